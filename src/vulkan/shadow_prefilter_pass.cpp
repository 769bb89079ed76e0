// SPDX-License-Identifier: Apache-2.0
// See shadow_prefilter_pass.h.
#include "shadow_prefilter_pass.h"

#include <string>

#include "polyvol_volume_shaders.h"
#include "vk_util.h"

namespace media::vk {

namespace {

// (Destroyed in reverse order: the extra view before its image.)
struct PfImage {
  OwnedImage image;   // its default view: the 2D array of every layer (storage + sampled)
  OwnedView view_2d;  // 2D view of layer 0 (sampled by the simple-map pipeline)
};

struct PfPair {
  PfImage tmp, out;
  VkExtent2D extent{0, 0};
  uint32_t layers = 0;
};

struct PfSlot {
  OwnedDescriptorPool pool;
  uint64_t frame = UINT64_MAX;
  uint32_t used = 0;
  std::vector<PfPair> pairs;
};

// Dst: the compute passes, in GENERAL.
void barrier(VkCommandBuffer cmd, VkImage image, uint32_t layers, VkImageLayout from, VkPipelineStageFlags2 src_stage,
             VkAccessFlags2 src_access, VkAccessFlags2 dst_access) {
  image_barrier(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, from, VK_IMAGE_LAYOUT_GENERAL, src_stage, src_access,
                VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, dst_access, layers);
}

}  // namespace

struct ShadowPrefilterPass::Impl {
  VkPhysicalDevice pd = VK_NULL_HANDLE;
  VkDevice dev = VK_NULL_HANDLE;
  OwnedSetLayout set_layout;
  OwnedPipelineLayout layout;
  OwnedPipeline pipe_2d, pipe_array;
  uint32_t max_lights = 0;
  std::vector<PfSlot> slots;

  Result<void> make(PfImage& m, VkExtent2D extent, uint32_t layers) {
    ImageSpec spec;
    spec.format = VK_FORMAT_R32_SFLOAT;
    spec.extent = extent;
    spec.layers = layers;
    spec.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
    spec.view_type = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
    Result<OwnedImage> im = OwnedImage::create(pd, dev, spec);
    if (!im) return im.error();
    m.image = std::move(im).value();
    Result<VkImageView> v =
        create_view(dev, m.image.image, VK_IMAGE_VIEW_TYPE_2D, VK_FORMAT_R32_SFLOAT, VK_IMAGE_ASPECT_COLOR_BIT, 0, 1);
    if (!v) return v.error();
    m.view_2d = OwnedView(dev, v.value());
    return {};
  }
};

ShadowPrefilterPass::ShadowPrefilterPass(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ShadowPrefilterPass::~ShadowPrefilterPass() = default;

Result<std::unique_ptr<ShadowPrefilterPass>> ShadowPrefilterPass::create(VkPhysicalDevice pd, VkDevice dev,
                                                                         uint32_t slots, uint32_t max_lights) {
  auto m = std::make_unique<Impl>();
  m->pd = pd;
  m->dev = dev;
  m->max_lights = max_lights;
  VkFormatProperties fp;
  vkGetPhysicalDeviceFormatProperties(pd, VK_FORMAT_R32_SFLOAT, &fp);
  const VkFormatFeatureFlags need = VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT;
  if ((fp.optimalTilingFeatures & need) != need) {
    return Error{ErrorCode::unsupported, "volume.prefilter: the device offers no R32_SFLOAT storage image"};
  }
  const VkDescriptorType types[2] = {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE};
  Result<ComputeLayouts> layouts = create_compute_layouts(dev, types, 32);
  if (!layouts) return layouts.error();
  m->set_layout = std::move(layouts.value().set);
  m->layout = std::move(layouts.value().pipeline);
  Result<OwnedPipeline> p2 = owned(dev, create_compute_pipeline(dev, shadow_prefilter_2d_comp_spirv, m->layout.get()));
  if (!p2) return p2.error();
  m->pipe_2d = std::move(p2).value();
  Result<OwnedPipeline> pa = owned(dev, create_compute_pipeline(dev, shadow_prefilter_comp_spirv, m->layout.get()));
  if (!pa) return pa.error();
  m->pipe_array = std::move(pa).value();
  m->slots.resize(slots);
  for (PfSlot& s : m->slots) {
    const VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 2 * max_lights},
                                           {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 2 * max_lights}};
    Result<OwnedDescriptorPool> pool = create_descriptor_pool(dev, 2 * max_lights, sizes);
    if (!pool) return pool.error();
    s.pool = std::move(pool).value();
    s.pairs.resize(max_lights);
  }
  return std::unique_ptr<ShadowPrefilterPass>(new ShadowPrefilterPass(std::move(m)));
}

Result<VkImageView> ShadowPrefilterPass::record(VkCommandBuffer cmd, uint32_t slot, uint64_t frame, VkSampler sampler,
                                                VkImageView src, VkImageLayout src_layout, bool src_array,
                                                VkExtent2D extent, uint32_t layers, const ShadowPrefilter& filter,
                                                bool reversed_z) {
  Impl& m = *impl_;
  if (slot >= m.slots.size()) return Error{ErrorCode::invalid_data, "shadow prefilter: frame slot out of range"};
  PfSlot& s = m.slots[slot];
  if (s.frame != frame) {  // the slot's previous frame has completed ("Frames in flight")
    POLYVOL_VK_CHECK(vkResetDescriptorPool(m.dev, s.pool.get(), 0));
    s.frame = frame;
    s.used = 0;
  }
  if (s.used >= s.pairs.size()) return Error{ErrorCode::invalid_data, "shadow prefilter: more lights than max_lights_per_frame"};
  PfPair& p = s.pairs[s.used++];
  if (p.extent.width != extent.width || p.extent.height != extent.height || p.layers != layers) {
    for (PfImage* im : {&p.tmp, &p.out}) {
      im->view_2d.reset();  // views before their image
      im->image.reset();
    }
    p.extent = {0, 0};
    p.layers = 0;
    if (Result<void> r = m.make(p.tmp, extent, layers); !r) return r.error();
    if (Result<void> r = m.make(p.out, extent, layers); !r) return r.error();
    p.extent = extent;
    p.layers = layers;
  }
  VkDescriptorSet sets[2];
  VkDescriptorSetLayout layouts[2] = {m.set_layout.get(), m.set_layout.get()};
  auto ai = vk_struct<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
  ai.descriptorPool = s.pool.get();
  ai.descriptorSetCount = 2;
  ai.pSetLayouts = layouts;
  POLYVOL_VK_CHECK(vkAllocateDescriptorSets(m.dev, &ai, sets));
  VkDescriptorImageInfo in0{sampler, src, src_layout}, out0{VK_NULL_HANDLE, p.tmp.image.view, VK_IMAGE_LAYOUT_GENERAL};
  VkDescriptorImageInfo in1{sampler, p.tmp.image.view, VK_IMAGE_LAYOUT_GENERAL},
      out1{VK_NULL_HANDLE, p.out.image.view, VK_IMAGE_LAYOUT_GENERAL};
  VkWriteDescriptorSet w[4]{};
  const VkDescriptorImageInfo* infos[4] = {&in0, &out0, &in1, &out1};
  for (int i = 0; i < 4; ++i) {
    w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    w[i].dstSet = sets[i / 2];
    w[i].dstBinding = uint32_t(i % 2);
    w[i].descriptorCount = 1;
    w[i].descriptorType = i % 2 == 0 ? VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER : VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
    w[i].pImageInfo = infos[i];
  }
  vkUpdateDescriptorSets(m.dev, 4, w, 0, nullptr);

  // Previous reads of these images (the last frame of this slot: the second pass and the
  // vertices pass, both compute) before this frame's writes; the old contents are discarded.
  for (VkImage im : {p.tmp.image.image, p.out.image.image}) {
    barrier(cmd, im, layers, VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, 0,
            VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  }
  const int larger = kernels::shadow_prefilter_keeps_larger(int(filter.kind), reversed_z) ? 1 : 0;
  const int push[8] = {int(extent.width), int(extent.height), int(layers), filter.radius, 0, larger, 0, 0};
  const uint32_t gx = (extent.width + 7u) / 8u, gy = (extent.height + 7u) / 8u;
  // Along x: the caller's map → tmp.
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, src_array ? m.pipe_array.get() : m.pipe_2d.get());
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.layout.get(), 0, 1, &sets[0], 0, nullptr);
  vkCmdPushConstants(cmd, m.layout.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, push);
  vkCmdDispatch(cmd, gx, gy, layers);
  barrier(cmd, p.tmp.image.image, layers, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
          VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  // Along y: tmp → out.
  const int push_y[8] = {push[0], push[1], push[2], push[3], 1, larger, 0, 0};
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.pipe_array.get());
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.layout.get(), 0, 1, &sets[1], 0, nullptr);
  vkCmdPushConstants(cmd, m.layout.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push_y, push_y);
  vkCmdDispatch(cmd, gx, gy, layers);
  barrier(cmd, p.out.image.image, layers, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
          VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  return src_array ? p.out.image.view : p.out.view_2d.view;
}

}  // namespace media::vk
