// SPDX-License-Identifier: Apache-2.0
// The quality knobs' internal path (RenderSettings: internal_scale, msaa_samples, temporal):
// the internal targets the volume passes render into (accum_ms / ds_ms at ceil(W/s) × ceil(H/s),
// `samples` each, and the downsampled scene depth), and end_accumulation's post pass — MSAA
// resolve, upsample, temporal filter — into the context's full-resolution accumulation.
//
// Resources: those targets (at the context's max_extent / s), the two temporal histories at
// max_extent, the post set layout (0 the internal accumulation at 1 sample, 1 its depth, 2 the
// history, 3 the MSAA target) and pipeline layout, and the pipelines: depth downsample, one
// per-sample depth copy per sample (static sample masks), MSAA resolve, upsample or temporal.
// State: the jitter sequence and which history holds what.
#ifndef POLYVOL_VULKAN_POST_PASS_H
#define POLYVOL_VULKAN_POST_PASS_H

#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "media/vulkan/volumetric.h"
#include "volume_pipelines.h"
#include "vk_util.h"

namespace media::vk {

class PostPass {
 public:
  static Result<std::unique_ptr<PostPass>> create(VkPhysicalDevice pd, const VolumePipelines& pipes,
                                                  VkExtent2D max_extent, const RenderSettings& settings,
                                                  VkSampleCountFlagBits samples);

  // This frame's sub-pixel cell of the s × s block: the jitter sequence (temporal) or the cell at
  // the block centre (s/2, rounded down-right).
  glm::ivec2 next_cell(bool temporal, int s);
  // Whether a previous frame left a history to reproject.
  bool have_history() const { return have_history_; }

  // The downsampled scene depth into depth_lo (the frame set's binding 4 is the full-res depth),
  // left readable by the depth copy and the passes.
  void record_depth_downsample(VkCommandBuffer cmd, VkPipelineLayout volume_pl, VkDescriptorSet frame_set,
                               VkExtent2D lo_extent) const;
  // With MSAA, the depth copy into ds_ms: one draw per sample (each sample's depth is the
  // full-res depth under it); false without MSAA (the caller draws its one-sample copy).
  bool record_depth_copies(VkCommandBuffer cmd, VkPipelineLayout volume_pl) const;

  // What end_accumulation's post pass reads and writes besides the pass's own targets.
  struct Frame {
    VkDescriptorPool pool = VK_NULL_HANDLE;  // the frame slot's (post sets)
    VkDescriptorSet frame_set = VK_NULL_HANDLE, full_set = VK_NULL_HANDLE;
    const OwnedImage* accum = nullptr;       // the full-res accumulation
    VkExtent2D extent{0, 0}, lo_extent{0, 0};
    bool temporal = false;
  };
  // Resolve (MSAA), then upsample (+ temporal filter) into f.accum, left as a colour attachment.
  Result<void> record(VkCommandBuffer cmd, const Frame& f);

  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  OwnedImage depth_lo, accum_ms, ds_ms, lo_res, history[2];

 private:
  Result<VkDescriptorSet> post_set(VkDescriptorPool pool, VkImageView b0, VkImageView b1, VkImageView b2,
                                   VkImageView b3) const;

  VkDevice dev_ = VK_NULL_HANDLE;
  VkSampler nearest_ = VK_NULL_HANDLE;
  OwnedSetLayout layout_;
  OwnedPipelineLayout pl_;
  OwnedPipeline down_, resolve_ms_, upsample_;
  std::vector<OwnedPipeline> copy_ms_;  // one per sample
  std::vector<glm::ivec2> cells_;       // jitter sequence (temporal)
  uint32_t jitter_index_ = 0, history_cur_ = 0;
  bool have_history_ = false, history_ready_[2] = {false, false};
};

}  // namespace media::vk

#endif  // POLYVOL_VULKAN_POST_PASS_H
