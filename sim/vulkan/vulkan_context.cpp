#include "sim/vulkan/vulkan_context.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "sim/vulkan/spirv_registry.h"

namespace bubbles::gpu {

const char* result_name(VkResult r) {
  switch (r) {
#define BUBBLES_VK_RESULT(x) \
  case x: return #x;
    BUBBLES_VK_RESULT(VK_SUCCESS)
    BUBBLES_VK_RESULT(VK_NOT_READY)
    BUBBLES_VK_RESULT(VK_TIMEOUT)
    BUBBLES_VK_RESULT(VK_INCOMPLETE)
    BUBBLES_VK_RESULT(VK_ERROR_OUT_OF_HOST_MEMORY)
    BUBBLES_VK_RESULT(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    BUBBLES_VK_RESULT(VK_ERROR_INITIALIZATION_FAILED)
    BUBBLES_VK_RESULT(VK_ERROR_DEVICE_LOST)
    BUBBLES_VK_RESULT(VK_ERROR_MEMORY_MAP_FAILED)
    BUBBLES_VK_RESULT(VK_ERROR_LAYER_NOT_PRESENT)
    BUBBLES_VK_RESULT(VK_ERROR_EXTENSION_NOT_PRESENT)
    BUBBLES_VK_RESULT(VK_ERROR_FEATURE_NOT_PRESENT)
    BUBBLES_VK_RESULT(VK_ERROR_INCOMPATIBLE_DRIVER)
    BUBBLES_VK_RESULT(VK_ERROR_TOO_MANY_OBJECTS)
    BUBBLES_VK_RESULT(VK_ERROR_FORMAT_NOT_SUPPORTED)
    BUBBLES_VK_RESULT(VK_ERROR_FRAGMENTED_POOL)
    BUBBLES_VK_RESULT(VK_ERROR_OUT_OF_POOL_MEMORY)
    BUBBLES_VK_RESULT(VK_ERROR_UNKNOWN)
#undef BUBBLES_VK_RESULT
    default: return "VK_ERROR (unnamed result)";
  }
}

std::span<const uint32_t> spirv(std::string_view name) {
  for (const SpirvModule& m : embedded_spirv())
    if (m.name == name) return m.words;
  throw std::out_of_range("no embedded compute shader named '" + std::string(name) + "'");
}

const char* device_kind_name(DeviceKind k) {
  switch (k) {
    case DeviceKind::DiscreteGpu: return "discrete-gpu";
    case DeviceKind::IntegratedGpu: return "integrated-gpu";
    case DeviceKind::VirtualGpu: return "virtual-gpu";
    case DeviceKind::Cpu: return "cpu";
    default: return "other";
  }
}

namespace {

DeviceKind kind_of(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return DeviceKind::DiscreteGpu;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return DeviceKind::IntegratedGpu;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return DeviceKind::VirtualGpu;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return DeviceKind::Cpu;
    default: return DeviceKind::Other;
  }
}

/// Preference order of list_devices (lower first).
int rank(DeviceKind k) {
  switch (k) {
    case DeviceKind::DiscreteGpu: return 0;
    case DeviceKind::IntegratedGpu: return 1;
    case DeviceKind::VirtualGpu: return 2;
    case DeviceKind::Cpu: return 3;
    default: return 4;
  }
}

VkInstance make_instance() {
  auto app = vk_struct<VkApplicationInfo>(VK_STRUCTURE_TYPE_APPLICATION_INFO);
  app.pApplicationName = "bubbles";
  app.apiVersion = VK_API_VERSION_1_1;
  auto ci = vk_struct<VkInstanceCreateInfo>(VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO);
  ci.pApplicationInfo = &app;
  VkInstance inst = VK_NULL_HANDLE;
  check(vkCreateInstance(&ci, nullptr, &inst), "vkCreateInstance");
  return inst;
}

int compute_queue_family(VkPhysicalDevice pd) {
  uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
  std::vector<VkQueueFamilyProperties> q(n);
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, q.data());
  // A compute-only family first (async compute on GPUs), else any with compute.
  for (uint32_t i = 0; i < n; ++i)
    if ((q[i].queueFlags & VK_QUEUE_COMPUTE_BIT) && !(q[i].queueFlags & VK_QUEUE_GRAPHICS_BIT)) return int(i);
  for (uint32_t i = 0; i < n; ++i)
    if (q[i].queueFlags & VK_QUEUE_COMPUTE_BIT) return int(i);
  return -1;
}

struct Candidate {
  DeviceInfo info;
  VkPhysicalDevice pd;
};

std::vector<Candidate> candidates(VkInstance inst) {
  uint32_t n = 0;
  check(vkEnumeratePhysicalDevices(inst, &n, nullptr), "vkEnumeratePhysicalDevices");
  std::vector<VkPhysicalDevice> pds(n);
  check(vkEnumeratePhysicalDevices(inst, &n, pds.data()), "vkEnumeratePhysicalDevices");
  std::vector<Candidate> out;
  for (uint32_t i = 0; i < n; ++i) {
    if (compute_queue_family(pds[i]) < 0) continue;
    auto drv = vk_struct<VkPhysicalDeviceDriverProperties>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES);
    auto p2 = vk_struct<VkPhysicalDeviceProperties2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2);
    VkPhysicalDeviceProperties p{};
    vkGetPhysicalDeviceProperties(pds[i], &p);
    if (p.apiVersion < VK_API_VERSION_1_1) continue;  // we ask for 1.1 (subgroups, 16-bit storage)
    p2.pNext = &drv;
    vkGetPhysicalDeviceProperties2(pds[i], &p2);
    DeviceInfo d;
    d.index = int(i);
    d.name = p.deviceName;
    d.kind = kind_of(p.deviceType);
    d.api_version = p.apiVersion;
    d.driver = std::string(drv.driverName);
    if (drv.driverInfo[0]) d.driver += std::string(" ") + drv.driverInfo;
    out.push_back({d, pds[i]});
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Candidate& a, const Candidate& b) { return rank(a.info.kind) < rank(b.info.kind); });
  return out;
}

}  // namespace

std::vector<DeviceInfo> list_devices(std::string* why) {
  std::vector<DeviceInfo> out;
  try {
    VkInstance inst = make_instance();
    try {
      for (const Candidate& c : candidates(inst)) out.push_back(c.info);
    } catch (...) {
      vkDestroyInstance(inst, nullptr);
      throw;
    }
    vkDestroyInstance(inst, nullptr);
    if (out.empty() && why) *why = "the Vulkan loader found no device with a compute queue and Vulkan 1.1";
  } catch (const VulkanError& e) {
    if (why) *why = std::string("no Vulkan driver or loader usable (") + e.what() + ")";
  }
  return out;
}

std::unique_ptr<Context> Context::create(bool allow_cpu) {
  std::unique_ptr<Context> c(new Context());
  c->instance_ = make_instance();
  std::vector<Candidate> cs = candidates(c->instance_);
  auto it = std::find_if(cs.begin(), cs.end(), [&](const Candidate& x) { return x.info.is_gpu() || allow_cpu; });
  if (it == cs.end()) {
    std::string m = cs.empty() ? "no Vulkan device with compute" : "no Vulkan GPU (only CPU implementations: ";
    if (!cs.empty()) {
      for (size_t i = 0; i < cs.size(); ++i) m += (i ? ", " : "") + cs[i].info.name;
      m += ")";
    }
    throw VulkanError(m, VK_ERROR_INITIALIZATION_FAILED);
  }
  c->info_ = it->info;
  c->physical_ = it->pd;
  c->queue_family_ = uint32_t(compute_queue_family(c->physical_));
  VkPhysicalDeviceProperties props{};
  vkGetPhysicalDeviceProperties(c->physical_, &props);
  c->limits_ = props.limits;
  vkGetPhysicalDeviceMemoryProperties(c->physical_, &c->memory_);
  VkPhysicalDeviceFeatures supported{};
  vkGetPhysicalDeviceFeatures(c->physical_, &supported);
  VkPhysicalDeviceFeatures enabled{};
  enabled.shaderFloat64 = supported.shaderFloat64;
  enabled.shaderInt64 = supported.shaderInt64;
  c->float64_ = supported.shaderFloat64 == VK_TRUE;

  const float priority = 1.0f;
  auto qi = vk_struct<VkDeviceQueueCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO);
  qi.queueFamilyIndex = c->queue_family_;
  qi.queueCount = 1;
  qi.pQueuePriorities = &priority;
  auto di = vk_struct<VkDeviceCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO);
  di.queueCreateInfoCount = 1;
  di.pQueueCreateInfos = &qi;
  di.pEnabledFeatures = &enabled;
  check(vkCreateDevice(c->physical_, &di, nullptr, &c->device_), "vkCreateDevice");
  vkGetDeviceQueue(c->device_, c->queue_family_, 0, &c->queue_);
  auto pi = vk_struct<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
  pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pi.queueFamilyIndex = c->queue_family_;
  check(vkCreateCommandPool(c->device_, &pi, nullptr, &c->pool_), "vkCreateCommandPool");
  auto fi = vk_struct<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
  check(vkCreateFence(c->device_, &fi, nullptr, &c->fence_), "vkCreateFence");
  if (const char* e = std::getenv("BUBBLES_VULKAN_LOSE_DEVICE_AFTER")) c->lose_after_ = std::atoll(e);
  return c;
}

Context::~Context() {
  if (device_) {
    vkDeviceWaitIdle(device_);
    if (fence_) vkDestroyFence(device_, fence_, nullptr);
    if (pool_) vkDestroyCommandPool(device_, pool_, nullptr);
    vkDestroyDevice(device_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
}

int Context::memory_type(uint32_t type_bits, VkMemoryPropertyFlags flags) const {
  for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i)
    if ((type_bits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & flags) == flags) return int(i);
  return -1;
}

VkCommandBuffer Context::begin_one_shot() {
  auto ai = vk_struct<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
  ai.commandPool = pool_;
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  VkCommandBuffer cb = VK_NULL_HANDLE;
  check(vkAllocateCommandBuffers(device_, &ai, &cb), "vkAllocateCommandBuffers");
  auto bi = vk_struct<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(cb, &bi), "vkBeginCommandBuffer");
  return cb;
}

void Context::end_one_shot(VkCommandBuffer cb) {
  check(vkEndCommandBuffer(cb), "vkEndCommandBuffer");
  auto si = vk_struct<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO);
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cb;
  submit_and_wait(si, fence_);
  vkFreeCommandBuffers(device_, pool_, 1, &cb);
}

void Context::submit_and_wait(const VkSubmitInfo& si, VkFence fence) {
  if (lose_after_ >= 0 && submits_ >= lose_after_)
    throw DeviceLostError("vkQueueSubmit failed: VK_ERROR_DEVICE_LOST (injected: BUBBLES_VULKAN_LOSE_DEVICE_AFTER)",
                          VK_ERROR_DEVICE_LOST);
  ++submits_;
  check(vkResetFences(device_, 1, &fence), "vkResetFences");
  check(vkQueueSubmit(queue_, 1, &si, fence), "vkQueueSubmit");
  check(vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
}

// ---------------------------------------------------------------------------------------

namespace {

struct RawBuffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  bool host_visible = false;
};

RawBuffer make_raw(Context& ctx, size_t bytes, VkBufferUsageFlags usage, bool prefer_device_local) {
  RawBuffer r;
  auto bi = vk_struct<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
  bi.size = bytes;
  bi.usage = usage;
  bi.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  check(vkCreateBuffer(ctx.device(), &bi, nullptr, &r.buffer), "vkCreateBuffer");
  VkMemoryRequirements req{};
  vkGetBufferMemoryRequirements(ctx.device(), r.buffer, &req);
  const VkMemoryPropertyFlags host = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  int type = -1;
  if (prefer_device_local) {
    type = ctx.memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | host);
    if (type >= 0) r.host_visible = true;
    else type = ctx.memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  }
  if (type < 0) {
    type = ctx.memory_type(req.memoryTypeBits, host);
    r.host_visible = type >= 0;
  }
  if (type < 0) {
    vkDestroyBuffer(ctx.device(), r.buffer, nullptr);
    throw VulkanError("no memory type for a storage buffer", VK_ERROR_OUT_OF_DEVICE_MEMORY);
  }
  auto ai = vk_struct<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
  ai.allocationSize = req.size;
  ai.memoryTypeIndex = uint32_t(type);
  const VkResult res = vkAllocateMemory(ctx.device(), &ai, nullptr, &r.memory);
  if (res != VK_SUCCESS) {
    vkDestroyBuffer(ctx.device(), r.buffer, nullptr);
    check(res, "vkAllocateMemory");
  }
  check(vkBindBufferMemory(ctx.device(), r.buffer, r.memory, 0), "vkBindBufferMemory");
  return r;
}

constexpr VkBufferUsageFlags kStorageUsage =
    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;

}  // namespace

Buffer::Buffer(Context& ctx, size_t bytes) : ctx_(&ctx), bytes_(bytes) {
  if (bytes == 0) throw std::invalid_argument("gpu::Buffer of 0 bytes");
  RawBuffer r = make_raw(ctx, bytes, kStorageUsage, true);
  buffer_ = r.buffer;
  memory_ = r.memory;
  if (r.host_visible) check(vkMapMemory(ctx.device(), memory_, 0, VK_WHOLE_SIZE, 0, &mapped_), "vkMapMemory");
}

Buffer::~Buffer() { release(); }

void Buffer::release() noexcept {
  if (!ctx_) return;
  if (mapped_) vkUnmapMemory(ctx_->device(), memory_);
  if (buffer_) vkDestroyBuffer(ctx_->device(), buffer_, nullptr);
  if (memory_) vkFreeMemory(ctx_->device(), memory_, nullptr);
  buffer_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
  mapped_ = nullptr;
  ctx_ = nullptr;
  bytes_ = 0;
}

Buffer::Buffer(Buffer&& o) noexcept { *this = std::move(o); }

Buffer& Buffer::operator=(Buffer&& o) noexcept {
  if (this != &o) {
    release();
    ctx_ = std::exchange(o.ctx_, nullptr);
    buffer_ = std::exchange(o.buffer_, VK_NULL_HANDLE);
    memory_ = std::exchange(o.memory_, VK_NULL_HANDLE);
    mapped_ = std::exchange(o.mapped_, nullptr);
    bytes_ = std::exchange(o.bytes_, 0);
  }
  return *this;
}

void Buffer::upload(const void* src, size_t bytes, size_t offset) {
  if (offset + bytes > bytes_) throw std::out_of_range("gpu::Buffer::upload past the end");
  if (bytes == 0) return;
  if (mapped_) {
    // The queue may still read this buffer: host writes must not race earlier submissions.
    check(vkQueueWaitIdle(ctx_->queue()), "vkQueueWaitIdle");
    std::memcpy(static_cast<char*>(mapped_) + offset, src, bytes);
  } else {
    staged_copy(src, nullptr, bytes, offset, true);
  }
}

void Buffer::download(void* dst, size_t bytes, size_t offset) const {
  if (offset + bytes > bytes_) throw std::out_of_range("gpu::Buffer::download past the end");
  if (bytes == 0) return;
  if (mapped_) {
    check(vkQueueWaitIdle(ctx_->queue()), "vkQueueWaitIdle");
    std::memcpy(dst, static_cast<const char*>(mapped_) + offset, bytes);
  } else {
    staged_copy(nullptr, dst, bytes, offset, false);
  }
}

void Buffer::staged_copy(const void* src, void* dst, size_t bytes, size_t offset, bool to_device) const {
  RawBuffer s = make_raw(*ctx_, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false);
  void* p = nullptr;
  try {
    check(vkMapMemory(ctx_->device(), s.memory, 0, VK_WHOLE_SIZE, 0, &p), "vkMapMemory");
    if (to_device) std::memcpy(p, src, bytes);
    VkBuffer self = buffer_;
    ctx_->submit_now([&](VkCommandBuffer cb) {
      VkBufferCopy region{};
      region.size = bytes;
      if (to_device) {
        region.dstOffset = offset;
        vkCmdCopyBuffer(cb, s.buffer, self, 1, &region);
      } else {
        region.srcOffset = offset;
        vkCmdCopyBuffer(cb, self, s.buffer, 1, &region);
      }
    });
    if (!to_device) std::memcpy(dst, p, bytes);
  } catch (...) {
    vkDestroyBuffer(ctx_->device(), s.buffer, nullptr);
    vkFreeMemory(ctx_->device(), s.memory, nullptr);
    throw;
  }
  vkDestroyBuffer(ctx_->device(), s.buffer, nullptr);
  vkFreeMemory(ctx_->device(), s.memory, nullptr);
}

// ---------------------------------------------------------------------------------------

Kernel::Kernel(Context& ctx, std::string_view name, uint32_t buffers, uint32_t push_bytes)
    : ctx_(ctx), name_(name), buffers_(buffers), push_bytes_(push_bytes) {
  if (buffers > 16 || push_bytes > 128 || push_bytes % 4 != 0)
    throw std::invalid_argument("kernel " + name_ + ": at most 16 buffers and 128 push bytes (multiple of 4)");
  const std::span<const uint32_t> code = spirv(name);
  VkDevice dev = ctx.device();
  auto mi = vk_struct<VkShaderModuleCreateInfo>(VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO);
  mi.codeSize = code.size_bytes();
  mi.pCode = code.data();
  check(vkCreateShaderModule(dev, &mi, nullptr, &module_), "vkCreateShaderModule");
  std::vector<VkDescriptorSetLayoutBinding> b(buffers);
  for (uint32_t i = 0; i < buffers; ++i) {
    b[i].binding = i;
    b[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    b[i].descriptorCount = 1;
    b[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
  }
  auto li = vk_struct<VkDescriptorSetLayoutCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO);
  li.bindingCount = buffers;
  li.pBindings = b.data();
  check(vkCreateDescriptorSetLayout(dev, &li, nullptr, &set_layout_), "vkCreateDescriptorSetLayout");
  VkPushConstantRange pr{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes};
  auto pli = vk_struct<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
  pli.setLayoutCount = 1;
  pli.pSetLayouts = &set_layout_;
  pli.pushConstantRangeCount = push_bytes ? 1 : 0;
  pli.pPushConstantRanges = push_bytes ? &pr : nullptr;
  check(vkCreatePipelineLayout(dev, &pli, nullptr, &layout_), "vkCreatePipelineLayout");
  auto ci = vk_struct<VkComputePipelineCreateInfo>(VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO);
  ci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  ci.stage.module = module_;
  ci.stage.pName = "main";
  ci.layout = layout_;
  check(vkCreateComputePipelines(dev, VK_NULL_HANDLE, 1, &ci, nullptr, &pipeline_),
        ("vkCreateComputePipelines (" + name_ + ")").c_str());
}

Kernel::~Kernel() {
  VkDevice dev = ctx_.device();
  if (pipeline_) vkDestroyPipeline(dev, pipeline_, nullptr);
  if (layout_) vkDestroyPipelineLayout(dev, layout_, nullptr);
  if (set_layout_) vkDestroyDescriptorSetLayout(dev, set_layout_, nullptr);
  if (module_) vkDestroyShaderModule(dev, module_, nullptr);
}

// ---------------------------------------------------------------------------------------

namespace {
constexpr uint32_t kSetsPerPool = 1024;
}

Stream::Stream(Context& ctx) : ctx_(ctx) {
  auto ai = vk_struct<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
  ai.commandPool = ctx.command_pool();
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  check(vkAllocateCommandBuffers(ctx.device(), &ai, &cb_), "vkAllocateCommandBuffers");
  auto fi = vk_struct<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
  check(vkCreateFence(ctx.device(), &fi, nullptr, &fence_), "vkCreateFence");
}

Stream::~Stream() {
  VkDevice dev = ctx_.device();
  if (recording_) vkEndCommandBuffer(cb_);  // discarded: never submitted
  for (VkDescriptorPool p : pools_) vkDestroyDescriptorPool(dev, p, nullptr);
  if (fence_) vkDestroyFence(dev, fence_, nullptr);
  if (cb_) vkFreeCommandBuffers(dev, ctx_.command_pool(), 1, &cb_);
}

void Stream::check_push(const Kernel& k, size_t bytes) {
  if (bytes != k.push_bytes())
    throw std::invalid_argument("kernel " + k.name() + ": push constants of " + std::to_string(bytes) +
                                " bytes, pipeline made for " + std::to_string(k.push_bytes()));
}

void Stream::begin_if_needed() {
  if (recording_) return;
  check(vkResetCommandBuffer(cb_, 0), "vkResetCommandBuffer");
  auto bi = vk_struct<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(cb_, &bi), "vkBeginCommandBuffer");
  recording_ = true;
}

void Stream::barrier() {
  auto mb = vk_struct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
  mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                     VK_ACCESS_TRANSFER_WRITE_BIT;
  const VkPipelineStageFlags stages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
  vkCmdPipelineBarrier(cb_, stages, stages, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

VkDescriptorSet Stream::allocate_set(VkDescriptorSetLayout layout) {
  for (;;) {
    if (pool_ == pools_.size()) {
      VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kSetsPerPool * 16};
      auto pi = vk_struct<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
      pi.maxSets = kSetsPerPool;
      pi.poolSizeCount = 1;
      pi.pPoolSizes = &size;
      VkDescriptorPool p = VK_NULL_HANDLE;
      check(vkCreateDescriptorPool(ctx_.device(), &pi, nullptr, &p), "vkCreateDescriptorPool");
      pools_.push_back(p);
    }
    auto ai = vk_struct<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
    ai.descriptorPool = pools_[pool_];
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &layout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    const VkResult r = vkAllocateDescriptorSets(ctx_.device(), &ai, &set);
    if (r == VK_SUCCESS) return set;
    if (r != VK_ERROR_OUT_OF_POOL_MEMORY && r != VK_ERROR_FRAGMENTED_POOL) check(r, "vkAllocateDescriptorSets");
    ++pool_;  // this pool is full: the next one (made above when missing)
  }
}

void Stream::dispatch(const Kernel& k, std::initializer_list<const Buffer*> buffers, const void* push, uint32_t gx,
                      uint32_t gy, uint32_t gz) {
  dispatch(k, std::span<const Buffer* const>(buffers.begin(), buffers.size()), push, gx, gy, gz);
}

void Stream::dispatch(const Kernel& k, std::span<const Buffer* const> buffers, const void* push, uint32_t gx,
                      uint32_t gy, uint32_t gz) {
  if (buffers.size() != k.buffers())
    throw std::invalid_argument("kernel " + k.name() + ": " + std::to_string(buffers.size()) + " buffers given, " +
                                std::to_string(k.buffers()) + " expected");
  if (gx == 0 || gy == 0 || gz == 0) return;  // nothing to do (empty particle set, say)
  const VkPhysicalDeviceLimits& lim = ctx_.limits();
  if (gx > lim.maxComputeWorkGroupCount[0] || gy > lim.maxComputeWorkGroupCount[1] ||
      gz > lim.maxComputeWorkGroupCount[2])
    throw std::invalid_argument("kernel " + k.name() + ": dispatch exceeds maxComputeWorkGroupCount");
  begin_if_needed();
  VkDescriptorSet set = allocate_set(k.set_layout());
  std::vector<VkDescriptorBufferInfo> info(buffers.size());
  std::vector<VkWriteDescriptorSet> w(buffers.size());
  for (size_t i = 0; i < buffers.size(); ++i) {
    if (!buffers[i] || !*buffers[i])
      throw std::invalid_argument("kernel " + k.name() + ": buffer " + std::to_string(i) + " is empty");
    info[i] = {buffers[i]->handle(), 0, VK_WHOLE_SIZE};
    w[i] = vk_struct<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET);
    w[i].dstSet = set;
    w[i].dstBinding = uint32_t(i);
    w[i].descriptorCount = 1;
    w[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    w[i].pBufferInfo = &info[i];
  }
  vkUpdateDescriptorSets(ctx_.device(), uint32_t(w.size()), w.data(), 0, nullptr);
  vkCmdBindPipeline(cb_, VK_PIPELINE_BIND_POINT_COMPUTE, k.pipeline());
  vkCmdBindDescriptorSets(cb_, VK_PIPELINE_BIND_POINT_COMPUTE, k.layout(), 0, 1, &set, 0, nullptr);
  if (k.push_bytes()) vkCmdPushConstants(cb_, k.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, k.push_bytes(), push);
  vkCmdDispatch(cb_, gx, gy, gz);
  barrier();
  ++pending_;
}

void Stream::fill(Buffer& b, uint32_t word, size_t bytes, size_t offset) {
  if (bytes == 0) bytes = b.bytes() - offset;
  if (bytes % 4 || offset % 4 || offset + bytes > b.bytes()) throw std::invalid_argument("Stream::fill: bad range");
  begin_if_needed();
  vkCmdFillBuffer(cb_, b.handle(), offset, bytes, word);
  barrier();
  ++pending_;
}

void Stream::copy(const Buffer& src, Buffer& dst, size_t bytes, size_t src_offset, size_t dst_offset) {
  if (bytes == 0) bytes = src.bytes() - src_offset;
  if (src_offset + bytes > src.bytes() || dst_offset + bytes > dst.bytes())
    throw std::invalid_argument("Stream::copy: range past a buffer's end");
  begin_if_needed();
  VkBufferCopy region{src_offset, dst_offset, bytes};
  vkCmdCopyBuffer(cb_, src.handle(), dst.handle(), 1, &region);
  barrier();
  ++pending_;
}

void Stream::submit() {
  if (!recording_) return;
  recording_ = false;
  check(vkEndCommandBuffer(cb_), "vkEndCommandBuffer");
  auto si = vk_struct<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO);
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cb_;
  ctx_.submit_and_wait(si, fence_);
  for (VkDescriptorPool p : pools_) check(vkResetDescriptorPool(ctx_.device(), p, 0), "vkResetDescriptorPool");
  pool_ = 0;
  pending_ = 0;
}

}  // namespace bubbles::gpu
