// SPDX-License-Identifier: Apache-2.0
// The quality knobs' internal targets and post pass (post_pass.h).
#include "post_pass.h"

#include <algorithm>

#include "polyvol_volume_shaders.h"

namespace media::vk {

namespace {

constexpr VkFormat depth_lo_format = VK_FORMAT_R32_SFLOAT;

double radical_inverse(uint32_t i, uint32_t base) {
  double f = 1.0, r = 0.0;
  for (; i > 0; i /= base) {
    f /= base;
    r += f * double(i % base);
  }
  return r;
}

// The s × s sub-pixel cells in the order a Halton(2, 3) sequence first visits them.
std::vector<glm::ivec2> jitter_cells(int s) {
  std::vector<glm::ivec2> cells;
  std::vector<bool> seen(std::size_t(s * s), false);
  for (uint32_t i = 1; int(cells.size()) < s * s && i < 100000; ++i) {
    const int x = std::min(s - 1, int(radical_inverse(i, 2) * s)), y = std::min(s - 1, int(radical_inverse(i, 3) * s));
    if (!seen[std::size_t(y * s + x)]) {
      seen[std::size_t(y * s + x)] = true;
      cells.emplace_back(x, y);
    }
  }
  return cells;
}

}  // namespace

// The internal targets (at max_extent / s), the histories, the post layouts and pipelines.
Result<std::unique_ptr<PostPass>> PostPass::create(VkPhysicalDevice pd, const VolumePipelines& pipes,
                                                   VkExtent2D max_extent, const RenderSettings& settings,
                                                   VkSampleCountFlagBits samples) {
  auto p = std::unique_ptr<PostPass>(new PostPass());
  VkDevice d = pipes.dev;
  p->dev_ = d;
  p->nearest_ = pipes.nearest.get();
  p->samples = samples;
  const uint32_t s = uint32_t(settings.internal_scale);
  const VkExtent2D lo{(max_extent.width + s - 1) / s, (max_extent.height + s - 1) / s};
  const VkImageUsageFlags ca = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
  auto img = [&](OwnedImage& out, VkFormat f, VkExtent2D e, VkImageUsageFlags u, VkImageAspectFlags a,
                 VkSampleCountFlagBits n) -> Result<void> {
    Result<OwnedImage> r = make_image(pd, d, f, e, 1, u, a, n);
    if (!r) return r.error();
    out = std::move(r).value();
    return {};
  };
  const bool ms = samples != VK_SAMPLE_COUNT_1_BIT;
  const VkImageAspectFlags color = VK_IMAGE_ASPECT_COLOR_BIT, depth_stencil = VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT;
  if (auto r = img(p->depth_lo, depth_lo_format, lo, ca, color, VK_SAMPLE_COUNT_1_BIT); !r) return r.error();
  const VkImageUsageFlags src = ms ? 0u : VkImageUsageFlags(VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  if (auto r = img(p->accum_ms, accum_format, lo, ca | src, color, samples); !r) return r.error();
  if (auto r = img(p->ds_ms, pipes.ds_format, lo, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, depth_stencil, samples);
      !r) {
    return r.error();
  }
  if (ms) {
    if (auto r = img(p->lo_res, accum_format, lo, ca | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, color, VK_SAMPLE_COUNT_1_BIT); !r) {
      return r.error();
    }
  }
  if (settings.temporal) {
    for (OwnedImage& h : p->history) {
      if (auto r = img(h, accum_format, max_extent, ca, color, VK_SAMPLE_COUNT_1_BIT); !r) return r.error();
    }
    p->cells_ = jitter_cells(int(s));
  }
  const VkDescriptorType img_t = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  const VkDescriptorType types[4] = {img_t, img_t, img_t, img_t};
  Result<OwnedSetLayout> layout = create_set_layout(d, types, VK_SHADER_STAGE_FRAGMENT_BIT);
  if (!layout) return layout.error();
  p->layout_ = std::move(layout).value();
  const VkDescriptorSetLayout sl[2] = {pipes.frame_layout.get(), p->layout_.get()};
  Result<OwnedPipelineLayout> pl = create_pipeline_layout(d, sl);
  if (!pl) return pl.error();
  p->pl_ = std::move(pl).value();
  auto pipe = [&](OwnedPipeline& out, std::span<const uint32_t> fs, VkPipelineLayout l, PipelineKind kind, VkFormat f,
                  VkSampleCountFlagBits n, uint32_t mask, uint32_t count) -> Result<void> {
    Result<OwnedPipeline> r =
        owned(d, make_volume_pipeline(d, pipes.ds_format, fullscreen_vert_spirv, fs, l, kind, f, n, mask, count));
    if (!r) return r.error();
    out = std::move(r).value();
    return {};
  };
  const VkPipelineLayout volume_pl = pipes.volume_pl.get(), post_pl = p->pl_.get();
  if (auto r = pipe(p->down_, depth_downsample_frag_spirv, volume_pl, PipelineKind::depth_downsample, depth_lo_format,
                    VK_SAMPLE_COUNT_1_BIT, ~0u, 1);
      !r) {
    return r.error();
  }
  if (ms) {
    p->copy_ms_.resize(std::size_t(samples));
    for (uint32_t k = 0; k < uint32_t(samples); ++k) {
      if (auto r = pipe(p->copy_ms_[k], depth_copy_ms_frag_spirv, volume_pl, PipelineKind::depth_copy, accum_format,
                        samples, 1u << k, 1);
          !r) {
        return r.error();
      }
    }
    if (auto r = pipe(p->resolve_ms_, msaa_resolve_frag_spirv, post_pl, PipelineKind::msaa_resolve, accum_format,
                      VK_SAMPLE_COUNT_1_BIT, ~0u, 1);
        !r) {
      return r.error();
    }
  }
  const std::span<const uint32_t> up = settings.temporal ? std::span<const uint32_t>(temporal_frag_spirv)
                                                         : std::span<const uint32_t>(upsample_frag_spirv);
  if (auto r = pipe(p->upsample_, up, post_pl, PipelineKind::upsample, accum_format, VK_SAMPLE_COUNT_1_BIT, ~0u,
                    settings.temporal ? 2u : 1u);
      !r) {
    return r.error();
  }
  return p;
}

glm::ivec2 PostPass::next_cell(bool temporal, int s) {
  if (!temporal) return glm::ivec2(s / 2);
  return cells_[jitter_index_++ % cells_.size()];
}

void PostPass::record_depth_downsample(VkCommandBuffer cmd, VkPipelineLayout volume_pl, VkDescriptorSet frame_set,
                                       VkExtent2D lo_extent) const {
  image_barrier(cmd, depth_lo.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT,
                VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  begin_color_rendering(cmd, {depth_lo.view}, lo_extent);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, down_.get());
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, volume_pl, 0, 1, &frame_set, 0, nullptr);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
  image_barrier(cmd, depth_lo.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
}

bool PostPass::record_depth_copies(VkCommandBuffer cmd, VkPipelineLayout volume_pl) const {
  if (copy_ms_.empty()) return false;
  for (uint32_t k = 0; k < copy_ms_.size(); ++k) {
    const glm::ivec4 push(int(k), 0, 0, 0);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, copy_ms_[k].get());
    vkCmdPushConstants(cmd, volume_pl, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
    vkCmdDraw(cmd, 3, 1, 0, 0);
  }
  return true;
}

Result<VkDescriptorSet> PostPass::post_set(VkDescriptorPool pool, VkImageView b0, VkImageView b1, VkImageView b2,
                                           VkImageView b3) const {
  Result<VkDescriptorSet> set = allocate_set(dev_, pool, layout_.get());
  if (!set) return set.error();
  DescriptorWrite w[4];
  const VkImageView views[4] = {b0, b1, b2, b3};
  for (uint32_t i = 0; i < 4; ++i) {
    w[i] = {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, {}, {nearest_, views[i], VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}};
  }
  write_set(dev_, set.value(), w);  // one update for the four bindings
  return set.value();
}

Result<void> PostPass::record(VkCommandBuffer cmd, const Frame& f) {
  const VkPipelineStageFlags2 att = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
  const VkPipelineStageFlags2 frag = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
  const VkAccessFlags2 aw = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, sr = VK_ACCESS_2_SHADER_SAMPLED_READ_BIT;
  const VkImageLayout CA = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, RO = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  const bool ms = samples != VK_SAMPLE_COUNT_1_BIT;
  image_barrier(cmd, accum_ms.image, VK_IMAGE_ASPECT_COLOR_BIT, CA, RO, att, aw, frag | VK_PIPELINE_STAGE_2_COPY_BIT,
                sr | (ms ? 0 : VK_ACCESS_2_TRANSFER_READ_BIT));
  const OwnedImage& lo = ms ? lo_res : accum_ms;
  if (ms) {  // custom resolve: the average of the samples
    Result<VkDescriptorSet> rset = post_set(f.pool, depth_lo.view, depth_lo.view, depth_lo.view, accum_ms.view);
    if (!rset) return rset.error();
    image_barrier(cmd, lo_res.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, CA,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT, att,
                  aw);
    begin_color_rendering(cmd, {lo_res.view}, f.lo_extent);
    VkDescriptorSet sets[2] = {f.frame_set, rset.value()};
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, resolve_ms_.get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pl_.get(), 0, 2, sets, 0, nullptr);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    vkCmdEndRendering(cmd);
    image_barrier(cmd, lo_res.image, VK_IMAGE_ASPECT_COLOR_BIT, CA, RO, att, aw, frag | VK_PIPELINE_STAGE_2_COPY_BIT,
                  sr | VK_ACCESS_2_TRANSFER_READ_BIT);
  }
  // Upsampling (+ temporal filter) into the full-res accumulation (and the next history).
  const bool temporal = f.temporal;
  const uint32_t prev = history_cur_ ^ 1u;
  if (temporal) {
    for (uint32_t h : {prev, history_cur_}) {
      const bool read = h == prev;
      if (read && history_ready_[h]) continue;  // left readable by the previous frame
      image_barrier(cmd, history[h].image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, read ? RO : CA,
                    VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT,
                    read ? frag : att, read ? sr : aw);
      history_ready_[h] = false;
    }
  }
  Result<VkDescriptorSet> uset =
      post_set(f.pool, lo.view, depth_lo.view, temporal ? history[prev].view : depth_lo.view, depth_lo.view);
  if (!uset) return uset.error();
  image_barrier(cmd, f.accum->image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, CA,
                VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT, att, aw);
  if (temporal) begin_color_rendering(cmd, {f.accum->view, history[history_cur_].view}, f.extent);
  else begin_color_rendering(cmd, {f.accum->view}, f.extent);
  VkDescriptorSet sets[2] = {f.full_set, uset.value()};
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, upsample_.get());
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pl_.get(), 0, 2, sets, 0, nullptr);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
  if (temporal) {
    image_barrier(cmd, history[history_cur_].image, VK_IMAGE_ASPECT_COLOR_BIT, CA, RO, att, aw, frag, sr);
    history_ready_[history_cur_] = true;
    history_cur_ = prev;
    have_history_ = true;
  }
  return {};
}

}  // namespace media::vk
