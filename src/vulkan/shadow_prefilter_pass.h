// SPDX-License-Identifier: Apache-2.0
// The shadow-map pre-filter pass of render_volume (VolumeDesc::prefilter; the rule is
// kernels/shadow_prefilter.h): two compute dispatches, along x from the caller's map into a
// temporary, then along y into a context-owned R32_SFLOAT image that the vertices pass samples
// at binding 1 of the light set instead of the caller's map (it reads .r either way).
//
// Resources: per frame slot and per pre-filtered light of that frame, one pair of images
// (temporary + filtered, `layers` layers each, the map's extent), created on first use and
// recreated when the extent or layer count changes — safe because the slot's previous frame has
// completed when it comes round again (volumetric.h, "Frames in flight"), and within a frame each
// light has its own pair.  Both stay in GENERAL (storage writes, then sampled reads).
#ifndef POLYVOL_VULKAN_SHADOW_PREFILTER_PASS_H
#define POLYVOL_VULKAN_SHADOW_PREFILTER_PASS_H

#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "media/errors.h"
#include "media/shadow_prefilter.h"

namespace media::vk {

class ShadowPrefilterPass {
 public:
  static Result<std::unique_ptr<ShadowPrefilterPass>> create(VkPhysicalDevice pd, VkDevice dev, uint32_t slots,
                                                             uint32_t max_lights_per_frame);
  ~ShadowPrefilterPass();
  ShadowPrefilterPass(const ShadowPrefilterPass&) = delete;
  ShadowPrefilterPass& operator=(const ShadowPrefilterPass&) = delete;

  // Records the filter of layers [0, layers) of `src` (a 2D view when !src_array, else a 2D-array
  // view; the caller has made its writes visible to compute-shader sampled reads) and a barrier
  // making the result visible to compute-shader sampled reads.  Returns the filtered image's view
  // (2D when !src_array, else 2D-array), in VK_IMAGE_LAYOUT_GENERAL.  `frame` identifies the
  // frame (a new value resets the slot's per-frame resources).
  Result<VkImageView> record(VkCommandBuffer cmd, uint32_t slot, uint64_t frame, VkSampler sampler, VkImageView src,
                             VkImageLayout src_layout, bool src_array, VkExtent2D extent, uint32_t layers,
                             const ShadowPrefilter& filter, bool reversed_z);

  struct Impl;

 private:
  explicit ShadowPrefilterPass(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace media::vk

#endif  // POLYVOL_VULKAN_SHADOW_PREFILTER_PASS_H
