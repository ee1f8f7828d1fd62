#pragma once
/// The one checker every Vulkan call goes through (STYLE 10): a failed call throws
/// VulkanError naming the call and the result; a lost device throws DeviceLostError, so a
/// run can end with its last complete frame kept (frames are written whole and renamed).
#include <stdexcept>
#include <string>

#include <vulkan/vulkan.h>

namespace bubbles::gpu {

/// A Vulkan call failed, or no usable device exists. what(): "vkCreateBuffer failed:
/// VK_ERROR_OUT_OF_DEVICE_MEMORY".
class VulkanError : public std::runtime_error {
 public:
  VulkanError(const std::string& message, VkResult result) : std::runtime_error(message), result_(result) {}
  VkResult result() const { return result_; }

 private:
  VkResult result_;
};

/// The device was lost (driver reset, GPU fault, hang): nothing on it can be trusted.
class DeviceLostError : public VulkanError {
 public:
  using VulkanError::VulkanError;
};

/// A zeroed Vulkan info struct with its sType set (the `VkX x{sType}` idiom leaves the
/// other members to -Wmissing-field-initializers).
template <class T>
T vk_struct(VkStructureType type) {
  T x{};
  x.sType = type;
  return x;
}

/// "VK_ERROR_DEVICE_LOST" etc.
const char* result_name(VkResult r);

/// Throws VulkanError (DeviceLostError for VK_ERROR_DEVICE_LOST) unless r is VK_SUCCESS
/// or another non-error status (r >= 0). `call` names the Vulkan function.
inline void check(VkResult r, const char* call) {
  if (r >= 0) return;
  const std::string m = std::string(call) + " failed: " + result_name(r);
  if (r == VK_ERROR_DEVICE_LOST) throw DeviceLostError(m, r);
  throw VulkanError(m, r);
}

}  // namespace bubbles::gpu
