// SPDX-License-Identifier: Apache-2.0
// The original library's per-light in-scatter table (InscatterTable::original_per_light,
// media/vulkan/volumetric.h): render_volume records one compute dispatch (original_table.comp,
// 512 workgroups of 128) that builds the light's 128 × 512 RGBA16F table for this frame's eye,
// and returns the set 2 that the faces and the resolve (VolumePipeline::volume_mesh_original,
// stencil_resolve_original) then read it through.
//
// Resources: per frame slot and per light of that frame that takes this path, one 3-layer image
// (storage + sampled + transfer source, GENERAL throughout), one set of original_layout and one
// 16-byte block (range sphere radius, layers), created on first use — safe because the slot's
// previous frame has completed when it comes round again ("Frames in flight"), and within a
// frame each light has its own.
#ifndef POLYVOL_VULKAN_ORIGINAL_TABLE_PASS_H
#define POLYVOL_VULKAN_ORIGINAL_TABLE_PASS_H

#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>

#include <glm/glm.hpp>

#include "media/errors.h"
#include "media/vulkan/light.h"

namespace media::vk {

class VolumePipelines;

inline constexpr uint32_t original_table_samples = 128;  // N, the distance axis (columns)
inline constexpr uint32_t original_table_rows = 512;     // the angle axis
inline constexpr uint32_t original_table_layer_count = 3;     // Σ f, Σ f δ/r, Σ f h/r

// The checks of a light for this path and what it builds (media/vulkan/volumetric.h,
// InscatterTable): the layers (omni and spot falloff none 1, spot fixed 3), or unsupported
// "volume.inscatter_table: …" naming the falloff or attenuation it cannot carry.  Directional
// lights take their closed form and are not asked.
Result<int> original_table_layers(const Light& light);
// The range sphere's radius: the largest distance from `light_position` to a corner (NDC x, y ±1,
// z 0 and 1) of the faces' frusta (`face_proj`: world → light clip); unsupported when a corner is
// not finite (an infinite far plane).
Result<double> original_table_radius(const glm::dmat4* face_proj, int faces, const glm::dvec3& light_position);

class OriginalTablePass {
 public:
  // `pipes` must have created its original pipelines (VolumePipelines::create_original).
  static Result<std::unique_ptr<OriginalTablePass>> create(VkPhysicalDevice pd, VkDevice dev,
                                                           const VolumePipelines& pipes, uint32_t slots,
                                                           uint32_t max_lights_per_frame);
  ~OriginalTablePass();
  OriginalTablePass(const OriginalTablePass&) = delete;
  OriginalTablePass& operator=(const OriginalTablePass&) = delete;

  // Records the build of light `light` (its index in this frame's render_volume calls) of frame
  // `frame` in slot `slot` — the frame set and the light's set bound at sets 0 and 1, range
  // sphere radius `radius`, `layers` (1 or 3) built — and the barrier making it visible to the
  // fragment shaders; returns the set 2 to bind for the light's draws.
  Result<VkDescriptorSet> record(VkCommandBuffer cmd, uint32_t slot, uint64_t frame, uint32_t light,
                                 VkDescriptorSet frame_set, VkDescriptorSet light_set, float radius, int layers);
  // The table light `light` of frame `frame` (in `slot`) built (VK_NULL_HANDLE if it took none).
  VkImage image(uint32_t slot, uint64_t frame, uint32_t light) const;

  struct Impl;

 private:
  explicit OriginalTablePass(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace media::vk

#endif  // POLYVOL_VULKAN_ORIGINAL_TABLE_PASS_H
