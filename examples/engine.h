// SPDX-License-Identifier: Apache-2.0
// What an engine already has, reduced to what examples/volumetric_frame.cpp needs: an instance
// with the validation layer (when installed) and a messenger counting its messages, a Vulkan 1.3
// device with the features polyvol's VolumetricContext asks for, memory, images and buffers,
// and a layout-change barrier.  Nothing here is polyvol's.
#ifndef POLYVOL_EXAMPLES_ENGINE_H
#define POLYVOL_EXAMPLES_ENGINE_H

#include <vulkan/vulkan.h>
#include <cstdio>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

inline int validation_messages = 0;
inline VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                                 const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
  std::fprintf(stderr, "validation: %s\n", data->pMessage);
  ++validation_messages;
  return VK_FALSE;
}
inline bool check(bool ok, const char* what) {
  if (!ok) std::fprintf(stderr, "volumetric_frame: %s failed\n", what);
  return ok;
}
// The resource helpers below throw on failure (main reports it).
inline void vk_ok(VkResult r, const char* what) {
  if (r != VK_SUCCESS) throw std::runtime_error(std::string(what) + " returned VkResult " + std::to_string(r));
}

// The engine side: device, memory, images, one command buffer.  Objects die with the struct.
struct Engine {
  VkInstance instance{};
  VkDebugUtilsMessengerEXT messenger{};
  VkPhysicalDevice pd{};
  VkDevice device{};
  uint32_t family = 0;
  VkQueue queue{};
  VkCommandPool pool{};
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13};
  std::vector<std::function<void()>> destroy;  // in reverse order at exit

  bool init() {
    uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, nullptr);
    std::vector<VkLayerProperties> layers(n);
    vkEnumerateInstanceLayerProperties(&n, layers.data());
    bool validation = false;
    for (const auto& l : layers) validation |= std::strcmp(l.layerName, "VK_LAYER_KHRONOS_validation") == 0;
    const char* layer = "VK_LAYER_KHRONOS_validation";
    const char* ext = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.apiVersion = VK_API_VERSION_1_3;
    VkInstanceCreateInfo ii{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO, nullptr, 0, &app, validation ? 1u : 0u, &layer,
                            validation ? 1u : 0u, &ext};
    if (!check(vkCreateInstance(&ii, nullptr, &instance) == VK_SUCCESS, "vkCreateInstance")) return false;
    if (validation) {
      VkDebugUtilsMessengerCreateInfoEXT mi{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
      mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
      mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT;
      mi.pfnUserCallback = on_message;
      auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
      if (!check(create && create(instance, &mi, nullptr, &messenger) == VK_SUCCESS, "debug messenger")) return false;
    }
    std::printf("validation layer: %s\n", validation ? "on" : "not installed");
    vkEnumeratePhysicalDevices(instance, &n, nullptr);
    std::vector<VkPhysicalDevice> pds(n);
    vkEnumeratePhysicalDevices(instance, &n, pds.data());
    for (VkPhysicalDevice p : pds) {  // the first Vulkan 1.3 device with a graphics queue
      VkPhysicalDeviceProperties props;
      vkGetPhysicalDeviceProperties(p, &props);
      uint32_t qn = 0;
      vkGetPhysicalDeviceQueueFamilyProperties(p, &qn, nullptr);
      std::vector<VkQueueFamilyProperties> q(qn);
      vkGetPhysicalDeviceQueueFamilyProperties(p, &qn, q.data());
      for (uint32_t i = 0; i < qn && !pd; ++i)
        if (props.apiVersion >= VK_API_VERSION_1_3 && (q[i].queueFlags & VK_QUEUE_GRAPHICS_BIT)) pd = p, family = i;
      if (pd) std::printf("device: %s\n", props.deviceName);
    }
    if (!check(pd != VK_NULL_HANDLE, "finding a Vulkan 1.3 device")) return false;
    // What VolumetricContext needs (ContextCreateInfo::enabled_features says so).
    f2.features.depthClamp = f2.features.dualSrcBlend = VK_TRUE;
    f13.dynamicRendering = f13.synchronization2 = VK_TRUE;
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO, nullptr, 0, family, 1, &priority};
    VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &f2, 0, 1, &qi};
    if (!check(vkCreateDevice(pd, &di, nullptr, &device) == VK_SUCCESS, "vkCreateDevice")) return false;
    vkGetDeviceQueue(device, family, 0, &queue);
    VkCommandPoolCreateInfo ci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO, nullptr, 0, family};
    return check(vkCreateCommandPool(device, &ci, nullptr, &pool) == VK_SUCCESS, "vkCreateCommandPool");
  }
  ~Engine() {
    if (device) vkDeviceWaitIdle(device);
    for (auto it = destroy.rbegin(); it != destroy.rend(); ++it) (*it)();
    if (pool) vkDestroyCommandPool(device, pool, nullptr);
    if (device) vkDestroyDevice(device, nullptr);
    if (messenger)
      reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"))(instance, messenger, nullptr);
    if (instance) vkDestroyInstance(instance, nullptr);
  }
  VkDeviceMemory allocate(VkMemoryRequirements r, VkMemoryPropertyFlags want) {
    VkPhysicalDeviceMemoryProperties mp;
    vkGetPhysicalDeviceMemoryProperties(pd, &mp);
    uint32_t type = 0;
    while (type < mp.memoryTypeCount &&
           (!((r.memoryTypeBits >> type) & 1u) || (mp.memoryTypes[type].propertyFlags & want) != want))
      ++type;
    if (type == mp.memoryTypeCount) throw std::runtime_error("no memory type with the properties asked for");
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, nullptr, r.size, type};
    VkDeviceMemory m{};
    vk_ok(vkAllocateMemory(device, &ai, nullptr, &m), "vkAllocateMemory");
    destroy.push_back([this, m] { vkFreeMemory(device, m, nullptr); });
    return m;
  }
  // A host-visible buffer of `bytes`, mapped.
  std::pair<VkBuffer, void*> buffer(VkDeviceSize bytes, VkBufferUsageFlags usage) {
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO, nullptr, 0, bytes, usage};
    VkBuffer b{};
    vk_ok(vkCreateBuffer(device, &bi, nullptr, &b), "vkCreateBuffer");
    VkMemoryRequirements r;
    vkGetBufferMemoryRequirements(device, b, &r);
    VkDeviceMemory m = allocate(r, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    vk_ok(vkBindBufferMemory(device, b, m, 0), "vkBindBufferMemory");
    void* p = nullptr;
    vk_ok(vkMapMemory(device, m, 0, bytes, 0, &p), "vkMapMemory");
    destroy.push_back([this, b] { vkDestroyBuffer(device, b, nullptr); });
    return {b, p};
  }
  std::pair<VkImage, VkImageView> image(VkFormat format, VkExtent2D e, VkImageUsageFlags usage, VkImageAspectFlags aspect) {
    VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO, nullptr, 0, VK_IMAGE_TYPE_2D, format, {e.width, e.height, 1},
                         1, 1, VK_SAMPLE_COUNT_1_BIT, VK_IMAGE_TILING_OPTIMAL, usage};
    VkImage img{};
    vk_ok(vkCreateImage(device, &ii, nullptr, &img), "vkCreateImage");
    VkMemoryRequirements r;
    vkGetImageMemoryRequirements(device, img, &r);
    vk_ok(vkBindImageMemory(device, img, allocate(r, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT), 0), "vkBindImageMemory");
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO, nullptr, 0, img, VK_IMAGE_VIEW_TYPE_2D, format,
                             {}, {aspect, 0, 1, 0, 1}};
    VkImageView view{};
    vk_ok(vkCreateImageView(device, &vi, nullptr, &view), "vkCreateImageView");
    destroy.push_back([this, img, view] { vkDestroyImageView(device, view, nullptr), vkDestroyImage(device, img, nullptr); });
    return {img, view};
  }
};

// A layout change ordered against everything before and after it (simple, not fast).
inline void barrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to) {
  VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
  b.srcStageMask = b.dstStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  b.srcAccessMask = b.dstAccessMask = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;
  b.oldLayout = from, b.newLayout = to, b.image = image, b.subresourceRange = {aspect, 0, 1, 0, 1};
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  VkDependencyInfo d{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  d.imageMemoryBarrierCount = 1, d.pImageMemoryBarriers = &b;
  vkCmdPipelineBarrier2(cmd, &d);
}


#endif  // POLYVOL_EXAMPLES_ENGINE_H
