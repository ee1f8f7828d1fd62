#pragma once
/// The Vulkan backend of Simulation::step (issue 6): owns the device, the device copies of
/// the simulation state and the kernel families, and runs the step's phases in order —
/// on the device where the phase's kernel family is built (every phase of both models,
/// viscosity, surface tension and PLS reseeding included), else on the host with the
/// fields that phase touches copied back and forth.
///
/// Residency: every state group (velocity, level set, external forces, PLS particles) has
/// a host copy (the Simulation's members) and a device copy; a group is copied only when
/// the side about to use it is stale. A scene whose phases all run on the device moves
/// nothing between steps but a few scalars (the CFL speed, the CG residuals, counts) and
/// reads the state back once per frame (sync_to_host, for output). Every copied byte is
/// counted (StepStats / FrameStats transfer_bytes), so a partial port is visible, not hidden.
#include <memory>
#include <string>
#include <vector>

namespace bubbles {

class Simulation;
struct StepStats;

class DeviceStepper {
 public:
  /// Opens the best Vulkan device (lavapipe accepted: resolve_backend() already decided
  /// Vulkan) and uploads the state of `sim`. Throws gpu::VulkanError when that fails.
  explicit DeviceStepper(Simulation& sim);
  ~DeviceStepper();
  DeviceStepper(const DeviceStepper&) = delete;
  DeviceStepper& operator=(const DeviceStepper&) = delete;

  /// One grid step of size dt (s), the phases of Simulation::step in the same order.
  void step(Simulation& sim, float dt, StepStats& st);
  /// Simulation::max_speed() of the current state (m/s).
  double max_speed(Simulation& sim);
  /// Copies every group whose host copy is stale back to the host (the PLS particles only
  /// when `particles`: output does not need them).
  void sync_to_host(Simulation& sim, bool particles);
  /// ParticleLevelSet::escaped(phi).size() of the current state, counted where the
  /// particles live (on the device: one uint comes back).
  int escaped_particles(Simulation& sim);
  /// Names of the phases that ran on the device since the last call (in step order).
  std::vector<std::string> take_device_phases();
  /// Bytes copied host <-> device since the last call.
  double take_transfer_bytes();
  /// The device's name ("llvmpipe (LLVM 15.0.6, 256 bits)", "NVIDIA H100 ...").
  std::string device_name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bubbles
