// SPDX-License-Identifier: Apache-2.0
// The shared Vulkan toolkit (see vk_util.h).
#include "vk_util.h"

#include <type_traits>

#include <utility>

namespace media::vk {

std::string to_string(VkResult r) {
  switch (r) {
#define POLYVOL_VK_CASE(x) \
  case x:                  \
    return #x;
    POLYVOL_VK_CASE(VK_SUCCESS)
    POLYVOL_VK_CASE(VK_NOT_READY)
    POLYVOL_VK_CASE(VK_TIMEOUT)
    POLYVOL_VK_CASE(VK_EVENT_SET)
    POLYVOL_VK_CASE(VK_EVENT_RESET)
    POLYVOL_VK_CASE(VK_INCOMPLETE)
    POLYVOL_VK_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    POLYVOL_VK_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    POLYVOL_VK_CASE(VK_ERROR_INITIALIZATION_FAILED)
    POLYVOL_VK_CASE(VK_ERROR_DEVICE_LOST)
    POLYVOL_VK_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    POLYVOL_VK_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    POLYVOL_VK_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    POLYVOL_VK_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    POLYVOL_VK_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    POLYVOL_VK_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    POLYVOL_VK_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    POLYVOL_VK_CASE(VK_ERROR_FRAGMENTED_POOL)
    POLYVOL_VK_CASE(VK_ERROR_UNKNOWN)
    POLYVOL_VK_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    POLYVOL_VK_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
    POLYVOL_VK_CASE(VK_ERROR_FRAGMENTATION)
    POLYVOL_VK_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
    POLYVOL_VK_CASE(VK_PIPELINE_COMPILE_REQUIRED)
    POLYVOL_VK_CASE(VK_ERROR_SURFACE_LOST_KHR)
    POLYVOL_VK_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
    POLYVOL_VK_CASE(VK_SUBOPTIMAL_KHR)
    POLYVOL_VK_CASE(VK_ERROR_OUT_OF_DATE_KHR)
    POLYVOL_VK_CASE(VK_ERROR_VALIDATION_FAILED_EXT)
#undef POLYVOL_VK_CASE
    default:
      return "VkResult(" + std::to_string(int(r)) + ")";
  }
}

Error vulkan_error(std::string_view call, VkResult r) {
  return Error{ErrorCode::vulkan, std::string(call) + " failed: " + to_string(r), int32_t(r)};
}

uint32_t find_memory_type(VkPhysicalDevice physical, uint32_t type_bits, VkMemoryPropertyFlags flags) {
  VkPhysicalDeviceMemoryProperties mp;
  vkGetPhysicalDeviceMemoryProperties(physical, &mp);
  for (uint32_t i = 0; i < mp.memoryTypeCount; ++i) {
    if ((type_bits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & flags) == flags) return i;
  }
  return UINT32_MAX;
}

Result<VkDeviceMemory> allocate_memory(VkPhysicalDevice physical, VkDevice device, const VkMemoryRequirements& req,
                                       VkMemoryPropertyFlags flags, const char* what, bool fallback_any) {
  uint32_t type = find_memory_type(physical, req.memoryTypeBits, flags);
  if (type == UINT32_MAX && fallback_any) type = find_memory_type(physical, req.memoryTypeBits, 0);
  if (type == UINT32_MAX) {
    return Error{ErrorCode::unsupported, std::string("no memory type with the required properties for ") + what};
  }
  auto ai = vk_struct<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
  ai.allocationSize = req.size;
  ai.memoryTypeIndex = type;
  VkDeviceMemory mem = VK_NULL_HANDLE;
  if (VkResult r = vkAllocateMemory(device, &ai, nullptr, &mem); r != VK_SUCCESS) {
    return vulkan_error(std::string("vkAllocateMemory (") + what + ")", r);
  }
  return mem;
}

// ---- OwnedBuffer --------------------------------------------------------------------------------

namespace {

Result<OwnedBuffer> make_buffer(VkPhysicalDevice physical, VkDevice device, VkDeviceSize size, VkBufferUsageFlags usage,
                                VkMemoryPropertyFlags flags, const char* what, bool fallback_any) {
  OwnedBuffer b;
  b.device = device;
  b.size = size;
  auto bi = vk_struct<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
  bi.size = size;
  bi.usage = usage;
  bi.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  POLYVOL_VK_CHECK(vkCreateBuffer(device, &bi, nullptr, &b.buffer));
  VkMemoryRequirements mr;
  vkGetBufferMemoryRequirements(device, b.buffer, &mr);
  Result<VkDeviceMemory> mem = allocate_memory(physical, device, mr, flags, what, fallback_any);
  if (!mem) return mem.error();
  b.memory = mem.value();
  POLYVOL_VK_CHECK(vkBindBufferMemory(device, b.buffer, b.memory, 0));
  return b;
}

}  // namespace

Result<OwnedBuffer> OwnedBuffer::host(VkPhysicalDevice physical, VkDevice device, VkDeviceSize size,
                                      VkBufferUsageFlags usage) {
  Result<OwnedBuffer> r = make_buffer(physical, device, size, usage,
                                      VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                                      "a buffer", false);
  if (!r) return r;
  OwnedBuffer b = std::move(r).value();
  POLYVOL_VK_CHECK(vkMapMemory(device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped));
  return b;
}

Result<OwnedBuffer> OwnedBuffer::device_local(VkPhysicalDevice physical, VkDevice device, VkDeviceSize size,
                                              VkBufferUsageFlags usage, const char* what) {
  return make_buffer(physical, device, size, usage, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, what, true);
}

void OwnedBuffer::reset() {
  if (device != VK_NULL_HANDLE) {
    if (buffer != VK_NULL_HANDLE) vkDestroyBuffer(device, buffer, nullptr);
    if (memory != VK_NULL_HANDLE) vkFreeMemory(device, memory, nullptr);  // unmaps implicitly
  }
  device = VK_NULL_HANDLE;
  buffer = VK_NULL_HANDLE;
  memory = VK_NULL_HANDLE;
  mapped = nullptr;
  size = 0;
}

// ---- OwnedImage ---------------------------------------------------------------------------------

Result<OwnedImage> OwnedImage::create(VkPhysicalDevice physical, VkDevice device, const ImageSpec& spec) {
  OwnedImage m;
  m.device = device;
  auto ii = vk_struct<VkImageCreateInfo>(VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO);
  ii.flags = spec.flags;
  ii.imageType = VK_IMAGE_TYPE_2D;
  ii.format = spec.format;
  ii.extent = {spec.extent.width, spec.extent.height, 1};
  ii.mipLevels = 1;
  ii.arrayLayers = spec.layers;
  ii.samples = spec.samples;
  ii.tiling = VK_IMAGE_TILING_OPTIMAL;
  ii.usage = spec.usage;
  ii.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  ii.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  POLYVOL_VK_CHECK(vkCreateImage(device, &ii, nullptr, &m.image));
  VkMemoryRequirements mr;
  vkGetImageMemoryRequirements(device, m.image, &mr);
  Result<VkDeviceMemory> mem =
      allocate_memory(physical, device, mr, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "an image", /*fallback_any=*/true);
  if (!mem) return mem.error();
  m.memory = mem.value();
  POLYVOL_VK_CHECK(vkBindImageMemory(device, m.image, m.memory, 0));
  if (spec.with_view) {
    const VkImageViewType type = spec.view_type != VK_IMAGE_VIEW_TYPE_MAX_ENUM ? spec.view_type
                                 : spec.layers > 1                          ? VK_IMAGE_VIEW_TYPE_2D_ARRAY
                                                                            : VK_IMAGE_VIEW_TYPE_2D;
    Result<VkImageView> v = create_view(device, m.image, type, spec.format, spec.aspect, 0, spec.layers);
    if (!v) return v.error();
    m.view = v.value();
  }
  return m;
}

void OwnedImage::reset() {
  if (device != VK_NULL_HANDLE) {
    if (view != VK_NULL_HANDLE) vkDestroyImageView(device, view, nullptr);
    if (image != VK_NULL_HANDLE) vkDestroyImage(device, image, nullptr);
    if (memory != VK_NULL_HANDLE) vkFreeMemory(device, memory, nullptr);
  }
  device = VK_NULL_HANDLE;
  image = VK_NULL_HANDLE;
  memory = VK_NULL_HANDLE;
  view = VK_NULL_HANDLE;
}

Result<VkImageView> create_view(VkDevice device, VkImage image, VkImageViewType type, VkFormat format,
                                VkImageAspectFlags aspect, uint32_t base_layer, uint32_t layers) {
  auto vi = vk_struct<VkImageViewCreateInfo>(VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO);
  vi.image = image;
  vi.viewType = type;
  vi.format = format;
  vi.subresourceRange = {aspect, 0, 1, base_layer, layers};
  VkImageView view = VK_NULL_HANDLE;
  POLYVOL_VK_CHECK(vkCreateImageView(device, &vi, nullptr, &view));
  return view;
}

// ---- barriers -----------------------------------------------------------------------------------

namespace {

// A synchronization2 barrier of type `type` with its stage and access masks (memory, buffer and
// image barriers alike; no queue family transfer where the type has one).
template <class Barrier>
Barrier barrier(VkStructureType type, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access) {
  auto b = vk_struct<Barrier>(type);
  b.srcStageMask = src_stage;
  b.srcAccessMask = src_access;
  b.dstStageMask = dst_stage;
  b.dstAccessMask = dst_access;
  if constexpr (!std::is_same_v<Barrier, VkMemoryBarrier2>) {
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  }
  return b;
}

// Records one dependency holding the given barriers (each null or one barrier).
void record_barrier(VkCommandBuffer cmd, const VkMemoryBarrier2* m, const VkBufferMemoryBarrier2* b,
                    const VkImageMemoryBarrier2* i) {
  auto di = vk_struct<VkDependencyInfo>(VK_STRUCTURE_TYPE_DEPENDENCY_INFO);
  di.memoryBarrierCount = m ? 1u : 0u;
  di.pMemoryBarriers = m;
  di.bufferMemoryBarrierCount = b ? 1u : 0u;
  di.pBufferMemoryBarriers = b;
  di.imageMemoryBarrierCount = i ? 1u : 0u;
  di.pImageMemoryBarriers = i;
  vkCmdPipelineBarrier2(cmd, &di);
}

}  // namespace

void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
                   VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access, VkPipelineStageFlags2 dst_stage,
                   VkAccessFlags2 dst_access, uint32_t layers, uint32_t base_layer) {
  auto b = barrier<VkImageMemoryBarrier2>(VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2, src_stage, src_access, dst_stage,
                                          dst_access);
  b.oldLayout = from;
  b.newLayout = to;
  b.image = image;
  b.subresourceRange = {aspect, 0, 1, base_layer, layers};
  record_barrier(cmd, nullptr, nullptr, &b);
}

void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                    VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access) {
  const auto b =
      barrier<VkMemoryBarrier2>(VK_STRUCTURE_TYPE_MEMORY_BARRIER_2, src_stage, src_access, dst_stage, dst_access);
  record_barrier(cmd, &b, nullptr, nullptr);
}

void buffer_barrier(VkCommandBuffer cmd, VkBuffer buffer, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                    VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access) {
  auto b = barrier<VkBufferMemoryBarrier2>(VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2, src_stage, src_access, dst_stage,
                                           dst_access);
  b.buffer = buffer;
  b.offset = 0;
  b.size = VK_WHOLE_SIZE;
  record_barrier(cmd, nullptr, &b, nullptr);
}

// ---- pipelines ----------------------------------------------------------------------------------

Result<VkShaderModule> create_shader_module(VkDevice device, std::span<const uint32_t> spirv) {
  auto mi = vk_struct<VkShaderModuleCreateInfo>(VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO);
  mi.codeSize = spirv.size_bytes();
  mi.pCode = spirv.data();
  VkShaderModule m = VK_NULL_HANDLE;
  POLYVOL_VK_CHECK(vkCreateShaderModule(device, &mi, nullptr, &m));
  return m;
}

namespace {

// Shader modules destroyed when the pipeline has been created (or creation failed).
struct Modules {
  VkDevice device;
  VkShaderModule m[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
  ~Modules() {
    for (VkShaderModule s : m) {
      if (s != VK_NULL_HANDLE) vkDestroyShaderModule(device, s, nullptr);
    }
  }
};

}  // namespace

Result<VkPipeline> create_graphics_pipeline(VkDevice device, const GraphicsPipelineDesc& desc) {
  Modules mods{device};
  VkPipelineShaderStageCreateInfo st[2]{};
  const std::span<const uint32_t> code[2] = {desc.vert, desc.frag};
  uint32_t stage_count = 0;
  for (int i = 0; i < 2; ++i) {
    if (code[i].empty()) continue;
    Result<VkShaderModule> m = create_shader_module(device, code[i]);
    if (!m) return m.error();
    mods.m[i] = m.value();
    st[stage_count].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    st[stage_count].stage = i == 0 ? VK_SHADER_STAGE_VERTEX_BIT : VK_SHADER_STAGE_FRAGMENT_BIT;
    st[stage_count].module = mods.m[i];
    st[stage_count].pName = "main";
    ++stage_count;
  }
  auto vi = vk_struct<VkPipelineVertexInputStateCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO);
  vi.vertexBindingDescriptionCount = uint32_t(desc.vertex_bindings.size());
  vi.pVertexBindingDescriptions = desc.vertex_bindings.data();
  vi.vertexAttributeDescriptionCount = uint32_t(desc.vertex_attributes.size());
  vi.pVertexAttributeDescriptions = desc.vertex_attributes.data();
  auto ia = vk_struct<VkPipelineInputAssemblyStateCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO);
  ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  auto vp = vk_struct<VkPipelineViewportStateCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO);
  vp.viewportCount = 1;
  vp.scissorCount = 1;
  auto rs = vk_struct<VkPipelineRasterizationStateCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO);
  rs.depthClampEnable = desc.depth_clamp ? VK_TRUE : VK_FALSE;
  rs.polygonMode = VK_POLYGON_MODE_FILL;
  rs.cullMode = VK_CULL_MODE_NONE;
  rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  rs.lineWidth = 1.0f;
  auto ms = vk_struct<VkPipelineMultisampleStateCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO);
  ms.rasterizationSamples = desc.samples;
  const VkSampleMask mask = desc.sample_mask;
  if (desc.sample_mask != ~0u) ms.pSampleMask = &mask;
  VkPipelineDepthStencilStateCreateInfo ds = desc.depth_stencil;
  ds.sType = VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO;
  const std::vector<VkPipelineColorBlendAttachmentState> atts(desc.color_count, desc.blend);
  const std::vector<VkFormat> formats(desc.color_count, desc.color_format);
  auto cb = vk_struct<VkPipelineColorBlendStateCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO);
  cb.attachmentCount = desc.color_count;
  cb.pAttachments = atts.data();
  std::vector<VkDynamicState> dyn = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  dyn.insert(dyn.end(), desc.extra_dynamic.begin(), desc.extra_dynamic.end());
  auto dy = vk_struct<VkPipelineDynamicStateCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO);
  dy.dynamicStateCount = uint32_t(dyn.size());
  dy.pDynamicStates = dyn.data();
  auto ri = vk_struct<VkPipelineRenderingCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO);
  ri.colorAttachmentCount = desc.color_count;
  ri.pColorAttachmentFormats = formats.data();
  ri.depthAttachmentFormat = desc.depth_format;
  ri.stencilAttachmentFormat = desc.stencil_format;
  auto gi = vk_struct<VkGraphicsPipelineCreateInfo>(VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO);
  gi.pNext = &ri;
  gi.stageCount = stage_count;
  gi.pStages = st;
  gi.pVertexInputState = &vi;
  gi.pInputAssemblyState = &ia;
  gi.pViewportState = &vp;
  gi.pRasterizationState = &rs;
  gi.pMultisampleState = &ms;
  gi.pDepthStencilState = &ds;
  gi.pColorBlendState = &cb;
  gi.pDynamicState = &dy;
  gi.layout = desc.layout;
  VkPipeline p = VK_NULL_HANDLE;
  POLYVOL_VK_CHECK(vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &gi, nullptr, &p));
  return p;
}

Result<VkPipeline> create_compute_pipeline(VkDevice device, std::span<const uint32_t> spirv, VkPipelineLayout layout) {
  Result<VkShaderModule> m = create_shader_module(device, spirv);
  if (!m) return m.error();
  Modules mods{device, {m.value(), VK_NULL_HANDLE}};
  auto ci = vk_struct<VkComputePipelineCreateInfo>(VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO);
  ci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  ci.stage.module = mods.m[0];
  ci.stage.pName = "main";
  ci.layout = layout;
  VkPipeline p = VK_NULL_HANDLE;
  POLYVOL_VK_CHECK(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &ci, nullptr, &p));
  return p;
}

Result<OwnedSetLayout> create_set_layout(VkDevice device, std::span<const VkDescriptorType> types,
                                         VkShaderStageFlags stages) {
  std::vector<VkDescriptorSetLayoutBinding> b(types.size());
  for (uint32_t i = 0; i < types.size(); ++i) b[i] = {i, types[i], 1, stages, nullptr};
  auto li = vk_struct<VkDescriptorSetLayoutCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO);
  li.bindingCount = uint32_t(b.size());
  li.pBindings = b.data();
  VkDescriptorSetLayout l = VK_NULL_HANDLE;
  POLYVOL_VK_CHECK(vkCreateDescriptorSetLayout(device, &li, nullptr, &l));
  return OwnedSetLayout(device, l);
}

Result<OwnedPipelineLayout> create_pipeline_layout(VkDevice device, std::span<const VkDescriptorSetLayout> sets,
                                                   VkShaderStageFlags push_stages, uint32_t push_bytes) {
  const VkPushConstantRange pc{push_stages, 0, push_bytes};
  auto pli = vk_struct<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
  pli.setLayoutCount = uint32_t(sets.size());
  pli.pSetLayouts = sets.data();
  pli.pushConstantRangeCount = push_bytes ? 1u : 0u;
  pli.pPushConstantRanges = push_bytes ? &pc : nullptr;
  VkPipelineLayout l = VK_NULL_HANDLE;
  POLYVOL_VK_CHECK(vkCreatePipelineLayout(device, &pli, nullptr, &l));
  return OwnedPipelineLayout(device, l);
}

Result<ComputeLayouts> create_compute_layouts(VkDevice device, std::span<const VkDescriptorType> types,
                                              uint32_t push_bytes) {
  Result<OwnedSetLayout> sl = create_set_layout(device, types, VK_SHADER_STAGE_COMPUTE_BIT);
  if (!sl) return sl.error();
  ComputeLayouts out{std::move(sl).value(), {}};
  const VkDescriptorSetLayout set = out.set.get();
  Result<OwnedPipelineLayout> pl = create_pipeline_layout(device, {&set, 1}, VK_SHADER_STAGE_COMPUTE_BIT, push_bytes);
  if (!pl) return pl.error();
  out.pipeline = std::move(pl).value();
  return out;
}

Result<OwnedDescriptorPool> create_descriptor_pool(VkDevice device, uint32_t max_sets,
                                                   std::span<const VkDescriptorPoolSize> sizes) {
  auto pi = vk_struct<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
  pi.maxSets = max_sets;
  pi.poolSizeCount = uint32_t(sizes.size());
  pi.pPoolSizes = sizes.data();
  VkDescriptorPool p = VK_NULL_HANDLE;
  POLYVOL_VK_CHECK(vkCreateDescriptorPool(device, &pi, nullptr, &p));
  return OwnedDescriptorPool(device, p);
}

Result<OwnedPipeline> owned(VkDevice device, Result<VkPipeline> pipeline) {
  if (!pipeline) return pipeline.error();
  return OwnedPipeline(device, *pipeline);
}

Result<VkDescriptorSet> allocate_set(VkDevice device, VkDescriptorPool pool, VkDescriptorSetLayout layout) {
  auto ai = vk_struct<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
  ai.descriptorPool = pool;
  ai.descriptorSetCount = 1;
  ai.pSetLayouts = &layout;
  VkDescriptorSet s = VK_NULL_HANDLE;
  POLYVOL_VK_CHECK(vkAllocateDescriptorSets(device, &ai, &s));
  return s;
}

void write_set(VkDevice device, VkDescriptorSet set, std::span<const DescriptorWrite> writes, uint32_t first_binding) {
  std::vector<VkWriteDescriptorSet> w(writes.size());
  for (std::size_t i = 0; i < writes.size(); ++i) {
    const DescriptorWrite& d = writes[i];
    const bool image = d.type == VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER || d.type == VK_DESCRIPTOR_TYPE_STORAGE_IMAGE ||
                       d.type == VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE || d.type == VK_DESCRIPTOR_TYPE_SAMPLER;
    w[i] = vk_struct<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET);
    w[i].dstSet = set;
    w[i].dstBinding = first_binding + uint32_t(i);
    w[i].descriptorCount = 1;
    w[i].descriptorType = d.type;
    w[i].pImageInfo = image ? &d.image : nullptr;
    w[i].pBufferInfo = image ? nullptr : &d.buffer;
  }
  vkUpdateDescriptorSets(device, uint32_t(w.size()), w.data(), 0, nullptr);
}

void write_sampler(VkDevice device, VkDescriptorSet set, uint32_t binding, VkSampler sampler, VkImageView view) {
  const DescriptorWrite w{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, {}, {sampler, view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}};
  write_set(device, set, {&w, 1}, binding);
}

Result<VkCommandBuffer> allocate_command_buffer(VkDevice device, VkCommandPool pool) {
  auto ai = vk_struct<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
  ai.commandPool = pool;
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  VkCommandBuffer cb = VK_NULL_HANDLE;
  POLYVOL_VK_CHECK(vkAllocateCommandBuffers(device, &ai, &cb));
  return cb;
}

void set_viewport(VkCommandBuffer cmd, float w, float h, VkExtent2D scissor) {
  VkViewport v{0.0f, 0.0f, w, h, 0.0f, 1.0f};
  VkRect2D sc{{0, 0}, scissor};
  vkCmdSetViewport(cmd, 0, 1, &v);
  vkCmdSetScissor(cmd, 0, 1, &sc);
}

void begin_color_rendering(VkCommandBuffer cmd, std::initializer_list<VkImageView> views, VkExtent2D extent,
                           bool load) {
  VkRenderingAttachmentInfo ca[2]{};
  uint32_t n = 0;
  for (VkImageView v : views) {
    ca[n] = vk_struct<VkRenderingAttachmentInfo>(VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO);
    ca[n].imageView = v;
    ca[n].imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    ca[n].loadOp = load ? VK_ATTACHMENT_LOAD_OP_LOAD : VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    ca[n].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    ++n;
  }
  auto ri = vk_struct<VkRenderingInfo>(VK_STRUCTURE_TYPE_RENDERING_INFO);
  ri.renderArea = {{0, 0}, extent};
  ri.layerCount = 1;
  ri.colorAttachmentCount = n;
  ri.pColorAttachments = ca;
  vkCmdBeginRendering(cmd, &ri);
  set_viewport(cmd, float(extent.width), float(extent.height), extent);
}

}  // namespace media::vk
