// SPDX-License-Identifier: Apache-2.0
// The test callers of the volume renderer (tests/vulkan/vulkan_*_test.cpp): an instance with the
// validation layer and a messenger collecting every warning/error, and a device created by the
// "engine" with exactly the features media::vk::ContextCreateInfo asks for — the library runs on a
// caller's device, not on polyvol's own HeadlessDevice.  One process-wide caller (caller()).
#ifndef POLYVOL_TESTS_VULKAN_CALLER_H
#define POLYVOL_TESTS_VULKAN_CALLER_H

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "headless.h"
#include "vk_util.h"
#include "radiance_check.h"
#include "media/medium.h"
#include "media/tables/medium_lut.h"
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
  ContextCreateInfo context_info(VkExtent2D extent) const;
  template <class F>
  void submit(F&& record) {
    Result<VkCommandBuffer> allocated = allocate_command_buffer(device, pool);
    ASSERT_TRUE(allocated.ok()) << allocated.error().message;
    const VkCommandBuffer cmd = allocated.value();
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
  ::media::test::expect_radiance(rgba.data(), rgba.size(), 4, 3, width, what);
}

inline Caller& caller() {
  static Caller* c = [] {
    auto* p = new Caller;
    p->init();
    return p;
  }();
  return *c;
}

// The fixture of the tests on the caller's device: fails without one; every validation message
// a test causes fails it.
class CallerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!caller().device) GTEST_FAIL() << "no Vulkan device: " << caller().error;
    caller().take_messages();
  }
  void TearDown() override {
    for (const std::string& m : caller().take_messages()) ADD_FAILURE() << "validation: " << m;
  }
};

// The ContextCreateInfo of a device the test holds (the caller's, or polyvol's HeadlessDevice):
// its handles, the features it enabled and the largest viewport; the rest at the defaults.
inline ContextCreateInfo device_context_info(VkPhysicalDevice pd, VkDevice device, uint32_t family, VkQueue queue,
                                             VkExtent2D max_extent, const VkPhysicalDeviceFeatures2* features) {
  return {.physical_device = pd, .device = device, .queue_family = family, .upload_queue = queue,
          .max_extent = max_extent, .enabled_features = features};
}
inline ContextCreateInfo Caller::context_info(VkExtent2D extent) const {
  return device_context_info(pd, device, family, queue, extent, &f2);
}
inline ContextCreateInfo context_info(const HeadlessDevice& dev, VkExtent2D extent) {
  return device_context_info(dev.physical_device(), dev.device(), dev.queue_family(), dev.queue(), extent,
                             &dev.enabled_features());
}

// Test resources from the shared toolkit (vk_util.h): a mapped host buffer and a D32 depth image
// (default view: 2D, or 2D array for several layers; with exactly `usage`, or, on the caller's
// device, `usage` and TRANSFER_DST for the tests' clears); a failure fails the test.
inline OwnedBuffer host_buffer(Caller& c, VkDeviceSize size, VkBufferUsageFlags usage) {
  Result<OwnedBuffer> b = OwnedBuffer::host(c.pd, c.device, size, usage);
  EXPECT_TRUE(b.ok()) << (b.ok() ? "" : b.error().message);
  return b.ok() ? std::move(b).value() : OwnedBuffer{};
}
inline OwnedImage depth_image(VkPhysicalDevice pd, VkDevice device, VkExtent2D e, uint32_t layers,
                              VkImageUsageFlags usage) {
  Result<OwnedImage> im = make_image(pd, device, VK_FORMAT_D32_SFLOAT, e, layers, usage, VK_IMAGE_ASPECT_DEPTH_BIT);
  EXPECT_TRUE(im.ok()) << (im.ok() ? "" : im.error().message);
  return im.ok() ? std::move(im).value() : OwnedImage{};
}
inline OwnedImage depth_image(Caller& c, VkExtent2D e, uint32_t layers, VkImageUsageFlags usage) {
  return depth_image(c.pd, c.device, e, layers, usage | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
}
// The tests' layout transition: all commands, memory read/write, on both sides.
inline void test_barrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from,
                         VkImageLayout to) {
  constexpr VkAccessFlags2 rw = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;
  image_barrier(cmd, image, aspect, from, to, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, rw,
                VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, rw);
}

// A caller-owned D32 depth image left in SHADER_READ_ONLY_OPTIMAL: every texel of every layer
// cleared to one value, or one layer uploaded texel by texel (row 0 first).
struct DepthImage {
  OwnedImage owned;
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
  VkExtent2D extent{};
  DepthImage(Caller& c, VkExtent2D e, uint32_t layers, float value, VkImageUsageFlags usage)
      : owned(depth_image(c, e, layers, usage)), image(owned.image), view(owned.view), extent(e) {
    fill(c, [&](VkCommandBuffer cmd) {
      VkClearDepthStencilValue v{value, 0};
      VkImageSubresourceRange r{VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 0, layers};
      vkCmdClearDepthStencilImage(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &v, 1, &r);
    });
  }
  DepthImage(Caller& c, VkExtent2D e, const std::vector<float>& texels)
      : owned(depth_image(c, e, 1, VK_IMAGE_USAGE_SAMPLED_BIT)), image(owned.image), view(owned.view), extent(e) {
    OwnedBuffer staging = host_buffer(c, texels.size() * 4, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
    std::memcpy(staging.mapped, texels.data(), texels.size() * 4);
    fill(c, [&](VkCommandBuffer cmd) {
      VkBufferImageCopy r{};
      r.imageSubresource = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1};
      r.imageExtent = {e.width, e.height, 1};
      vkCmdCopyBufferToImage(cmd, staging.buffer, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &r);
    });
  }

 private:
  // UNDEFINED → TRANSFER_DST, write(cmd), → SHADER_READ_ONLY, in one submission.
  template <class Write>
  void fill(Caller& c, Write&& write) {
    c.submit([&](VkCommandBuffer cmd) {
      test_barrier(cmd, image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
      write(cmd);
      test_barrier(cmd, image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                   VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    });
  }
};

// Reads an RGBA32F image in SHADER_READ_ONLY_OPTIMAL back (and leaves it in that layout).
inline std::vector<float> read_image(Caller& c, VkImage image, VkExtent2D e) {
  OwnedBuffer buf = host_buffer(c, VkDeviceSize(e.width) * e.height * 16, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  c.submit([&](VkCommandBuffer cmd) {
    test_barrier(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                 VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    VkBufferImageCopy r{};
    r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    r.imageExtent = {e.width, e.height, 1};
    vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buf.buffer, 1, &r);
    test_barrier(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                 VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  });
  std::vector<float> out(std::size_t(e.width) * e.height * 4);
  std::memcpy(out.data(), buf.mapped, out.size() * sizeof(float));
  return out;
}

// A Vulkan perspective projection (depth 0 at the near plane, 1 at the far one; or reversed, 1 at
// near and 0 at far), right-handed view space looking down −z, framebuffer y down.
inline glm::dmat4 perspective_vk(double fovy, double aspect, double n, double f, bool reversed = false) {
  const double t = 1.0 / std::tan(0.5 * fovy);
  glm::dmat4 m(0.0);
  m[0][0] = t / aspect;
  m[1][1] = -t;  // y down in the framebuffer: world up → row 0 at the top
  if (!reversed) {
    m[2][2] = f / (n - f);
    m[3][2] = f * n / (n - f);
  } else {
    m[2][2] = n / (f - n);
    m[3][2] = f * n / (f - n);
  }
  m[2][3] = -1.0;
  return m;
}

// The volume renderer tests' medium (HG 0.37 + Rayleigh, coloured absorption) and its small
// directional-only table (64 × 16; the GPU is compared with the CPU through this same table).
inline Medium test_medium() {
  return Medium({{PhaseFunction::henyey_greenstein(0.37), Rgb(0.013, 0.021, 0.034)},
                 {PhaseFunction::rayleigh(), Rgb(0.004, 0.006, 0.011)}},
                Rgb(0.002, 0.003, 0.0017));
}
// test_medium()'s table of nx × nz (spot_layers: the spot/omni layers too), the other options at
// their defaults.
inline MediumLut test_lut(int nx, int nz, bool spot_layers) {
  LutOptions o;
  o.nx = nx;
  o.nz = nz;
  o.spot_layers = spot_layers;
  return MediumLut::build(test_medium(), o);
}
inline const MediumLut& small_lut() {
  static const MediumLut lut = test_lut(64, 16, false);
  return lut;
}

}  // namespace media::vk::test

#endif  // POLYVOL_TESTS_VULKAN_CALLER_H
