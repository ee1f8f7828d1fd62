// parity: the same scene stepped on the CPU backend and on the Vulkan backend, compared
// field by field after K grid steps (issue 6).
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "sim/backend/backend.h"
#include "sim/core/error.h"
#include "sim/core/timer.h"
#include "sim/scene/scene_loader.h"
#include "sim/solver/simulation.h"
#include "sim/sph/bubble_system.h"
#include "sim/validation/cases.h"

namespace bubbles {
namespace {

/// max |a - b| and max |a| over two equally sized float arrays.
struct Diff {
  double max_abs = 0, max_ref = 0;
  void add(const float* a, const float* b, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      const double d = std::abs(double(a[i]) - double(b[i]));
      max_abs = std::isnan(d) ? INFINITY : std::max(max_abs, d);
      max_ref = std::max(max_ref, std::abs(double(a[i])));
    }
  }
};

std::string default_parity_scene() {
  const std::string rel = "scenes/rising_bubbles_small.toml";
  if (std::filesystem::exists(rel)) return rel;
#ifdef BUBBLES_SOURCE_DIR
  if (std::filesystem::exists(std::string(BUBBLES_SOURCE_DIR) + "/" + rel)) return std::string(BUBBLES_SOURCE_DIR) + "/" + rel;
#endif
  throw InputError("", 0, "--scene", "no scene given and " + rel + " not found from here", "a scene file");
}

}  // namespace

nlohmann::json run_parity(const ValidateOptions& o) {
  Stopwatch watch;
  const std::string path = o.has("scene") ? o.get_string("scene", "") : default_parity_scene();
  const int steps = o.get_int("steps", 10, 1, 100000);
  const Scene scene = load_scene_file(path);
  // resolve_backend("vulkan") is the one check: exit 2 with the reason when no device.
  resolve_backend("vulkan");
  Simulation cpu(scene, Backend::Cpu), gpu(scene, Backend::Vulkan);
  double t_cpu = 0, t_gpu = 0;
  for (int k = 0; k < steps; ++k) {
    // The CPU run chooses each step; the Vulkan run takes the same dt, so the comparison
    // measures the kernels, not a different step sequence.
    const double dt = cpu.stable_dt();
    Stopwatch a;
    cpu.step(dt);
    t_cpu += a.seconds();
    Stopwatch b;
    gpu.step(dt);
    t_gpu += b.seconds();
  }
  // What crossed the bus during the steps, before the final read-back for the comparison.
  const Simulation::DeviceUsage usage = gpu.take_device_usage();
  gpu.sync_to_host();
  const double readback = gpu.take_device_usage().transfer_bytes;
  nlohmann::json fields = nlohmann::json::object();
  auto report = [&](const char* name, const Diff& d, double scale, const char* scale_name) {
    fields[name] = {{"max_abs_diff", d.max_abs},
                    {"max_rel_diff", scale > 0 ? d.max_abs / scale : d.max_abs},
                    {"relative_to", scale_name}};
  };
  Diff dv;
  for (int a = 0; a < 3; ++a) dv.add(cpu.velocity()[a].data(), gpu.velocity()[a].data(), cpu.velocity()[a].count());
  report("velocity", dv, dv.max_ref, "max |u| of the cpu run");
  Diff dp;
  dp.add(cpu.phi().data(), gpu.phi().data(), cpu.phi().count());
  report("level_set", dp, double(cpu.grid().dx), "dx");
  size_t bubbles_cpu = 0, bubbles_gpu = 0;
  if (cpu.bubbles() && gpu.bubbles()) {
    const BubbleParticles& a = cpu.bubbles()->particles();
    const BubbleParticles& b = gpu.bubbles()->particles();
    bubbles_cpu = a.size();
    bubbles_gpu = b.size();
    Diff db;
    if (a.size() == b.size()) {
      db.add(a.x.data(), b.x.data(), a.size());
      db.add(a.y.data(), b.y.data(), a.size());
      db.add(a.z.data(), b.z.data(), a.size());
    } else {
      db.max_abs = INFINITY;
    }
    report("bubble_positions", db, double(cpu.grid().dx), "dx");
  }
  double worst = 0;
  for (const auto& [k, v] : fields.items()) worst = std::max(worst, v["max_rel_diff"].get<double>());
  nlohmann::json j;
  j["case"] = "parity";
  j["scene"] = path;
  j["res"] = {scene.domain.res.x, scene.domain.res.y, scene.domain.res.z};
  j["steps"] = steps;
  j["device"] = backend_device_name(Backend::Vulkan);
  j["fields"] = fields;
  j["max_rel_diff"] = worst;
  j["bubbles_cpu"] = bubbles_cpu;
  j["bubbles_vulkan"] = bubbles_gpu;
  // Which phases ran on the device; bytes copied host <-> device per step (the phases still
  // on the host cause them) and by the one final read-back of the state.
  j["device_phases"] = usage.phases;
  j["transfer_bytes_per_step"] = usage.transfer_bytes / steps;
  j["readback_bytes"] = readback;
  j["cpu_step_seconds"] = t_cpu / steps;
  j["vulkan_step_seconds"] = t_gpu / steps;
  j["seconds"] = watch.seconds();
  return j;
}

}  // namespace bubbles
