// SPDX-License-Identifier: Apache-2.0
// See scene_pipelines.h.
#include "scene_pipelines.h"

#include <span>

#include "render_shaders.h"
#include "render_structs.h"
#include "scenes.h"

namespace media::render {

namespace {

// The scene renderer's raster pipelines over its Vertex: with `frag`, the lit scene (one colour
// target, position + normal + albedo); without, the depth-only shadow pass (position only).  Depth
// test and write, no culling (thin, single-sided geometry).
Result<VkPipeline> create_scene_pipeline(VkDevice d, std::span<const uint32_t> vert, std::span<const uint32_t> frag,
                                         VkPipelineLayout layout, bool reversed_z) {
  const bool lit = !frag.empty();
  const VkVertexInputBindingDescription vb{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
  const VkVertexInputAttributeDescription attrs[3] = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
                                                      {1, 0, VK_FORMAT_R32G32B32_SFLOAT, 12},
                                                      {2, 0, VK_FORMAT_R32G32B32_SFLOAT, 24}};
  vk::GraphicsPipelineDesc pd;
  pd.vert = vert;
  pd.frag = frag;
  pd.layout = layout;
  pd.vertex_bindings = {&vb, 1};
  pd.vertex_attributes = {attrs, lit ? 3u : 1u};
  pd.depth_stencil.depthTestEnable = VK_TRUE;
  pd.depth_stencil.depthWriteEnable = VK_TRUE;
  pd.depth_stencil.depthCompareOp = reversed_z ? VK_COMPARE_OP_GREATER : VK_COMPARE_OP_LESS;
  pd.blend.colorWriteMask = 0xF;
  pd.color_count = lit ? 1 : 0;
  pd.color_format = VK_FORMAT_R16G16B16A16_SFLOAT;
  pd.depth_format = VK_FORMAT_D32_SFLOAT;
  return vk::create_graphics_pipeline(d, pd);
}


}  // namespace



FramePipelines::~FramePipelines() {
  if (device == VK_NULL_HANDLE) return;
  for (VkPipeline p : {shadow[0], shadow[1], scene[0], scene[1]}) {
    if (p != VK_NULL_HANDLE) vkDestroyPipeline(device, p, nullptr);
  }
  if (scene_layout != VK_NULL_HANDLE) vkDestroyPipelineLayout(device, scene_layout, nullptr);
  if (scene_set_layout != VK_NULL_HANDLE) vkDestroyDescriptorSetLayout(device, scene_set_layout, nullptr);
  if (shadow_layout != VK_NULL_HANDLE) vkDestroyPipelineLayout(device, shadow_layout, nullptr);
  if (sampler != VK_NULL_HANDLE) vkDestroySampler(device, sampler, nullptr);
}

Result<void> FramePipelines::create_layouts(VkDevice d) {
  device = d;
  VkSamplerCreateInfo ci{};
  ci.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO;
  ci.magFilter = ci.minFilter = VK_FILTER_NEAREST;
  ci.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  ci.addressModeU = ci.addressModeV = ci.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  POLYVOL_VK_CHECK(vkCreateSampler(d, &ci, nullptr, &sampler));
  VkPushConstantRange pc{VK_SHADER_STAGE_VERTEX_BIT, 0, 64};
  VkPipelineLayoutCreateInfo li{};
  li.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  li.pushConstantRangeCount = 1;
  li.pPushConstantRanges = &pc;
  POLYVOL_VK_CHECK(vkCreatePipelineLayout(d, &li, nullptr, &shadow_layout));
  VkDescriptorSetLayoutBinding b[2]{};
  b[0] = {0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
  b[1] = {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo sl{};
  sl.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
  sl.bindingCount = 2;
  sl.pBindings = b;
  POLYVOL_VK_CHECK(vkCreateDescriptorSetLayout(d, &sl, nullptr, &scene_set_layout));
  VkPushConstantRange spc{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, 80};
  VkPipelineLayoutCreateInfo sli{};
  sli.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  sli.setLayoutCount = 1;
  sli.pSetLayouts = &scene_set_layout;
  sli.pushConstantRangeCount = 1;
  sli.pPushConstantRanges = &spc;
  POLYVOL_VK_CHECK(vkCreatePipelineLayout(d, &sli, nullptr, &scene_layout));
  return {};
}

Result<void> FramePipelines::ensure(vk::HeadlessDevice& dev, bool shadow_reversed_z, bool reversed_z, bool march) {
  const VkDevice d = dev.device();
  if (device == VK_NULL_HANDLE) {
    if (Result<void> r = create_layouts(d); !r) return r;
  }
  if (VkPipeline& p = shadow[shadow_reversed_z ? 1 : 0]; p == VK_NULL_HANDLE) {
    Result<VkPipeline> made = create_scene_pipeline(d, shadow_vert_spirv, {}, shadow_layout, shadow_reversed_z);
    if (!made) return made.error();
    p = made.value();
  }
  if (VkPipeline& p = scene[reversed_z ? 1 : 0]; p == VK_NULL_HANDLE) {
    Result<VkPipeline> made = create_scene_pipeline(d, scene_vert_spirv, scene_frag_spirv, scene_layout, reversed_z);
    if (!made) return made.error();
    p = made.value();
  }
  if (readback.pipeline() == VK_NULL_HANDLE) {
    auto rb = vk::ComputePipeline::create(
        dev, readback_comp_spirv, {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, 16);
    if (!rb) return rb.error();
    readback = std::move(rb).value();
  }
  if (march && raymarch.pipeline() == VK_NULL_HANDLE) {
    auto rm = vk::ComputePipeline::create(
        dev, raymarch_comp_spirv,
        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
         VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER});
    if (!rm) return rm.error();
    raymarch = std::move(rm).value();
  }
  return {};
}

}  // namespace media::render
