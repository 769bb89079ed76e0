// SPDX-License-Identifier: Apache-2.0
// Headless Vulkan 1.3 instance + device (see headless.h).
#include "headless.h"

#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <sstream>

namespace media::vk {

namespace {
struct MessageLog {
  mutable std::mutex mutex;
  std::vector<std::string> messages;
};
}  // namespace

struct HeadlessDevice::Log : MessageLog {};

namespace {

std::string version_string(uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

int type_rank(VkPhysicalDeviceType t, bool prefer_gpu) {
  if (!prefer_gpu) return 0;
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
    default: return 0;
  }
}

}  // namespace

// The messenger's user data is the Log (heap-allocated, it outlives the messenger).
static VKAPI_ATTR VkBool32 VKAPI_CALL record_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                     VkDebugUtilsMessageTypeFlagsEXT types,
                                                     const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                     void* user) {
  if (severity < VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) return VK_FALSE;
  auto* log = static_cast<MessageLog*>(user);
  std::ostringstream s;
  s << (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error" : "warning");
  if (types & VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT) s << " [validation]";
  if (types & VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT) s << " [performance]";
  if (types & VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT) s << " [general]";
  if (data->pMessageIdName) s << " " << data->pMessageIdName;
  s << ": " << (data->pMessage ? data->pMessage : "");
  std::lock_guard<std::mutex> lock(log->mutex);
  log->messages.push_back(s.str());
  return VK_FALSE;  // never abort the call (the application decides)
}

int keep_vulkan_libraries_resident() {
  std::vector<std::string> paths;
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* user) {
        const char* name = info->dlpi_name;
        if (!name || !*name) return 0;
        const char* base = std::strrchr(name, '/');
        base = base ? base + 1 : name;
        // ICDs: libvulkan_<driver>.so (Mesa), layers: libVkLayer_*.so; not the loader libvulkan.so.1.
        if (std::strncmp(base, "libvulkan_", 10) == 0 || std::strncmp(base, "libVkLayer_", 11) == 0) {
          static_cast<std::vector<std::string>*>(user)->push_back(name);
        }
        return 0;
      },
      &paths);
  int pinned = 0;
  for (const std::string& p : paths) {
    // A second reference with RTLD_NODELETE; never closed (that is the point).
    if (dlopen(p.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE)) ++pinned;
  }
  return pinned;
}

namespace {

// The loader must offer instance version 1.3.
Result<void> check_loader_version() {
  uint32_t loader_version = VK_API_VERSION_1_0;
  if (auto enumerate = reinterpret_cast<PFN_vkEnumerateInstanceVersion>(
          vkGetInstanceProcAddr(VK_NULL_HANDLE, "vkEnumerateInstanceVersion"))) {
    if (VkResult r = enumerate(&loader_version); r != VK_SUCCESS) return vulkan_error("vkEnumerateInstanceVersion", r);
  }
  if (loader_version < VK_API_VERSION_1_3) {
    return Error{ErrorCode::unsupported,
                 "the Vulkan loader offers instance version " + version_string(loader_version) + ", 1.3 is required"};
  }
  return {};
}

// Validation was requested: VK_LAYER_KHRONOS_validation must be installed (never a silent skip).
Result<void> check_validation_layer() {
  uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> props(n);
  POLYVOL_VK_CHECK(vkEnumerateInstanceLayerProperties(&n, props.data()));
  const bool found = std::any_of(props.begin(), props.end(), [](const VkLayerProperties& p) {
    return std::strcmp(p.layerName, "VK_LAYER_KHRONOS_validation") == 0;
  });
  if (!found) {
    return Error{ErrorCode::unsupported,
                 "validation was requested but VK_LAYER_KHRONOS_validation is not installed "
                 "(Debian: apt-get install vulkan-validationlayers)"};
  }
  return {};
}

}  // namespace

Result<std::unique_ptr<HeadlessDevice>> HeadlessDevice::create(const HeadlessOptions& options) {
  std::unique_ptr<HeadlessDevice> d(new HeadlessDevice());
  d->log_ = std::make_unique<Log>();

  if (Result<void> r = check_loader_version(); !r) return r.error();
  std::vector<const char*> layers, extensions;
  if (options.validation) {
    if (Result<void> r = check_validation_layer(); !r) return r.error();
    layers.push_back("VK_LAYER_KHRONOS_validation");
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }

  VkDebugUtilsMessengerCreateInfoEXT messenger_info{};
  messenger_info.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
  messenger_info.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger_info.pfnUserCallback = record_message;
  messenger_info.pUserData = static_cast<MessageLog*>(d->log_.get());

  VkApplicationInfo app{};
  app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
  app.pApplicationName = "polyvol";
  app.pEngineName = "polyvol";
  app.apiVersion = VK_API_VERSION_1_3;
  VkInstanceCreateInfo ici{};
  ici.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
  ici.pNext = options.validation ? &messenger_info : nullptr;  // also covers create/destroy
  ici.pApplicationInfo = &app;
  ici.enabledLayerCount = uint32_t(layers.size());
  ici.ppEnabledLayerNames = layers.data();
  ici.enabledExtensionCount = uint32_t(extensions.size());
  ici.ppEnabledExtensionNames = extensions.data();
  POLYVOL_VK_CHECK(vkCreateInstance(&ici, nullptr, &d->instance_));
  if (options.validation) {
    auto create_messenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(d->instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (!create_messenger) return Error{ErrorCode::unsupported, "vkCreateDebugUtilsMessengerEXT is not available"};
    if (VkResult r = create_messenger(d->instance_, &messenger_info, nullptr, &d->messenger_); r != VK_SUCCESS) {
      return vulkan_error("vkCreateDebugUtilsMessengerEXT", r);
    }
  }

  // Pick the physical device.
  uint32_t count = 0;
  POLYVOL_VK_CHECK(vkEnumeratePhysicalDevices(d->instance_, &count, nullptr));
  std::vector<VkPhysicalDevice> devices(count);
  POLYVOL_VK_CHECK(vkEnumeratePhysicalDevices(d->instance_, &count, devices.data()));
  std::string wanted = options.device_name;
  if (const char* env = std::getenv("POLYVOL_VK_DEVICE"); env && *env) wanted = env;
  int best_rank = -1;
  for (VkPhysicalDevice pd : devices) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(pd, &p);
    d->available_.push_back(std::string(p.deviceName) + " (Vulkan " + version_string(p.apiVersion) + ")");
    if (p.apiVersion < VK_API_VERSION_1_3) continue;
    if (!wanted.empty() && std::string(p.deviceName).find(wanted) == std::string::npos) continue;
    uint32_t nq = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &nq, nullptr);
    std::vector<VkQueueFamilyProperties> qf(nq);
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &nq, qf.data());
    uint32_t family = UINT32_MAX;
    for (uint32_t i = 0; i < nq; ++i) {
      const VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
      if ((qf[i].queueFlags & need) == need && qf[i].queueCount > 0) {
        family = i;
        break;
      }
    }
    if (family == UINT32_MAX) continue;
    const int rank = type_rank(p.deviceType, options.prefer_discrete_gpu);
    if (rank > best_rank) {
      best_rank = rank;
      d->physical_ = pd;
      d->props_ = p;
      d->queue_family_ = family;
    }
  }
  if (d->physical_ == VK_NULL_HANDLE) {
    std::string list;
    for (const std::string& s : d->available_) list += (list.empty() ? "" : ", ") + s;
    return Error{ErrorCode::unsupported,
                 "no Vulkan 1.3 device with a graphics+compute queue" +
                     (wanted.empty() ? std::string() : " whose name contains \"" + wanted + "\"") +
                     "; devices: " + (list.empty() ? "none" : list)};
  }

  // Features: maintenance4 when offered; what the volume renderer needs (depth clamp, dual-source
  // blending, dynamic rendering, synchronization2) when offered — the renderer checks the
  // enabled_features() chain and names anything missing.
  VkPhysicalDeviceVulkan13Features f13{};
  f13.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES;
  VkPhysicalDeviceFeatures2 f2{};
  f2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
  f2.pNext = &f13;
  vkGetPhysicalDeviceFeatures2(d->physical_, &f2);
  d->enabled13_ = VkPhysicalDeviceVulkan13Features{};
  d->enabled13_.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES;
  d->enabled13_.maintenance4 = f13.maintenance4;
  d->enabled13_.dynamicRendering = f13.dynamicRendering;
  d->enabled13_.synchronization2 = f13.synchronization2;
  d->maintenance4_ = f13.maintenance4 == VK_TRUE;
  d->enabled2_ = VkPhysicalDeviceFeatures2{};
  d->enabled2_.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
  d->enabled2_.pNext = &d->enabled13_;
  d->enabled2_.features.depthClamp = f2.features.depthClamp;
  d->enabled2_.features.dualSrcBlend = f2.features.dualSrcBlend;
  d->enabled2_.features.independentBlend = f2.features.independentBlend;
  d->enabled2_.features.shaderStorageImageWriteWithoutFormat = f2.features.shaderStorageImageWriteWithoutFormat;

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo qci{};
  qci.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
  qci.queueFamilyIndex = d->queue_family_;
  qci.queueCount = 1;
  qci.pQueuePriorities = &priority;
  VkDeviceCreateInfo dci{};
  dci.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
  dci.pNext = &d->enabled2_;
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  POLYVOL_VK_CHECK(vkCreateDevice(d->physical_, &dci, nullptr, &d->device_));
  keep_vulkan_libraries_resident();
  vkGetDeviceQueue(d->device_, d->queue_family_, 0, &d->queue_);

  VkCommandPoolCreateInfo pci{};
  pci.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
  pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT | VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  pci.queueFamilyIndex = d->queue_family_;
  POLYVOL_VK_CHECK(vkCreateCommandPool(d->device_, &pci, nullptr, &d->pool_));
  return d;
}

HeadlessDevice::~HeadlessDevice() {
  if (device_ != VK_NULL_HANDLE) {
    vkDeviceWaitIdle(device_);
    if (pool_ != VK_NULL_HANDLE) vkDestroyCommandPool(device_, pool_, nullptr);
    vkDestroyDevice(device_, nullptr);
  }
  if (messenger_ != VK_NULL_HANDLE) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_ != VK_NULL_HANDLE) vkDestroyInstance(instance_, nullptr);
}

std::vector<std::string> HeadlessDevice::validation_messages() const {
  std::lock_guard<std::mutex> lock(log_->mutex);
  return log_->messages;
}

void HeadlessDevice::clear_validation_messages() {
  std::lock_guard<std::mutex> lock(log_->mutex);
  log_->messages.clear();
}

uint32_t HeadlessDevice::find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags flags) const {
  return vk::find_memory_type(physical_, type_bits, flags);
}

Result<void> HeadlessDevice::submit_and_wait_impl(void (*fn)(VkCommandBuffer, void*), void* ctx) {
  Result<VkCommandBuffer> allocated = allocate_command_buffer(device_, pool_);
  if (!allocated) return allocated.error();
  const VkCommandBuffer cb = allocated.value();
  struct Cleanup {
    VkDevice dev;
    VkCommandPool pool;
    VkCommandBuffer cb;
    VkFence fence = VK_NULL_HANDLE;
    ~Cleanup() {
      if (fence != VK_NULL_HANDLE) vkDestroyFence(dev, fence, nullptr);
      vkFreeCommandBuffers(dev, pool, 1, &cb);
    }
  } cleanup{device_, pool_, cb};
  VkCommandBufferBeginInfo bi{};
  bi.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  POLYVOL_VK_CHECK(vkBeginCommandBuffer(cb, &bi));
  fn(cb, ctx);
  POLYVOL_VK_CHECK(vkEndCommandBuffer(cb));
  VkFenceCreateInfo fi{};
  fi.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
  POLYVOL_VK_CHECK(vkCreateFence(device_, &fi, nullptr, &cleanup.fence));
  VkSubmitInfo si{};
  si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cb;
  POLYVOL_VK_CHECK(vkQueueSubmit(queue_, 1, &si, cleanup.fence));
  // 10 minutes: far beyond any test dispatch, short of hanging CI forever.
  POLYVOL_VK_CHECK(vkWaitForFences(device_, 1, &cleanup.fence, VK_TRUE, 600ull * 1000000000ull));
  return {};
}

}  // namespace media::vk
