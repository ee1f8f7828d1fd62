#include "sim/vulkan/grid/grid_bench.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include "sim/core/parallel.h"
#include "sim/grid/advection.h"
#include "sim/grid/extrapolation.h"
#include "sim/grid/two_phase.h"
#include "sim/grid/viscosity.h"
#include "sim/solver/face_forces.h"
#include "sim/vulkan/device_grid.h"
#include "sim/vulkan/grid/device_viscosity.h"
#include "sim/vulkan/grid/grid_kernels.h"

namespace bubbles::gpu {
namespace {

/// Synthetic state: a rotating, sloshing velocity and a half-full box of water.
struct BenchState {
  GridDesc g;
  MacVelocity vel;
  Array3f phi;
  std::array<Array3u8, 3> valid;
  SolidBoundary solids;
};

BenchState make_state(Vec3i res) {
  BenchState s;
  s.g.res = res;
  s.g.dx = 1.0f / float(res.y);
  const Vec3f c = s.g.extent() * 0.5f;
  s.vel.resize(s.g);
  for (int a = 0; a < 3; ++a) {
    Array3f& u = s.vel[a];
    for (int k = 0; k < u.nz(); ++k)
      for (int j = 0; j < u.ny(); ++j)
        for (int i = 0; i < u.nx(); ++i) {
          const Vec3f p = s.g.face_center(a, i, j, k) - c;
          const Vec3f v(-p.z, 0.2f * std::sin(6.0f * p.x), p.x);
          u(i, j, k) = v[a];
        }
  }
  s.phi.resize(res);
  for (int k = 0; k < res.z; ++k)
    for (int j = 0; j < res.y; ++j)
      for (int i = 0; i < res.x; ++i) s.phi(i, j, k) = s.g.cell_center(i, j, k).y - c.y;
  for (int a = 0; a < 3; ++a) {
    s.valid[size_t(a)].resize(s.g.face_res(a), 0);
    Array3u8& v = s.valid[size_t(a)];
    for (int k = 0; k < v.nz(); ++k)
      for (int j = 0; j < v.ny(); ++j)
        for (int i = 0; i < v.nx(); ++i) v(i, j, k) = s.g.face_center(a, i, j, k).y < c.y ? 1 : 0;
  }
  s.solids.walls[3] = WallType::Open;
  s.solids.solid.resize(res, 0);
  return s;
}

size_t face_count(const GridDesc& g) {
  size_t n = 0;
  for (int a = 0; a < 3; ++a) n += DeviceField::count_of(g.face_res(a));
  return n;
}

/// Edges of the viscosity solve's stacked edge arrays (xy, xz, yz: res + the two axes).
size_t edge_count(const GridDesc& g) {
  size_t n = 0;
  for (Vec3i o : {Vec3i(1, 1, 0), Vec3i(1, 0, 1), Vec3i(0, 1, 1)}) n += DeviceField::count_of(g.res + o);
  return n;
}

/// Water, free surface (as Simulation::viscosity_properties without two-phase): the gas
/// side has the water's density and no viscosity.
constexpr PhaseProperties kWater{1000.0f, 1000.0f, 1e-3f, 0.0f};

}  // namespace

std::vector<KernelTiming> bench_grid_kernels(Context* ctx, const KernelBenchOptions& opts) {
  std::vector<KernelTiming> out;
  std::vector<Vec3i> sizes{Vec3i(128, 128, 128)};
  if (opts.large) sizes.push_back(Vec3i(256, 128, 128));
  constexpr int kLayers = 4;  // SolverSettings::extrapolation_layers' default
  for (const Vec3i res : sizes) {
    const bool large = res.x > 128;
    const BenchState st = make_state(res);
    const GridDesc& g = st.g;
    const float dt = 1.5f * g.dx / 0.5f;  // |u| <= ~0.5 m/s: departure points ~1.5 cells away
    const OpenBoundaryValue air{st.solids.walls, 5 * g.dx};
    const Vec3f gravity(0.0f, -9.81f, 0.0f);
    const double mass = double(g.cell_volume()) * 1000.0;
    const float kMaxAccel = 2.0f * 9.81f;  // m/s^2, the default of bubbles.max_reaction_accel
    const double F = double(face_count(g)) * 4.0, C = double(DeviceField::count_of(res)) * 4.0;  // bytes per array set
    const std::string size = std::to_string(res.x) + "x" + std::to_string(res.y) + "x" + std::to_string(res.z);
    // Large sizes run once (no warm-up call), as the issue asks.
    auto time = [&](const std::string& name, double bytes, const std::function<void()>& call) {
      KernelTiming t;
      t.family = "grid";
      t.kernel = name;
      t.size = size;
      t.bytes = bytes;
      if (large) {
        const auto a = std::chrono::steady_clock::now();
        call();
        t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
        t.repeats = 1;
      } else {
        t.seconds = median_seconds(opts.repeats, call);
        t.repeats = std::max(1, opts.repeats);
      }
      out.push_back(t);
    };
    // Least traffic per call (bytes): every input array read once and every output written once;
    // MacCormack also writes and reads its forward step; extrapolation's restore copies
    // (u and the masks, 4-byte words on the device) are counted with it.
    const double b_sl = 2 * F, b_mc = 4 * F + C, b_cell_sl = F + 2 * C, b_cell_mc = F + 4 * C;
    const double b_extrap = 4 * F + 4 * F;  // restore copies of u and masks (read + write), then read + write both
    const double b_forces = 4 * F, b_speed = F + C;
    // Viscosity (device_viscosity.cpp), as the device call moves it: every dispatch and copy
    // with each array it binds read or written once (faces F, cells C, edges E of 4 bytes;
    // the double CG iterate 2F; masks 4 bytes a face; the reductions' partials left out).
    // The CPU rows carry the same counts. Set-up: stack rho (2F), edge viscosities (C + E),
    // unknown mask + Jacobi diagonal (2C + E + 3F), stack u* (2F), x = masked u* (5F).
    const double E = double(edge_count(g)) * 4.0;
    const double b_cell_mu = 2 * C;
    const double b_visc_setup = 2 * F + (C + E) + (2 * C + E + 3 * F) + 2 * F + 5 * F;
    const double b_visc_op = 5 * F + C + E;  // A x: x (2F), mask, rho, mu, edge mu read; A x written
    const double b_visc_apply = b_visc_setup + b_visc_op + 2 * F;  // + unstack
    // Solve: the first residual and one true-residual check (A x, then r = b - A x: 6F),
    // per CG iteration A p (4F + C + E), the x/r update (9F) and the direction (4F), and
    // the write-back (x read, u written, unstacked: 5F).
    auto b_visc_solve = [&](int iterations) {
      return b_visc_setup + 2 * (b_visc_op + 6 * F) + iterations * (4 * F + C + E + 9 * F + 4 * F) + 5 * F;
    };
    // The solve's row names its CG iterations (the table has no field for them).
    auto name_solve = [&](const ViscosityResult& r) {
      out.back().kernel = "viscosity_solve_" + std::to_string(r.iterations) + "_iter";
      out.back().bytes = b_visc_solve(r.iterations);
    };
    if (!ctx) {
      MacVelocity o(g), scratch(g), u = st.vel, ext(g);
      Array3f po, ps;
      std::array<Array3u8, 3> valid;
      time("advect_velocity_semi_lagrangian", b_sl, [&] {
        advect_velocity(g, st.vel, dt, AdvectionScheme::SemiLagrangian, st.vel, o, scratch, &st.phi);
      });
      time("advect_velocity_maccormack", b_mc, [&] {
        advect_velocity(g, st.vel, dt, AdvectionScheme::MacCormack, st.vel, o, scratch, &st.phi);
      });
      time("advect_cell_field_maccormack", b_cell_mc, [&] {
        advect_cell_field(g, st.vel, dt, AdvectionScheme::MacCormack, st.phi, po, ps, &air);
      });
      time("advect_cell_field_semi_lagrangian", b_cell_sl, [&] {
        advect_cell_field(g, st.vel, dt, AdvectionScheme::SemiLagrangian, st.phi, po, ps, &air);
      });
      time("extrapolate_velocity_4", b_extrap, [&] {
        u = st.vel;
        valid = st.valid;
        extrapolate_velocity(u, valid, kLayers);
      });
      time("apply_forces", b_forces, [&] {
        // The force loop of Simulation::step.
        double imp[3];
        for (int a = 0; a < 3; ++a) {
          Array3f& ua = u[a];
          Array3f& ea = ext[a];
          imp[a] = parallel_sum(int64_t(ua.count()), [&](int64_t n) {
            const float e = cap_reaction(ea[size_t(n)], kMaxAccel);
            ua[size_t(n)] += dt * (gravity[a] + e);
            ea[size_t(n)] = 0.0f;
            return mass * double(dt) * double(e);
          });
        }
        (void)imp;
      });
      time("max_speed", b_speed, [&] {
        volatile double m = parallel_max(int64_t(st.phi.count()), [&](int64_t n) {
          const int i = int(n % res.x), j = int((n / res.x) % res.y), k = int(n / (int64_t(res.x) * res.y));
          if (st.phi[size_t(n)] >= g.dx) return 0.0f;
          return length(cell_velocity(st.vel, i, j, k));
        });
        (void)m;
      });
      ViscositySolver visc;
      Array3f mu;
      MacVelocity rho;
      compute_face_densities(g, st.phi, kWater, rho);
      time("cell_viscosity", b_cell_mu,
           [&] { cell_viscosity(g, st.phi, kWater.liquid_viscosity, kWater.gas_viscosity, mu); });
      time("viscosity_apply", b_visc_apply, [&] { visc.apply(g, st.solids, mu, rho, dt, st.vel, o); });
      ViscosityResult vr;
      time("viscosity_solve", 0.0, [&] {
        u = st.vel;  // a fresh u* every call (copy included in the time)
        vr = visc.solve(g, st.solids, mu, rho, dt, u);
      });
      name_solve(vr);
      continue;
    }
    GridKernels k(*ctx, g);
    DeviceMac vel(*ctx, g), o(*ctx, g), scratch(*ctx, g), u(*ctx, g), ext(*ctx, g);
    vel.upload(st.vel);
    DeviceField phi(*ctx, res), po(*ctx, res), ps(*ctx, res);
    phi.upload(st.phi);
    std::array<DeviceMask, 3> valid0, valid;
    for (int a = 0; a < 3; ++a) {
      valid0[size_t(a)] = upload_mask(*ctx, st.valid[size_t(a)], g.face_res(a));
      valid[size_t(a)] = DeviceMask(*ctx, g.face_res(a));
    }
    Buffer result(*ctx, 3 * sizeof(double)), capped(*ctx, sizeof(uint32_t));
    Stream s(*ctx);
    for (int a = 0; a < 3; ++a) s.fill(ext[a].buf, 0u);
    s.submit();
    time("advect_velocity_semi_lagrangian", b_sl, [&] {
      k.advect_velocity(s, vel, dt, AdvectionScheme::SemiLagrangian, vel, o, scratch, &phi);
      s.submit();
    });
    time("advect_velocity_maccormack", b_mc, [&] {
      k.advect_velocity(s, vel, dt, AdvectionScheme::MacCormack, vel, o, scratch, &phi);
      s.submit();
    });
    time("advect_cell_field_maccormack", b_cell_mc, [&] {
      k.advect_cell_field(s, vel, dt, AdvectionScheme::MacCormack, phi, po, ps, &air);
      s.submit();
    });
    time("advect_cell_field_semi_lagrangian", b_cell_sl, [&] {
      k.advect_cell_field(s, vel, dt, AdvectionScheme::SemiLagrangian, phi, po, ps, &air);
      s.submit();
    });
    time("extrapolate_velocity_4", b_extrap, [&] {
      for (int a = 0; a < 3; ++a) {
        s.copy(vel[a].buf, u[a].buf);
        s.copy(valid0[size_t(a)].buf, valid[size_t(a)].buf);
      }
      k.extrapolate_velocity(s, u, valid, kLayers);
      s.submit();
    });
    time("apply_forces", b_forces, [&] {
      k.apply_forces(s, u, ext, gravity, dt, mass, kMaxAccel, result, capped);
      s.submit();
    });
    time("max_speed", b_speed, [&] {
      k.max_speed(s, vel, phi, g.dx, result);
      s.submit();
    });
    DeviceViscositySolver visc(*ctx, g);
    const DeviceSolids solids(*ctx, g, st.solids);
    DeviceField mu(*ctx, res);
    DeviceMac rho(*ctx, g);
    visc.face_densities(s, phi, kWater, rho);
    s.submit();
    time("cell_viscosity", b_cell_mu, [&] {
      visc.cell_viscosity(s, phi, kWater.liquid_viscosity, kWater.gas_viscosity, mu);
      s.submit();
    });
    time("viscosity_apply", b_visc_apply, [&] {
      visc.apply(s, solids, mu, rho, dt, vel, o);
      s.submit();
    });
    ViscosityResult vr;
    time("viscosity_solve", 0.0, [&] {
      for (int a = 0; a < 3; ++a) s.copy(vel[a].buf, u[a].buf);  // a fresh u* every call
      vr = visc.solve(s, solids, mu, rho, dt, u);
      s.submit();
    });
    name_solve(vr);
  }
  return out;
}

}  // namespace bubbles::gpu
