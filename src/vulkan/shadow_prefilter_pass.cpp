// See shadow_prefilter_pass.h.
#include "shadow_prefilter_pass.h"

#include <string>

#include "polyvol_volume_shaders.h"

namespace media::vk {

namespace {

Error pf_fail(const std::string& call, VkResult r) {
  return Error{ErrorCode::vulkan, "shadow prefilter: " + call + " failed: VkResult " + std::to_string(int(r))};
}

#define PF_CHECK(call)                                  \
  do {                                                  \
    VkResult pf_r = (call);                             \
    if (pf_r != VK_SUCCESS) return pf_fail(#call, pf_r); \
  } while (0)

struct PfImage {
  VkImage image = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkImageView array_view = VK_NULL_HANDLE;  // 2D-array view of every layer (storage + sampled)
  VkImageView view_2d = VK_NULL_HANDLE;     // 2D view of layer 0 (sampled by the simple-map pipeline)
};

struct PfPair {
  PfImage tmp, out;
  VkExtent2D extent{0, 0};
  uint32_t layers = 0;
};

struct PfSlot {
  VkDescriptorPool pool = VK_NULL_HANDLE;
  uint64_t frame = UINT64_MAX;
  uint32_t used = 0;
  std::vector<PfPair> pairs;
};

void destroy(VkDevice d, PfImage& m) {
  if (m.view_2d) vkDestroyImageView(d, m.view_2d, nullptr);
  if (m.array_view) vkDestroyImageView(d, m.array_view, nullptr);
  if (m.image) vkDestroyImage(d, m.image, nullptr);
  if (m.memory) vkFreeMemory(d, m.memory, nullptr);
  m = PfImage{};
}

void barrier(VkCommandBuffer cmd, VkImage image, uint32_t layers, VkImageLayout from, VkPipelineStageFlags2 src_stage,
             VkAccessFlags2 src_access, VkAccessFlags2 dst_access) {
  VkImageMemoryBarrier2 b{};
  b.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2;
  b.srcStageMask = src_stage;
  b.srcAccessMask = src_access;
  b.dstStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
  b.dstAccessMask = dst_access;
  b.oldLayout = from;
  b.newLayout = VK_IMAGE_LAYOUT_GENERAL;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, layers};
  VkDependencyInfo di{};
  di.sType = VK_STRUCTURE_TYPE_DEPENDENCY_INFO;
  di.imageMemoryBarrierCount = 1;
  di.pImageMemoryBarriers = &b;
  vkCmdPipelineBarrier2(cmd, &di);
}

}  // namespace

struct ShadowPrefilterPass::Impl {
  VkPhysicalDevice pd = VK_NULL_HANDLE;
  VkDevice dev = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkPipeline pipe_2d = VK_NULL_HANDLE, pipe_array = VK_NULL_HANDLE;
  uint32_t max_lights = 0;
  std::vector<PfSlot> slots;

  ~Impl() {
    if (!dev) return;
    for (PfSlot& s : slots) {
      for (PfPair& p : s.pairs) {
        destroy(dev, p.tmp);
        destroy(dev, p.out);
      }
      if (s.pool) vkDestroyDescriptorPool(dev, s.pool, nullptr);
    }
    for (VkPipeline p : {pipe_2d, pipe_array}) if (p) vkDestroyPipeline(dev, p, nullptr);
    if (layout) vkDestroyPipelineLayout(dev, layout, nullptr);
    if (set_layout) vkDestroyDescriptorSetLayout(dev, set_layout, nullptr);
  }

  Result<VkPipeline> pipeline(std::span<const uint32_t> cs) {
    VkShaderModuleCreateInfo mi{};
    mi.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
    mi.codeSize = cs.size_bytes();
    mi.pCode = cs.data();
    VkShaderModule mod = VK_NULL_HANDLE;
    PF_CHECK(vkCreateShaderModule(dev, &mi, nullptr, &mod));
    VkComputePipelineCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
    ci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    ci.stage.module = mod;
    ci.stage.pName = "main";
    ci.layout = layout;
    VkPipeline p = VK_NULL_HANDLE;
    VkResult r = vkCreateComputePipelines(dev, VK_NULL_HANDLE, 1, &ci, nullptr, &p);
    vkDestroyShaderModule(dev, mod, nullptr);
    if (r != VK_SUCCESS) return pf_fail("vkCreateComputePipelines", r);
    return p;
  }

  Result<bool> make(PfImage& m, VkExtent2D extent, uint32_t layers) {
    VkImageCreateInfo ii{};
    ii.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO;
    ii.imageType = VK_IMAGE_TYPE_2D;
    ii.format = VK_FORMAT_R32_SFLOAT;
    ii.extent = {extent.width, extent.height, 1};
    ii.mipLevels = 1;
    ii.arrayLayers = layers;
    ii.samples = VK_SAMPLE_COUNT_1_BIT;
    ii.tiling = VK_IMAGE_TILING_OPTIMAL;
    ii.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
    ii.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    PF_CHECK(vkCreateImage(dev, &ii, nullptr, &m.image));
    VkMemoryRequirements mr;
    vkGetImageMemoryRequirements(dev, m.image, &mr);
    VkPhysicalDeviceMemoryProperties mp;
    vkGetPhysicalDeviceMemoryProperties(pd, &mp);
    uint32_t type = UINT32_MAX;
    for (VkMemoryPropertyFlags want : {VkMemoryPropertyFlags(VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT), VkMemoryPropertyFlags(0)}) {
      for (uint32_t i = 0; i < mp.memoryTypeCount && type == UINT32_MAX; ++i) {
        if ((mr.memoryTypeBits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & want) == want) type = i;
      }
    }
    if (type == UINT32_MAX) return Error{ErrorCode::unsupported, "shadow prefilter: no memory type for its image"};
    VkMemoryAllocateInfo ai{};
    ai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
    ai.allocationSize = mr.size;
    ai.memoryTypeIndex = type;
    PF_CHECK(vkAllocateMemory(dev, &ai, nullptr, &m.memory));
    PF_CHECK(vkBindImageMemory(dev, m.image, m.memory, 0));
    VkImageViewCreateInfo vi{};
    vi.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
    vi.image = m.image;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
    vi.format = VK_FORMAT_R32_SFLOAT;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, layers};
    PF_CHECK(vkCreateImageView(dev, &vi, nullptr, &m.array_view));
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.subresourceRange.layerCount = 1;
    PF_CHECK(vkCreateImageView(dev, &vi, nullptr, &m.view_2d));
    return true;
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
  VkDescriptorSetLayoutBinding b[2] = {
      {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
      {1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr}};
  VkDescriptorSetLayoutCreateInfo li{};
  li.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
  li.bindingCount = 2;
  li.pBindings = b;
  PF_CHECK(vkCreateDescriptorSetLayout(dev, &li, nullptr, &m->set_layout));
  VkPushConstantRange pc{VK_SHADER_STAGE_COMPUTE_BIT, 0, 32};
  VkPipelineLayoutCreateInfo pli{};
  pli.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  pli.setLayoutCount = 1;
  pli.pSetLayouts = &m->set_layout;
  pli.pushConstantRangeCount = 1;
  pli.pPushConstantRanges = &pc;
  PF_CHECK(vkCreatePipelineLayout(dev, &pli, nullptr, &m->layout));
  Result<VkPipeline> p2 = m->pipeline(shadow_prefilter_2d_comp_spirv);
  if (!p2) return p2.error();
  m->pipe_2d = p2.value();
  Result<VkPipeline> pa = m->pipeline(shadow_prefilter_comp_spirv);
  if (!pa) return pa.error();
  m->pipe_array = pa.value();
  m->slots.resize(slots);
  for (PfSlot& s : m->slots) {
    VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 2 * max_lights},
                                     {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 2 * max_lights}};
    VkDescriptorPoolCreateInfo pi{};
    pi.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    pi.maxSets = 2 * max_lights;
    pi.poolSizeCount = 2;
    pi.pPoolSizes = sizes;
    PF_CHECK(vkCreateDescriptorPool(dev, &pi, nullptr, &s.pool));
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
    PF_CHECK(vkResetDescriptorPool(m.dev, s.pool, 0));
    s.frame = frame;
    s.used = 0;
  }
  if (s.used >= s.pairs.size()) return Error{ErrorCode::invalid_data, "shadow prefilter: more lights than max_lights_per_frame"};
  PfPair& p = s.pairs[s.used++];
  if (p.extent.width != extent.width || p.extent.height != extent.height || p.layers != layers) {
    destroy(m.dev, p.tmp);
    destroy(m.dev, p.out);
    p.extent = {0, 0};
    p.layers = 0;
    if (Result<bool> r = m.make(p.tmp, extent, layers); !r) return r.error();
    if (Result<bool> r = m.make(p.out, extent, layers); !r) return r.error();
    p.extent = extent;
    p.layers = layers;
  }
  VkDescriptorSet sets[2];
  VkDescriptorSetLayout layouts[2] = {m.set_layout, m.set_layout};
  VkDescriptorSetAllocateInfo ai{};
  ai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
  ai.descriptorPool = s.pool;
  ai.descriptorSetCount = 2;
  ai.pSetLayouts = layouts;
  PF_CHECK(vkAllocateDescriptorSets(m.dev, &ai, sets));
  VkDescriptorImageInfo in0{sampler, src, src_layout}, out0{VK_NULL_HANDLE, p.tmp.array_view, VK_IMAGE_LAYOUT_GENERAL};
  VkDescriptorImageInfo in1{sampler, p.tmp.array_view, VK_IMAGE_LAYOUT_GENERAL},
      out1{VK_NULL_HANDLE, p.out.array_view, VK_IMAGE_LAYOUT_GENERAL};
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
  for (VkImage im : {p.tmp.image, p.out.image}) {
    barrier(cmd, im, layers, VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, 0,
            VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  }
  const int larger = kernels::shadow_prefilter_keeps_larger(int(filter.kind), reversed_z) ? 1 : 0;
  const int push[8] = {int(extent.width), int(extent.height), int(layers), filter.radius, 0, larger, 0, 0};
  const uint32_t gx = (extent.width + 7u) / 8u, gy = (extent.height + 7u) / 8u;
  // Along x: the caller's map → tmp.
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, src_array ? m.pipe_array : m.pipe_2d);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.layout, 0, 1, &sets[0], 0, nullptr);
  vkCmdPushConstants(cmd, m.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, push);
  vkCmdDispatch(cmd, gx, gy, layers);
  barrier(cmd, p.tmp.image, layers, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
          VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  // Along y: tmp → out.
  const int push_y[8] = {push[0], push[1], push[2], push[3], 1, larger, 0, 0};
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.pipe_array);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.layout, 0, 1, &sets[1], 0, nullptr);
  vkCmdPushConstants(cmd, m.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push_y, push_y);
  vkCmdDispatch(cmd, gx, gy, layers);
  barrier(cmd, p.out.image, layers, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
          VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  return src_array ? p.out.array_view : p.out.view_2d;
}

}  // namespace media::vk
