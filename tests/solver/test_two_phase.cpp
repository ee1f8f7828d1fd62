// The two-phase grid solver end to end: a column at rest, the Hysing rising bubble
// against TP2D, the density-ratio-1000 case staying finite, the shape metrics, the
// rising air pocket scene and the volume correction.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/scene/scene_loader.h"
#include "sim/solver/simulation.h"
#include "sim/validation/cases.h"

namespace bubbles {
namespace {

nlohmann::json run(nlohmann::json (*f)(const ValidateOptions&), std::map<std::string, std::string> opts) {
  ValidateOptions o;
  o.values = std::move(opts);
  return f(o);
}

TEST(TwoPhase, StillColumnStaysAtRestAtRatio1000) {
  // Validation-data §9: a flat water/air interface at rest must stay at rest. The
  // ghost-fluid face density makes the discrete hydrostatic state exact, so what is left
  // is the solver tolerance (1e-6): issue target 1e-4 m/s, measured ~4e-8 at 32 cells.
  const nlohmann::json r = run(run_still_column, {{"ratio", "1000"}, {"res", "16"}});
  EXPECT_LE(r["max_velocity"].get<double>(), 1e-6);
  EXPECT_LE(r["max_velocity_any_step"].get<double>(), 1e-6);
  EXPECT_LE(std::fabs(r["volume_drift"].get<double>()), 1e-4);
}

TEST(TwoPhase, HysingCase1AtCoarseResolutionIsNearTP2D) {
  // Hysing et al. 2009 case 1 at h = 1/20 (10 cells across the bubble's radius... 5
  // cells) to t = 3. The errors shrink with h (docs/validation-cases.md: 3.6/1.5/0.8 % for v_max
  // at N = 20/40/80); at N = 20 we hold v_max within 5 %, c_min within 1.5 % and the
  // final centroid within 2 % of TP2D (0.2417, 0.9013, 1.0813), and the rise velocity
  // peak where TP2D has it (t ~ 0.92 +- 0.1).
  const nlohmann::json r = run(run_hysing, {{"case", "1"}, {"res", "20"}});
  EXPECT_LE(r["v_max_rel_error"].get<double>(), 0.05);
  EXPECT_LE(r["c_min_rel_error"].get<double>(), 0.015);
  EXPECT_LE(r["yc_t3_rel_error"].get<double>(), 0.02);
  EXPECT_NEAR(r["t_v_max"].get<double>(), 0.92, 0.1);
}

TEST(TwoPhase, HysingCase2AtRatio1000RunsToTheEndAndRises) {
  // Case 2 (density ratio 1000, viscosity ratio 100) must reach t = 3 with no NaN or
  // blow-up (either would throw NumericalError); the bubble rises past y = 1 and, with
  // the particle level set both phases use (air particles correct too), keeps its area
  // within 5 % (measured 3.8 %; the level set alone loses 22 % into its thin skirts).
  nlohmann::json r;
  ASSERT_NO_THROW(r = run(run_hysing, {{"case", "2"}, {"res", "20"}, {"method", "pls"}}));
  EXPECT_GT(r["yc_end"].get<double>(), 1.0);
  EXPECT_LT(r["yc_end"].get<double>(), 1.3);
  EXPECT_LE(r["area_drift_max"].get<double>(), 0.05);
}

TEST(BubbleShape2D, CircleHasUnitCircularityAndExactCentroid) {
  // A disk of radius 20 cells: the smeared-Heaviside area is second order (< 0.1 %), the
  // marching-squares perimeter of an inscribed polyline is short by ~(pi/2)^2/(6 R^2)
  // per segment (< 0.1 %), so circularity is 1 to 0.2 %.
  GridDesc g{{80, 160, 1}, 1.0f / 80.0f, {0, 0, 0}};
  Array3f phi(g.res);
  for (int j = 0; j < g.res.y; ++j)
    for (int i = 0; i < g.res.x; ++i) {
      const Vec3f p = g.cell_center(i, j, 0);
      phi(i, j, 0) = 0.25f - std::hypot(p.x - 0.5f, p.y - 0.6f);
    }
  const BubbleShape2D b = measure_bubble_2d(g, phi);
  EXPECT_NEAR(b.area, M_PI * 0.0625, 1e-3 * M_PI * 0.0625);
  EXPECT_NEAR(b.centroid_x, 0.5, 1e-4);
  EXPECT_NEAR(b.centroid_y, 0.6, 1e-4);
  EXPECT_NEAR(b.perimeter, 2 * M_PI * 0.25, 1e-3 * 2 * M_PI * 0.25);
  EXPECT_NEAR(b.circularity, 1.0, 2e-3);
  // An ellipse with semi-axes 0.25 and 0.125: Ramanujan's perimeter gives c = 0.9213.
  for (int j = 0; j < g.res.y; ++j)
    for (int i = 0; i < g.res.x; ++i) {
      const Vec3f p = g.cell_center(i, j, 0);
      const float x = (p.x - 0.5f) / 0.25f, y = (p.y - 0.6f) / 0.125f;
      phi(i, j, 0) = 0.125f * (1.0f - std::sqrt(x * x + y * y));  // not a distance: area and contour only
    }
  const BubbleShape2D e = measure_bubble_2d(g, phi);
  const double a = 0.25, bb = 0.125, h = std::pow(a - bb, 2) / std::pow(a + bb, 2);
  const double perim = M_PI * (a + bb) * (1 + 3 * h / (10 + std::sqrt(4 - 3 * h)));
  EXPECT_NEAR(e.perimeter, perim, 2e-3 * perim);
}

/// scenes/air_pocket.toml with `cells` cells along x (same physics, coarser grid).
Scene air_pocket(int cells, bool correct) {
  Scene s = load_scene_file(std::string(BUBBLES_SOURCE_DIR) + "/scenes/air_pocket.toml");
  const float dx = (s.domain.max.x - s.domain.min.x) / float(cells);
  s.domain.res = Vec3i(cells, int(std::lround((s.domain.max.y - s.domain.min.y) / dx)),
                       int(std::lround((s.domain.max.z - s.domain.min.z) / dx)));
  s.domain.dx = dx;
  s.solver.volume_correction = correct;
  return s;
}

TEST(TwoPhase, AirPocketRisesWithVolumeHeld) {
  // The air_pocket scene at half its resolution (16 cells across), 0.75 s: the pocket
  // rises (the mean height of air cells more than 6 cm under the water line climbs by
  // more than 3 cm in the first 0.25 s; free rise at ~2g from rest would give ~6 cm), and
  // with the scene's volume correction the water volume stays within 1e-3 (two Newton
  // steps per grid step leave ~1e-6). The full-resolution scene is test_two_phase_slow.
  Scene s = air_pocket(16, true);
  Simulation sim(s);
  const double v0 = sim.reference_volume();
  auto pocket_height = [&] {
    double sy = 0, n = 0;
    for (int k = 0; k < sim.grid().res.z; ++k)
      for (int j = 0; j < sim.grid().res.y; ++j)
        for (int i = 0; i < sim.grid().res.x; ++i) {
          const Vec3f c = sim.grid().cell_center(i, j, k);
          if (c.y < 0.30f && sim.phi()(i, j, k) > 0) sy += c.y, n += 1;
        }
    return n > 0 ? sy / n : -1.0;
  };
  const double y0 = pocket_height();
  EXPECT_NEAR(y0, 0.12, 0.01);
  double drift = 0;
  for (int f = 0; f < 18; ++f) {
    sim.advance_frame();
    drift = std::max(drift, std::fabs(sim.water_volume() / v0 - 1.0));
    if (f == 5) {
      EXPECT_GT(pocket_height(), y0 + 0.03);
    }
  }
  EXPECT_LE(drift, 1e-3);
}

TEST(TwoPhase, AirPocketWithoutCorrectionLosesLittleWater) {
  // The same run with the correction off measures the solver's own conservation, which
  // changes where the film over the pocket thins below a cell and bursts and while the
  // surface sloshes (docs/design.md). Guard: within 5 % at 16 cells.
  Scene s = air_pocket(16, false);
  Simulation sim(s);
  const double v0 = sim.reference_volume();
  for (int f = 0; f < 18; ++f) sim.advance_frame();
  EXPECT_LE(std::fabs(sim.water_volume() / v0 - 1.0), 0.05);
}

}  // namespace
}  // namespace bubbles
