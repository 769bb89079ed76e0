// SPDX-License-Identifier: Apache-2.0
// The volume renderer's pipelines by named kind: the fixed-function state of each kind of
// graphics pipeline (make_volume_pipeline), and the sampler, set layouts, pipeline layouts and
// pipelines every frame binds (VolumePipelines, created with the context and owned by it).
#ifndef POLYVOL_VULKAN_VOLUME_PIPELINES_H
#define POLYVOL_VULKAN_VOLUME_PIPELINES_H

#include <array>
#include <cstddef>
#include <map>
#include <span>

#include "vk_util.h"

namespace media::vk {

// The accumulation targets' format (linear in-scatter, RGBA32F).
inline constexpr VkFormat accum_format = VK_FORMAT_R32G32B32A32_SFLOAT;

// The graphics pipelines' fixed-function state.
enum class PipelineKind {
  depth_copy,          // writes depth (compare ALWAYS), no colour
  volume_mesh,         // light-volume faces: depth clamp, depth test, signed stencil count, additive
  stencil_resolve,     // stencil EQUAL the dynamic reference, zeroed where it passes; additive
  apply,               // dual-source blend onto the caller's target
  depth_downsample,    // colour-only full-screen passes without blending
  msaa_resolve,
  upsample,            // upsample / temporal filter
  accumulation_clamp,  // blend MAX with zero
};

// A pipeline of `kind` from a vertex and a fragment shader; `ds_format` is the depth-stencil
// attachment's format of the kinds that have one (depth_copy, volume_mesh, stencil_resolve).
Result<VkPipeline> make_volume_pipeline(VkDevice dev, VkFormat ds_format, std::span<const uint32_t> vs,
                                        std::span<const uint32_t> fs, VkPipelineLayout layout, PipelineKind kind,
                                        VkFormat color_format, VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT,
                                        uint32_t sample_mask = ~0u, uint32_t color_count = 1);

// The pipelines of every frame, by name.
enum class VolumePipeline {
  depth_copy,          // the scene depth into the context's depth-stencil (one sample)
  volume_mesh,         // the light-volume faces into the stencil count
  stencil_resolve,     // the signed stencil resolve
  accumulation_clamp,  // dst = max(0, dst)
  vertices,            // compute: the mesh vertices of a 2D shadow map
  vertices_cube,       // compute: of a layered map (cube faces, cascades)
  // InscatterTable::original_per_light (create_original, on first use; null before):
  volume_mesh_original,      // the faces reading the per-light table (volume_face_original.frag)
  stencil_resolve_original,  // its resolve (volume_resolve_original.frag)
  original_table,            // compute: the table's build (original_table.comp)
};
inline constexpr std::size_t volume_pipeline_count = 9;

class VolumePipelines {
 public:
  // The layouts and pipelines for volume passes rendering with `samples` samples into the
  // accumulation format and `ds_format`.
  static Result<VolumePipelines> create(VkDevice dev, VkFormat ds_format, VkSampleCountFlagBits samples);

  VkPipeline operator[](VolumePipeline p) const { return pipes_[std::size_t(p)].get(); }
  // apply_lighting's pipeline for a target format (created on first use of the format).
  Result<VkPipeline> apply(VkFormat target_format);
  // The original_per_light pipelines and original_layout / original_pl (no-op once created):
  // created on first use, so contexts that never take that path compile nothing more.
  Result<void> create_original();

  VkDevice dev = VK_NULL_HANDLE;
  VkFormat ds_format = VK_FORMAT_UNDEFINED;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  OwnedSampler nearest;
  // Frame set: block, medium, scene depth (at the pass's resolution), the caller's full-res
  // depth.  Light set: block, shadow map, the mesh's vertices (written by the compute pass), the
  // mesh's index buffer read as a storage buffer (volume_mesh.vert fetches its triangle's three
  // vertices for the exact ray–plane intersection of volume_face.frag), the light's attenuation
  // table (DeviceLightTable, or the context's zero header).  Apply set: the accumulation.
  OwnedSetLayout frame_layout, light_layout, apply_layout;
  OwnedPipelineLayout volume_pl, apply_pl;  // {frame, light} + 16 push bytes; {frame, apply}
  // The original_per_light set 2 (the table as a storage image, as a linear sampler, its block;
  // original_table_common.glsl) and {frame, light, original} + volume_pl's push range, so sets 0
  // and 1 stay bound across volume_pl's pipelines.  The frame set is visible to compute for it.
  OwnedSetLayout original_layout;
  OwnedPipelineLayout original_pl;
  OwnedSampler linear;  // the table's (clamp to edge)

 private:
  std::array<OwnedPipeline, volume_pipeline_count> pipes_;
  std::map<VkFormat, OwnedPipeline> apply_;
};

}  // namespace media::vk

#endif  // POLYVOL_VULKAN_VOLUME_PIPELINES_H
