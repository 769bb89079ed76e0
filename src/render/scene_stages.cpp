// SPDX-License-Identifier: Apache-2.0
// See scene_stages.h.
#include "scene_stages.h"

#include "vk_util.h"

namespace media::render {

namespace {

void set_viewport(VkCommandBuffer cb, uint32_t w, uint32_t h) {
  VkViewport v{0.0f, 0.0f, float(w), float(h), 0.0f, 1.0f};
  VkRect2D s{{0, 0}, {w, h}};
  vkCmdSetViewport(cb, 0, 1, &v);
  vkCmdSetScissor(cb, 0, 1, &s);
}

}  // namespace

void copy_image_to_buffer(VkCommandBuffer cb, VkImage image, VkImageAspectFlags aspect, uint32_t w, uint32_t h,
                          uint32_t layers, VkBuffer buffer) {
  VkBufferImageCopy r{};
  r.imageSubresource = {aspect, 0, 0, layers};
  r.imageExtent = {w, h, 1};
  vkCmdCopyImageToBuffer(cb, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buffer, 1, &r);
}

void record_original_table_readback(VkCommandBuffer cb, VkImage table, VkBuffer buffer) {
  vk::image_barrier(cb, table, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                    VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                    VK_ACCESS_2_TRANSFER_READ_BIT);
  copy_image_to_buffer(cb, table, VK_IMAGE_ASPECT_COLOR_BIT, 128, 512, 3, buffer);
  vk::image_barrier(cb, table, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL,
                    VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0);
}

namespace {

constexpr VkDeviceSize zero = 0;

// A depth image's `layers` from UNDEFINED to DEPTH_ATTACHMENT_OPTIMAL, for a pass that clears it.
void to_depth_attachment(VkCommandBuffer cb, VkImage image, uint32_t layers) {
  vk::image_barrier(cb, image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0,
                    VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT,
                    layers);
}

// A pass that draws the scene's mesh: dynamic rendering over w × h into `depth` (cleared to
// `clear`) and `color` (none when null), `pipe` bound with the viewport and the mesh's buffers.
// The shadow faces and the lit scene both draw through it.
void begin_mesh_pass(VkCommandBuffer cb, const FrameRecord& fr, VkImageView depth, float clear, uint32_t w, uint32_t h,
                     const VkRenderingAttachmentInfo* color, VkPipeline pipe) {
  VkRenderingAttachmentInfo da{};
  da.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO;
  da.imageView = depth;
  da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  da.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  da.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  da.clearValue.depthStencil = {clear, 0};
  VkRenderingInfo ri{};
  ri.sType = VK_STRUCTURE_TYPE_RENDERING_INFO;
  ri.renderArea = {{0, 0}, {w, h}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = color ? 1 : 0;
  ri.pColorAttachments = color;
  ri.pDepthAttachment = &da;
  vkCmdBeginRendering(cb, &ri);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipe);
  set_viewport(cb, w, h);
  const VkBuffer vb = fr.vbuf;
  vkCmdBindVertexBuffers(cb, 0, 1, &vb, &zero);
  vkCmdBindIndexBuffer(cb, fr.ibuf, 0, VK_INDEX_TYPE_UINT32);
}

}  // namespace

// Stage "shadow_maps": every light's shadow faces, left SHADER_READ_ONLY_OPTIMAL.
void record_shadow_maps(VkCommandBuffer cb, const FrameRecord& fr) {
  for (std::size_t li = 0; li < fr.ls.size(); ++li) {
    const VkImage shadow_img = fr.ls[li].image;
    const uint32_t nf = fr.ls[li].faces, nl = fr.ls[li].n;
    to_depth_attachment(cb, shadow_img, nf);
    for (uint32_t f = 0; f < nf; ++f) {
      begin_mesh_pass(cb, fr, fr.ls[li].face_views[f], fr.depth_clear_shadow, nl, nl, nullptr, fr.shadow_pipe);
      const glm::mat4 m = glm::mat4(fr.projs[li].faces[f]);
      vkCmdPushConstants(cb, fr.shadow_layout, VK_SHADER_STAGE_VERTEX_BIT, 0, 64, &m);
      vkCmdDrawIndexed(cb, uint32_t(fr.scene.mesh.indices.size()), 1, 0, 0, 0);
      vkCmdEndRendering(cb);
    }
    vk::image_barrier(cb, shadow_img, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                      VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                      VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_MEMORY_READ_BIT, nf);
  }
}

// Stage "scene": the lit scene into the colour and depth targets.
void record_lit_scene(VkCommandBuffer cb, const FrameRecord& fr) {
  vk::image_barrier(cb, fr.color_img, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0,
                    VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, 1);
  to_depth_attachment(cb, fr.depth_img, 1);
  VkRenderingAttachmentInfo ca{};
  ca.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO;
  ca.imageView = fr.color_view;
  ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  ca.clearValue.color = {{0.0f, 0.0f, 0.0f, 1.0f}};
  begin_mesh_pass(cb, fr, fr.depth_view, fr.depth_clear_camera, fr.W, fr.H, &ca, fr.scene_pipe);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, fr.scene_layout, 0, 1, &fr.scene_set, 0, nullptr);
  struct {
    glm::mat4 vp;
    glm::vec4 eye;
  } push{fr.view_proj, glm::vec4(glm::vec3(fr.scene.camera.eye), 1.0f)};
  vkCmdPushConstants(cb, fr.scene_layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, 80, &push);
  vkCmdDrawIndexed(cb, uint32_t(fr.scene.mesh.indices.size()), 1, 0, 0, 0);
  vkCmdEndRendering(cb);
}

// Stage "scene" read-back: the no-scatter colour, the scene depth and the shadow faces copied to
// their buffers, the images returned to their layouts.
void record_scene_readback(VkCommandBuffer cb, const FrameRecord& fr) {
  // Read back the no-scatter colour, the scene depth and the shadow faces.
  vk::image_barrier(cb, fr.color_img, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
          VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
          VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, 1);
  vk::image_barrier(cb, fr.depth_img, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
          VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
          VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, 1);
  for (const LightShadow& L : fr.ls) {
    vk::image_barrier(cb, L.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
            VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT,
            VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, L.faces);
  }
  copy_image_to_buffer(cb, fr.color_img, VK_IMAGE_ASPECT_COLOR_BIT, fr.W, fr.H, 1, fr.rb_noscatter);
  copy_image_to_buffer(cb, fr.depth_img, VK_IMAGE_ASPECT_DEPTH_BIT, fr.W, fr.H, 1, fr.rb_depth);
  for (const LightShadow& L : fr.ls) {
    copy_image_to_buffer(cb, L.image, VK_IMAGE_ASPECT_DEPTH_BIT, L.n, L.n, L.faces, L.readback.handle());
  }
  vk::image_barrier(cb, fr.color_img, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
          VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
          VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT, 1);
  vk::image_barrier(cb, fr.depth_img, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
          VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
          VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT, 1);
  for (const LightShadow& L : fr.ls) {
    vk::image_barrier(cb, L.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
            VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
            VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT, L.faces);
  }
}

}  // namespace media::render
