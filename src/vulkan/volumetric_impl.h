// SPDX-License-Identifier: Apache-2.0
// VolumetricContext's private state (media/vulkan/volumetric.h), shared by the files that
// implement it: volumetric.cpp (the frame: begin_accumulation, render_volume),
// volumetric_setup.cpp (creation: the pipelines by kind, the targets, the adaptive mesh's passes),
// volumetric_resources.cpp (uploads: media, light tables, index meshes, per-frame allocation) and
// volumetric_post.cpp (the attachments and the post pass: resolve, upsample, temporal, apply) and
// volumetric_light.cpp (the light checks and the light block).
#ifndef POLYVOL_VULKAN_VOLUMETRIC_IMPL_H
#define POLYVOL_VULKAN_VOLUMETRIC_IMPL_H

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "media/gpu_structs.h"
#include "media/vulkan/volume_structs.h"
#include "media/vulkan/volumetric.h"
#include "shadow_prefilter_pass.h"
#include "vk_util.h"

namespace media::vk {


inline Error invalid(const std::string& field, const std::string& why) {
  return Error{ErrorCode::invalid_data, field + ": " + why};
}
// "usage 0x4 (TRANSFER_DST)"-style text for messages.
inline std::string usage_text(VkImageUsageFlags u) {
  static const std::pair<VkImageUsageFlags, const char*> names[] = {
      {VK_IMAGE_USAGE_TRANSFER_SRC_BIT, "TRANSFER_SRC"}, {VK_IMAGE_USAGE_TRANSFER_DST_BIT, "TRANSFER_DST"},
      {VK_IMAGE_USAGE_SAMPLED_BIT, "SAMPLED"},           {VK_IMAGE_USAGE_STORAGE_BIT, "STORAGE"},
      {VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, "COLOR_ATTACHMENT"},
      {VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, "DEPTH_STENCIL_ATTACHMENT"},
      {VK_IMAGE_USAGE_INPUT_ATTACHMENT_BIT, "INPUT_ATTACHMENT"}};
  char hex[16];
  std::snprintf(hex, sizeof hex, "0x%x", unsigned(u));
  std::string s = std::string("usage ") + hex + " (";
  bool first = true;
  for (const auto& [bit, name] : names) {
    if (u & bit) {
      if (!first) s += '|';
      s += name;
      first = false;
    }
  }
  return s + (first ? "none)" : ")");
}

inline Error unsupported(const std::string& field, const std::string& why) {
  return Error{ErrorCode::unsupported, field + ": " + why};
}

inline VkDeviceSize align_up(VkDeviceSize v, VkDeviceSize a) { return (v + a - 1) / a * a; }

inline Result<OwnedImage> make_image(VkPhysicalDevice pd, VkDevice dev, VkFormat format, VkExtent2D extent, uint32_t layers,
                              VkImageUsageFlags usage, VkImageAspectFlags aspect,
                              VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT) {
  ImageSpec spec;
  spec.format = format;
  spec.extent = extent;
  spec.layers = layers;
  spec.usage = usage;
  spec.aspect = aspect;
  spec.samples = samples;
  return OwnedImage::create(pd, dev, spec);
}

inline bool sampleable_layout(VkImageLayout l) {
  return l == VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL || l == VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL ||
         l == VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL || l == VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL ||
         l == VK_IMAGE_LAYOUT_GENERAL || l == VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_STENCIL_ATTACHMENT_OPTIMAL;
}

inline glm::mat4 to_float(const glm::dmat4& m) { return glm::mat4(m); }

constexpr VkFormat accum_format = VK_FORMAT_R32G32B32A32_SFLOAT;
constexpr VkFormat depth_lo_format = VK_FORMAT_R32_SFLOAT;

// ---- DeviceMedium -------------------------------------------------------------------------------

class DeviceMedium {
 public:
  Medium medium;
  int table_layers = 1;
  OwnedImage lut;
  OwnedBuffer ubo;
};

// ---- DeviceLightTable ---------------------------------------------------------------------------

// A PointLightTable in a device-local storage buffer { GpuLightTable header; float data[]; },
// with what render_volume checks a light against.
class DeviceLightTable {
 public:
  const void* context = nullptr;  // the Impl that created it
  Attenuation attenuation;
  double range = 0.0;
  Medium medium;
  OwnedBuffer buffer;
};

// ---- Impl ---------------------------------------------------------------------------------------

// The light-volume vertices of one frame: chunks of device memory, reused from the start when
// the slot comes round again (its previous frame has completed by then: "Frames in flight").
struct VertexArena {
  std::vector<OwnedBuffer> chunks;
  std::size_t chunk = 0;
  VkDeviceSize used = 0;
};

struct FrameSlot {
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VkDeviceSize ubo_offset = 0;
  std::shared_ptr<DeviceMedium> medium;  // kept alive while the slot may be in flight
  std::vector<std::shared_ptr<DeviceLightTable>> tables;  // the lights' tables, likewise
  VertexArena vertices;
  // The adaptive mesh (RenderSettings::adaptive_mesh_pixels; created on first use): the draw
  // commands the GPU writes (host-visible: mesh_triangles reads them back), one
  // MEDIA_VOLUME_MAX_FACES block per light, the pool of the passes' sets, and this frame's
  // statistics (triangles of static meshes; offsets and face counts of the adaptive draws).
  OwnedBuffer draws;
  VkDescriptorPool adaptive_pool = VK_NULL_HANDLE;
  uint64_t static_triangles = 0;
  std::vector<std::pair<VkDeviceSize, int>> adaptive_draws;
};

struct IndexMesh {
  OwnedBuffer buffer;
  uint32_t count = 0;
};

// The graphics pipelines' fixed-function state (Impl::make_pipeline).
enum class PipelineKind {
  depth_copy,          // writes depth (compare ALWAYS), no colour
  volume_mesh,         // light-volume faces: depth clamp, depth test, signed stencil count, additive
  stencil_resolve,     // stencil EQUAL the dynamic reference, zeroed where it passes; additive
  apply,               // dual-source blend onto the caller's target
  depth_downsample,    // colour-only full-screen passes without blending
  msaa_resolve,
  upsample,            // upsample / temporal filter
  accumulation_clamp,  // blend MAX with zero
};

class VolumetricContext::Impl {
 public:
  ContextCreateInfo info;
  VkPhysicalDeviceProperties props{};
  VkFormat ds_format = VK_FORMAT_UNDEFINED;
  VkSampler nearest = VK_NULL_HANDLE;
  VkDescriptorSetLayout frame_layout = VK_NULL_HANDLE, light_layout = VK_NULL_HANDLE, apply_layout = VK_NULL_HANDLE;
  VkPipelineLayout volume_pl = VK_NULL_HANDLE, apply_pl = VK_NULL_HANDLE;
  VkPipeline copy_pipe = VK_NULL_HANDLE, mesh_pipe = VK_NULL_HANDLE, resolve_pipe = VK_NULL_HANDLE,
             clamp_pipe = VK_NULL_HANDLE,
             vertices_pipe = VK_NULL_HANDLE, vertices_cube_pipe = VK_NULL_HANDLE;
  std::map<VkFormat, VkPipeline> apply_pipes;
  OwnedImage accum, ds;
  OwnedBuffer ubo;
  OwnedBuffer dummy_table;  // binding 4 of a light without an attenuation table (a zero header)
  VkDeviceSize frame_stride = 0, light_stride = 0, slot_stride = 0;
  std::vector<FrameSlot> slots;
  std::map<std::pair<uint32_t, uint32_t>, IndexMesh> meshes;
  // The adaptive mesh's passes (shaders/volume_adaptive_body.glsl), created on first use.
  std::map<std::pair<uint32_t, uint32_t>, IndexMesh> border_meshes;  // volume_mesh_border_indices
  VkDescriptorSetLayout adaptive_layout = VK_NULL_HANDLE;
  VkPipelineLayout adaptive_pl = VK_NULL_HANDLE;
  VkPipeline levels_pipe = VK_NULL_HANDLE, refine_pipe = VK_NULL_HANDLE, refine_cube_pipe = VK_NULL_HANDLE,
             indices_pipe = VK_NULL_HANDLE;
  VkDeviceSize draws_stride = 0;
  uint32_t last_slot = 0;
  std::unique_ptr<ShadowPrefilterPass> prefilter;  // VolumeDesc::prefilter, created on first use
  VkCommandPool upload_pool = VK_NULL_HANDLE;

  // Quality knobs (RenderSettings).  `internal`: the volume passes render into the internal
  // targets (accum_ms / ds_ms at ceil(W/s) × ceil(H/s), `samples` each) and end_accumulation
  // resolves / upsamples / filters into `accum`; otherwise they render into accum / ds directly.
  RenderSettings settings;
  bool internal = false;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  OwnedImage depth_lo, accum_ms, ds_ms, lo_res, history[2];
  VkDescriptorSetLayout post_layout = VK_NULL_HANDLE;
  VkPipelineLayout post_pl = VK_NULL_HANDLE;
  VkPipeline down_pipe = VK_NULL_HANDLE, resolve_ms_pipe = VK_NULL_HANDLE, upsample_pipe = VK_NULL_HANDLE;
  std::vector<VkPipeline> copy_ms_pipes;  // one per sample (static sample masks)
  std::vector<glm::ivec2> cells;          // jitter sequence (temporal)
  uint32_t jitter_index = 0, history_cur = 0;
  bool have_history = false, history_ready[2] = {false, false}, history_valid = false;
  glm::ivec2 cell{0};
  Viewer previous;
  VkExtent2D lo_extent{0, 0};  // this frame's internal extent
  // The volume passes' raster transform of this frame: world → clip (jittered with the knobs) and
  // the viewport size it maps NDC onto (W/s × H/s with the knobs); render_volume's scissor.
  glm::dmat4 raster_view_proj{1.0};
  glm::dvec2 raster_size{0.0};
  VkDescriptorSet full_set = VK_NULL_HANDLE;  // frame set of the full-res block (end / apply)

  // Frame state.
  uint64_t frame_counter = 0;
  bool in_frame = false, ended = false;
  uint32_t slot = 0, lights_this_frame = 0;
  VkDescriptorSet frame_set = VK_NULL_HANDLE;
  Viewer viewer;
  std::shared_ptr<DeviceMedium> medium;

  VkDevice dev() const { return info.device; }
  ~Impl();
  Result<bool> init();
  Result<VkPipeline> make_pipeline(std::span<const uint32_t> vs, std::span<const uint32_t> fs, VkPipelineLayout layout,
                                   PipelineKind kind, VkFormat color_format,
                                   VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT,
                                   uint32_t sample_mask = ~0u, uint32_t color_count = 1);
  Result<VkPipeline> make_compute_pipeline(std::span<const uint32_t> cs, VkPipelineLayout layout = VK_NULL_HANDLE);
  Result<bool> init_adaptive();
  Result<VkDescriptorSet> alloc_set(VkDescriptorSetLayout layout);
  Result<VkDescriptorBufferInfo> alloc_vertices(VkDeviceSize size);
  Result<IndexMesh*> mesh(uint32_t nx, uint32_t ny);
  void begin_rendering(VkCommandBuffer cmd, bool clear);
  void set_viewport(VkCommandBuffer cmd);
  void set_viewport(VkCommandBuffer cmd, float w, float h, VkExtent2D scissor);
  void begin_color(VkCommandBuffer cmd, std::initializer_list<VkImageView> views, VkExtent2D extent,
                   bool load = false);
  void resolve_stencil_count(VkCommandBuffer cmd, int face);
  void clamp_accumulation(VkCommandBuffer cmd);
  Result<bool> init_knobs();
  Result<VkDescriptorSet> post_set(VkImageView b0, VkImageView b1, VkImageView b2, VkImageView b3);
};

// What render_volume derives from a light and its shadow map before recording anything: the mesh
// grid, the light block, the faces' light-space projections and their winding on screen.
struct LightPlan {
  uint32_t mesh_x = 0, mesh_y = 0;
  bool coarse = false, adaptive = false;
  gpu::VolumeLightBlock lb{};
  int faces = 1;
  glm::dmat4 face_proj[6];
  VkFrontFace front[6];
};

// render_volume's checks of the call, the shadow map and the volume; fills the mesh grid of `p`.
Result<bool> check_light(const VolumetricContext::Impl& m, VkCommandBuffer cmd, const ShadowMap& shadow,
                         const Light& light, const VolumeDesc& volume, LightPlan& p);
// The light block of a checked light, the faces' projections and windings (volumetric_light.cpp).
Result<bool> pack_light(const VolumetricContext::Impl& m, const ShadowMap& shadow, const Light& light,
                        const VolumeDesc& volume, LightPlan& p);

}  // namespace media::vk

#endif  // POLYVOL_VULKAN_VOLUMETRIC_IMPL_H
