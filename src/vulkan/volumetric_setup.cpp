// SPDX-License-Identifier: Apache-2.0
// VolumetricContext creation: the pipelines by kind, the targets, the quality knobs' passes and the
// adaptive mesh's passes (see volumetric_impl.h).
#include "volumetric_impl.h"

#include <algorithm>
#include <cstring>

#include "polyvol_volume_shaders.h"

namespace media::vk {

namespace {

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

VolumetricContext::Impl::~Impl() {
  VkDevice d = dev();
  if (!d) return;
  for (VkPipeline p : {levels_pipe, refine_pipe, refine_cube_pipe, indices_pipe}) if (p) vkDestroyPipeline(d, p, nullptr);
  if (adaptive_pl) vkDestroyPipelineLayout(d, adaptive_pl, nullptr);
  if (adaptive_layout) vkDestroyDescriptorSetLayout(d, adaptive_layout, nullptr);
  for (auto& s : slots) {
    if (s.adaptive_pool) vkDestroyDescriptorPool(d, s.adaptive_pool, nullptr);
  }
  for (auto& s : slots) {
    if (s.pool) vkDestroyDescriptorPool(d, s.pool, nullptr);
  }
  for (auto& [f, p] : apply_pipes) vkDestroyPipeline(d, p, nullptr);
  for (VkPipeline p : {copy_pipe, mesh_pipe, resolve_pipe, clamp_pipe, vertices_pipe, vertices_cube_pipe, down_pipe, resolve_ms_pipe,
                       upsample_pipe}) if (p) vkDestroyPipeline(d, p, nullptr);
  for (VkPipeline p : copy_ms_pipes) if (p) vkDestroyPipeline(d, p, nullptr);
  if (post_pl) vkDestroyPipelineLayout(d, post_pl, nullptr);
  if (post_layout) vkDestroyDescriptorSetLayout(d, post_layout, nullptr);
  if (volume_pl) vkDestroyPipelineLayout(d, volume_pl, nullptr);
  if (apply_pl) vkDestroyPipelineLayout(d, apply_pl, nullptr);
  for (VkDescriptorSetLayout l : {frame_layout, light_layout, apply_layout}) if (l) vkDestroyDescriptorSetLayout(d, l, nullptr);
  if (nearest) vkDestroySampler(d, nearest, nullptr);
  if (upload_pool) vkDestroyCommandPool(d, upload_pool, nullptr);
}

// The fixed-function state of each graphics pipeline kind (see PipelineKind).
Result<VkPipeline> VolumetricContext::Impl::make_pipeline(std::span<const uint32_t> vs, std::span<const uint32_t> fs,
                                                          VkPipelineLayout layout, PipelineKind kind,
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
  return create_graphics_pipeline(dev(), g);
}

Result<VkPipeline> VolumetricContext::Impl::make_compute_pipeline(std::span<const uint32_t> cs, VkPipelineLayout layout) {
  return create_compute_pipeline(dev(), cs, layout ? layout : volume_pl);
}

Result<bool> VolumetricContext::Impl::init() {
  VkDevice d = dev();
  vkGetPhysicalDeviceProperties(info.physical_device, &props);
  for (VkFormat f : {VK_FORMAT_D32_SFLOAT_S8_UINT, VK_FORMAT_D24_UNORM_S8_UINT}) {
    VkFormatProperties fp;
    vkGetPhysicalDeviceFormatProperties(info.physical_device, f, &fp);
    if (fp.optimalTilingFeatures & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT) {
      ds_format = f;
      break;
    }
  }
  if (ds_format == VK_FORMAT_UNDEFINED) return unsupported("depth-stencil format", "neither D32S8 nor D24S8 is offered");
  if (samples != VK_SAMPLE_COUNT_1_BIT) {
    VkImageFormatProperties ip{};
    VkResult r = vkGetPhysicalDeviceImageFormatProperties(info.physical_device, ds_format, VK_IMAGE_TYPE_2D,
                                                          VK_IMAGE_TILING_OPTIMAL,
                                                          VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, 0, &ip);
    if (r != VK_SUCCESS || !(ip.sampleCounts & VkSampleCountFlags(samples))) {
      return unsupported("settings.msaa_samples", "not offered for the depth-stencil format");
    }
    if (!(props.limits.standardSampleLocations) && samples == VK_SAMPLE_COUNT_4_BIT) {
      return unsupported("settings.msaa_samples", "the device has no standard sample locations");
    }
    if (samples != VK_SAMPLE_COUNT_4_BIT) {
      return unsupported("settings.msaa_samples", "only 4 samples (standard locations) are implemented besides 1");
    }
  }

  auto si = vk_struct<VkSamplerCreateInfo>(VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO);
  si.magFilter = si.minFilter = VK_FILTER_NEAREST;
  si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  POLYVOL_VK_CHECK(vkCreateSampler(d, &si, nullptr, &nearest));

  auto layout = [&](std::vector<VkDescriptorType> types, VkShaderStageFlags stages, VkDescriptorSetLayout* out) {
    std::vector<VkDescriptorSetLayoutBinding> b(types.size());
    for (uint32_t i = 0; i < types.size(); ++i) b[i] = {i, types[i], 1, stages, nullptr};
    auto li = vk_struct<VkDescriptorSetLayoutCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO);
    li.bindingCount = uint32_t(b.size());
    li.pBindings = b.data();
    return vkCreateDescriptorSetLayout(d, &li, nullptr, out);
  };
  const VkShaderStageFlags vf = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  const VkDescriptorType ubo_t = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, img_t = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                         ssbo_t = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  // Every binding of every set is written before the set is bound: Mesa 22.3's lavapipe reads
  // each combined-image-sampler of a bound set at bind time and crashes on an unwritten one
  // (docs/renderer.md, "lavapipe").
  // Frame set: block, medium, scene depth (at the pass's resolution), the caller's full-res depth.
  POLYVOL_VK_CHECK(layout({ubo_t, ubo_t, img_t, img_t, img_t}, vf, &frame_layout));
  // Light set: block, shadow map, the mesh's vertices (written by the compute pass), and the
  // mesh's index buffer read as a storage buffer (volume_mesh.vert fetches its triangle's three
  // vertices for the exact ray–plane intersection of volume_face.frag).
  // Binding 4: the light's attenuation table (DeviceLightTable), or dummy_table.
  POLYVOL_VK_CHECK(layout({ubo_t, img_t, ssbo_t, ssbo_t, ssbo_t}, vf | VK_SHADER_STAGE_COMPUTE_BIT, &light_layout));
  POLYVOL_VK_CHECK(layout({img_t}, vf, &apply_layout));
  VkPushConstantRange pc{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, 16};
  VkDescriptorSetLayout vl[2] = {frame_layout, light_layout};
  auto pli = vk_struct<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
  pli.setLayoutCount = 2;
  pli.pSetLayouts = vl;
  pli.pushConstantRangeCount = 1;
  pli.pPushConstantRanges = &pc;
  POLYVOL_VK_CHECK(vkCreatePipelineLayout(d, &pli, nullptr, &volume_pl));
  VkDescriptorSetLayout al[2] = {frame_layout, apply_layout};
  pli.pSetLayouts = al;
  pli.pushConstantRangeCount = 0;
  POLYVOL_VK_CHECK(vkCreatePipelineLayout(d, &pli, nullptr, &apply_pl));

  auto mk = [&](std::span<const uint32_t> vs, std::span<const uint32_t> fs, PipelineKind kind, VkPipeline* out) -> Result<bool> {
    Result<VkPipeline> p = make_pipeline(vs, fs, volume_pl, kind, accum_format, samples);
    if (!p) return p.error();
    *out = p.value();
    return true;
  };
  if (auto r = mk(fullscreen_vert_spirv, depth_copy_frag_spirv, PipelineKind::depth_copy, &copy_pipe); !r) return r;
  if (auto r = mk(volume_mesh_vert_spirv, volume_face_frag_spirv, PipelineKind::volume_mesh, &mesh_pipe); !r) return r;
  for (auto [cs, out] : {std::pair{volume_vertices_comp_spirv, &vertices_pipe},
                         std::pair{volume_vertices_cube_comp_spirv, &vertices_cube_pipe}}) {
    Result<VkPipeline> p = make_compute_pipeline(cs);
    if (!p) return p.error();
    *out = p.value();
  }
  if (auto r = mk(fullscreen_vert_spirv, volume_resolve_frag_spirv, PipelineKind::stencil_resolve, &resolve_pipe); !r) return r;
  {
    Result<VkPipeline> p = make_pipeline(fullscreen_vert_spirv, accumulation_clamp_frag_spirv, volume_pl,
                                         PipelineKind::accumulation_clamp,
                                         accum_format, VK_SAMPLE_COUNT_1_BIT);
    if (!p) return p.error();
    clamp_pipe = p.value();
  }

  // Accumulation target and depth-stencil at max_extent.
  {
    Result<OwnedImage> a = make_image(info.physical_device, d, accum_format, info.max_extent, 1,
                                    VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                                        VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                                    VK_IMAGE_ASPECT_COLOR_BIT);
    if (!a) return a.error();
    accum = std::move(a).value();
    Result<OwnedImage> z = make_image(info.physical_device, d, ds_format, info.max_extent, 1,
                                    VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                                    VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT);
    if (!z) return z.error();
    ds = std::move(z).value();
  }
  // Per-frame uniforms and descriptor pools.
  const VkDeviceSize al_ubo = std::max<VkDeviceSize>(props.limits.minUniformBufferOffsetAlignment, 16);
  frame_stride = align_up(sizeof(gpu::VolumeFrameBlock), al_ubo);
  light_stride = align_up(sizeof(gpu::VolumeLightBlock), al_ubo);
  slot_stride = 2 * frame_stride + light_stride * info.max_lights_per_frame;  // full-res + internal block
  {
    Result<OwnedBuffer> b = OwnedBuffer::host(info.physical_device, d, slot_stride * info.frames_in_flight,
                                           VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    if (!b) return b.error();
    ubo = std::move(b).value();
  }
  slots.resize(info.frames_in_flight);
  for (uint32_t i = 0; i < info.frames_in_flight; ++i) {
    const uint32_t n = info.max_lights_per_frame;
    VkDescriptorPoolSize sizes[3] = {{ubo_t, 4 + n}, {img_t, n + 20}, {ssbo_t, 3 * n}};
    auto pi = vk_struct<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
    pi.maxSets = n + 8;
    pi.poolSizeCount = 3;
    pi.pPoolSizes = sizes;
    POLYVOL_VK_CHECK(vkCreateDescriptorPool(d, &pi, nullptr, &slots[i].pool));
    slots[i].ubo_offset = slot_stride * i;
  }
  auto cpi = vk_struct<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
  cpi.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  cpi.queueFamilyIndex = info.queue_family;
  POLYVOL_VK_CHECK(vkCreateCommandPool(d, &cpi, nullptr, &upload_pool));
  {
    Result<OwnedBuffer> b = OwnedBuffer::host(info.physical_device, d, sizeof(gpu::GpuLightTable) + 16,
                                           VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    if (!b) return b.error();
    dummy_table = std::move(b).value();
    std::memset(dummy_table.mapped, 0, sizeof(gpu::GpuLightTable) + 16);
  }
  if (internal) return init_knobs();
  return true;
}

// The internal targets and passes of the quality knobs (RenderSettings).
Result<bool> VolumetricContext::Impl::init_knobs() {
  VkDevice d = dev();
  const uint32_t s = uint32_t(settings.internal_scale);
  const VkExtent2D lo{(info.max_extent.width + s - 1) / s, (info.max_extent.height + s - 1) / s};
  const VkImageUsageFlags ca = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
  auto img = [&](OwnedImage& out, VkFormat f, VkExtent2D e, VkImageUsageFlags u, VkImageAspectFlags a,
                 VkSampleCountFlagBits n) -> Result<bool> {
    Result<OwnedImage> r = make_image(info.physical_device, d, f, e, 1, u, a, n);
    if (!r) return r.error();
    out = std::move(r).value();
    return true;
  };
  const bool ms = samples != VK_SAMPLE_COUNT_1_BIT;
  if (auto r = img(depth_lo, depth_lo_format, lo, ca, VK_IMAGE_ASPECT_COLOR_BIT, VK_SAMPLE_COUNT_1_BIT); !r) return r;
  const VkImageUsageFlags src = ms ? 0u : VkImageUsageFlags(VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  if (auto r = img(accum_ms, accum_format, lo, ca | src, VK_IMAGE_ASPECT_COLOR_BIT,
                   samples); !r) return r;
  if (auto r = img(ds_ms, ds_format, lo, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                   VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT, samples); !r) return r;
  if (ms) {
    if (auto r = img(lo_res, accum_format, lo, ca | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, VK_IMAGE_ASPECT_COLOR_BIT,
                     VK_SAMPLE_COUNT_1_BIT); !r) return r;
  }
  if (settings.temporal) {
    for (OwnedImage& h : history) {
      if (auto r = img(h, accum_format, info.max_extent, ca, VK_IMAGE_ASPECT_COLOR_BIT, VK_SAMPLE_COUNT_1_BIT); !r) return r;
    }
    cells = jitter_cells(int(s));
  }
  // Post set: 0 the internal accumulation (1 sample), 1 its depth, 2 the history, 3 the MSAA target.
  {
    std::vector<VkDescriptorSetLayoutBinding> b(4);
    for (uint32_t i = 0; i < 4; ++i) {
      b[i] = {i, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
    }
    auto li = vk_struct<VkDescriptorSetLayoutCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO);
    li.bindingCount = 4;
    li.pBindings = b.data();
    POLYVOL_VK_CHECK(vkCreateDescriptorSetLayout(d, &li, nullptr, &post_layout));
    VkDescriptorSetLayout pl[2] = {frame_layout, post_layout};
    auto pli = vk_struct<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
    pli.setLayoutCount = 2;
    pli.pSetLayouts = pl;
    POLYVOL_VK_CHECK(vkCreatePipelineLayout(d, &pli, nullptr, &post_pl));
  }
  auto pipe = [&](std::span<const uint32_t> fs, VkPipelineLayout l, PipelineKind kind, VkFormat f, VkSampleCountFlagBits n,
                  uint32_t mask, uint32_t count, VkPipeline* out) -> Result<bool> {
    Result<VkPipeline> p = make_pipeline(fullscreen_vert_spirv, fs, l, kind, f, n, mask, count);
    if (!p) return p.error();
    *out = p.value();
    return true;
  };
  if (auto r = pipe(depth_downsample_frag_spirv, volume_pl, PipelineKind::depth_downsample, depth_lo_format, VK_SAMPLE_COUNT_1_BIT, ~0u, 1, &down_pipe);
      !r) return r;
  if (ms) {
    copy_ms_pipes.assign(std::size_t(samples), VK_NULL_HANDLE);
    for (uint32_t k = 0; k < uint32_t(samples); ++k) {
      if (auto r = pipe(depth_copy_ms_frag_spirv, volume_pl, PipelineKind::depth_copy, accum_format, samples, 1u << k, 1, &copy_ms_pipes[k]); !r) {
        return r;
      }
    }
    if (auto r = pipe(msaa_resolve_frag_spirv, post_pl, PipelineKind::msaa_resolve, accum_format, VK_SAMPLE_COUNT_1_BIT, ~0u, 1, &resolve_ms_pipe);
        !r) return r;
  }
  if (auto r = pipe(settings.temporal ? std::span<const uint32_t>(temporal_frag_spirv)
                                      : std::span<const uint32_t>(upsample_frag_spirv),
                    post_pl, PipelineKind::upsample, accum_format, VK_SAMPLE_COUNT_1_BIT, ~0u, settings.temporal ? 2u : 1u, &upsample_pipe);
      !r) return r;
  return true;
}

// The adaptive mesh's set layout (levels, draws, static part, generated indices, frame block),
// pipeline layout, pipelines and per-slot draws buffers and pools: on first use.
Result<bool> VolumetricContext::Impl::init_adaptive() {
  if (indices_pipe) return true;
  VkDevice d = dev();
  if (!adaptive_layout) {
    VkDescriptorSetLayoutBinding b[5];
    for (uint32_t i = 0; i < 5; ++i) {
      b[i] = {i, i == 4 ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
              VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    }
    auto li = vk_struct<VkDescriptorSetLayoutCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO);
    li.bindingCount = 5;
    li.pBindings = b;
    POLYVOL_VK_CHECK(vkCreateDescriptorSetLayout(d, &li, nullptr, &adaptive_layout));
  }
  if (!adaptive_pl) {
    VkPushConstantRange pc{VK_SHADER_STAGE_COMPUTE_BIT, 0, 32};
    VkDescriptorSetLayout sl[3] = {frame_layout, light_layout, adaptive_layout};
    auto pli = vk_struct<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
    pli.setLayoutCount = 3;
    pli.pSetLayouts = sl;
    pli.pushConstantRangeCount = 1;
    pli.pPushConstantRanges = &pc;
    POLYVOL_VK_CHECK(vkCreatePipelineLayout(d, &pli, nullptr, &adaptive_pl));
  }
  const VkDeviceSize al = std::max<VkDeviceSize>(props.limits.minStorageBufferOffsetAlignment, 16);
  draws_stride = align_up(sizeof(VkDrawIndirectCommand) * MEDIA_VOLUME_MAX_FACES, al);
  for (FrameSlot& s : slots) {
    const uint32_t n = info.max_lights_per_frame;
    if (!s.adaptive_pool) {
      VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 4 * n}, {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, n}};
      auto pi = vk_struct<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
      pi.maxSets = n;
      pi.poolSizeCount = 2;
      pi.pPoolSizes = sizes;
      POLYVOL_VK_CHECK(vkCreateDescriptorPool(d, &pi, nullptr, &s.adaptive_pool));
    }
    if (!s.draws.buffer) {
      Result<OwnedBuffer> b = OwnedBuffer::host(info.physical_device, d, draws_stride * n,
                                             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
      if (!b) return b.error();
      s.draws = std::move(b).value();
    }
  }
  for (auto [cs, out] : {std::pair{volume_adaptive_levels_comp_spirv, &levels_pipe},
                         std::pair{volume_adaptive_refine_comp_spirv, &refine_pipe},
                         std::pair{volume_adaptive_refine_cube_comp_spirv, &refine_cube_pipe},
                         std::pair{volume_adaptive_indices_comp_spirv, &indices_pipe}}) {
    if (*out) continue;
    Result<VkPipeline> p = make_compute_pipeline(cs, adaptive_pl);
    if (!p) return p.error();
    *out = p.value();
  }
  return true;
}

// The checks of RenderSettings shared by create() and update_settings(): the first problem, as
// invalid_data naming the field and value.
static std::optional<Error> settings_problem(const RenderSettings& rs) {
  auto check = [&]() -> Result<bool> {
    if (rs.internal_scale != 1 && rs.internal_scale != 2 && rs.internal_scale != 4) {
      return invalid("settings.internal_scale", std::to_string(rs.internal_scale) + " (1, 2 or 4)");
    }
    if (int(rs.depth_downsample) < 0 || int(rs.depth_downsample) > 3) return invalid("settings.depth_downsample", "unknown");
    if (int(rs.upsample) < 0 || int(rs.upsample) > 2) return invalid("settings.upsample", "unknown");
    if (!(rs.bilateral_sigma > 0.0f) || !std::isfinite(rs.bilateral_sigma)) {
      return invalid("settings.bilateral_sigma", "must be finite and > 0");
    }
    if (!(rs.temporal_blend > 0.0f && rs.temporal_blend <= 1.0f)) return invalid("settings.temporal_blend", "must lie in (0, 1]");
    if (!(rs.temporal_depth_tolerance > 0.0f) || !std::isfinite(rs.temporal_depth_tolerance)) {
      return invalid("settings.temporal_depth_tolerance", "must be finite and > 0");
    }
    if (rs.mesh_divisor < 1) return invalid("settings.mesh_divisor", "must be >= 1");
    if (!(rs.adaptive_mesh_pixels >= 0.0f) || !std::isfinite(rs.adaptive_mesh_pixels)) {
      return invalid("settings.adaptive_mesh_pixels", std::to_string(rs.adaptive_mesh_pixels) +
                                                          " must be finite and >= 0 (0 = off)");
    }
    if (rs.adaptive_mesh_pixels > 0.0f && rs.mesh_divisor != 1) {
      return invalid("settings.adaptive_mesh_pixels", std::to_string(rs.adaptive_mesh_pixels) +
                                                          " needs mesh_divisor = 1 (it refines the per-texel mesh), not " +
                                                          std::to_string(rs.mesh_divisor));
    }
    if (!(rs.temporal_clip_margin >= 0.0f) || !std::isfinite(rs.temporal_clip_margin)) {
      return invalid("settings.temporal_clip_margin", "must be finite and >= 0");
    }
    if (rs.msaa_samples != 1 && rs.msaa_samples != 2 && rs.msaa_samples != 4 && rs.msaa_samples != 8) {
      return invalid("settings.msaa_samples", std::to_string(rs.msaa_samples) + " (1, 2, 4 or 8)");
    }
    return true;
  };
  Result<bool> r = check();
  if (!r) return r.error();
  return std::nullopt;
}

Result<bool> VolumetricContext::update_settings(const RenderSettings& next) {
  Impl& m = *impl_;
  if (m.in_frame) return invalid("update_settings", "called between begin_accumulation and end_accumulation");
  if (std::optional<Error> e = settings_problem(next)) return *e;
  const RenderSettings& cur = m.settings;
  auto fixed = [&](const char* field, auto a, auto b) -> std::optional<Error> {
    if (a == b) return std::nullopt;
    return Error{ErrorCode::invalid_data, std::string("settings.") + field + ": " + std::to_string((long long)b) +
                                              " differs from the context's " + std::to_string((long long)a) +
                                              " (it sizes the context's targets and pipelines: create a new context)"};
  };
  if (auto e = fixed("internal_scale", cur.internal_scale, next.internal_scale)) return *e;
  if (auto e = fixed("msaa_samples", cur.msaa_samples, next.msaa_samples)) return *e;
  if (auto e = fixed("temporal", int(cur.temporal), int(next.temporal))) return *e;
  m.settings = next;
  return true;
}

Result<std::unique_ptr<VolumetricContext>> VolumetricContext::create(const ContextCreateInfo& info) {
  if (!info.physical_device) return invalid("info.physical_device", "is VK_NULL_HANDLE");
  if (!info.device) return invalid("info.device", "is VK_NULL_HANDLE");
  if (info.max_extent.width == 0 || info.max_extent.height == 0) return invalid("info.max_extent", "must be non-zero");
  if (info.frames_in_flight < 1) return invalid("info.frames_in_flight", "must be >= 1");
  if (info.max_lights_per_frame < 1) return invalid("info.max_lights_per_frame", "must be >= 1");
  if (!info.enabled_features) {
    return invalid("info.enabled_features", "must point to the VkPhysicalDeviceFeatures2 chain used at vkCreateDevice");
  }
  if (!info.enabled_features->features.depthClamp) {
    return unsupported("enabled_features.depthClamp", "must be enabled (the volume mesh relies on depth clamp)");
  }
  if (!info.enabled_features->features.dualSrcBlend) {
    return unsupported("enabled_features.dualSrcBlend", "must be enabled (apply_lighting)");
  }
  const VkPhysicalDeviceVulkan13Features* f13 = nullptr;
  for (auto* p = static_cast<const VkBaseInStructure*>(info.enabled_features->pNext); p; p = p->pNext) {
    if (p->sType == VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES) {
      f13 = reinterpret_cast<const VkPhysicalDeviceVulkan13Features*>(p);
    }
  }
  if (!f13) return invalid("info.enabled_features.pNext", "must hold VkPhysicalDeviceVulkan13Features");
  if (!f13->dynamicRendering) return unsupported("enabled_features.dynamicRendering", "must be enabled");
  if (!f13->synchronization2) return unsupported("enabled_features.synchronization2", "must be enabled");
  const RenderSettings& rs = info.settings;
  if (std::optional<Error> e = settings_problem(rs)) return *e;
  auto impl = std::make_unique<Impl>();
  impl->info = info;
  impl->info.enabled_features = nullptr;
  impl->settings = rs;
  impl->internal = rs.internal_scale > 1 || rs.msaa_samples > 1 || rs.temporal;
  impl->samples = VkSampleCountFlagBits(rs.msaa_samples);
  if (rs.msaa_samples > 1) {
    // The device must offer the count for RGBA32F (attachment + sampled: the custom resolve
    // reads it) and for the depth-stencil format (checked in init once that format is chosen).
    VkImageFormatProperties ip{};
    VkResult r = vkGetPhysicalDeviceImageFormatProperties(
        info.physical_device, accum_format, VK_IMAGE_TYPE_2D, VK_IMAGE_TILING_OPTIMAL,
        VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT, 0, &ip);
    if (r != VK_SUCCESS || !(ip.sampleCounts & VkSampleCountFlags(rs.msaa_samples))) {
      return unsupported("settings.msaa_samples", std::to_string(rs.msaa_samples) + " samples not offered for RGBA32F");
    }
  }
  if (Result<bool> r = impl->init(); !r) return r.error();
  return std::unique_ptr<VolumetricContext>(new VolumetricContext(std::move(impl)));
}

}  // namespace media::vk
