// bubbles_bench_advection [--scene PATH] [--warmup N] [--repeats N] [--threads T] [--swirl M_PER_S]
//   [--only KERNEL]...:
// times the CPU kernels of a grid step's advection, level set and reinitialisation
// phases one by one on a scene's real state (issue 8, docs/performance.md "Fig. 3 at
// full size"), and prints one JSON object with each kernel's median and minimum wall
// seconds, its process CPU seconds (all threads; steadier than wall time on a shared
// machine) and an FNV-1a hash of its output, so that two builds can be compared both for
// speed and for bitwise-identical results.
//
// The state: the scene's Simulation (CPU backend) after `warmup` grid steps of
// stable_dt() each, plus (--swirl A, m/s) an ABC flow of amplitude A on every face, so
// that a still tank's departure points move off the sample points as in a running
// simulation (Fig. 3 reaches |u| ~ 0.23 m/s). Every timed call starts from copies of
// that state, so repeats do the same work and give the same hash.
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/core/parallel.h"
#include "sim/core/timer.h"
#include "sim/grid/advection.h"
#include "sim/levelset/particle_level_set.h"
#include "sim/levelset/reinitialize.h"
#include "sim/scene/scene_loader.h"
#include "sim/solver/simulation.h"

namespace {

using namespace bubbles;

/// FNV-1a 64 over raw bytes, continuing from h.
uint64_t fnv1a(const void* data, size_t bytes, uint64_t h = 0xcbf29ce484222325ULL) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t n = 0; n < bytes; ++n) h = (h ^ p[n]) * 0x100000001b3ULL;
  return h;
}
uint64_t hash_array(const Array3f& a, uint64_t h = 0xcbf29ce484222325ULL) {
  return fnv1a(a.data(), a.count() * sizeof(float), h);
}
uint64_t hash_mac(const MacVelocity& u) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (int a = 0; a < 3; ++a) h = hash_array(u[a], h);
  return h;
}
uint64_t hash_pls(const ParticleLevelSet& p) {
  uint64_t h = 0xcbf29ce484222325ULL;
  h = fnv1a(p.x().data(), p.x().size() * sizeof(float), h);
  h = fnv1a(p.y().data(), p.y().size() * sizeof(float), h);
  h = fnv1a(p.z().data(), p.z().size() * sizeof(float), h);
  h = fnv1a(p.radius().data(), p.radius().size() * sizeof(float), h);
  return fnv1a(p.sign().data(), p.sign().size(), h);
}
std::string hex(uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scene_path = "scenes/rising_bubbles.toml";
  int warmup = 2, repeats = 3, threads = 0;
  float swirl = 0.1f;
  std::vector<std::string> only;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    const bool has_value = a + 1 < argc;
    if (arg == "--scene" && has_value) scene_path = argv[++a];
    else if (arg == "--warmup" && has_value) warmup = std::atoi(argv[++a]);
    else if (arg == "--repeats" && has_value) repeats = std::atoi(argv[++a]);
    else if (arg == "--threads" && has_value) threads = std::atoi(argv[++a]);
    else if (arg == "--swirl" && has_value) swirl = float(std::atof(argv[++a]));
    else if (arg == "--only" && has_value) only.push_back(argv[++a]);
    else {
      std::cerr << "usage: bubbles_bench_advection [--scene PATH] [--warmup N >= 0] [--repeats N >= 1] "
                   "[--threads T] [--swirl M_PER_S] [--only KERNEL]...\n";
      return 2;
    }
  }
  if (warmup < 0 || repeats < 1) {
    std::cerr << "need --warmup >= 0 and --repeats >= 1\n";
    return 2;
  }
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);

  try {
    const Scene scene = load_scene_file(scene_path);
    Stopwatch setup;
    Simulation sim(scene, Backend::Cpu);
    for (int s = 0; s < warmup; ++s) sim.step(sim.stable_dt());
    const double setup_s = setup.seconds();
    const GridDesc& g = sim.grid();
    if (swirl != 0.0f) {
      // ABC flow with one period across the domain's width.
      const float kw = 2.0f * 3.14159265f / g.extent().x;
      for (int a = 0; a < 3; ++a) {
        Array3f& u = sim.velocity()[a];
        parallel_for_3d(u.size(), [&](int i, int j, int k) {
          const Vec3f p = g.face_center(a, i, j, k) * kw;
          const Vec3f v(std::sin(p.z) + std::cos(p.y), std::sin(p.x) + std::cos(p.z), std::sin(p.y) + std::cos(p.x));
          u(i, j, k) += 0.5f * swirl * v[a];
        });
      }
    }
    const float dt = float(sim.stable_dt());
    const AdvectionScheme scheme = scene.solver.advection;
    const MacVelocity vel = sim.velocity();
    const Array3f phi = sim.phi();
    const OpenBoundaryValue air{sim.solids().walls, float(Simulation::kBandCells) * g.dx};

    nlohmann::json j;
    j["benchmark"] = "advection";
    j["scene"] = scene_path;
    j["res"] = {g.res.x, g.res.y, g.res.z};
    j["warmup_steps"] = warmup;
    j["swirl"] = swirl;
    j["setup_seconds"] = setup_s;
    j["dt"] = dt;
    j["pls_particles"] = sim.particles() ? sim.particles()->size() : 0;
    nlohmann::json kernels = nlohmann::json::array();
    // prepare() (untimed) resets the inputs, run() is timed, hash() digests the output.
    auto time = [&](const std::string& name, const std::function<void()>& prepare, const std::function<void()>& run,
                    const std::function<uint64_t()>& hash) {
      if (!only.empty() && std::find(only.begin(), only.end(), name) == only.end()) return;
      std::vector<double> t, cpu;
      uint64_t h = 0;
      bool same = true;
      for (int r = 0; r < repeats; ++r) {
        prepare();
        const std::clock_t c0 = std::clock();
        Stopwatch w;
        run();
        t.push_back(w.seconds());
        cpu.push_back(double(std::clock() - c0) / CLOCKS_PER_SEC);
        const uint64_t hr = hash();
        if (r > 0 && hr != h) same = false;
        h = hr;
      }
      std::vector<double> sorted = t;
      std::sort(sorted.begin(), sorted.end());
      kernels.push_back({{"kernel", name},
                         {"seconds", t},
                         {"median_seconds", sorted[sorted.size() / 2]},
                         {"min_seconds", sorted.front()},
                         {"cpu_seconds", cpu},
                         {"hash", hex(h)},
                         {"repeats_agree", same}});
    };

    MacVelocity vel_out, vel_scratch;
    time("advect_velocity", [] {},
         [&] { advect_velocity(g, vel, dt, scheme, vel, vel_out, vel_scratch, &phi); },
         [&] { return hash_mac(vel_out); });
    Array3f phi_out, phi_scratch;
    time("advect_level_set", [] {},
         [&] { advect_cell_field(g, vel, dt, scheme, phi, phi_out, phi_scratch, &air); },
         [&] { return hash_array(phi_out); });
    Array3f work;
    time("reinitialize", [&] { work = phi; },
         [&] { reinitialize(g, work, Simulation::kBandCells); },
         [&] { return hash_array(work); });
    // The level set after one advection through the (swirled) velocity: an interface
    // that has moved off the distance field, as reinitialisation sees it in a step.
    Array3f phi_adv;
    advect_cell_field(g, vel, dt, scheme, phi, phi_adv, phi_scratch, &air);
    time("reinitialize_advected", [&] { work = phi_adv; },
         [&] { reinitialize(g, work, Simulation::kBandCells); },
         [&] { return hash_array(work); });
    if (const ParticleLevelSet* pls0 = sim.particles()) {
      std::unique_ptr<ParticleLevelSet> pls;
      time("pls_advect", [&] { pls = std::make_unique<ParticleLevelSet>(*pls0); },
           [&] { pls->advect(vel, dt); },
           [&] { return hash_pls(*pls); });
      // Correction and radius adjustment against the advected level set (as in a step).
      ParticleLevelSet moved(*pls0);
      moved.advect(vel, dt);
      int corrected = 0;
      time("pls_correct", [&] { work = phi_adv; },
           [&] { corrected = moved.correct(work); },
           [&] { return hash_array(work); });
      j["pls_corrected"] = corrected;
      time("pls_adjust_radii", [&] { pls = std::make_unique<ParticleLevelSet>(moved); },
           [&] { pls->adjust_radii(phi_adv); },
           [&] { return hash_pls(*pls); });
    }
    j["kernels"] = kernels;
    std::cout << j.dump(2) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "bubbles_bench_advection: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
