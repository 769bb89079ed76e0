// SPDX-License-Identifier: Apache-2.0
// The Vulkan toolkit shared by the volume renderer (polyvol::vulkan), the headless compute
// helpers (compute.h), the scene renderer and the tests: one home for what each of them used to
// write for itself.
//
//   vulkan_error / POLYVOL_VK_CHECK  one form of a failed call: ErrorCode::vulkan, "<call> failed:
//                   <VkResult name>", the VkResult itself kept in Error::vk_result.
//   vk_struct<T>    a zeroed Vulkan struct with its sType.
//   find_memory_type  the one memory-type finder.
//   DeviceHandle (OwnedPipeline, OwnedPipelineLayout, OwnedSetLayout, OwnedDescriptorPool,
//                   OwnedSampler, OwnedCommandPool)  move-only owners of one device-level handle,
//                   with create_set_layout / create_pipeline_layout / create_descriptor_pool.
//   OwnedBuffer / OwnedImage  move-only owners of a buffer (+ memory, + mapping) and of an image
//                   (+ memory, + default view); destroyed with their device handle, so no
//                   destroy list is kept by hand.  The handles are public for recording.
//   image_barrier / memory_barrier  synchronization2 barriers of one image / of all memory.
//   GraphicsPipelineDesc / create_graphics_pipeline, create_compute_pipeline  a small builder
//                   for dynamic-rendering pipelines (no render pass) from SPIR-V words.
#ifndef POLYVOL_VULKAN_VK_UTIL_H
#define POLYVOL_VULKAN_VK_UTIL_H

#include <vulkan/vulkan.h>

#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "media/errors.h"

namespace media::vk {

// "VK_ERROR_OUT_OF_DEVICE_MEMORY" (or "VkResult(<n>)" for a code this build does not name).
std::string to_string(VkResult r);
// ErrorCode::vulkan, "<call> failed: <to_string(r)>", vk_result = r.
Error vulkan_error(std::string_view call, VkResult r);

// The function name of a call's text: "vkCreateSampler(d, &si, …)" → "vkCreateSampler".
constexpr std::string_view call_name(std::string_view call) { return call.substr(0, call.find('(')); }

// Return vulkan_error(<the call's function name>, r) from the enclosing function (returning
// Result<T> or Error) when `call` does not return VK_SUCCESS: "vkCreateSampler failed:
// VK_ERROR_OUT_OF_HOST_MEMORY", vk_result = the VkResult.
#define POLYVOL_VK_CHECK(call)                                                                       \
  do {                                                                                               \
    if (VkResult pv_r = (call); pv_r != VK_SUCCESS) {                                                \
      return ::media::vk::vulkan_error(::media::vk::call_name(#call), pv_r);                         \
    }                                                                                                \
  } while (0)

template <class T>
T vk_struct(VkStructureType type) {
  T t{};
  t.sType = type;
  return t;
}

// The first memory type allowed by type_bits that has every flag of `flags`; UINT32_MAX if none.
uint32_t find_memory_type(VkPhysicalDevice physical, uint32_t type_bits, VkMemoryPropertyFlags flags);
// Allocate memory for `req` of a type with `flags` (or, when fallback_any, of any allowed type if
// none has them); ErrorCode::unsupported naming `what` when no type fits.
Result<VkDeviceMemory> allocate_memory(VkPhysicalDevice physical, VkDevice device, const VkMemoryRequirements& req,
                                       VkMemoryPropertyFlags flags, const char* what, bool fallback_any = false);

// Move-assignment of an owner whose handles are its base H (a plain struct): frees what `to`
// holds, takes the handles of `from` and leaves `from` empty.
template <class H, class Owner>
Owner& move_handles(Owner& to, Owner& from) noexcept {
  if (&to != &from) {
    to.reset();
    static_cast<H&>(to) = std::exchange(static_cast<H&>(from), H{});
  }
  return to;
}

struct BufferHandles {
  VkDevice device = VK_NULL_HANDLE;
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  void* mapped = nullptr;
  VkDeviceSize size = 0;
};

// A buffer with its memory; host buffers are host-visible, host-coherent and persistently mapped.
class OwnedBuffer : public BufferHandles {
 public:
  // A host-visible, host-coherent, mapped buffer of `size` bytes.
  static Result<OwnedBuffer> host(VkPhysicalDevice physical, VkDevice device, VkDeviceSize size,
                                  VkBufferUsageFlags usage);
  // A device-local buffer (any memory type when the device offers no device-local one), not
  // mapped; `what` names it in the out-of-memory message.
  static Result<OwnedBuffer> device_local(VkPhysicalDevice physical, VkDevice device, VkDeviceSize size,
                                          VkBufferUsageFlags usage, const char* what);

  OwnedBuffer() = default;
  OwnedBuffer(OwnedBuffer&& o) noexcept { *this = std::move(o); }
  OwnedBuffer& operator=(OwnedBuffer&& o) noexcept { return move_handles<BufferHandles>(*this, o); }
  OwnedBuffer(const OwnedBuffer&) = delete;
  OwnedBuffer& operator=(const OwnedBuffer&) = delete;
  ~OwnedBuffer() { reset(); }
  void reset();
};

struct ImageSpec {
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkExtent2D extent{1, 1};
  uint32_t layers = 1;
  VkImageUsageFlags usage = 0;
  VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;  // of the default view
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  VkImageCreateFlags flags = 0;
  // The default view: VK_IMAGE_VIEW_TYPE_MAX_ENUM picks 2D for one layer, 2D_ARRAY for more;
  // `with_view = false` creates none (the owner makes its own views).
  VkImageViewType view_type = VK_IMAGE_VIEW_TYPE_MAX_ENUM;
  bool with_view = true;
};

struct ImageHandles {
  VkDevice device = VK_NULL_HANDLE;
  VkImage image = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
};

// An optimal-tiling 2D image (one mip level) in device-local memory (any memory type when the
// device offers no device-local one), initial layout UNDEFINED, with its default view.
class OwnedImage : public ImageHandles {
 public:
  static Result<OwnedImage> create(VkPhysicalDevice physical, VkDevice device, const ImageSpec& spec);

  OwnedImage() = default;
  OwnedImage(OwnedImage&& o) noexcept { *this = std::move(o); }
  OwnedImage& operator=(OwnedImage&& o) noexcept { return move_handles<ImageHandles>(*this, o); }
  OwnedImage(const OwnedImage&) = delete;
  OwnedImage& operator=(const OwnedImage&) = delete;
  ~OwnedImage() { reset(); }
  void reset();
};

// OwnedImage::create of a `layers`-layer image with its default view.
inline Result<OwnedImage> make_image(VkPhysicalDevice pd, VkDevice dev, VkFormat format, VkExtent2D extent,
                                     uint32_t layers, VkImageUsageFlags usage, VkImageAspectFlags aspect,
                                     VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT) {
  return OwnedImage::create(pd, dev, ImageSpec{format, extent, layers, usage, aspect, samples});
}

// An image view of an image someone else owns.
class OwnedView {
 public:
  OwnedView() = default;
  OwnedView(VkDevice d, VkImageView v) : device(d), view(v) {}
  OwnedView(OwnedView&& o) noexcept { *this = std::move(o); }
  OwnedView& operator=(OwnedView&& o) noexcept {
    if (this != &o) {
      reset();
      device = std::exchange(o.device, VK_NULL_HANDLE);
      view = std::exchange(o.view, VK_NULL_HANDLE);
    }
    return *this;
  }
  OwnedView(const OwnedView&) = delete;
  OwnedView& operator=(const OwnedView&) = delete;
  ~OwnedView() { reset(); }
  void reset() {
    if (device != VK_NULL_HANDLE && view != VK_NULL_HANDLE) vkDestroyImageView(device, view, nullptr);
    device = VK_NULL_HANDLE;
    view = VK_NULL_HANDLE;
  }

  VkDevice device = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
};

// A move-only owner of one device-level handle (a pipeline, a layout, a pool, a sampler),
// destroyed with its device by Destroy; no destroy list is kept by hand.
template <class Handle, void (*Destroy)(VkDevice, Handle)>
class DeviceHandle {
 public:
  DeviceHandle() = default;
  DeviceHandle(VkDevice d, Handle h) : device(d), handle(h) {}
  DeviceHandle(DeviceHandle&& o) noexcept { *this = std::move(o); }
  DeviceHandle& operator=(DeviceHandle&& o) noexcept {
    if (this != &o) {
      reset();
      device = std::exchange(o.device, VK_NULL_HANDLE);
      handle = std::exchange(o.handle, VK_NULL_HANDLE);
    }
    return *this;
  }
  DeviceHandle(const DeviceHandle&) = delete;
  DeviceHandle& operator=(const DeviceHandle&) = delete;
  ~DeviceHandle() { reset(); }
  void reset() {
    if (device != VK_NULL_HANDLE && handle != VK_NULL_HANDLE) Destroy(device, handle);
    device = VK_NULL_HANDLE;
    handle = VK_NULL_HANDLE;
  }
  Handle get() const { return handle; }
  explicit operator bool() const { return handle != VK_NULL_HANDLE; }

  VkDevice device = VK_NULL_HANDLE;
  Handle handle = VK_NULL_HANDLE;
};
namespace destroy {
inline void pipeline(VkDevice d, VkPipeline h) { vkDestroyPipeline(d, h, nullptr); }
inline void pipeline_layout(VkDevice d, VkPipelineLayout h) { vkDestroyPipelineLayout(d, h, nullptr); }
inline void set_layout(VkDevice d, VkDescriptorSetLayout h) { vkDestroyDescriptorSetLayout(d, h, nullptr); }
inline void descriptor_pool(VkDevice d, VkDescriptorPool h) { vkDestroyDescriptorPool(d, h, nullptr); }
inline void sampler(VkDevice d, VkSampler h) { vkDestroySampler(d, h, nullptr); }
inline void command_pool(VkDevice d, VkCommandPool h) { vkDestroyCommandPool(d, h, nullptr); }
}  // namespace destroy
using OwnedPipeline = DeviceHandle<VkPipeline, destroy::pipeline>;
using OwnedPipelineLayout = DeviceHandle<VkPipelineLayout, destroy::pipeline_layout>;
using OwnedSetLayout = DeviceHandle<VkDescriptorSetLayout, destroy::set_layout>;
using OwnedDescriptorPool = DeviceHandle<VkDescriptorPool, destroy::descriptor_pool>;
using OwnedSampler = DeviceHandle<VkSampler, destroy::sampler>;
using OwnedCommandPool = DeviceHandle<VkCommandPool, destroy::command_pool>;

// A set layout whose binding i has types[i] (one descriptor each) for `stages`.
Result<OwnedSetLayout> create_set_layout(VkDevice device, std::span<const VkDescriptorType> types,
                                         VkShaderStageFlags stages);
// A pipeline layout of `sets` with at most one push-constant range (`push_bytes` = 0: none).
Result<OwnedPipelineLayout> create_pipeline_layout(VkDevice device, std::span<const VkDescriptorSetLayout> sets,
                                                   VkShaderStageFlags push_stages = 0, uint32_t push_bytes = 0);
// A compute pass's layouts: one set whose binding i has types[i], and `push_bytes` of push
// constants (compute stage).
struct ComputeLayouts {
  OwnedSetLayout set;
  OwnedPipelineLayout pipeline;
};
Result<ComputeLayouts> create_compute_layouts(VkDevice device, std::span<const VkDescriptorType> types,
                                              uint32_t push_bytes);
// A descriptor pool of `max_sets` sets with the given sizes.
Result<OwnedDescriptorPool> create_descriptor_pool(VkDevice device, uint32_t max_sets,
                                                   std::span<const VkDescriptorPoolSize> sizes);
// A graphics / compute pipeline owned (create_graphics_pipeline / create_compute_pipeline).
Result<OwnedPipeline> owned(VkDevice device, Result<VkPipeline> pipeline);

// A view of layers [base_layer, base_layer + layers) of `image`.
Result<VkImageView> create_view(VkDevice device, VkImage image, VkImageViewType type, VkFormat format,
                                VkImageAspectFlags aspect, uint32_t base_layer = 0, uint32_t layers = 1);

// One image's layout transition / dependency (mip 0, layers [base_layer, base_layer + layers)).
void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
                   VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access, VkPipelineStageFlags2 dst_stage,
                   VkAccessFlags2 dst_access, uint32_t layers = VK_REMAINING_ARRAY_LAYERS, uint32_t base_layer = 0);
// A global memory dependency.
void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                    VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access);
// A dependency on the whole of one buffer (no queue family transfer).
void buffer_barrier(VkCommandBuffer cmd, VkBuffer buffer, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                    VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access);

// One set of `layout` from `pool`.
Result<VkDescriptorSet> allocate_set(VkDevice device, VkDescriptorPool pool, VkDescriptorSetLayout layout);
// Writes a combined image sampler (SHADER_READ_ONLY_OPTIMAL) into binding `binding` of `set`.
void write_sampler(VkDevice device, VkDescriptorSet set, uint32_t binding, VkSampler sampler, VkImageView view);
// One descriptor of a set: a buffer range (uniform / storage buffers) or an image (samplers,
// storage images; its sampler null for the latter).
struct DescriptorWrite {
  VkDescriptorType type;
  VkDescriptorBufferInfo buffer{};
  VkDescriptorImageInfo image{};
};
// Writes writes[i] into binding first_binding + i of `set` (one descriptor each), in one call.
void write_set(VkDevice device, VkDescriptorSet set, std::span<const DescriptorWrite> writes, uint32_t first_binding = 0);
// One primary command buffer from `pool`.
Result<VkCommandBuffer> allocate_command_buffer(VkDevice device, VkCommandPool pool);

// Viewport (0, 0, w, h, depth 0…1) and scissor {0, 0, scissor}.
void set_viewport(VkCommandBuffer cmd, float w, float h, VkExtent2D scissor);
// Dynamic rendering into colour attachments `views` (COLOR_ATTACHMENT_OPTIMAL, stored; loaded
// when `load`, else don't-care) over `extent`, with the viewport and scissor of `extent`.
void begin_color_rendering(VkCommandBuffer cmd, std::initializer_list<VkImageView> views, VkExtent2D extent,
                           bool load = false);

Result<VkShaderModule> create_shader_module(VkDevice device, std::span<const uint32_t> spirv);

// A dynamic-rendering graphics pipeline: triangle lists, fill, no culling, counter-clockwise
// front faces, dynamic viewport and scissor (plus `extra_dynamic`); every colour attachment has
// the format `color_format` and the blend state `blend`.  The depth-stencil state is used as given
// (its sType is set here).
struct GraphicsPipelineDesc {
  std::span<const uint32_t> vert, frag;  // frag may be empty (depth only)
  VkPipelineLayout layout = VK_NULL_HANDLE;
  std::span<const VkVertexInputBindingDescription> vertex_bindings;
  std::span<const VkVertexInputAttributeDescription> vertex_attributes;
  bool depth_clamp = false;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  uint32_t sample_mask = ~0u;  // ~0u: no mask
  VkPipelineDepthStencilStateCreateInfo depth_stencil{};
  VkPipelineColorBlendAttachmentState blend{};
  uint32_t color_count = 0;
  VkFormat color_format = VK_FORMAT_UNDEFINED;
  VkFormat depth_format = VK_FORMAT_UNDEFINED, stencil_format = VK_FORMAT_UNDEFINED;
  std::vector<VkDynamicState> extra_dynamic;
};
Result<VkPipeline> create_graphics_pipeline(VkDevice device, const GraphicsPipelineDesc& desc);
Result<VkPipeline> create_compute_pipeline(VkDevice device, std::span<const uint32_t> spirv, VkPipelineLayout layout);

}  // namespace media::vk

#endif  // POLYVOL_VULKAN_VK_UTIL_H
