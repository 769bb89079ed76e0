// SPDX-License-Identifier: Apache-2.0
// See original_table_pass.h.
#include "original_table_pass.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "vk_util.h"
#include "volume_pipelines.h"

namespace media::vk {

namespace {

constexpr VkFormat table_format = VK_FORMAT_R16G16B16A16_SFLOAT;
constexpr VkDeviceSize block_stride = 256;  // ≥ every device's minUniformBufferOffsetAlignment

struct OtSlot {
  OwnedDescriptorPool pool;
  uint64_t frame = UINT64_MAX;
  std::vector<OwnedImage> images;  // by light index, created on first use
  std::vector<VkDescriptorSet> sets;  // by light index, written with its image (from `pool`)
  std::vector<bool> built;         // by light index: built in the slot's last frame
};

}  // namespace

struct OriginalTablePass::Impl {
  VkPhysicalDevice pd = VK_NULL_HANDLE;
  VkDevice dev = VK_NULL_HANDLE;
  const VolumePipelines* pipes = nullptr;
  uint32_t max_lights = 0;
  OwnedBuffer blocks;  // per slot and light one block (x: R, y: layers)
  std::vector<OtSlot> slots;
};

Result<int> original_table_layers(const Light& light) {
  if (light.attenuation.kind != AttenuationKind::inverse_square || light.attenuation_table) {
    return Error{ErrorCode::unsupported, "volume.inscatter_table: original_per_light takes inverse-square lights "
                                         "without an attenuation table (light.attenuation.kind: " +
                                             std::string(to_string(light.attenuation.kind)) +
                                             (light.attenuation_table ? ", with a table)" : ")")};
  }
  if (light.type == LightType::omni) return 1;
  if (light.falloff == SpotFalloff::none) return 1;
  if (light.falloff == SpotFalloff::fixed) return 3;
  return Error{ErrorCode::unsupported, std::string("volume.inscatter_table: original_per_light cannot carry light.falloff ") +
                                           to_string(light.falloff) +
                                           " (not linear in the angle to the spot axis); use none or fixed"};
}

Result<double> original_table_radius(const glm::dmat4* face_proj, int faces, const glm::dvec3& light_position) {
  double radius = 0.0;
  for (int f = 0; f < faces; ++f) {
    const glm::dmat4 inv = glm::inverse(face_proj[f]);
    for (int c = 0; c < 8; ++c) {
      const glm::dvec4 w = inv * glm::dvec4(c & 1 ? 1.0 : -1.0, c & 2 ? 1.0 : -1.0, c & 4 ? 1.0 : 0.0, 1.0);
      const double d = glm::length(glm::dvec3(w) / w.w - light_position);
      if (!std::isfinite(d)) {
        return Error{ErrorCode::unsupported, "volume.inscatter_table: original_per_light needs a finite range sphere, "
                                             "and the shadow map's frustum has no finite far corner"};
      }
      radius = std::max(radius, d);
    }
  }
  return radius;
}

OriginalTablePass::OriginalTablePass(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OriginalTablePass::~OriginalTablePass() = default;

Result<std::unique_ptr<OriginalTablePass>> OriginalTablePass::create(VkPhysicalDevice pd, VkDevice dev,
                                                                     const VolumePipelines& pipes, uint32_t slots,
                                                                     uint32_t max_lights) {
  VkFormatProperties fp;
  vkGetPhysicalDeviceFormatProperties(pd, table_format, &fp);
  const VkFormatFeatureFlags need = VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT |
                                    VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
  if ((fp.optimalTilingFeatures & need) != need) {
    return Error{ErrorCode::unsupported,
                 "volume.inscatter_table: the device offers no filterable R16G16B16A16_SFLOAT storage image"};
  }
  auto m = std::make_unique<Impl>();
  m->pd = pd;
  m->dev = dev;
  m->pipes = &pipes;
  m->max_lights = max_lights;
  Result<OwnedBuffer> b =
      OwnedBuffer::host(pd, dev, block_stride * slots * max_lights, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  if (!b) return b.error();
  m->blocks = std::move(b).value();
  m->slots.resize(slots);
  for (OtSlot& s : m->slots) {
    const VkDescriptorPoolSize sizes[3] = {{VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, max_lights},
                                           {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, max_lights},
                                           {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, max_lights}};
    Result<OwnedDescriptorPool> pool = create_descriptor_pool(dev, max_lights, sizes);
    if (!pool) return pool.error();
    s.pool = std::move(pool).value();
    s.images.resize(max_lights);
    s.sets.assign(max_lights, VK_NULL_HANDLE);
    s.built.assign(max_lights, false);
  }
  return std::unique_ptr<OriginalTablePass>(new OriginalTablePass(std::move(m)));
}

VkImage OriginalTablePass::image(uint32_t slot, uint64_t frame, uint32_t light) const {
  const Impl& m = *impl_;
  if (slot >= m.slots.size() || light >= m.max_lights) return VK_NULL_HANDLE;
  if (m.slots[slot].frame != frame || !m.slots[slot].built[light]) return VK_NULL_HANDLE;
  return m.slots[slot].images[light].image;
}

Result<VkDescriptorSet> OriginalTablePass::record(VkCommandBuffer cmd, uint32_t slot, uint64_t frame, uint32_t light,
                                                  VkDescriptorSet frame_set, VkDescriptorSet light_set, float radius,
                                                  int layers) {
  Impl& m = *impl_;
  if (slot >= m.slots.size()) return Error{ErrorCode::invalid_data, "original table: frame slot out of range"};
  if (light >= m.max_lights) return Error{ErrorCode::invalid_data, "original table: more lights than max_lights_per_frame"};
  OtSlot& s = m.slots[slot];
  if (s.frame != frame) {  // the slot's previous frame has completed ("Frames in flight")
    s.frame = frame;
    s.built.assign(m.max_lights, false);
  }
  OwnedImage& im = s.images[light];
  if (!im.image) {
    ImageSpec spec;
    spec.format = table_format;
    spec.extent = {original_table_samples, original_table_rows};
    spec.layers = original_table_layer_count;
    spec.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    spec.view_type = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
    Result<OwnedImage> made = OwnedImage::create(m.pd, m.dev, spec);
    if (!made) return made.error();
    im = std::move(made).value();
  }
  const VkDeviceSize off = block_stride * (VkDeviceSize(slot) * m.max_lights + light);
  const glm::vec4 block(radius, float(layers), 0.0f, 0.0f);
  if (!s.sets[light]) {  // everything the set names is fixed per (slot, light): written once
    Result<VkDescriptorSet> set = allocate_set(m.dev, s.pool.get(), m.pipes->original_layout.get());
    if (!set) return set.error();
    const DescriptorWrite w[3] = {
        {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, {}, {VK_NULL_HANDLE, im.view, VK_IMAGE_LAYOUT_GENERAL}},
        {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, {}, {m.pipes->linear.get(), im.view, VK_IMAGE_LAYOUT_GENERAL}},
        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, {m.blocks.buffer, off, sizeof block}, {}}};
    write_set(m.dev, set.value(), w);
    s.sets[light] = set.value();
  }
  std::memcpy(static_cast<char*>(m.blocks.mapped) + off, &block, sizeof block);

  // The slot's last frame read this image (fragment) or copied it (a read-back): its contents are
  // discarded; then the build, and its writes before this light's faces and resolve.
  image_barrier(cmd, im.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  const VkPipelineLayout pl = m.pipes->original_pl.get();
  const VkDescriptorSet sets[3] = {frame_set, light_set, s.sets[light]};
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, (*m.pipes)[VolumePipeline::original_table]);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pl, 0, 3, sets, 0, nullptr);
  vkCmdDispatch(cmd, 1, original_table_rows, 1);
  image_barrier(cmd, im.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_GENERAL,
                VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COPY_BIT,
                VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
  s.built[light] = true;
  return s.sets[light];
}

}  // namespace media::vk
