// SPDX-License-Identifier: Apache-2.0
// The scene renderer's recorded stages (SceneRenderer::render): the shadow maps, the lit scene and
// its read-back, over one FrameRecord of the frame's targets, pipelines and buffers.
#ifndef POLYVOL_RENDER_SCENE_STAGES_H
#define POLYVOL_RENDER_SCENE_STAGES_H

#include <vulkan/vulkan.h>

#include <glm/glm.hpp>
#include <vector>

#include "compute.h"
#include "scenes.h"

namespace media::render {

// One shadow map per light (each with its own size and face count).
struct LightShadow {
  VkImage image = VK_NULL_HANDLE;
  uint32_t n = 0, faces = 0;
  std::vector<VkImageView> face_views;
  VkImageView array_view = VK_NULL_HANDLE;  // 2D array of the faces (scene shading, ray march)
  VkImageView ctx_view = VK_NULL_HANDLE;    // 2D (simple) or 2D array (cube): for the context
  vk::Buffer readback;
};


// What the frame's recorded stages draw into and with (SceneRenderer::render).
struct FrameRecord {
  const Scene& scene;
  VkBuffer vbuf, ibuf;
  uint32_t W, H;
  VkImage color_img, depth_img;
  VkImageView color_view, depth_view;
  const std::vector<LightShadow>& ls;
  const std::vector<ShadowProjection>& projs;
  VkPipeline shadow_pipe, scene_pipe;
  VkPipelineLayout shadow_layout, scene_layout;
  VkDescriptorSet scene_set;
  glm::mat4 view_proj;
  float depth_clear_shadow, depth_clear_camera;
  VkBuffer rb_noscatter, rb_depth;
};


void record_shadow_maps(VkCommandBuffer cb, const FrameRecord& fr);
void record_lit_scene(VkCommandBuffer cb, const FrameRecord& fr);
void record_scene_readback(VkCommandBuffer cb, const FrameRecord& fr);
// Copies mip 0, layers [0, layers) of `image` (TRANSFER_SRC_OPTIMAL) to `buffer`, tightly packed.
void copy_image_to_buffer(VkCommandBuffer cb, VkImage image, VkImageAspectFlags aspect, uint32_t w, uint32_t h,
                          uint32_t layers, VkBuffer buffer);

// The original_per_light table of a volume pass (VolumetricContext::original_table_image, GENERAL,
// read by that pass's fragments) copied whole into `buffer` (kOriginalTableBytes).
inline constexpr VkDeviceSize kOriginalTableBytes = VkDeviceSize(128) * 512 * 3 * 8;
void record_original_table_readback(VkCommandBuffer cb, VkImage table, VkBuffer buffer);

}  // namespace media::render

#endif  // POLYVOL_RENDER_SCENE_STAGES_H
