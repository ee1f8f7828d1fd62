#include "sim/backend/backend.h"

#include "sim/core/error.h"
#ifdef BUBBLES_HAVE_VULKAN
#include "sim/vulkan/vulkan_context.h"
#endif

namespace bubbles {

const char* backend_name(Backend b) { return b == Backend::Vulkan ? "vulkan" : "cpu"; }

bool vulkan_built() {
#ifdef BUBBLES_HAVE_VULKAN
  return true;
#else
  return false;
#endif
}

Backend resolve_backend(const std::string& requested) {
  if (requested == "cpu") return Backend::Cpu;
  if (requested != "auto" && requested != "vulkan")
    throw InputError("", 0, "--device", "unknown device '" + requested + "'", "auto|cpu|vulkan");
#ifdef BUBBLES_HAVE_VULKAN
  std::string why;
  const std::vector<gpu::DeviceInfo> devices = gpu::list_devices(&why);
  if (requested == "auto") {
    // auto: a real GPU only; a CPU Vulkan implementation would be slower than the CPU path.
    for (const gpu::DeviceInfo& d : devices)
      if (d.is_gpu()) return Backend::Vulkan;
    return Backend::Cpu;
  }
  if (!devices.empty()) return Backend::Vulkan;  // vulkan: any device, lavapipe included
  throw InputError("", 0, "--device", "no Vulkan device: " + why +
                   " (install a GPU driver, or mesa-vulkan-drivers for the lavapipe CPU device)", "auto|cpu|vulkan");
#else
  if (requested == "auto") return Backend::Cpu;
  throw InputError("", 0, "--device", "this build has no Vulkan backend (configured with BUBBLES_ENABLE_VULKAN=OFF)",
                   "auto|cpu");
#endif
}

std::string backend_device_name(Backend b) {
#ifdef BUBBLES_HAVE_VULKAN
  if (b == Backend::Vulkan) {
    const std::vector<gpu::DeviceInfo> devices = gpu::list_devices();
    if (!devices.empty()) return devices.front().name;
  }
#endif
  return b == Backend::Vulkan ? "none" : "host CPU";
}

}  // namespace bubbles
