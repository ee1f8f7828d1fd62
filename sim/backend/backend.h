#pragma once
/// The one place that decides which backend runs the simulation kernels (STYLE 7).
/// The Vulkan compute backend lives in sim/vulkan/ (built with BUBBLES_ENABLE_VULKAN).
#include <string>

namespace bubbles {

/// A backend that can run the simulation kernels.
enum class Backend { Cpu, Vulkan };

/// Name printed in logs, stats.jsonl and run.json ("cpu", "vulkan").
const char* backend_name(Backend b);

/// Resolves a --device request ("auto", "cpu", "vulkan") to the backend that will run.
/// "auto" takes a Vulkan GPU when the build and machine have one, else the CPU path (a CPU
/// Vulkan implementation such as lavapipe does not count: it is slower than the CPU path).
/// "vulkan" takes any Vulkan device, lavapipe included (how CI runs the shaders).
/// Asking for "vulkan" where none exists throws InputError (exit 2), never falls back.
Backend resolve_backend(const std::string& requested);

/// Whether this build has the Vulkan backend compiled in.
bool vulkan_built();

/// The device a backend runs on, for logs: the Vulkan device's name, or "host CPU".
std::string backend_device_name(Backend b);

}  // namespace bubbles
