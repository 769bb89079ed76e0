// SPDX-License-Identifier: Apache-2.0
// The test callers of the volume renderer (tests/vulkan_*_test.cpp): an instance with the
// validation layer and a messenger collecting every warning/error, and a device created by the
// "engine" with exactly the features media::vk::ContextCreateInfo asks for — the library runs on a
// caller's device, not on polyvol's own HeadlessDevice.  One process-wide caller (caller()).
#ifndef POLYVOL_TESTS_VULKAN_CALLER_H
#define POLYVOL_TESTS_VULKAN_CALLER_H

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "headless.h"
#include "vk_util.h"
#include "radiance_check.h"
#include "media/vulkan/volumetric.h"

namespace media::vk::test {

// ---- a minimal caller: instance + validation + device with the features the context needs ----

struct Caller {
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  VkPhysicalDevice pd = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  uint32_t family = 0;
  VkCommandPool pool = VK_NULL_HANDLE;
  VkPhysicalDeviceVulkan13Features f13{};
  VkPhysicalDeviceFeatures2 f2{};
  std::mutex mutex;
  std::vector<std::string> messages;
  std::string error;

  static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                                   VkDebugUtilsMessageTypeFlagsEXT,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* c = static_cast<Caller*>(user);
    std::lock_guard<std::mutex> lock(c->mutex);
    c->messages.emplace_back(data->pMessage ? data->pMessage : "?");
    return VK_FALSE;
  }

  bool init() {
    VkApplicationInfo app{};
    app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
    app.apiVersion = VK_API_VERSION_1_3;
    const char* layer = "VK_LAYER_KHRONOS_validation";
    const char* ext = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
    VkDebugUtilsMessengerCreateInfoEXT mi{};
    mi.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
    mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT;
    mi.pfnUserCallback = on_message;
    mi.pUserData = this;
    VkInstanceCreateInfo ii{};
    ii.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
    ii.pApplicationInfo = &app;
    ii.enabledLayerCount = 1;
    ii.ppEnabledLayerNames = &layer;
    ii.enabledExtensionCount = 1;
    ii.ppEnabledExtensionNames = &ext;
    if (vkCreateInstance(&ii, nullptr, &instance) != VK_SUCCESS) return fail("vkCreateInstance (validation layer)");
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
    if (!create || create(instance, &mi, nullptr, &messenger) != VK_SUCCESS) return fail("debug messenger");
    uint32_t n = 0;
    vkEnumeratePhysicalDevices(instance, &n, nullptr);
    std::vector<VkPhysicalDevice> pds(n);
    vkEnumeratePhysicalDevices(instance, &n, pds.data());
    for (VkPhysicalDevice p : pds) {
      VkPhysicalDeviceProperties props;
      vkGetPhysicalDeviceProperties(p, &props);
      if (props.apiVersion < VK_API_VERSION_1_3) continue;
      uint32_t qn = 0;
      vkGetPhysicalDeviceQueueFamilyProperties(p, &qn, nullptr);
      std::vector<VkQueueFamilyProperties> q(qn);
      vkGetPhysicalDeviceQueueFamilyProperties(p, &qn, q.data());
      for (uint32_t i = 0; i < qn; ++i) {
        if (q[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) {
          pd = p;
          family = i;
          break;
        }
      }
      if (pd) break;
    }
    if (!pd) return fail("no Vulkan 1.3 device");
    f13.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES;
    f13.dynamicRendering = VK_TRUE;
    f13.synchronization2 = VK_TRUE;
    f2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
    f2.pNext = &f13;
    f2.features.depthClamp = VK_TRUE;
    f2.features.dualSrcBlend = VK_TRUE;
    const float prio = 1.0f;
    VkDeviceQueueCreateInfo qi{};
    qi.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
    qi.queueFamilyIndex = family;
    qi.queueCount = 1;
    qi.pQueuePriorities = &prio;
    VkDeviceCreateInfo di{};
    di.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
    di.pNext = &f2;
    di.queueCreateInfoCount = 1;
    di.pQueueCreateInfos = &qi;
    if (vkCreateDevice(pd, &di, nullptr, &device) != VK_SUCCESS) return fail("vkCreateDevice");
    keep_vulkan_libraries_resident();  // LSan attributes the driver's leftovers (headless.h)
    vkGetDeviceQueue(device, family, 0, &queue);
    VkCommandPoolCreateInfo pi{};
    pi.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pi.queueFamilyIndex = family;
    vkCreateCommandPool(device, &pi, nullptr, &pool);
    return true;
  }
  bool fail(const std::string& what) {
    error = what;
    return false;
  }
  ~Caller() {
    if (device) {
      vkDeviceWaitIdle(device);
      vkDestroyCommandPool(device, pool, nullptr);
      vkDestroyDevice(device, nullptr);
    }
    if (messenger) {
      auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
      destroy(instance, messenger, nullptr);
    }
    if (instance) vkDestroyInstance(instance, nullptr);
  }
  std::vector<std::string> take_messages() {
    std::lock_guard<std::mutex> lock(mutex);
    return std::exchange(messages, {});
  }
  ContextCreateInfo context_info(VkExtent2D extent) const {
    ContextCreateInfo ci;
    ci.physical_device = pd;
    ci.device = device;
    ci.queue_family = family;
    ci.upload_queue = queue;
    ci.max_extent = extent;
    ci.enabled_features = &f2;
    return ci;
  }
  template <class F>
  void submit(F&& record) {
    VkCommandBufferAllocateInfo ai{};
    ai.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    ai.commandPool = pool;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VkCommandBuffer cmd;
    vkAllocateCommandBuffers(device, &ai, &cmd);
    VkCommandBufferBeginInfo bi{};
    bi.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    vkBeginCommandBuffer(cmd, &bi);
    record(cmd);
    vkEndCommandBuffer(cmd);
    VkSubmitInfo si{};
    si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    vkQueueSubmit(queue, 1, &si, VK_NULL_HANDLE);
    vkQueueWaitIdle(queue);
    vkFreeCommandBuffers(device, pool, 1, &cmd);
  }
};

// Every accumulation a test reads back (RGBA32F rows; alpha unused) holds radiance
// (radiance_check.h).
inline void expect_radiance_rgba(const std::vector<float>& rgba, uint32_t width, const char* what) {
  polyvol_test::expect_radiance(rgba.data(), rgba.size(), 4, 3, width, what);
}

inline Caller& caller() {
  static Caller* c = [] {
    auto* p = new Caller;
    p->init();
    return p;
  }();
  return *c;
}

// Test resources from the shared toolkit (vk_util.h): a mapped host buffer and a D32 depth image
// (default view: 2D, or 2D array for several layers); a failure fails the test.
inline OwnedBuffer host_buffer(Caller& c, VkDeviceSize size, VkBufferUsageFlags usage) {
  Result<OwnedBuffer> b = OwnedBuffer::host(c.pd, c.device, size, usage);
  EXPECT_TRUE(b.ok()) << (b.ok() ? "" : b.error().message);
  return b.ok() ? std::move(b).value() : OwnedBuffer{};
}
inline OwnedImage depth_image(Caller& c, VkExtent2D e, uint32_t layers, VkImageUsageFlags usage) {
  ImageSpec spec;
  spec.format = VK_FORMAT_D32_SFLOAT;
  spec.extent = e;
  spec.layers = layers;
  spec.usage = usage | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  spec.aspect = VK_IMAGE_ASPECT_DEPTH_BIT;
  Result<OwnedImage> im = OwnedImage::create(c.pd, c.device, spec);
  EXPECT_TRUE(im.ok()) << (im.ok() ? "" : im.error().message);
  return im.ok() ? std::move(im).value() : OwnedImage{};
}
// The tests' layout transition: all commands, memory read/write, on both sides.
inline void test_barrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from,
                         VkImageLayout to) {
  constexpr VkAccessFlags2 rw = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;
  image_barrier(cmd, image, aspect, from, to, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, rw,
                VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, rw);
}

}  // namespace media::vk::test

#endif  // POLYVOL_TESTS_VULKAN_CALLER_H
