// Simulation::save_state / load_state: the checkpoint of a run (simulation.h).
#include <string>
#include "sim/core/error.h"
#include "sim/core/state_archive.h"
#include "sim/levelset/particle_level_set.h"
#include "sim/solver/simulation.h"
#include "sim/sph/bubble_system.h"

namespace bubbles {

void Simulation::save_state(StateWriter& w) const {
  if (backend_ != Backend::Cpu)
    throw InputError("", 0, "--device", "checkpoints are written on the CPU backend only", "cpu");
  w.put("sim.time", time_);
  w.put("sim.frame", frame_);
  w.put("sim.steps", steps_);
  w.put("sim.initial_volume", initial_volume_);
  w.put_array("sim.phi", phi_);
  for (int a = 0; a < 3; ++a) w.put_array("sim.u" + std::to_string(a), vel_[a]);
  w.put_vector("sim.escaped_air", escaped_air_);
  w.put("sim.has_pls", uint8_t(pls_ ? 1 : 0));
  if (pls_) {
    const ParticleLevelSet::State& p = pls_->state();
    w.put_vector("pls.x", p.x);
    w.put_vector("pls.y", p.y);
    w.put_vector("pls.z", p.z);
    w.put_vector("pls.radius", p.radius);
    w.put_vector("pls.sign", p.sign);
    w.put("pls.seed", p.seed);
    w.put("pls.generation", p.generation);
  }
  w.put("sim.has_bubbles", uint8_t(bubbles_ ? 1 : 0));
  if (bubbles_) bubbles_->save_state(w, "bubbles");
}

void Simulation::load_state(const StateReader& r) {
  if (backend_ != Backend::Cpu)
    throw InputError(r.file(), 0, "--device", "a run resumes from a checkpoint on the CPU backend only", "cpu");
  time_ = r.get<double>("sim.time");
  frame_ = r.get<int>("sim.frame");
  steps_ = r.get<int64_t>("sim.steps");
  initial_volume_ = r.get<double>("sim.initial_volume");
  r.get_array("sim.phi", grid_.res, phi_);
  for (int a = 0; a < 3; ++a) r.get_array("sim.u" + std::to_string(a), grid_.face_res(a), vel_[a]);
  escaped_air_ = r.get_vector<EscapedParticle>("sim.escaped_air");
  if ((r.get<uint8_t>("sim.has_pls") != 0) != bool(pls_))
    r.mismatch("sim.has_pls", "the particle level set is on in one and off in the other");
  if (pls_) {
    ParticleLevelSet::State p;
    p.x = r.get_vector<float>("pls.x");
    p.y = r.get_vector<float>("pls.y");
    p.z = r.get_vector<float>("pls.z");
    p.radius = r.get_vector<float>("pls.radius");
    p.sign = r.get_vector<int8_t>("pls.sign");
    const size_t n = p.x.size();
    if (p.y.size() != n || p.z.size() != n || p.radius.size() != n || p.sign.size() != n)
      r.mismatch("pls.x", "particle fields of different lengths");
    p.seed = r.get<uint64_t>("pls.seed");
    p.generation = r.get<uint64_t>("pls.generation");
    pls_->restore(std::move(p));
  }
  if ((r.get<uint8_t>("sim.has_bubbles") != 0) != bool(bubbles_))
    r.mismatch("sim.has_bubbles", "bubbles are on in one and off in the other");
  if (bubbles_) bubbles_->load_state(r, "bubbles");
}

}  // namespace bubbles
