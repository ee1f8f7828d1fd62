// `bubbles bench sph`: SPH bubble substeps timed phase by phase (see sph_bench.h).
#include "sim/bench/sph_bench.h"
#include "sim/sph/sph_forces.h"

#include <tbb/info.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <string>
#include "sim/bench/projection_bench.h"
#include "sim/core/parallel.h"
#include "sim/core/rng.h"
#include "sim/core/timer.h"
#include "sim/sph/bubble_system.h"

namespace bubbles {
namespace {
/// Cells per edge of the plume's box (sph_bench_plume): count / per_cell cells.
int plume_side(size_t count, int res, float per_cell) {
  const double cells = double(count) / double(std::max(1e-3f, per_cell));
  return std::clamp(int(std::lround(std::cbrt(cells))), 1, res - 8);
}
}  // namespace

namespace {

constexpr double kPi = 3.14159265358979323846;

// ABC flow (Arnold-Beltrami-Childress), A = B = C = amp, wavenumber k (1/m):
//   u = amp (sin kz + cos ky, sin kx + cos kz, sin ky + cos kx): div u = 0, curl u = k u.
Vec3f abc_velocity(Vec3f x, float amp, float k) {
  return Vec3f{std::sin(k * x.z) + std::cos(k * x.y), std::sin(k * x.x) + std::cos(k * x.z),
               std::sin(k * x.y) + std::cos(k * x.x)} *
         amp;
}

void fill_velocity(const GridDesc& g, MacVelocity& u, float amp) {
  const float k = float(2.0 * kPi) / g.extent().x;
  for (int a = 0; a < 3; ++a) {
    const Vec3i fr = g.face_res(a);
    const Vec3i o = axis_offset(a);
    parallel_for_3d(fr, [&](int i, int j, int kk) {
      // Face (i,j,k) of axis a: at origin + (i, j, k) dx + 0.5 dx on the other two axes.
      Vec3f x = g.origin + (Vec3f(float(i), float(j), float(kk)) + Vec3f(0.5f) - Vec3f(float(o.x), float(o.y), float(o.z)) * 0.5f) * g.dx;
      const int n = a == 0 ? i : (a == 1 ? j : kk);
      u[a](i, j, kk) = (n == 0 || n == g.res[a]) ? 0.0f : abc_velocity(x, amp, k)[a];
    });
  }
}

// Mean number of bubbles (self excluded) within the pair-force radius and within each
// bubble's own density support h_i.
std::pair<double, double> mean_neighbors(const BubbleParticles& p, const SphForceParams& prm) {
  const float radius = sph_interaction_radius(p, prm);
  NeighborGrid ng;
  Vec3f lo(1e30f), hi(-1e30f);
  for (size_t n = 0; n < p.size(); ++n)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p.position(n)[a]), hi[a] = std::max(hi[a], p.position(n)[a]);
  ng.build(p, lo, radius, neighbor_grid_dims_for_box(lo, hi, radius));
  std::vector<int> pair(p.size()), dens(p.size());
  parallel_for(int64_t(p.size()), [&](int64_t n) {
    const float h = prm.support_scale * p.radius[size_t(n)];
    int a = -1, b = -1;
    ng.for_each_neighbor(p.position(size_t(n)), radius, [&](uint32_t, Vec3f, float d2) {
      ++a;
      b += d2 < h * h ? 1 : 0;
    });
    pair[size_t(n)] = a;
    dens[size_t(n)] = b;
  });
  double sa = 0, sb = 0;
  for (size_t n = 0; n < p.size(); ++n) sa += pair[n], sb += dens[n];
  const double c = double(std::max<size_t>(1, p.size()));
  return {sa / c, sb / c};
}

}  // namespace

nlohmann::json run_sph_bench(const SphBenchOptions& o) {
  const int res = std::max(8, o.grid);
  const float dx = 0.01f;  // 1 cm, as scenes/rising_bubbles_small.toml: radii 3-8 mm
  const GridDesc g{{res, res, res}, dx, Vec3f{}};
  const SolidBoundary solid;  // closed walls, no obstacle
  MacVelocity u(g);
  const float amp = 0.1f;
  fill_velocity(g, u, amp);
  Array3f phi(g.res, 0.0f);
  const float surface = 0.9f * g.extent().y;
  parallel_for_3d(g.res, [&](int i, int j, int k) { phi(i, j, k) = g.cell_center(i, j, k).y - surface; });

  BubbleSystemSettings s;
  s.self_induced_correction = o.self_induced;
  s.sph.pressure_on = true;
  s.sph.pressure_k = 1.0f;
  s.sph.cohesion_on = true;
  s.sph.cohesion_k = 1e-10f;
  s.sph.vorticity_on = true;
  s.sph.vorticity_eps = 1e-6f;
  s.preset = BubblePreset::physical();
  s.preset.disturbance_on = true;
  s.cfl = 1e9f;  // substeps set by min_substeps = max_substeps
  s.min_substeps = s.max_substeps = std::max(1, o.substeps);
  s.seed = 11;

  nlohmann::json out;
  out["cpu_model"] = cpu_model_name();
  out["sph_simd"] = sph_simd_in_use() == SphSimd::kAvx2 ? "avx2" : "baseline";
  out["threads"] = tbb::info::default_concurrency();
  out["settings"] = {{"grid", {res, res, res}},
                     {"dx_m", dx},
                     {"radius_dx", {0.3, 0.8}},
                     {"bubbles_per_cell", o.per_cell},
                     {"velocity", "ABC flow, amplitude 0.1 m/s, wavelength = domain"},
                     {"terms", "pressure k=1, cohesion k=1e-10, vorticity eps=1e-6, drag Tomiyama, lift, buoyancy, "
                               "disturbance"},
                     {"self_induced_correction", o.self_induced},
                     {"substeps_per_grid_step", s.min_substeps},
                     {"dt_grid_s", o.dt_grid},
                     {"timed_grid_steps", o.repeats}};
  out["counts"] = nlohmann::json::array();
  for (const size_t count : o.counts) {
    s.max_bubbles = count;
    BubbleSystem b(s);
    const BubbleParticles plume = sph_bench_plume(count, res, dx, o.per_cell);
    for (size_t n = 0; n < plume.size(); ++n)
      b.add_bubble(plume.position(n), sample_velocity(g, u, plume.position(n)), plume.radius[n]);
    MacVelocity accel(g);
    PhaseTimes times;
    b.advance(g, solid, u, phi, o.dt_grid, accel, 998.0f);  // warm-up (first touch, sorting)
    const auto [nb_pair, nb_density] = mean_neighbors(b.particles(), s.sph);
    b.set_phase_times(&times);
    double best = 1e30;
    int substeps = 0;
    const std::clock_t cpu0 = std::clock();
    for (int r = 0; r < std::max(1, o.repeats); ++r) {
      Stopwatch w;
      const BubbleStepStats st = b.advance(g, solid, u, phi, o.dt_grid, accel, 998.0f);
      best = std::min(best, w.seconds());
      substeps += st.substeps;
    }
    const double cpu_s = double(std::clock() - cpu0) / double(CLOCKS_PER_SEC);
    b.set_phase_times(nullptr);
    const BubbleParticles& p = b.particles();
    const double mean_speed =
        parallel_sum(int64_t(p.size()), [&](int64_t n) { return length(p.velocity(size_t(n))); }) /
        double(std::max<size_t>(1, p.size()));
    const int steps = std::max(1, o.repeats);
    nlohmann::json phases = nlohmann::json::object();
    double sub_ms = 0.0, step_ms = 0.0;
    for (const auto& [name, sec] : times) {
      const bool per_sub = name.find(".sub_") != std::string::npos;
      const double ms = 1e3 * sec / double(per_sub ? std::max(1, substeps) : steps);
      phases[name] = ms;
      (per_sub ? sub_ms : step_ms) += ms;
    }
    nlohmann::json row;
    row["bubbles"] = count;
    row["bubbles_end"] = b.particles().size();
    row["box_cells"] = plume_side(count, res, o.per_cell);
    row["substeps"] = substeps;
    row["grid_steps"] = steps;
    row["neighbors_mean"] = nb_pair;
    row["density_neighbors_mean"] = nb_density;
    row["substep_ms"] = sub_ms;
    row["ns_per_bubble"] = 1e6 * sub_ms / double(std::max<size_t>(1, count));
    row["step_overhead_ms"] = step_ms;
    row["advance_best_ms"] = 1e3 * best;
    // Process CPU time (all threads) of the timed advances: the work, whatever the load.
    row["cpu_ms_per_advance"] = 1e3 * cpu_s / double(steps);
    row["phases_ms"] = phases;
    row["mean_speed_m_s"] = mean_speed;
#ifndef BUBBLES_BENCH_OLD_API
    row["neighbor_capped"] = b.neighbor_capped_total();
    row["slip_capped"] = b.slip_capped_total();
#endif
    out["counts"].push_back(row);
  }
  return out;
}

BubbleParticles sph_bench_plume(size_t count, int res, float dx, float per_cell) {
  // The occupied box: count / per_cell cells, centred in x and z, 4 cells above the floor.
  const int side = plume_side(count, res, per_cell);
  const float lo_xz = 0.5f * float(res - side) * dx, lo_y = 4.0f * dx;
  const Vec3f lo{lo_xz, lo_y, lo_xz}, hi = lo + Vec3f(float(side) * dx);
  Pcg32 rng(2026, 4);
  BubbleParticles p;
  p.reserve(count);
  for (size_t n = 0; n < count; ++n) {
    const Vec3f x{rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z)};
    const float r = rng.uniform(0.3f, 0.8f) * dx;
    p.add(x, {}, r, mass_for_radius(r, 1.2f));
  }
  return p;
}

}  // namespace bubbles
