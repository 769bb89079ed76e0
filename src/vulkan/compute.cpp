// SPDX-License-Identifier: Apache-2.0
// RAII compute helpers (see compute.h).
#include "compute.h"

#include <cstring>
#include <utility>

#include "media/half.h"

namespace media::vk {

// ---- Buffer --------------------------------------------------------------------------------------

Result<Buffer> Buffer::create(HeadlessDevice& device, VkDeviceSize bytes, VkBufferUsageFlags usage) {
  Result<OwnedBuffer> r = OwnedBuffer::host(device.physical_device(), device.device(), bytes, usage);
  if (!r) return r.error();
  Buffer b;
  b.buf_ = std::move(r).value();
  return b;
}

Result<bool> Buffer::upload(const void* data, VkDeviceSize bytes, VkDeviceSize offset) {
  if (!buf_.mapped || offset + bytes > buf_.size) {
    return Error{ErrorCode::unsupported, "Buffer::upload: " + std::to_string(bytes) + " bytes at offset " +
                                             std::to_string(offset) + " exceed the buffer's " +
                                             std::to_string(buf_.size)};
  }
  std::memcpy(static_cast<char*>(buf_.mapped) + offset, data, bytes);
  return true;
}

Result<bool> Buffer::download(void* data, VkDeviceSize bytes, VkDeviceSize offset) const {
  if (!buf_.mapped || offset + bytes > buf_.size) {
    return Error{ErrorCode::unsupported, "Buffer::download: " + std::to_string(bytes) + " bytes at offset " +
                                             std::to_string(offset) + " exceed the buffer's " +
                                             std::to_string(buf_.size)};
  }
  std::memcpy(data, static_cast<const char*>(buf_.mapped) + offset, bytes);
  return true;
}

// ---- SampledImage --------------------------------------------------------------------------------

uint32_t components(TexelFormat f) { return f == TexelFormat::r32f || f == TexelFormat::r16f ? 1u : 4u; }

VkFormat vk_format(TexelFormat f) {
  switch (f) {
    case TexelFormat::r32f: return VK_FORMAT_R32_SFLOAT;
    case TexelFormat::rgba32f: return VK_FORMAT_R32G32B32A32_SFLOAT;
    case TexelFormat::r16f: return VK_FORMAT_R16_SFLOAT;
    case TexelFormat::rgba16f: return VK_FORMAT_R16G16B16A16_SFLOAT;
  }
  return VK_FORMAT_UNDEFINED;
}

Result<SampledImage> SampledImage::create(HeadlessDevice& device, const ImageDesc& desc, std::span<const float> texels) {
  const std::size_t count = std::size_t(desc.width) * desc.height * desc.layers * components(desc.format);
  if (texels.size() != count || count == 0) {
    return Error{ErrorCode::invalid_data, "SampledImage::create: texels.size() = " + std::to_string(texels.size()) +
                                              ", expected width*height*layers*components = " + std::to_string(count)};
  }
  const VkFormat format = vk_format(desc.format);
  VkFormatProperties fp;
  vkGetPhysicalDeviceFormatProperties(device.physical_device(), format, &fp);
  VkFormatFeatureFlags need = VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT | VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
  if (desc.filter == VK_FILTER_LINEAR) need |= VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
  if ((fp.optimalTilingFeatures & need) != need) {
    return Error{ErrorCode::unsupported, "SampledImage::create: " + device.device_name() +
                                             " cannot sample (or linearly filter) VkFormat " +
                                             std::to_string(int(format)) + " with optimal tiling"};
  }
  const bool half = desc.format == TexelFormat::r16f || desc.format == TexelFormat::rgba16f;
  const VkDeviceSize bytes = VkDeviceSize(count) * (half ? 2 : 4);

  SampledImage img;
  img.desc_ = desc;
  VkDevice d = device.device();
  ImageSpec spec;
  spec.format = format;
  spec.extent = {desc.width, desc.height};
  spec.layers = desc.layers;
  spec.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  spec.view_type = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
  Result<OwnedImage> im = OwnedImage::create(device.physical_device(), d, spec);
  if (!im) return im.error();
  img.img_ = std::move(im).value();

  // Staging upload.
  Result<Buffer> staging = Buffer::create(device, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  if (!staging) return staging.error();
  Buffer st = std::move(staging).value();
  if (half) {
    auto* dst = static_cast<std::uint16_t*>(st.mapped());
    for (std::size_t i = 0; i < count; ++i) dst[i] = float_to_half_bits(texels[i]);
  } else {
    std::memcpy(st.mapped(), texels.data(), bytes);
  }
  VkImage image = img.img_.image;
  VkBuffer src = st.handle();
  Result<bool> copied = device.submit_and_wait([&](VkCommandBuffer cb) {
    image_barrier(cb, image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                  VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  desc.layers);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, desc.layers};
    region.imageExtent = {desc.width, desc.height, 1};
    vkCmdCopyBufferToImage(cb, src, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    image_barrier(cb, image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                  VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_READ_BIT,
                  desc.layers);
  });
  if (!copied) return copied.error();

  VkSamplerCreateInfo si{};
  si.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO;
  si.magFilter = desc.filter;
  si.minFilter = desc.filter;
  si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  si.addressModeU = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  si.addressModeV = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  si.minLod = 0.0f;
  si.maxLod = 0.0f;
  si.unnormalizedCoordinates = VK_FALSE;
  if (VkResult r = vkCreateSampler(d, &si, nullptr, &img.sampler_); r != VK_SUCCESS) {
    return vulkan_error("vkCreateSampler", r);
  }
  return img;
}

SampledImage& SampledImage::operator=(SampledImage&& o) noexcept {
  if (this != &o) {
    reset();
    desc_ = o.desc_;
    img_ = std::move(o.img_);
    sampler_ = std::exchange(o.sampler_, VK_NULL_HANDLE);
  }
  return *this;
}

void SampledImage::reset() {
  if (sampler_ != VK_NULL_HANDLE) vkDestroySampler(img_.device, sampler_, nullptr);
  sampler_ = VK_NULL_HANDLE;
  img_.reset();
}

// ---- ComputePipeline -----------------------------------------------------------------------------

Result<ComputePipeline> ComputePipeline::create(HeadlessDevice& device, std::span<const uint32_t> spirv,
                                                std::vector<VkDescriptorType> bindings, uint32_t push_constant_bytes) {
  if (spirv.empty()) return Error{ErrorCode::invalid_data, "ComputePipeline::create: empty SPIR-V"};
  if (push_constant_bytes % 4 != 0 || push_constant_bytes > device.properties().limits.maxPushConstantsSize) {
    return Error{ErrorCode::unsupported, "ComputePipeline::create: push_constant_bytes = " +
                                             std::to_string(push_constant_bytes) +
                                             " (must be a multiple of 4 and <= maxPushConstantsSize)"};
  }
  ComputePipeline p;
  p.device_ = &device;
  p.bindings_ = std::move(bindings);
  p.push_bytes_ = push_constant_bytes;
  VkDevice d = device.device();

  VkShaderModuleCreateInfo mi{};
  mi.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
  mi.codeSize = spirv.size_bytes();
  mi.pCode = spirv.data();
  if (VkResult r = vkCreateShaderModule(d, &mi, nullptr, &p.module_); r != VK_SUCCESS) {
    return vulkan_error("vkCreateShaderModule", r);
  }

  std::vector<VkDescriptorSetLayoutBinding> lb(p.bindings_.size());
  std::vector<VkDescriptorPoolSize> sizes;
  for (std::size_t i = 0; i < p.bindings_.size(); ++i) {
    lb[i].binding = uint32_t(i);
    lb[i].descriptorType = p.bindings_[i];
    lb[i].descriptorCount = 1;
    lb[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    bool merged = false;
    for (VkDescriptorPoolSize& s : sizes) {
      if (s.type == p.bindings_[i]) {
        ++s.descriptorCount;
        merged = true;
      }
    }
    if (!merged) sizes.push_back({p.bindings_[i], 1});
  }
  VkDescriptorSetLayoutCreateInfo li{};
  li.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
  li.bindingCount = uint32_t(lb.size());
  li.pBindings = lb.data();
  if (VkResult r = vkCreateDescriptorSetLayout(d, &li, nullptr, &p.set_layout_); r != VK_SUCCESS) {
    return vulkan_error("vkCreateDescriptorSetLayout", r);
  }
  VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_constant_bytes};
  VkPipelineLayoutCreateInfo pli{};
  pli.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  pli.setLayoutCount = 1;
  pli.pSetLayouts = &p.set_layout_;
  pli.pushConstantRangeCount = push_constant_bytes > 0 ? 1u : 0u;
  pli.pPushConstantRanges = &range;
  if (VkResult r = vkCreatePipelineLayout(d, &pli, nullptr, &p.layout_); r != VK_SUCCESS) {
    return vulkan_error("vkCreatePipelineLayout", r);
  }
  VkComputePipelineCreateInfo ci{};
  ci.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
  ci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  ci.stage.module = p.module_;
  ci.stage.pName = "main";
  ci.layout = p.layout_;
  if (VkResult r = vkCreateComputePipelines(d, VK_NULL_HANDLE, 1, &ci, nullptr, &p.pipeline_); r != VK_SUCCESS) {
    return vulkan_error("vkCreateComputePipelines", r);
  }
  if (!sizes.empty()) {
    VkDescriptorPoolCreateInfo dpi{};
    dpi.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    dpi.maxSets = 1;
    dpi.poolSizeCount = uint32_t(sizes.size());
    dpi.pPoolSizes = sizes.data();
    if (VkResult r = vkCreateDescriptorPool(d, &dpi, nullptr, &p.pool_); r != VK_SUCCESS) {
      return vulkan_error("vkCreateDescriptorPool", r);
    }
    VkDescriptorSetAllocateInfo ai{};
    ai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    ai.descriptorPool = p.pool_;
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &p.set_layout_;
    if (VkResult r = vkAllocateDescriptorSets(d, &ai, &p.set_); r != VK_SUCCESS) {
      return vulkan_error("vkAllocateDescriptorSets", r);
    }
  }
  return p;
}

ComputePipeline& ComputePipeline::operator=(ComputePipeline&& o) noexcept {
  if (this != &o) {
    reset();
    device_ = std::exchange(o.device_, nullptr);
    bindings_ = std::move(o.bindings_);
    push_bytes_ = o.push_bytes_;
    module_ = std::exchange(o.module_, VK_NULL_HANDLE);
    set_layout_ = std::exchange(o.set_layout_, VK_NULL_HANDLE);
    layout_ = std::exchange(o.layout_, VK_NULL_HANDLE);
    pipeline_ = std::exchange(o.pipeline_, VK_NULL_HANDLE);
    pool_ = std::exchange(o.pool_, VK_NULL_HANDLE);
    set_ = std::exchange(o.set_, VK_NULL_HANDLE);
  }
  return *this;
}

void ComputePipeline::reset() {
  if (!device_) return;
  VkDevice d = device_->device();
  if (pool_ != VK_NULL_HANDLE) vkDestroyDescriptorPool(d, pool_, nullptr);  // frees the set
  if (pipeline_ != VK_NULL_HANDLE) vkDestroyPipeline(d, pipeline_, nullptr);
  if (layout_ != VK_NULL_HANDLE) vkDestroyPipelineLayout(d, layout_, nullptr);
  if (set_layout_ != VK_NULL_HANDLE) vkDestroyDescriptorSetLayout(d, set_layout_, nullptr);
  if (module_ != VK_NULL_HANDLE) vkDestroyShaderModule(d, module_, nullptr);
  pool_ = VK_NULL_HANDLE;
  pipeline_ = VK_NULL_HANDLE;
  layout_ = VK_NULL_HANDLE;
  set_layout_ = VK_NULL_HANDLE;
  module_ = VK_NULL_HANDLE;
  set_ = VK_NULL_HANDLE;
  device_ = nullptr;
}

Result<bool> ComputePipeline::bind(uint32_t binding, const Buffer& buffer) {
  if (binding >= bindings_.size() || (bindings_[binding] != VK_DESCRIPTOR_TYPE_STORAGE_BUFFER &&
                                      bindings_[binding] != VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER)) {
    return Error{ErrorCode::invalid_data,
                 "ComputePipeline::bind: binding " + std::to_string(binding) + " is not a buffer binding"};
  }
  VkDescriptorBufferInfo bi{buffer.handle(), 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet w{};
  w.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
  w.dstSet = set_;
  w.dstBinding = binding;
  w.descriptorCount = 1;
  w.descriptorType = bindings_[binding];
  w.pBufferInfo = &bi;
  vkUpdateDescriptorSets(device_->device(), 1, &w, 0, nullptr);
  return true;
}

Result<bool> ComputePipeline::bind(uint32_t binding, const SampledImage& image) {
  if (binding >= bindings_.size() || bindings_[binding] != VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER) {
    return Error{ErrorCode::invalid_data,
                 "ComputePipeline::bind: binding " + std::to_string(binding) + " is not a combined image sampler"};
  }
  VkDescriptorImageInfo ii{image.sampler(), image.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  VkWriteDescriptorSet w{};
  w.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
  w.dstSet = set_;
  w.dstBinding = binding;
  w.descriptorCount = 1;
  w.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  w.pImageInfo = &ii;
  vkUpdateDescriptorSets(device_->device(), 1, &w, 0, nullptr);
  return true;
}

void ComputePipeline::record(VkCommandBuffer cb, uint32_t gx, uint32_t gy, uint32_t gz, const void* push,
                             uint32_t push_bytes) const {
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
  if (set_ != VK_NULL_HANDLE) {
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set_, 0, nullptr);
  }
  if (push && push_bytes > 0) vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes, push);
  vkCmdDispatch(cb, gx, gy, gz);
  memory_barrier(cb, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                 VK_ACCESS_2_HOST_READ_BIT);
}

Result<bool> ComputePipeline::dispatch(uint32_t gx, uint32_t gy, uint32_t gz, const void* push, uint32_t push_bytes) {
  if (push_bytes != push_bytes_ && push) {
    return Error{ErrorCode::invalid_data, "ComputePipeline::dispatch: push constants of " + std::to_string(push_bytes) +
                                              " bytes, the layout declares " + std::to_string(push_bytes_)};
  }
  return device_->submit_and_wait([&](VkCommandBuffer cb) { record(cb, gx, gy, gz, push, push_bytes); });
}

// ---- medium-only table ---------------------------------------------------------------------------

std::vector<float> pack_medium_lut_rgba(const MediumLut& lut, uint32_t* layers) {
  if (layers) *layers = uint32_t(lut.rgba_array_layers());
  return lut.pack_rgba();
}

Result<SampledImage> upload_medium_lut(HeadlessDevice& device, const MediumLut& lut, VkFilter filter) {
  uint32_t layers = 0;
  const std::vector<float> texels = pack_medium_lut_rgba(lut, &layers);
  ImageDesc desc;
  desc.width = uint32_t(lut.nx());
  desc.height = uint32_t(lut.nz());
  desc.layers = layers;
  desc.format = lut.precision() == LutPrecision::f16 ? TexelFormat::rgba16f : TexelFormat::rgba32f;
  desc.filter = filter;
  return SampledImage::create(device, desc, texels);
}

Result<gpu::GpuMedium> make_gpu_medium(const Medium& medium, const MediumLut* lut, int flags) {
  gpu::GpuMedium g{};
  const std::size_t nt = medium.terms().size();
  if (nt > MEDIA_GPU_MAX_TERMS) {
    return Error{ErrorCode::unsupported, "make_gpu_medium: " + std::to_string(nt) + " phase terms, the GPU layout holds " +
                                             std::to_string(MEDIA_GPU_MAX_TERMS)};
  }
  const Rgb st = medium.sigma_t();
  g.sigma_t = glm::vec4(float(st.r), float(st.g), float(st.b), 0.0f);
  const bool gw = medium.mode() == PhaseMode::gameworks;
  for (std::size_t i = 0; i < nt; ++i) {
    const PhaseTerm& t = medium.terms()[i];
    const PhaseFunction& p = t.phase;
    int type = -1;
    glm::vec4 params(0.0f);
    switch (p.type) {
      case PhaseType::isotropic: type = gw ? MEDIA_GPU_PHASE_GAMEWORKS_ISOTROPIC : MEDIA_GPU_PHASE_ISOTROPIC; break;
      case PhaseType::rayleigh: type = gw ? MEDIA_GPU_PHASE_GAMEWORKS_RAYLEIGH : MEDIA_GPU_PHASE_RAYLEIGH; break;
      case PhaseType::henyey_greenstein:
        type = gw ? MEDIA_GPU_PHASE_GAMEWORKS_HG : MEDIA_GPU_PHASE_HG;
        params.x = float(p.g);
        break;
      case PhaseType::cornette_shanks:
        type = MEDIA_GPU_PHASE_CORNETTE_SHANKS;
        params.x = float(p.g);
        break;
      case PhaseType::draine:
        type = MEDIA_GPU_PHASE_DRAINE;
        params = glm::vec4(float(p.g), float(p.alpha), 0.0f, 0.0f);
        break;
      case PhaseType::mie_hazy: type = gw ? MEDIA_GPU_PHASE_GAMEWORKS_MIE_HAZY : MEDIA_GPU_PHASE_MIE_HAZY; break;
      case PhaseType::mie_murky: type = gw ? MEDIA_GPU_PHASE_GAMEWORKS_MIE_MURKY : MEDIA_GPU_PHASE_MIE_MURKY; break;
      case PhaseType::jendersie_deon: {
        double ghg, gd, a, wd;
        kernels::jendersie_deon_params(p.diameter_um, ghg, gd, a, wd);
        type = MEDIA_GPU_PHASE_HG_DRAINE_MIX;
        params = glm::vec4(float(ghg), float(gd), float(a), float(wd));
        break;
      }
      case PhaseType::tabulated: break;
    }
    if (type < 0) {
      return Error{ErrorCode::unsupported,
                   "make_gpu_medium: terms[" + std::to_string(i) + "] has a tabulated phase (not on the GPU yet)"};
    }
    g.term_sigma_s[i] = glm::vec4(float(t.sigma_s.r), float(t.sigma_s.g), float(t.sigma_s.b), float(type));
    g.term_params[i] = params;
  }
  g.lut_layout = glm::ivec4(int(nt), 0, (int(nt) + 3) / 4, flags);
  if (lut) {
    g.lut_shape = glm::vec4(float(lut->peak_width()), float(lut->back_peak_width()), float(lut->nx()), float(lut->nz()));
    g.lut_layout.y = lut->layers();
    if (lut->filter() == LutFilter::catmull_rom) g.lut_layout.w |= MEDIA_GPU_LUT_CATMULL_ROM;
  }
  return g;
}

gpu::GpuPointLight make_gpu_point_light(const PointLight& light) {
  gpu::GpuPointLight g{};
  g.position = glm::vec4(glm::vec3(light.position), float(light.min_distance));
  g.intensity = glm::vec4(float(light.intensity.r), float(light.intensity.g), float(light.intensity.b), 0.0f);
  return g;
}

}  // namespace media::vk
