// SPDX-License-Identifier: Apache-2.0
// The volume renderer's pipelines by named kind (volume_pipelines.h).
#include "volume_pipelines.h"

#include <tuple>
#include <utility>

#include "polyvol_volume_shaders.h"

namespace media::vk {

// The fixed-function state of each graphics pipeline kind (see PipelineKind).
Result<VkPipeline> make_volume_pipeline(VkDevice dev, VkFormat ds_format, std::span<const uint32_t> vs,
                                        std::span<const uint32_t> fs, VkPipelineLayout layout, PipelineKind kind,
                                        VkFormat color_format, VkSampleCountFlagBits raster_samples,
                                        uint32_t sample_mask, uint32_t color_count) {
  GraphicsPipelineDesc g;
  g.vert = vs;
  g.frag = fs;
  g.layout = layout;
  g.depth_clamp = kind == PipelineKind::volume_mesh;
  g.samples = raster_samples;
  g.sample_mask = sample_mask;
  g.color_count = color_count;
  g.color_format = color_format;
  VkPipelineDepthStencilStateCreateInfo& ds_state = g.depth_stencil;
  const VkStencilOpState keep{VK_STENCIL_OP_KEEP, VK_STENCIL_OP_KEEP, VK_STENCIL_OP_KEEP, VK_COMPARE_OP_ALWAYS,
                              0xff, 0xff, 0};
  ds_state.front = ds_state.back = keep;
  if (kind == PipelineKind::depth_copy) {
    ds_state.depthTestEnable = VK_TRUE;
    ds_state.depthWriteEnable = VK_TRUE;
    ds_state.depthCompareOp = VK_COMPARE_OP_ALWAYS;
  } else if (kind == PipelineKind::volume_mesh) {
    ds_state.depthTestEnable = VK_TRUE;
    ds_state.depthWriteEnable = VK_FALSE;
    ds_state.stencilTestEnable = VK_TRUE;
    ds_state.front.depthFailOp = VK_STENCIL_OP_DECREMENT_AND_WRAP;
    ds_state.back.depthFailOp = VK_STENCIL_OP_INCREMENT_AND_WRAP;
    g.extra_dynamic = {VK_DYNAMIC_STATE_DEPTH_COMPARE_OP, VK_DYNAMIC_STATE_FRONT_FACE};
  } else if (kind == PipelineKind::stencil_resolve) {
    // Signed resolve (resolve_stencil_count): each draw adds c·L(eye → scene) where the stencil
    // EQUALS the (dynamic) reference c mod 256 and zeroes it there; c is a push constant.
    ds_state.stencilTestEnable = VK_TRUE;
    const VkStencilOpState reset{VK_STENCIL_OP_KEEP, VK_STENCIL_OP_ZERO, VK_STENCIL_OP_KEEP, VK_COMPARE_OP_EQUAL,
                                 0xff, 0xff, 1};
    ds_state.front = ds_state.back = reset;
    g.extra_dynamic = {VK_DYNAMIC_STATE_STENCIL_REFERENCE};
  }
  VkPipelineColorBlendAttachmentState& att = g.blend;
  att.colorWriteMask = kind == PipelineKind::depth_copy
                           ? 0u
                           : (VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT |
                              VK_COLOR_COMPONENT_A_BIT);
  if (kind == PipelineKind::accumulation_clamp) {  // dst = max(src = 0, dst) (the blend factors are ignored)
    att.blendEnable = VK_TRUE;
    att.srcColorBlendFactor = att.dstColorBlendFactor = VK_BLEND_FACTOR_ONE;
    att.srcAlphaBlendFactor = att.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    att.colorBlendOp = att.alphaBlendOp = VK_BLEND_OP_MAX;
  } else if (kind == PipelineKind::volume_mesh || kind == PipelineKind::stencil_resolve) {
    att.blendEnable = VK_TRUE;
    att.srcColorBlendFactor = att.dstColorBlendFactor = VK_BLEND_FACTOR_ONE;
    att.srcAlphaBlendFactor = att.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    att.colorBlendOp = att.alphaBlendOp = VK_BLEND_OP_ADD;
  } else if (kind == PipelineKind::apply) {
    att.blendEnable = VK_TRUE;
    att.srcColorBlendFactor = VK_BLEND_FACTOR_ONE;
    att.dstColorBlendFactor = VK_BLEND_FACTOR_SRC1_COLOR;
    att.colorBlendOp = VK_BLEND_OP_ADD;
    att.srcAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;
    att.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    att.alphaBlendOp = VK_BLEND_OP_ADD;
  }
  if (kind == PipelineKind::depth_copy || kind == PipelineKind::volume_mesh || kind == PipelineKind::stencil_resolve) {
    g.depth_format = g.stencil_format = ds_format;
  }
  return create_graphics_pipeline(dev, g);
}

// A clamp-to-edge sampler with `filter` (one mip level).
static Result<OwnedSampler> clamped_sampler(VkDevice d, VkFilter filter) {
  auto si = vk_struct<VkSamplerCreateInfo>(VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO);
  si.magFilter = si.minFilter = filter;
  si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  VkSampler sampler = VK_NULL_HANDLE;
  POLYVOL_VK_CHECK(vkCreateSampler(d, &si, nullptr, &sampler));
  return OwnedSampler(d, sampler);
}

Result<VolumePipelines> VolumePipelines::create(VkDevice d, VkFormat ds_format, VkSampleCountFlagBits samples) {
  VolumePipelines p;
  p.dev = d;
  p.ds_format = ds_format;
  p.samples = samples;
  Result<OwnedSampler> nearest = clamped_sampler(d, VK_FILTER_NEAREST);
  if (!nearest) return nearest.error();
  p.nearest = std::move(nearest).value();

  const VkShaderStageFlags vf = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  const VkDescriptorType ubo_t = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, img_t = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                         ssbo_t = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  // Every binding of every set is written before the set is bound: Mesa 22.3's lavapipe reads
  // each combined-image-sampler of a bound set at bind time and crashes on an unwritten one
  // (docs/renderer.md, "lavapipe").
  const VkDescriptorType frame_types[] = {ubo_t, ubo_t, img_t, img_t, img_t};
  const VkDescriptorType light_types[] = {ubo_t, img_t, ssbo_t, ssbo_t, ssbo_t};
  const VkDescriptorType apply_types[] = {img_t};
  for (auto [types, stages, out] :
       {std::tuple{std::span<const VkDescriptorType>(frame_types), vf | VK_SHADER_STAGE_COMPUTE_BIT, &p.frame_layout},
        std::tuple{std::span<const VkDescriptorType>(light_types), vf | VK_SHADER_STAGE_COMPUTE_BIT, &p.light_layout},
        std::tuple{std::span<const VkDescriptorType>(apply_types), vf, &p.apply_layout}}) {
    Result<OwnedSetLayout> l = create_set_layout(d, types, stages);
    if (!l) return l.error();
    *out = std::move(l).value();
  }
  const VkDescriptorSetLayout vl[2] = {p.frame_layout.get(), p.light_layout.get()};
  Result<OwnedPipelineLayout> volume_pl = create_pipeline_layout(d, vl, vf, 16);
  if (!volume_pl) return volume_pl.error();
  p.volume_pl = std::move(volume_pl).value();
  const VkDescriptorSetLayout al[2] = {p.frame_layout.get(), p.apply_layout.get()};
  Result<OwnedPipelineLayout> apply_pl = create_pipeline_layout(d, al);
  if (!apply_pl) return apply_pl.error();
  p.apply_pl = std::move(apply_pl).value();

  struct Graphics {
    VolumePipeline name;
    std::span<const uint32_t> vs, fs;
    PipelineKind kind;
    VkSampleCountFlagBits samples;
  };
  const Graphics graphics[] = {
      {VolumePipeline::depth_copy, fullscreen_vert_spirv, depth_copy_frag_spirv, PipelineKind::depth_copy, samples},
      {VolumePipeline::volume_mesh, volume_mesh_vert_spirv, volume_face_frag_spirv, PipelineKind::volume_mesh, samples},
      {VolumePipeline::stencil_resolve, fullscreen_vert_spirv, volume_resolve_frag_spirv, PipelineKind::stencil_resolve,
       samples},
      {VolumePipeline::accumulation_clamp, fullscreen_vert_spirv, accumulation_clamp_frag_spirv,
       PipelineKind::accumulation_clamp, VK_SAMPLE_COUNT_1_BIT}};
  for (const Graphics& g : graphics) {
    Result<OwnedPipeline> pipe =
        owned(d, make_volume_pipeline(d, ds_format, g.vs, g.fs, p.volume_pl.get(), g.kind, accum_format, g.samples));
    if (!pipe) return pipe.error();
    p.pipes_[std::size_t(g.name)] = std::move(pipe).value();
  }
  for (auto [name, cs] : {std::pair{VolumePipeline::vertices, std::span<const uint32_t>(volume_vertices_comp_spirv)},
                          std::pair{VolumePipeline::vertices_cube,
                                    std::span<const uint32_t>(volume_vertices_cube_comp_spirv)}}) {
    Result<OwnedPipeline> pipe = owned(d, create_compute_pipeline(d, cs, p.volume_pl.get()));
    if (!pipe) return pipe.error();
    p.pipes_[std::size_t(name)] = std::move(pipe).value();
  }
  return p;
}

Result<void> VolumePipelines::create_original() {
  if (pipes_[std::size_t(VolumePipeline::original_table)]) return {};
  Result<OwnedSampler> lin = clamped_sampler(dev, VK_FILTER_LINEAR);
  if (!lin) return lin.error();
  linear = std::move(lin).value();
  const VkDescriptorType types[] = {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                                    VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER};
  Result<OwnedSetLayout> l =
      create_set_layout(dev, types, VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT);
  if (!l) return l.error();
  original_layout = std::move(l).value();
  const VkDescriptorSetLayout sets[3] = {frame_layout.get(), light_layout.get(), original_layout.get()};
  Result<OwnedPipelineLayout> pl =
      create_pipeline_layout(dev, sets, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 16);
  if (!pl) return pl.error();
  original_pl = std::move(pl).value();
  for (auto [name, fs, kind] : {std::tuple{VolumePipeline::volume_mesh_original, volume_face_original_frag_spirv,
                                           PipelineKind::volume_mesh},
                                std::tuple{VolumePipeline::stencil_resolve_original,
                                           volume_resolve_original_frag_spirv, PipelineKind::stencil_resolve}}) {
    const std::span<const uint32_t> vs = kind == PipelineKind::volume_mesh ? std::span<const uint32_t>(volume_mesh_vert_spirv)
                                                                           : std::span<const uint32_t>(fullscreen_vert_spirv);
    Result<OwnedPipeline> pipe =
        owned(dev, make_volume_pipeline(dev, ds_format, vs, fs, original_pl.get(), kind, accum_format, samples));
    if (!pipe) return pipe.error();
    pipes_[std::size_t(name)] = std::move(pipe).value();
  }
  Result<OwnedPipeline> cs = owned(dev, create_compute_pipeline(dev, original_table_comp_spirv, original_pl.get()));
  if (!cs) return cs.error();
  pipes_[std::size_t(VolumePipeline::original_table)] = std::move(cs).value();
  return {};
}

Result<VkPipeline> VolumePipelines::apply(VkFormat target_format) {
  auto it = apply_.find(target_format);
  if (it == apply_.end()) {
    Result<OwnedPipeline> p = owned(dev, make_volume_pipeline(dev, ds_format, fullscreen_vert_spirv,
                                                              apply_lighting_frag_spirv, apply_pl.get(),
                                                              PipelineKind::apply, target_format));
    if (!p) return p.error();
    it = apply_.emplace(target_format, std::move(p).value()).first;
  }
  return it->second.get();
}

}  // namespace media::vk
