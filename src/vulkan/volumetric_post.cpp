// SPDX-License-Identifier: Apache-2.0
// VolumetricContext attachments and the end of a frame: rendering scopes, the stencil resolve, the
// accumulation clamp, end_accumulation (the post pass of post_pass.h with the knobs) and
// apply_lighting (see volumetric_impl.h).
#include "volumetric_impl.h"

#include <cstring>

namespace media::vk {

// The volume passes' viewport: the full viewer extent, or W/s × H/s (fractional for sizes not
// divisible by s: low-res pixel P then covers full-res [sP, sP + s) exactly).
void VolumetricContext::Impl::set_viewport(VkCommandBuffer cmd) {
  if (!internal) {
    vk::set_viewport(cmd, float(viewer.extent.width), float(viewer.extent.height), viewer.extent);
    return;
  }
  const float s = float(settings.internal_scale);
  vk::set_viewport(cmd, float(viewer.extent.width) / s, float(viewer.extent.height) / s, lo_extent);
}

void VolumetricContext::Impl::begin_rendering(VkCommandBuffer cmd, bool clear) {
  auto ca = vk_struct<VkRenderingAttachmentInfo>(VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO);
  ca.imageView = internal ? post->accum_ms.view : accum.view;
  ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  ca.loadOp = clear ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD;
  ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  auto da = vk_struct<VkRenderingAttachmentInfo>(VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO);
  da.imageView = internal ? post->ds_ms.view : ds.view;
  da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
  da.loadOp = clear ? VK_ATTACHMENT_LOAD_OP_DONT_CARE : VK_ATTACHMENT_LOAD_OP_LOAD;
  da.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  VkRenderingAttachmentInfo sa = da;
  sa.loadOp = clear ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD;
  auto ri = vk_struct<VkRenderingInfo>(VK_STRUCTURE_TYPE_RENDERING_INFO);
  ri.renderArea = {{0, 0}, internal ? lo_extent : viewer.extent};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &ca;
  ri.pDepthAttachment = &da;
  ri.pStencilAttachment = &sa;
  vkCmdBeginRendering(cmd, &ri);
  set_viewport(cmd);
}

// The stencil resolve of one light (one cascade): adds c·L(eye → scene) where the stencil holds
// the signed 8-bit count c of volume faces behind the scene (back +1, front −1, wrapping), and
// leaves the stencil 0.  A closed volume gives c ∈ {0, 1} in exact arithmetic, but rounding at
// the scene surface does not: a front face within depth rounding of the scene can fail the depth
// test while its back face passes (c = −1), and two of a cube map's six volumes (one shared
// count) can both count a scene point as inside, or coincident faces at a silhouette flip
// together (|c| = 2 or more) — a resolve of ±1 only left those pixels at ∓2 L_s, a "black hole".
// So every count |c| ≤ kMaxResolvedCount is resolved, one EQUAL draw per value (±1 first, the
// common case), each adding exactly c·L (no cancellation) and zeroing its pixels.  Only the
// stencil REFERENCE changes between the draws: lavapipe compiles a new fragment-shader variant
// for each stencil compare/write mask (seconds for this shader), not for a new reference; the
// draws for counts that no pixel holds cost only their scissored stencil test.
constexpr int kMaxResolvedCount = 8;

void VolumetricContext::Impl::resolve_stencil_count(VkCommandBuffer cmd, int face, VolumePipeline pipe) {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipes[pipe]);
  for (int n = 1; n <= kMaxResolvedCount; ++n) {
    for (int c : {n, -n}) {
      const glm::ivec4 push(face, c, 0, 0);
      vkCmdPushConstants(cmd, pipes.volume_pl.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push),
                         &push);
      vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, uint32_t(c) & 0xffu);
      vkCmdDraw(cmd, 3, 1, 0, 0);
    }
  }
}

// Where the accumulation becomes final (end_accumulation, after every light and any
// resolve/upsample): negative values — fp32 cancellation of the ± sums, ≲ 1e-3 of the pixel's
// largest term — are clamped to 0 by one full-screen blend pass, dst = max(0, dst), so no
// negative radiance reaches accumulation_view() or apply_lighting.
void VolumetricContext::Impl::clamp_accumulation(VkCommandBuffer cmd) {
  auto mb = vk_struct<VkMemoryBarrier2>(VK_STRUCTURE_TYPE_MEMORY_BARRIER_2);
  mb.srcStageMask = mb.dstStageMask = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
  mb.srcAccessMask = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
  auto di = vk_struct<VkDependencyInfo>(VK_STRUCTURE_TYPE_DEPENDENCY_INFO);
  di.memoryBarrierCount = 1;
  di.pMemoryBarriers = &mb;
  vkCmdPipelineBarrier2(cmd, &di);
  begin_color_rendering(cmd, {accum.view}, viewer.extent, true);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipes[VolumePipeline::accumulation_clamp]);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
}

Result<void> VolumetricContext::end_accumulation(VkCommandBuffer cmd) {
  Impl& m = *impl_;
  if (!m.in_frame) return invalid("end_accumulation", "called without begin_accumulation");
  if (!cmd) return invalid("cmd", "is VK_NULL_HANDLE");
  if (m.internal) {
    PostPass::Frame f;
    f.pool = m.slots[m.slot].pool.get();
    f.frame_set = m.frame_set;
    f.full_set = m.full_set;
    f.accum = &m.accum;
    f.extent = m.viewer.extent;
    f.lo_extent = m.lo_extent;
    f.temporal = m.settings.temporal;
    if (Result<void> r = m.post->record(cmd, f); !r) return r;
  }
  m.clamp_accumulation(cmd);
  image_barrier(cmd, m.accum.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
  m.in_frame = false;
  m.ended = true;
  return {};
}

Result<void> VolumetricContext::apply_lighting(VkCommandBuffer cmd, const ColorTarget& target, const PostDesc& post) {
  Impl& m = *impl_;
  if (!m.ended) return invalid("apply_lighting", "needs end_accumulation first");
  if (!cmd) return invalid("cmd", "is VK_NULL_HANDLE");
  if (!target.image || !target.view) return invalid("target.view", "is VK_NULL_HANDLE");
  if (!(target.usage & VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT)) {
    return invalid("target.usage", usage_text(target.usage) + " lacks VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT (it is blended into)");
  }
  if (target.layout != VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL && target.layout != VK_IMAGE_LAYOUT_ATTACHMENT_OPTIMAL &&
      target.layout != VK_IMAGE_LAYOUT_GENERAL) {
    return invalid("target.layout", "must be COLOR_ATTACHMENT_OPTIMAL, ATTACHMENT_OPTIMAL or GENERAL");
  }
  if (!(post.exposure >= 0.0f) || !std::isfinite(post.exposure)) return invalid("post.exposure", "must be finite and >= 0");
  VkFormatProperties fp;
  vkGetPhysicalDeviceFormatProperties(m.info.physical_device, target.format, &fp);
  if (!(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT)) {
    return unsupported("target.format", "is not a blendable colour-attachment format");
  }
  Result<VkPipeline> pipe = m.pipes.apply(target.format);
  if (!pipe) return pipe.error();
  // exposure: the frame block's post.x (written here: the UBO is read when this executes).
  const float exposure = post.exposure;
  std::memcpy(static_cast<char*>(m.ubo.mapped) + m.slots[m.slot].ubo_offset + offsetof(gpu::VolumeFrameBlock, post),
              &exposure, sizeof(float));
  Result<VkDescriptorSet> set = m.alloc_set(m.pipes.apply_layout.get());
  if (!set) return set.error();
  VkDescriptorImageInfo ia{m.pipes.nearest.get(), m.accum.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  auto w = vk_struct<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET);
  w.dstSet = set.value();
  w.dstBinding = 0;
  w.descriptorCount = 1;
  w.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  w.pImageInfo = &ia;
  vkUpdateDescriptorSets(m.dev(), 1, &w, 0, nullptr);
  image_barrier(cmd, target.image, VK_IMAGE_ASPECT_COLOR_BIT, target.layout, target.layout,
                VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT | VK_ACCESS_2_MEMORY_READ_BIT,
                VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  auto ca = vk_struct<VkRenderingAttachmentInfo>(VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO);
  ca.imageView = target.view;
  ca.imageLayout = target.layout;
  ca.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
  ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  auto ri = vk_struct<VkRenderingInfo>(VK_STRUCTURE_TYPE_RENDERING_INFO);
  ri.renderArea = {{0, 0}, m.viewer.extent};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &ca;
  vkCmdBeginRendering(cmd, &ri);
  set_viewport(cmd, float(m.viewer.extent.width), float(m.viewer.extent.height), m.viewer.extent);
  VkDescriptorSet sets[2] = {m.full_set, set.value()};
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, *pipe);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.pipes.apply_pl.get(), 0, 2, sets, 0, nullptr);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
  m.ended = false;
  return {};
}

}  // namespace media::vk
