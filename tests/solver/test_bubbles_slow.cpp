// The shipped test-sized Fig. 3 scene, scenes/rising_bubbles_small.toml, for 2 s of
// animation (48 frames, ~40 s on 2 cores): bubbles are seeded at the floor at 150/s, rise
// through the 0.42 m of water at ~0.25 m/s plus the plume they drive, and pop at the
// surface, so the count levels off below what the emitter has made; no safety cap fires.
#include <gtest/gtest.h>

#include <string>
#include "sim/scene/scene_loader.h"
#include "sim/solver/simulation.h"
#include "sim/sph/bubble_system.h"

namespace bubbles {
namespace {

TEST(RisingBubblesSmallScene, BubblesRiseDriveAPlumeAndPop) {
  Scene s = load_scene_file(std::string(BUBBLES_SOURCE_DIR) + "/scenes/rising_bubbles_small.toml");
  Simulation sim(s);
  int emitted = 0, popped = 0, capped = 0;
  double max_speed = 0;
  for (int f = 0; f < 48; ++f) {
    const FrameStats fs = sim.advance_frame();
    emitted += fs.bubbles_emitted;
    popped += fs.bubbles_popped;
    capped += fs.bubbles_neighbor_capped + fs.bubbles_slip_capped;
    max_speed = std::max(max_speed, fs.max_speed);
  }
  EXPECT_NEAR(emitted, 300, 2) << "150 bubbles/s for 2 s";
  EXPECT_GT(popped, 30) << "the first bubbles reach the surface after ~1.5 s";
  EXPECT_EQ(size_t(emitted - popped), sim.bubbles()->particles().size()) << "bubbles lost or made elsewhere";
  EXPECT_EQ(capped, 0);
  // The plume: bubbles drag the water up, but a 2 s plume of 150 bubbles/s stays far from
  // the m/s of a blow-up (bubble slip ~0.25 m/s plus the water's rise).
  EXPECT_GT(max_speed, 0.05);
  EXPECT_LT(max_speed, 1.5);
  // Water neither made nor lost by the bubbles: the level set keeps its volume.
  EXPECT_NEAR(sim.water_volume() / sim.reference_volume(), 1.0, 0.01);
}

}  // namespace
}  // namespace bubbles
