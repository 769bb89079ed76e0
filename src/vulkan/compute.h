// SPDX-License-Identifier: Apache-2.0
// Small RAII helpers for compute work on a HeadlessDevice: what the GPU-vs-CPU tests, the GPU
// benchmarks and tools need, nothing an engine would use (engines record into their own command
// buffers through include/media/vulkan/).
//
//   Buffer          host-visible, host-coherent, persistently mapped buffer (storage by default,
//                   or uniform); upload / download.
//   SampledImage    a 2D-array image (RGBA32F, RGBA16F, R32F, R16F) with its own sampler:
//                   linear (or nearest) filter, clamp-to-edge, normalised coordinates, no mips.
//                   Uploaded through a staging buffer, left in SHADER_READ_ONLY_OPTIMAL.
//   ComputePipeline a compute pipeline from SPIR-V words (polyvol_embed_spirv headers), one
//                   descriptor set whose binding i has the type bindings[i] (storage buffer,
//                   uniform buffer or combined image sampler), optional push constants; bind
//                   resources, then dispatch (record + submit + wait) or record() into a caller's
//                   command buffer.
// Every create/upload/dispatch returns media::Result; destruction is silent under validation.
// The objects keep a pointer to their HeadlessDevice, which must outlive them.
//
// LUT helpers: pack_medium_lut_rgba / upload_medium_lut turn a MediumLut into the sampler2DArray
// layout described in media/gpu_structs.h, and make_gpu_medium fills the GPU medium (a light's
// GPU form: media::vk::pack_gpu_light, media/vulkan/light.h).
#ifndef POLYVOL_VULKAN_COMPUTE_H
#define POLYVOL_VULKAN_COMPUTE_H

#include <cstdint>
#include <span>
#include <vector>

#include "headless.h"
#include "vk_util.h"
#include "media/gpu_structs.h"
#include "media/tables/medium_lut.h"

namespace media::vk {

class Buffer {
 public:
  static constexpr VkBufferUsageFlags default_usage =
      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  static Result<Buffer> create(HeadlessDevice& device, VkDeviceSize bytes, VkBufferUsageFlags usage = default_usage);
  // create + upload in one call.
  template <class T>
  static Result<Buffer> create_from(HeadlessDevice& device, std::span<const T> data,
                                    VkBufferUsageFlags usage = default_usage);

  Buffer() = default;

  VkBuffer handle() const { return buf_.buffer; }
  VkDeviceSize size() const { return buf_.size; }
  void* mapped() const { return buf_.mapped; }

  // Copy bytes in/out of the mapping (unsupported error if the range exceeds size()).  Call
  // download only after the work that wrote the buffer has completed (dispatch() waits).
  Result<void> upload(const void* data, VkDeviceSize bytes, VkDeviceSize offset = 0);
  Result<void> download(void* data, VkDeviceSize bytes, VkDeviceSize offset = 0) const;
  template <class T>
  Result<void> upload(std::span<const T> data, VkDeviceSize offset = 0) {
    return upload(data.data(), data.size_bytes(), offset);
  }
  template <class T>
  Result<std::vector<T>> download_vector(std::size_t count, VkDeviceSize offset = 0) const {
    std::vector<T> v(count);
    Result<void> r = download(v.data(), count * sizeof(T), offset);
    if (!r) return r.error();
    return v;
  }

 private:
  OwnedBuffer buf_;  // move-only: so is Buffer
};

enum class TexelFormat { r32f, rgba32f, r16f, rgba16f };
// Components per texel and the VkFormat.
uint32_t components(TexelFormat f);
VkFormat vk_format(TexelFormat f);

struct ImageDesc {
  uint32_t width = 1, height = 1, layers = 1;
  TexelFormat format = TexelFormat::rgba32f;
  VkFilter filter = VK_FILTER_LINEAR;  // the sampler's mag/min filter (mipmaps: none)
};

class SampledImage {
 public:
  // texels: width·height·layers·components(format) floats, layout [layer][row][column][component];
  // converted to binary16 (round to nearest even, media/half.h) for the 16-bit formats.  Linear
  // filtering of a format the device cannot filter is an ErrorCode::unsupported error.
  static Result<SampledImage> create(HeadlessDevice& device, const ImageDesc& desc, std::span<const float> texels);

  SampledImage() = default;
  SampledImage(SampledImage&& o) noexcept { *this = std::move(o); }
  SampledImage& operator=(SampledImage&& o) noexcept;
  SampledImage(const SampledImage&) = delete;
  SampledImage& operator=(const SampledImage&) = delete;
  ~SampledImage() { reset(); }

  VkImage image() const { return img_.image; }
  VkImageView view() const { return img_.view; }
  VkSampler sampler() const { return sampler_; }
  const ImageDesc& desc() const { return desc_; }

 private:
  void reset();  // the sampler (the image owns itself)
  ImageDesc desc_;
  OwnedImage img_;
  VkSampler sampler_ = VK_NULL_HANDLE;
};

class ComputePipeline {
 public:
  // bindings[i]: the descriptor type of binding i of set 0 (VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
  // _UNIFORM_BUFFER or _COMBINED_IMAGE_SAMPLER).  push_constant_bytes: size of the shader's push
  // constant block (0: none; a multiple of 4).  Specialisation constants: none.
  static Result<ComputePipeline> create(HeadlessDevice& device, std::span<const uint32_t> spirv,
                                        std::vector<VkDescriptorType> bindings, uint32_t push_constant_bytes = 0);

  ComputePipeline() = default;
  ComputePipeline(ComputePipeline&&) noexcept = default;
  ComputePipeline& operator=(ComputePipeline&&) noexcept = default;
  ComputePipeline(const ComputePipeline&) = delete;
  ComputePipeline& operator=(const ComputePipeline&) = delete;

  // Write binding `binding` of the set (whole buffer / the image with its sampler).  Not while a
  // dispatch using the set is in flight.
  Result<void> bind(uint32_t binding, const Buffer& buffer);
  Result<void> bind(uint32_t binding, const SampledImage& image);

  // Bind pipeline + set, push constants, dispatch, then a compute-write → host-read barrier.
  void record(VkCommandBuffer cb, uint32_t groups_x, uint32_t groups_y = 1, uint32_t groups_z = 1,
              const void* push = nullptr, uint32_t push_bytes = 0) const;
  // record() into a fresh command buffer, submit, wait.
  Result<void> dispatch(uint32_t groups_x, uint32_t groups_y = 1, uint32_t groups_z = 1, const void* push = nullptr,
                        uint32_t push_bytes = 0);
  template <class P>
  Result<void> dispatch_with(const P& push, uint32_t groups_x, uint32_t groups_y = 1, uint32_t groups_z = 1) {
    return dispatch(groups_x, groups_y, groups_z, &push, uint32_t(sizeof(P)));
  }

  VkPipeline pipeline() const { return pipeline_.get(); }
  VkPipelineLayout layout() const { return layout_.get(); }
  VkDescriptorSet descriptor_set() const { return set_; }

 private:
  // Destroyed in reverse order: the pool (which frees the set), the pipeline, its layouts.
  HeadlessDevice* device_ = nullptr;
  std::vector<VkDescriptorType> bindings_;
  uint32_t push_bytes_ = 0;
  OwnedSetLayout set_layout_;
  OwnedPipelineLayout layout_;
  OwnedPipeline pipeline_;
  OwnedDescriptorPool pool_;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
};

// ---- medium-only table on the GPU (layout: media/gpu_structs.h, GpuMedium) ---------------------

// The texels of `lut` as RGBA layers: array layer L·((terms + 3)/4) + i/4 holds term i of table
// layer L in component i%4; [layer][iz][ix][rgba].  Returns the array-layer count in *layers.
std::vector<float> pack_medium_lut_rgba(const MediumLut& lut, uint32_t* layers);
// pack + SampledImage::create (rgba32f, or rgba16f when the table is fp16: the values are
// already binary16-exact, so the conversion is lossless).
Result<SampledImage> upload_medium_lut(HeadlessDevice& device, const MediumLut& lut, VkFilter filter = VK_FILTER_LINEAR);
// The GpuMedium of a medium (lut: its table's constants, or nullptr for a medium without one):
// media::gpu_medium_from (media/gpu_medium.h), the converter the renderer's create_medium uses.
// ErrorCode::unsupported for more than MEDIA_GPU_MAX_TERMS terms or a tabulated phase term.
// flags: GpuMedium::lut_layout.w (e.g. MEDIA_GPU_LUT_MANUAL_BILINEAR).
Result<gpu::GpuMedium> make_gpu_medium(const Medium& medium, const MediumLut* lut = nullptr, int flags = 0);

// ---- template definitions ------------------------------------------------------------------------

template <class T>
Result<Buffer> Buffer::create_from(HeadlessDevice& device, std::span<const T> data, VkBufferUsageFlags usage) {
  Result<Buffer> b = create(device, data.size_bytes() > 0 ? data.size_bytes() : 4, usage);
  if (!b) return b;
  Buffer buf = std::move(b).value();
  Result<void> r = buf.upload(data);
  if (!r) return r.error();
  return buf;
}

}  // namespace media::vk

#endif  // POLYVOL_VULKAN_COMPUTE_H
