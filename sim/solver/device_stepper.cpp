#include "sim/solver/device_stepper.h"

#include <cmath>
#include <limits>

#include "sim/core/error.h"
#include "sim/core/timer.h"
#include "sim/grid/extrapolation.h"
#include "sim/levelset/level_set.h"
#include "sim/solver/simulation.h"
#include "sim/sph/bubble_system.h"
#include "sim/vulkan/device_grid.h"
#include "sim/vulkan/vulkan_context.h"
#ifdef BUBBLES_VK_GRID
#include "sim/vulkan/grid/device_viscosity.h"
#include "sim/vulkan/grid/grid_kernels.h"
#endif
#ifdef BUBBLES_VK_PRESSURE
#include "sim/vulkan/pressure/device_projection.h"
#endif
#ifdef BUBBLES_VK_SPH
#include "sim/vulkan/sph/sph_bubble_system.h"
#endif
#ifdef BUBBLES_VK_LEVELSET
#include "sim/vulkan/levelset/device_particle_level_set.h"
#include "sim/vulkan/levelset/device_reinitializer.h"
#endif

namespace bubbles {
namespace {

/// State groups with a host and a device copy.
enum Group : unsigned {
  kVel = 1u << 0,        // Simulation::vel_
  kPhi = 1u << 1,        // Simulation::phi_
  kExt = 1u << 2,        // Simulation::external_
  kFaceValid = 1u << 3,  // Simulation::face_valid_ / the projection's valid faces
  kPls = 1u << 4,        // the particle level set's particles
  kBubbles = 1u << 5,    // the SPH bubbles (device -> host only: the host never moves them)
  kAll = (1u << 6) - 1
};

}  // namespace

struct DeviceStepper::Impl {
  std::unique_ptr<gpu::Context> ctx;
  std::unique_ptr<gpu::Stream> stream;
  GridDesc grid;
  gpu::DeviceMac vel, vel_tmp, vel_scratch, ext;
  gpu::DeviceField phi, phi_tmp, phi_scratch;
  gpu::DeviceSolids solids;
  std::array<gpu::DeviceMask, 3> face_valid;
  gpu::Buffer scalars;  // small results read back: 8 doubles
  gpu::Buffer counts;   // small integer results read back: 4 uint32
#ifdef BUBBLES_VK_GRID
  std::unique_ptr<gpu::GridKernels> grid_kernels;
  std::unique_ptr<gpu::DeviceViscositySolver> viscosity;  // only when the scene has viscosity
  gpu::DeviceField cell_mu;                               // its cell viscosities (Pa s)
  gpu::DeviceMac face_rho;                                // and face densities (kg/m^3)
#endif
#ifdef BUBBLES_VK_PRESSURE
  std::unique_ptr<gpu::DeviceProjection> projection;
#endif
#ifdef BUBBLES_VK_SPH
  std::unique_ptr<gpu::DeviceBubbleSystem> bubbles;
#endif
#ifdef BUBBLES_VK_LEVELSET
  std::unique_ptr<gpu::DeviceReinitializer> reinit;
  std::unique_ptr<gpu::DeviceParticleLevelSet> pls;
#endif
  unsigned host_stale = 0;     // groups whose newest copy is on the device
  unsigned device_stale = kAll;  // groups whose newest copy is on the host
  double bytes = 0;
  std::vector<std::string> device_phases;

  /// Makes the host copy of `groups` current.
  void need_host(Simulation& sim, unsigned groups) {
    const unsigned g = groups & host_stale;
    if (!g) return;
    if (g & kVel) bytes += download_mac(vel, sim.vel_);
    if (g & kPhi) bytes += download_field(phi, sim.phi_);
    if (g & kExt) bytes += download_mac(ext, sim.external_);
    if (g & kFaceValid) {
      for (int a = 0; a < 3; ++a) {
        gpu::download_mask(face_valid[size_t(a)], sim.face_valid_[size_t(a)]);
        bytes += double(face_valid[size_t(a)].count()) * 4;
      }
    }
#ifdef BUBBLES_VK_LEVELSET
    if ((g & kPls) && pls && sim.pls_) {
      pls->download(*sim.pls_);
      bytes += double(sim.pls_->size()) * 24;
    }
#endif
#ifdef BUBBLES_VK_SPH
    if ((g & kBubbles) && bubbles && sim.bubbles_) {
      bubbles->download(*sim.bubbles_);
      bytes += double(sim.bubbles_->particles().size()) * (4.0 * gpu::kBubbleFields + 4.0);
    }
#endif
    host_stale &= ~g;
  }
  /// Makes the device copy of `groups` current.
  void need_device(Simulation& sim, unsigned groups) {
    const unsigned g = groups & device_stale;
    if (!g) return;
    if (g & kVel) bytes += upload_mac(vel, sim.vel_);
    if (g & kPhi) bytes += upload_field(phi, sim.phi_);
    if (g & kExt) bytes += upload_mac(ext, sim.external_);
    if (g & kFaceValid) {
      for (int a = 0; a < 3; ++a) {
        face_valid[size_t(a)] = gpu::upload_mask(*ctx, sim.face_valid_[size_t(a)], grid.face_res(a));
        bytes += double(face_valid[size_t(a)].count()) * 4;
      }
    }
#ifdef BUBBLES_VK_LEVELSET
    if ((g & kPls) && pls && sim.pls_) {
      pls->upload(*sim.pls_);
      bytes += double(sim.pls_->size()) * 24;
    }
#endif
    device_stale &= ~g;
  }
  /// A host phase reads and writes `groups` on the host.
  template <class F>
  void on_host(Simulation& sim, unsigned reads, unsigned writes, F&& f) {
    need_host(sim, reads | writes);
    f();
    device_stale |= writes;
  }
  /// A device phase: `record` records into the stream; submitted at the phase's end so
  /// the phase timings are the device's.
  template <class F>
  void on_device(Simulation& sim, const char* name, unsigned reads, unsigned writes, F&& record) {
    need_device(sim, reads | writes);
    record(*stream);
    stream->submit();
    host_stale |= writes;
    if (device_phases.empty() || device_phases.back() != name) {
      bool seen = false;
      for (const std::string& p : device_phases) seen = seen || p == name;
      if (!seen) device_phases.emplace_back(name);
    }
  }

  static double upload_mac(gpu::DeviceMac& d, const MacVelocity& h) {
    d.upload(h);
    return double(h[0].count() + h[1].count() + h[2].count()) * 4;
  }
  static double download_mac(const gpu::DeviceMac& d, MacVelocity& h) {
    d.download(h);
    return double(h[0].count() + h[1].count() + h[2].count()) * 4;
  }
  static double upload_field(gpu::DeviceField& d, const Array3f& h) {
    d.upload(h);
    return double(h.count()) * 4;
  }
  static double download_field(const gpu::DeviceField& d, Array3f& h) {
    d.download(h);
    return double(h.count()) * 4;
  }
  uint32_t read_count() {
    uint32_t v = 0;
    counts.download(&v, sizeof v);
    return v;
  }
  double read_double(int slot) {
    double v = 0;
    scalars.download(&v, sizeof v, size_t(slot) * sizeof(double));
    return v;
  }
};

DeviceStepper::DeviceStepper(Simulation& sim) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.ctx = gpu::Context::create(/*allow_cpu=*/true);
  m.stream = std::make_unique<gpu::Stream>(*m.ctx);
  m.grid = sim.grid_;
  gpu::Context& c = *m.ctx;
  m.vel = gpu::DeviceMac(c, m.grid);
  m.vel_tmp = gpu::DeviceMac(c, m.grid);
  m.vel_scratch = gpu::DeviceMac(c, m.grid);
  m.ext = gpu::DeviceMac(c, m.grid);
  m.phi = gpu::DeviceField(c, m.grid.res);
  m.phi_tmp = gpu::DeviceField(c, m.grid.res);
  m.phi_scratch = gpu::DeviceField(c, m.grid.res);
  m.solids = gpu::DeviceSolids(c, m.grid, sim.solids_);
  for (int a = 0; a < 3; ++a) m.face_valid[size_t(a)] = gpu::DeviceMask(c, m.grid.face_res(a));
  m.scalars = gpu::Buffer(c, 8 * sizeof(double));
  m.counts = gpu::Buffer(c, 4 * sizeof(uint32_t));
#ifdef BUBBLES_VK_GRID
  m.grid_kernels = std::make_unique<gpu::GridKernels>(c, m.grid);
  if (sim.viscosity_) {
    m.viscosity = std::make_unique<gpu::DeviceViscositySolver>(c, m.grid);
    m.cell_mu = gpu::DeviceField(c, m.grid.res);
    m.face_rho = gpu::DeviceMac(c, m.grid);
  }
#endif
#ifdef BUBBLES_VK_PRESSURE
  m.projection = std::make_unique<gpu::DeviceProjection>(c, m.grid);
#endif
#ifdef BUBBLES_VK_LEVELSET
  m.reinit = std::make_unique<gpu::DeviceReinitializer>(c, m.grid);
  if (sim.pls_) m.pls = std::make_unique<gpu::DeviceParticleLevelSet>(c, *sim.pls_);
#endif
#ifdef BUBBLES_VK_SPH
  if (sim.bubbles_) m.bubbles = std::make_unique<gpu::DeviceBubbleSystem>(c, m.grid, sim.solids_, *sim.bubbles_);
#endif
  // The initial state goes up once here; the counter then measures the steps' traffic.
  m.need_device(sim, kAll & ~kBubbles);
  m.device_stale &= ~kBubbles;
  m.bytes = 0;
}

DeviceStepper::~DeviceStepper() = default;

std::string DeviceStepper::device_name() const { return impl_->ctx->info().name; }

std::vector<std::string> DeviceStepper::take_device_phases() { return std::exchange(impl_->device_phases, {}); }

double DeviceStepper::take_transfer_bytes() { return std::exchange(impl_->bytes, 0.0); }

void DeviceStepper::sync_to_host(Simulation& sim, bool particles) {
  // The valid-face masks and the external forces (zeroed by every force phase) are
  // scratch of the step, not state anyone reads between steps.
  unsigned groups = kAll & ~(kFaceValid | kExt);
  if (!particles) groups &= ~kPls;
  impl_->need_host(sim, groups);
}

int DeviceStepper::escaped_particles(Simulation& sim) {
  Impl& m = *impl_;
#ifdef BUBBLES_VK_LEVELSET
  if (m.pls && (m.host_stale & (kPls | kPhi))) {
    m.need_device(sim, kPls | kPhi);
    return int(m.pls->count_escaped(*m.stream, m.phi));
  }
#endif
  m.need_host(sim, kPls | kPhi);
  return int(sim.pls_->escaped(sim.phi_).size());
}

double DeviceStepper::max_speed(Simulation& sim) {
  Impl& m = *impl_;
#ifdef BUBBLES_VK_GRID
  if (!(m.device_stale & (kVel | kPhi))) {
    const float near = sim.two_phase() ? std::numeric_limits<float>::infinity() : m.grid.dx;
    m.on_device(sim, "max_speed", kVel | kPhi, 0, [&](gpu::Stream& s) {
      m.grid_kernels->max_speed(s, m.vel, m.phi, near, m.scalars);
    });
    return m.read_double(0);
  }
#endif
  m.need_host(sim, kVel | kPhi);
  return sim.max_speed();
}

void DeviceStepper::step(Simulation& sim, float dt, StepStats& st) {
  Impl& m = *impl_;
  const Scene& scene = sim.scene_;
  [[maybe_unused]] const bool free_surface = !sim.two_phase();
  [[maybe_unused]] const int band = Simulation::kBandCells;
  PhaseTimes& phases = sim.phases_;
  const double bytes_at_start = m.bytes;

  if (sim.bubbles_) {
    ScopedPhase p(phases, "bubbles");
    // The SPH bubbles (DeviceBubbleSystem: the host only emits and keeps the clock) read u
    // and phi and add their reactions to the external forces, once per grid step.
    // Escaped air (paper §3): found on the device where the particles live there (only
    // the short list comes back); free surface at every step, two-phase at reseeding.
    bool escaped_known = false;
#ifdef BUBBLES_VK_LEVELSET
    if (sim.pls_ && m.pls && scene.bubbles.escaped_air && !sim.two_phase()) {
      m.need_device(sim, kPhi | kPls);
      sim.escaped_air_ = m.pls->take_escaped(*m.stream, m.phi, +1);
      m.host_stale |= kPls;
      m.bytes += double(sim.escaped_air_.size()) * sizeof(EscapedParticle);
      escaped_known = true;
    }
#endif
#ifdef BUBBLES_VK_SPH
    if (m.bubbles && (escaped_known || !sim.pls_ || !scene.bubbles.escaped_air || sim.two_phase())) {
      if (sim.pls_ && scene.bubbles.escaped_air && !sim.escaped_air_.empty()) {
        // Filtering samples phi at the few escaped particles: phi comes down only then.
        m.need_host(sim, kPhi);
        st.bubbles_from_air = int(m.bubbles->add_escaped(sim.entrained_air()));
      }
      sim.escaped_air_.clear();
      BubbleStepStats b;
      m.on_device(sim, "bubbles", kVel | kPhi | kExt, kExt | kBubbles, [&](gpu::Stream& s) {
        b = m.bubbles->advance(s, m.solids, m.vel, m.phi, dt, m.ext, scene.solver.density);
      });
      Simulation::record_bubble_stats(b, st);
    } else
#endif
    if (escaped_known) {
      m.on_host(sim, kVel | kPhi, kExt, [&] { sim.advance_bubbles_with_escaped(dt, st); });
    } else
      m.on_host(sim, kVel | kPhi | kPls, kExt | kPls, [&] { sim.advance_bubbles(dt, st); });
  }
  {
    ScopedPhase p(phases, "advect");
#ifdef BUBBLES_VK_GRID
    if (true) {
      m.on_device(sim, "advect", kVel | kPhi, kVel, [&](gpu::Stream& s) {
        if (free_surface)
          m.grid_kernels->advect_velocity(s, m.vel, dt, scene.solver.advection, m.vel, m.vel_tmp, m.vel_scratch,
                                          &m.phi);
        else
          m.grid_kernels->advect_two_phase_velocity(s, m.vel, dt, scene.solver.advection, m.phi, m.solids, m.vel_tmp);
        std::swap(m.vel, m.vel_tmp);
        m.grid_kernels->enforce_solid_velocity(s, m.solids, m.vel);
      });
    } else
#endif
      m.on_host(sim, kVel | kPhi, kVel, [&] { sim.phase_advect(dt); });
  }
  {
    ScopedPhase p(phases, "forces");
    bool sources_active = false;
    for (const Source& s : scene.sources) sources_active = sources_active || (float(sim.time_) >= s.start && float(sim.time_) < s.end);
#ifdef BUBBLES_VK_GRID
    if (true) {
      // Sources stamp their regions into phi and u (Simulation::apply_sources), then
      // gravity and the reactions.
      if (sources_active) {
        const float t = float(sim.time_);
        m.on_device(sim, "sources", kVel | kPhi, kVel | kPhi, [&](gpu::Stream& s) {
          for (const Source& src : scene.sources)
            if (t >= src.start && t < src.end) m.grid_kernels->apply_source(s, src.region, src.velocity, m.phi, m.vel);
        });
      }
      const double mass = double(m.grid.cell_volume()) * scene.solver.density;
      m.on_device(sim, "forces", kVel | kExt, kVel | kExt, [&](gpu::Stream& s) {
        m.grid_kernels->apply_forces(s, m.vel, m.ext, scene.gravity, dt, mass, scene.bubbles.max_reaction_accel,
                                     m.scalars, m.counts);
      });
      for (int a = 0; a < 3; ++a) st.external_impulse[size_t(a)] = m.read_double(a);
      st.reactions_capped = int(m.read_count());
    } else
#endif
      m.on_host(sim, kVel | kPhi | kExt, kVel | kPhi | kExt, [&] { sim.phase_forces(dt, st); });
  }
  if (sim.viscosity_) {
    ScopedPhase p(phases, "viscosity");
#ifdef BUBBLES_VK_GRID
    if (m.viscosity) {
      const PhaseProperties pm = sim.viscosity_properties();
      ViscosityResult r;
      m.on_device(sim, "viscosity", kVel | kPhi, kVel, [&](gpu::Stream& s) {
        m.viscosity->face_densities(s, m.phi, pm, m.face_rho);
        m.viscosity->cell_viscosity(s, m.phi, pm.liquid_viscosity, pm.gas_viscosity, m.cell_mu);
        r = m.viscosity->solve(s, m.solids, m.cell_mu, m.face_rho, dt, m.vel);  // the CPU's default settings
      });
      Simulation::finish_viscosity(r, st);
    } else
#endif
      m.on_host(sim, kVel | kPhi, kVel, [&] { sim.phase_viscosity(dt, st); });
  }
  [[maybe_unused]] bool projected_on_device = false;
  {
    ScopedPhase p(phases, "project");
    [[maybe_unused]] const ProjectionSettings ps = sim.projection_settings();
#ifdef BUBBLES_VK_PRESSURE
    if (true) {  // every projection, surface tension included, runs on the device
      ProjectionResult r;
      m.on_device(sim, "project", kVel | kPhi, kVel | kFaceValid, [&](gpu::Stream& s) {
        r = m.projection->project(s, m.solids, m.phi, dt, m.vel, ps);
        for (int a = 0; a < 3; ++a) s.copy(m.projection->face_valid()[size_t(a)].buf, m.face_valid[size_t(a)].buf);
      });
      st.pressure_iterations = r.iterations;
      st.pressure_residual = r.residual;
      projected_on_device = true;
    } else
#endif
      m.on_host(sim, kVel | kPhi, kVel, [&] { sim.phase_project(dt, st); });
  }
  {
    ScopedPhase p(phases, "extrapolate");
#ifdef BUBBLES_VK_GRID
    if (true) {
      // Free surface: the valid faces come from the projection that ran (the device's, or
      // the host's), and the velocity is extended from them. Two-phase: solved everywhere.
      if (free_surface && !projected_on_device) {
        sim.face_valid_ = sim.projection_->face_valid();
        m.device_stale |= kFaceValid;
      }
      const unsigned groups = free_surface ? kVel | kFaceValid : kVel;
      m.on_device(sim, "extrapolate", groups, groups, [&](gpu::Stream& s) {
        if (free_surface)
          m.grid_kernels->extrapolate_velocity(s, m.vel, m.face_valid, sim.extrapolation_layers());
        m.grid_kernels->enforce_solid_velocity(s, m.solids, m.vel);
        m.grid_kernels->count_nonfinite(s, m.vel, m.counts);
      });
      // Checked before the level set and its particles move with it (as on the host).
      if (m.read_count() != 0) throw NumericalError("non-finite velocity");
    } else
#endif
      m.on_host(sim, kVel, kVel | kFaceValid, [&] { sim.phase_extrapolate(); });
  }
  {
    ScopedPhase p(phases, "levelset");
#ifdef BUBBLES_VK_GRID
    if (true) {
      const OpenBoundaryValue air = sim.open_boundary_air();
      m.on_device(sim, "levelset", kVel | kPhi, kPhi, [&](gpu::Stream& s) {
        m.grid_kernels->advect_cell_field(s, m.vel, dt, scene.solver.advection, m.phi, m.phi_tmp, m.phi_scratch, &air);
        std::swap(m.phi, m.phi_tmp);
        m.grid_kernels->extrapolate_into_solids(s, m.solids, m.phi, band);
      });
      if (sim.pls_) {
#ifdef BUBBLES_VK_LEVELSET
        m.on_device(sim, "pls", kVel | kPhi | kPls, kPhi | kPls, [&](gpu::Stream& s) {
          m.pls->advect(s, m.vel, dt);
          m.pls->correct(s, m.phi);
        });
#else
        m.on_host(sim, kVel | kPhi | kPls, kPhi | kPls, [&] {
          sim.pls_->advect(sim.vel_, dt);
          sim.pls_->correct(sim.phi_);
        });
#endif
      }
    } else
#endif
      m.on_host(sim, kVel | kPhi | kPls, kPhi | kPls, [&] { sim.phase_levelset(dt); });
  }
  {
    ScopedPhase p(phases, "reinit");
#if defined(BUBBLES_VK_LEVELSET) && defined(BUBBLES_VK_GRID)
    if (true) {
      if (sim.reinit_due()) {
        m.on_device(sim, "reinit", kPhi | kPls, kPhi, [&](gpu::Stream& s) {
          m.reinit->reinitialize(s, m.phi, band);
          m.grid_kernels->extrapolate_into_solids(s, m.solids, m.phi, band);
          if (m.pls) m.pls->correct(s, m.phi);
        });
      }
      if (sim.pls_) {
        m.on_device(sim, "reinit", kPhi | kPls, kPls, [&](gpu::Stream& s) { m.pls->adjust_radii(s, m.phi); });
        // Simulation::phase_reseed on the device (every 20 steps; its random draws are
        // keyed by cell, so the device draws the CPU's): two-phase first takes the escaped
        // particles (the air ones become bubbles at the next step), then reseeds.
        if (sim.reseed_due()) {
          m.on_device(sim, "reinit", kPhi | kPls, kPls, [&](gpu::Stream& s) {
            if (sim.two_phase()) {
              const std::vector<EscapedParticle> gone = m.pls->take_escaped(s, m.phi, 0);
              m.bytes += double(gone.size()) * sizeof(EscapedParticle);
              sim.keep_escaped_air(gone);
            }
            m.pls->reseed(s, m.phi);
          });
        }
      }
    } else
#endif
      m.on_host(sim, kPhi | kPls, kPhi | kPls, [&] { sim.phase_reinit(); });
  }
  if (scene.solver.volume_correction) {
#ifdef BUBBLES_VK_GRID
    // Simulation::correct_volume: two Newton steps phi += (V - V0) / A, with the volume
    // and the interface area reduced on the device (two doubles come back per step).
    const gpu::DeviceMask* exclude = scene.obstacles.empty() ? nullptr : &m.solids.solid;
    for (int it = 0; it < 2; ++it) {
      m.on_device(sim, "volume", kPhi, 0, [&](gpu::Stream& s) {
        m.grid_kernels->level_set_volume(s, m.phi, exclude, m.scalars, 0);
        m.grid_kernels->interface_area(s, m.phi, &m.solids.solid, m.scalars, 1);
      });
      const double v = m.read_double(0), area = m.read_double(1);
      if (area <= 0) break;
      const float shift = float((v - sim.initial_volume_) / area);
      m.on_device(sim, "volume", kPhi, kPhi, [&](gpu::Stream& s) { m.grid_kernels->add_scalar(s, m.phi, shift); });
    }
#else
    m.on_host(sim, kPhi, kPhi, [&] { sim.correct_volume(); });
#endif
  }
  // The level set's finiteness: on whichever side holds the current copy.
#ifdef BUBBLES_VK_GRID
  if (m.host_stale & kPhi) {
    m.on_device(sim, "check", kPhi, 0, [&](gpu::Stream& s) { m.grid_kernels->count_nonfinite(s, m.phi, m.counts); });
    if (m.read_count() != 0) throw NumericalError("non-finite level set");
  } else
#endif
    sim.check_finite("level set");
  st.transfer_bytes = m.bytes - bytes_at_start;
}

}  // namespace bubbles
