// The shipped scenes/air_pocket.toml at its own resolution (32 x 48 x 32, 24 frames,
// about 6 minutes on 2 cores): issue 3's "volume conservation of a rising air pocket
// (<= 1 % over the run at the default scene resolution)". Label slow.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/scene/scene_loader.h"
#include "sim/solver/simulation.h"

namespace bubbles {
namespace {

TEST(TwoPhaseSlow, AirPocketSceneHoldsWaterVolumeWithinOnePercent) {
  // With the scene's settings (volume correction on) the drift must stay below 1 %; the
  // uncorrected solver ends 1.5 % short, from the film over the pocket bursting and the
  // sloshing after it (docs/design.md).
  Scene s = load_scene_file(std::string(BUBBLES_SOURCE_DIR) + "/scenes/air_pocket.toml");
  ASSERT_TRUE(s.solver.volume_correction);
  Simulation sim(s);
  const double v0 = sim.water_volume();
  double drift = 0;
  for (int f = 0; f < s.output.frames; ++f) {
    const FrameStats fs = sim.advance_frame();
    drift = std::max(drift, std::fabs(fs.water_volume / v0 - 1.0));
    std::printf("frame %d: volume %.6f m^3, %d steps, max |u| %.2f m/s\n", fs.frame, fs.water_volume, fs.steps,
                fs.max_speed);
  }
  EXPECT_LE(drift, 0.01);
}

}  // namespace
}  // namespace bubbles
