// SPDX-License-Identifier: Apache-2.0
// Harness of the fragments marked <!-- harness: vulkan_frame -->: one frame of the Vulkan layer
// as an engine records it.  It is given what an engine has at that point:
//   VkPhysicalDevice pd; VkDevice device; uint32_t family; VkQueue queue;  your device and queue
//   uint32_t w, h;                                   the largest viewport
//   const VkPhysicalDeviceFeatures2& enabled_features2;  the chain passed to vkCreateDevice
//   const media::vk::ContextCreateInfo& info;        those, filled in
//   const media::MediumLut& lut;                     the medium's table (MediumLut::build or load_lut)
//   VkCommandBuffer cmd;                             begun, outside any render pass
//   scene_depth, viewer, shadow_map, light, volume, color_target, post: this frame's inputs
// The fragments are compiled and linked against polyvol::vulkan, not run: they need a device and
// images.  examples/volumetric_frame.cpp runs the same calls on a real device (the
// examples_build_and_run test).
#ifndef POLYVOL_TESTS_DOCS_HARNESS_VULKAN_FRAME_H
#define POLYVOL_TESTS_DOCS_HARNESS_VULKAN_FRAME_H

#include <cstdio>
#include <initializer_list>

#include <media/vulkan/volumetric.h>

#define POLYVOL_HARNESS_PARAMS                                                                     \
  [[maybe_unused]] VkPhysicalDevice pd, [[maybe_unused]] VkDevice device,                          \
      [[maybe_unused]] uint32_t family, [[maybe_unused]] VkQueue queue, [[maybe_unused]] uint32_t w, \
      [[maybe_unused]] uint32_t h, [[maybe_unused]] const VkPhysicalDeviceFeatures2& enabled_features2, \
      [[maybe_unused]] const media::vk::ContextCreateInfo& info,                                   \
      [[maybe_unused]] const media::MediumLut& lut, [[maybe_unused]] VkCommandBuffer cmd,          \
      [[maybe_unused]] const media::vk::SceneDepth& scene_depth,                                   \
      [[maybe_unused]] const media::vk::Viewer& viewer,                                            \
      [[maybe_unused]] const media::vk::ShadowMap& shadow_map,                                     \
      [[maybe_unused]] const media::vk::Light& light,                                              \
      [[maybe_unused]] const media::vk::VolumeDesc& volume,                                        \
      [[maybe_unused]] const media::vk::ColorTarget& color_target,                                 \
      [[maybe_unused]] const media::vk::PostDesc& post

struct Snippet {
  const char* where;  // file:line of the block's fence
  void (*run)(POLYVOL_HARNESS_PARAMS);
};

inline int polyvol_harness_main(std::initializer_list<Snippet> snippets) {
  for (const Snippet& s : snippets) std::printf("%s: compiled and linked\n", s.where);
  return 0;
}

#endif  // POLYVOL_TESTS_DOCS_HARNESS_VULKAN_FRAME_H
