#pragma once
/// The Vulkan compute runtime: one device and queue (Context), storage buffers (Buffer),
/// compute pipelines built from the embedded SPIR-V (Kernel), and a recorder that batches
/// dispatches into one submission (Stream). The C API is used directly; every call that
/// returns a VkResult goes through check() (vulkan_check.h), which names the call.
///
/// Threading: a Context and everything made from it are used from one host thread.
/// Memory: buffers are device-local; where the device-local heap is also host-visible
/// (lavapipe, unified-memory GPUs, resizable BAR) they are mapped and copied directly,
/// else upload/download go through a staging buffer and a copy command.
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <vulkan/vulkan.h>

#include "sim/vulkan/vulkan_check.h"

namespace bubbles::gpu {

/// What kind of device a Vulkan physical device is.
enum class DeviceKind { DiscreteGpu, IntegratedGpu, VirtualGpu, Cpu, Other };

/// "discrete-gpu", "integrated-gpu", "virtual-gpu", "cpu", "other".
const char* device_kind_name(DeviceKind k);

/// One Vulkan device that can run compute.
struct DeviceInfo {
  int index = -1;          ///< position in vkEnumeratePhysicalDevices
  std::string name;        ///< e.g. "NVIDIA H100", "llvmpipe (LLVM 15.0.6, 256 bits)"
  DeviceKind kind = DeviceKind::Other;
  uint32_t api_version = 0;
  std::string driver;      ///< driver name and info when the driver reports them
  bool is_gpu() const { return kind == DeviceKind::DiscreteGpu || kind == DeviceKind::IntegratedGpu || kind == DeviceKind::VirtualGpu; }
};

/// The compute-capable devices of this machine, best first (discrete, integrated,
/// virtual GPU, then CPU implementations such as lavapipe). Never throws: without a
/// Vulkan loader, driver or device the list is empty and `why` (when given) says why.
std::vector<DeviceInfo> list_devices(std::string* why = nullptr);

/// One logical device with one compute queue.
class Context {
 public:
  /// Opens the best device of list_devices(); a CPU implementation only when allow_cpu.
  /// Throws VulkanError when there is none (what() says why).
  static std::unique_ptr<Context> create(bool allow_cpu);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  const DeviceInfo& info() const { return info_; }
  VkDevice device() const { return device_; }
  VkPhysicalDevice physical_device() const { return physical_; }
  VkQueue queue() const { return queue_; }
  uint32_t queue_family() const { return queue_family_; }
  VkCommandPool command_pool() const { return pool_; }
  /// Whether shaders may use 64-bit floats (deterministic double reductions).
  bool has_float64() const { return float64_; }
  /// Limits the kernels size their dispatches by.
  const VkPhysicalDeviceLimits& limits() const { return limits_; }
  /// Memory type index for `flags` among `type_bits`, or -1.
  int memory_type(uint32_t type_bits, VkMemoryPropertyFlags flags) const;

  /// Records commands with `record`, submits them and waits (used by uploads/downloads).
  template <class F>
  void submit_now(F&& record) {
    VkCommandBuffer cb = begin_one_shot();
    record(cb);
    end_one_shot(cb);
  }
  VkCommandBuffer begin_one_shot();
  void end_one_shot(VkCommandBuffer cb);
  /// Submits `si` to the queue and waits on `fence` (every submission goes through here).
  /// Fault injection for tests: with BUBBLES_VULKAN_LOSE_DEVICE_AFTER=N in the
  /// environment, submission N+1 and every later one throw DeviceLostError, as a driver
  /// reset would.
  void submit_and_wait(const VkSubmitInfo& si, VkFence fence);

 private:
  Context() = default;
  VkInstance instance_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  bool float64_ = false;
  long long submits_ = 0, lose_after_ = -1;  // fault injection (submit_and_wait)
  VkPhysicalDeviceLimits limits_{};
  VkPhysicalDeviceMemoryProperties memory_{};
  DeviceInfo info_;
};

/// A device storage buffer of `bytes` bytes (move-only). Contents start undefined;
/// Stream::fill or upload sets them.
class Buffer {
 public:
  Buffer() = default;
  Buffer(Context& ctx, size_t bytes);
  ~Buffer();
  Buffer(Buffer&& o) noexcept;
  Buffer& operator=(Buffer&& o) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  size_t bytes() const { return bytes_; }
  VkBuffer handle() const { return buffer_; }
  explicit operator bool() const { return buffer_ != VK_NULL_HANDLE; }
  /// Copies `bytes` host bytes into the buffer at `offset` (synchronous).
  void upload(const void* src, size_t bytes, size_t offset = 0);
  /// Copies `bytes` from the buffer at `offset` to the host (synchronous; waits for the
  /// device to finish what was submitted before).
  void download(void* dst, size_t bytes, size_t offset = 0) const;
  template <class T>
  void upload(std::span<const T> v) { upload(v.data(), v.size_bytes()); }
  template <class T>
  void download(std::span<T> v) const { download(v.data(), v.size_bytes()); }
  /// A buffer sized for and holding `v`.
  template <class T>
  static Buffer from(Context& ctx, std::span<const T> v) {
    Buffer b(ctx, v.size_bytes() == 0 ? sizeof(T) : v.size_bytes());
    if (!v.empty()) b.upload(v);
    return b;
  }
  /// The whole buffer as a vector of T.
  template <class T>
  std::vector<T> read() const {
    std::vector<T> v(bytes_ / sizeof(T));
    download(v.data(), v.size() * sizeof(T));
    return v;
  }

 private:
  void release() noexcept;
  void staged_copy(const void* src, void* dst, size_t bytes, size_t offset, bool to_device) const;
  Context* ctx_ = nullptr;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  void* mapped_ = nullptr;   // non-null when the memory is host-visible and coherent
  size_t bytes_ = 0;
};

/// A compute pipeline: shader `name` from the embedded SPIR-V, `buffers` storage buffers
/// at bindings 0..buffers-1 of set 0, `push_bytes` of push constants (0..128).
class Kernel {
 public:
  Kernel(Context& ctx, std::string_view name, uint32_t buffers, uint32_t push_bytes);
  ~Kernel();
  Kernel(const Kernel&) = delete;
  Kernel& operator=(const Kernel&) = delete;

  const std::string& name() const { return name_; }
  uint32_t buffers() const { return buffers_; }
  uint32_t push_bytes() const { return push_bytes_; }
  VkPipeline pipeline() const { return pipeline_; }
  VkPipelineLayout layout() const { return layout_; }
  VkDescriptorSetLayout set_layout() const { return set_layout_; }

 private:
  Context& ctx_;
  std::string name_;
  uint32_t buffers_ = 0, push_bytes_ = 0;
  VkShaderModule module_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
};

/// Workgroups needed to cover n items with groups of `local`.
inline uint32_t groups_for(uint64_t n, uint32_t local) { return uint32_t((n + local - 1) / local); }

/// Records dispatches, fills and copies into one command buffer and submits them at once.
/// Every recorded command is followed by a full compute/transfer memory barrier, so each
/// kernel sees the writes of the ones before it (kernels of one step form a chain).
class Stream {
 public:
  explicit Stream(Context& ctx);
  ~Stream();
  Stream(const Stream&) = delete;
  Stream& operator=(const Stream&) = delete;

  /// Dispatches `k` over (gx, gy, gz) workgroups with `buffers` bound in order and
  /// `push` (k.push_bytes() bytes) as push constants.
  void dispatch(const Kernel& k, std::initializer_list<const Buffer*> buffers, const void* push, uint32_t gx,
                uint32_t gy = 1, uint32_t gz = 1);
  void dispatch(const Kernel& k, std::span<const Buffer* const> buffers, const void* push, uint32_t gx,
                uint32_t gy = 1, uint32_t gz = 1);
  template <class P>
  void dispatch(const Kernel& k, std::initializer_list<const Buffer*> buffers, const P& push, uint32_t gx,
                uint32_t gy = 1, uint32_t gz = 1) {
    check_push(k, sizeof(P));
    dispatch(k, buffers, static_cast<const void*>(&push), gx, gy, gz);
  }
  /// Sets `bytes` bytes (a multiple of 4; 0 = the whole buffer) to the 32-bit `word`.
  void fill(Buffer& b, uint32_t word, size_t bytes = 0, size_t offset = 0);
  /// Copies `bytes` (0 = all of src) from src to dst.
  void copy(const Buffer& src, Buffer& dst, size_t bytes = 0, size_t src_offset = 0, size_t dst_offset = 0);
  /// Submits what was recorded and waits for it; the stream can then record again.
  void submit();
  /// Commands recorded since the last submit.
  int pending() const { return pending_; }

 private:
  void begin_if_needed();
  void barrier();
  VkDescriptorSet allocate_set(VkDescriptorSetLayout layout);
  static void check_push(const Kernel& k, size_t bytes);
  Context& ctx_;
  VkCommandBuffer cb_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  std::vector<VkDescriptorPool> pools_;
  size_t pool_ = 0;  // pools_[pool_] is the one being allocated from
  bool recording_ = false;
  int pending_ = 0;
};

}  // namespace bubbles::gpu
