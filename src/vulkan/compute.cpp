// SPDX-License-Identifier: Apache-2.0
// RAII compute helpers (see compute.h).
#include "compute.h"

#include <algorithm>

#include <cstring>
#include <utility>

#include "media/gpu_medium.h"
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

Result<void> Buffer::upload(const void* data, VkDeviceSize bytes, VkDeviceSize offset) {
  if (!buf_.mapped || offset + bytes > buf_.size) {
    return Error{ErrorCode::unsupported, "Buffer::upload: " + std::to_string(bytes) + " bytes at offset " +
                                             std::to_string(offset) + " exceed the buffer's " +
                                             std::to_string(buf_.size)};
  }
  std::memcpy(static_cast<char*>(buf_.mapped) + offset, data, bytes);
  return {};
}

Result<void> Buffer::download(void* data, VkDeviceSize bytes, VkDeviceSize offset) const {
  if (!buf_.mapped || offset + bytes > buf_.size) {
    return Error{ErrorCode::unsupported, "Buffer::download: " + std::to_string(bytes) + " bytes at offset " +
                                             std::to_string(offset) + " exceed the buffer's " +
                                             std::to_string(buf_.size)};
  }
  std::memcpy(data, static_cast<const char*>(buf_.mapped) + offset, bytes);
  return {};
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
  Result<void> copied = device.submit_and_wait([&](VkCommandBuffer cb) {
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
  POLYVOL_VK_CHECK(vkCreateSampler(d, &si, nullptr, &img.sampler_));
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
  const VkDevice d = device.device();
  std::vector<VkDescriptorPoolSize> sizes;  // one entry per descriptor type
  for (VkDescriptorType t : p.bindings_) {
    auto same = std::find_if(sizes.begin(), sizes.end(), [t](const VkDescriptorPoolSize& s) { return s.type == t; });
    if (same != sizes.end()) {
      ++same->descriptorCount;
    } else {
      sizes.push_back({t, 1});
    }
  }
  Result<OwnedSetLayout> set_layout = create_set_layout(d, p.bindings_, VK_SHADER_STAGE_COMPUTE_BIT);
  if (!set_layout) return set_layout.error();
  p.set_layout_ = std::move(set_layout).value();
  const VkDescriptorSetLayout sl = p.set_layout_.get();
  Result<OwnedPipelineLayout> layout =
      create_pipeline_layout(d, {&sl, 1}, VK_SHADER_STAGE_COMPUTE_BIT, push_constant_bytes);
  if (!layout) return layout.error();
  p.layout_ = std::move(layout).value();
  Result<OwnedPipeline> pipeline = owned(d, create_compute_pipeline(d, spirv, p.layout_.get()));
  if (!pipeline) return pipeline.error();
  p.pipeline_ = std::move(pipeline).value();
  if (!sizes.empty()) {
    Result<OwnedDescriptorPool> pool = create_descriptor_pool(d, 1, sizes);
    if (!pool) return pool.error();
    p.pool_ = std::move(pool).value();
    Result<VkDescriptorSet> set = allocate_set(d, p.pool_.get(), sl);
    if (!set) return set.error();
    p.set_ = set.value();
  }
  return p;
}

Result<void> ComputePipeline::bind(uint32_t binding, const Buffer& buffer) {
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
  return {};
}

Result<void> ComputePipeline::bind(uint32_t binding, const SampledImage& image) {
  if (binding >= bindings_.size() || bindings_[binding] != VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER) {
    return Error{ErrorCode::invalid_data,
                 "ComputePipeline::bind: binding " + std::to_string(binding) + " is not a combined image sampler"};
  }
  write_sampler(device_->device(), set_, binding, image.sampler(), image.view());
  return {};
}

void ComputePipeline::record(VkCommandBuffer cb, uint32_t gx, uint32_t gy, uint32_t gz, const void* push,
                             uint32_t push_bytes) const {
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.get());
  if (set_ != VK_NULL_HANDLE) {
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.get(), 0, 1, &set_, 0, nullptr);
  }
  if (push && push_bytes > 0) vkCmdPushConstants(cb, layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes, push);
  vkCmdDispatch(cb, gx, gy, gz);
  memory_barrier(cb, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                 VK_ACCESS_2_HOST_READ_BIT);
}

Result<void> ComputePipeline::dispatch(uint32_t gx, uint32_t gy, uint32_t gz, const void* push, uint32_t push_bytes) {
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
  return gpu_medium_from(medium, lut ? std::optional(gpu_table_shape(*lut)) : std::nullopt, flags, "make_gpu_medium: medium");
}

}  // namespace media::vk
