// SPDX-License-Identifier: Apache-2.0
// VolumetricContext attachments and post pass: rendering scopes, the stencil resolve, the
// accumulation clamp, end_accumulation (MSAA resolve, upsample, temporal) and apply_lighting
// (see volumetric_impl.h).
#include "volumetric_impl.h"

#include <cstring>

#include "polyvol_volume_shaders.h"

namespace media::vk {

void VolumetricContext::Impl::set_viewport(VkCommandBuffer cmd, float w, float h, VkExtent2D scissor) {
  VkViewport v{0.0f, 0.0f, w, h, 0.0f, 1.0f};
  VkRect2D sc{{0, 0}, scissor};
  vkCmdSetViewport(cmd, 0, 1, &v);
  vkCmdSetScissor(cmd, 0, 1, &sc);
}

// The volume passes' viewport: the full viewer extent, or W/s × H/s (fractional for sizes not
// divisible by s: low-res pixel P then covers full-res [sP, sP + s) exactly).
void VolumetricContext::Impl::set_viewport(VkCommandBuffer cmd) {
  if (!internal) {
    set_viewport(cmd, float(viewer.extent.width), float(viewer.extent.height), viewer.extent);
    return;
  }
  const float s = float(settings.internal_scale);
  set_viewport(cmd, float(viewer.extent.width) / s, float(viewer.extent.height) / s, lo_extent);
}

void VolumetricContext::Impl::begin_color(VkCommandBuffer cmd, std::initializer_list<VkImageView> views,
                                          VkExtent2D extent, bool load) {
  VkRenderingAttachmentInfo ca[2]{};
  uint32_t n = 0;
  for (VkImageView v : views) {
    ca[n] = vk_struct<VkRenderingAttachmentInfo>(VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO);
    ca[n].imageView = v;
    ca[n].imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    ca[n].loadOp = load ? VK_ATTACHMENT_LOAD_OP_LOAD : VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    ca[n].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    ++n;
  }
  auto ri = vk_struct<VkRenderingInfo>(VK_STRUCTURE_TYPE_RENDERING_INFO);
  ri.renderArea = {{0, 0}, extent};
  ri.layerCount = 1;
  ri.colorAttachmentCount = n;
  ri.pColorAttachments = ca;
  vkCmdBeginRendering(cmd, &ri);
  set_viewport(cmd, float(extent.width), float(extent.height), extent);
}

void VolumetricContext::Impl::begin_rendering(VkCommandBuffer cmd, bool clear) {
  auto ca = vk_struct<VkRenderingAttachmentInfo>(VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO);
  ca.imageView = internal ? accum_ms.view : accum.view;
  ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  ca.loadOp = clear ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD;
  ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  auto da = vk_struct<VkRenderingAttachmentInfo>(VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO);
  da.imageView = internal ? ds_ms.view : ds.view;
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

void VolumetricContext::Impl::resolve_stencil_count(VkCommandBuffer cmd, int face) {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, resolve_pipe);
  for (int n = 1; n <= kMaxResolvedCount; ++n) {
    for (int c : {n, -n}) {
      const glm::ivec4 push(face, c, 0, 0);
      vkCmdPushConstants(cmd, volume_pl, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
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
  begin_color(cmd, {accum.view}, viewer.extent, true);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, clamp_pipe);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
}

Result<VkDescriptorSet> VolumetricContext::Impl::post_set(VkImageView b0, VkImageView b1, VkImageView b2,
                                                          VkImageView b3) {
  Result<VkDescriptorSet> set = alloc_set(post_layout);
  if (!set) return set.error();
  VkDescriptorImageInfo ii[4] = {{nearest, b0, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
                                 {nearest, b1, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
                                 {nearest, b2, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
                                 {nearest, b3, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}};
  VkWriteDescriptorSet w[4]{};
  for (uint32_t i = 0; i < 4; ++i) {
    w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    w[i].dstSet = set.value();
    w[i].dstBinding = i;
    w[i].descriptorCount = 1;
    w[i].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    w[i].pImageInfo = &ii[i];
  }
  vkUpdateDescriptorSets(dev(), 4, w, 0, nullptr);
  return set.value();
}

Result<bool> VolumetricContext::end_accumulation(VkCommandBuffer cmd) {
  Impl& m = *impl_;
  if (!m.in_frame) return invalid("end_accumulation", "called without begin_accumulation");
  if (!cmd) return invalid("cmd", "is VK_NULL_HANDLE");
  if (m.internal) {
    const VkPipelineStageFlags2 att = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
    const VkPipelineStageFlags2 frag = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
    const VkAccessFlags2 aw = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, sr = VK_ACCESS_2_SHADER_SAMPLED_READ_BIT;
    const VkImageLayout CA = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, RO = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    const bool ms = m.samples != VK_SAMPLE_COUNT_1_BIT;
    image_barrier(cmd, m.accum_ms.image, VK_IMAGE_ASPECT_COLOR_BIT, CA, RO, att, aw, frag | VK_PIPELINE_STAGE_2_COPY_BIT,
                  sr | (ms ? 0 : VK_ACCESS_2_TRANSFER_READ_BIT));
    const OwnedImage& lo = ms ? m.lo_res : m.accum_ms;
    if (ms) {  // custom resolve: the average of the samples
      Result<VkDescriptorSet> rset = m.post_set(m.depth_lo.view, m.depth_lo.view, m.depth_lo.view, m.accum_ms.view);
      if (!rset) return rset.error();
      image_barrier(cmd, m.lo_res.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, CA,
                    VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT, att,
                    aw);
      m.begin_color(cmd, {m.lo_res.view}, m.lo_extent);
      VkDescriptorSet sets[2] = {m.frame_set, rset.value()};
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.resolve_ms_pipe);
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.post_pl, 0, 2, sets, 0, nullptr);
      vkCmdDraw(cmd, 3, 1, 0, 0);
      vkCmdEndRendering(cmd);
      image_barrier(cmd, m.lo_res.image, VK_IMAGE_ASPECT_COLOR_BIT, CA, RO, att, aw, frag | VK_PIPELINE_STAGE_2_COPY_BIT,
                    sr | VK_ACCESS_2_TRANSFER_READ_BIT);
    }
    // Upsampling (+ temporal filter) into the full-res accumulation (and the next history).
    const bool temporal = m.settings.temporal;
    const uint32_t prev = m.history_cur ^ 1u;
    if (temporal) {
      for (uint32_t h : {prev, m.history_cur}) {
        const bool read = h == prev;
        if (read && m.history_ready[h]) continue;  // left readable by the previous frame
        image_barrier(cmd, m.history[h].image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, read ? RO : CA,
                      VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT,
                      read ? frag : att, read ? sr : aw);
        m.history_ready[h] = false;
      }
    }
    Result<VkDescriptorSet> uset =
        m.post_set(lo.view, m.depth_lo.view, temporal ? m.history[prev].view : m.depth_lo.view, m.depth_lo.view);
    if (!uset) return uset.error();
    image_barrier(cmd, m.accum.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, CA,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT, att, aw);
    if (temporal) m.begin_color(cmd, {m.accum.view, m.history[m.history_cur].view}, m.viewer.extent);
    else m.begin_color(cmd, {m.accum.view}, m.viewer.extent);
    VkDescriptorSet sets[2] = {m.full_set, uset.value()};
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.upsample_pipe);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.post_pl, 0, 2, sets, 0, nullptr);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    vkCmdEndRendering(cmd);
    if (temporal) {
      image_barrier(cmd, m.history[m.history_cur].image, VK_IMAGE_ASPECT_COLOR_BIT, CA, RO, att, aw, frag, sr);
      m.history_ready[m.history_cur] = true;
      m.history_cur = prev;
      m.have_history = true;
    }
  }
  m.clamp_accumulation(cmd);
  image_barrier(cmd, m.accum.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
  m.in_frame = false;
  m.ended = true;
  return true;
}

Result<bool> VolumetricContext::apply_lighting(VkCommandBuffer cmd, const ColorTarget& target, const PostDesc& post) {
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
  auto it = m.apply_pipes.find(target.format);
  if (it == m.apply_pipes.end()) {
    Result<VkPipeline> p = m.make_pipeline(fullscreen_vert_spirv, apply_lighting_frag_spirv, m.apply_pl, PipelineKind::apply, target.format);
    if (!p) return p.error();
    it = m.apply_pipes.emplace(target.format, p.value()).first;
  }
  // exposure: the frame block's post.x (written here: the UBO is read when this executes).
  const float exposure = post.exposure;
  std::memcpy(static_cast<char*>(m.ubo.mapped) + m.slots[m.slot].ubo_offset + offsetof(gpu::VolumeFrameBlock, post),
              &exposure, sizeof(float));
  Result<VkDescriptorSet> set = m.alloc_set(m.apply_layout);
  if (!set) return set.error();
  VkDescriptorImageInfo ia{m.nearest, m.accum.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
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
  m.set_viewport(cmd, float(m.viewer.extent.width), float(m.viewer.extent.height), m.viewer.extent);
  VkDescriptorSet sets[2] = {m.full_set, set.value()};
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, it->second);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.apply_pl, 0, 2, sets, 0, nullptr);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
  m.ended = false;
  return true;
}

}  // namespace media::vk
