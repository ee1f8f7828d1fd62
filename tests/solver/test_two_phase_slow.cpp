// The shipped scenes/air_pocket.toml at its own resolution (32 x 48 x 32, 24 frames,
// about 6 minutes on 2 cores): issue 3's "volume conservation of a rising air pocket
// (<= 1 % over the run at the default scene resolution)". Label slow.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>

#include "sim/scene/scene_loader.h"
#include "sim/solver/simulation.h"

namespace bubbles {
namespace {

TEST(TwoPhaseSlow, AirPocketSceneHoldsWaterVolumeWithinOnePercent) {
  // With the scene's settings (volume correction on) the drift must stay below 1 %; the
  // uncorrected solver ends 1.25 % off (docs/design.md).
  Scene s = load_scene_file(std::string(BUBBLES_SOURCE_DIR) + "/scenes/air_pocket.toml");
  ASSERT_TRUE(s.solver.volume_correction);
  Simulation sim(s);
  const double v0 = sim.reference_volume();
  auto deep_air_cells = [&] {  // air cells more than 6 cm under the initial water line
    int64_t n = 0;
    for (int k = 0; k < sim.grid().res.z; ++k)
      for (int j = 0; j < sim.grid().res.y; ++j)
        for (int i = 0; i < sim.grid().res.x; ++i)
          if (sim.grid().cell_center(i, j, k).y < 0.30f && sim.phi()(i, j, k) > 0) ++n;
    return n;
  };
  const int64_t pocket0 = deep_air_cells();
  double drift = 0;
  for (int f = 0; f < s.output.frames; ++f) {
    const FrameStats fs = sim.advance_frame();
    drift = std::max(drift, std::fabs(fs.water_volume / v0 - 1.0));
    std::printf("frame %d: volume %.6f m^3, %d steps, max |u| %.2f m/s\n", fs.frame, fs.water_volume, fs.steps,
                fs.max_speed);
  }
  EXPECT_LE(drift, 0.01);
  // The pocket broke through the surface: under a quarter of its cells' worth of air is
  // left 6 cm or more under the water line (troughs of the sloshing surface and small
  // entrained pockets; measured on the cached frames: the pocket's top reaches the
  // surface by frame 7 and the deep air falls to ~15 % by frame 16).
  EXPECT_LT(deep_air_cells(), pocket0 / 4) << "of " << pocket0;
}

}  // namespace
}  // namespace bubbles
