// SPDX-License-Identifier: Apache-2.0
// VolumetricContext's private state (media/vulkan/volumetric.h), shared by the files that
// implement it: volumetric.cpp (the frame: begin_accumulation, render_volume),
// volumetric_setup.cpp (creation and settings), volumetric_resources.cpp (the handles: media,
// light tables; index meshes, per-frame allocation), volumetric_post.cpp (the attachments,
// end_accumulation, apply_lighting) and volumetric_light.cpp (the light checks and the light
// block).  The passes that own their resources live in their own files (see Impl below).
#ifndef POLYVOL_VULKAN_VOLUMETRIC_IMPL_H
#define POLYVOL_VULKAN_VOLUMETRIC_IMPL_H

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "media/gpu_structs.h"
#include "media/medium.h"  // Medium (a member: the frame's medium)
#include "media/vulkan/volume_structs.h"
#include "media/vulkan/volumetric.h"
#include "adaptive_mesh_pass.h"
#include "original_table_pass.h"
#include "post_pass.h"
#include "shadow_prefilter_pass.h"
#include "medium_bake_pass.h"
#include "uploads.h"
#include "vk_util.h"
#include "volume_pipelines.h"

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

inline bool sampleable_layout(VkImageLayout l) {
  return l == VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL || l == VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL ||
         l == VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL || l == VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL ||
         l == VK_IMAGE_LAYOUT_GENERAL || l == VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_STENCIL_ATTACHMENT_OPTIMAL;
}

inline glm::mat4 to_float(const glm::dmat4& m) { return glm::mat4(m); }


// ---- Handles ------------------------------------------------------------------------------------

// The device resources of a handle belong to the context that created it: ~Impl releases those
// of every handle still alive (release()), so a handle may be dropped after its context — and
// after the device, once the context is gone — without touching either.  A released handle holds
// nothing (context = null); a frame refuses it with an error naming it.
class DeviceMedium {
 public:
  const void* context = nullptr;  // the Impl that created it; null once released
  Medium medium;
  int table_layers = 1;
  OwnedImage lut;
  OwnedBuffer ubo;
  // update_medium's table, swapped in by the first begin_accumulation that finds it done().
  std::unique_ptr<MediumBake> pending;
  void release() {
    pending.reset();  // waits for a bake in flight
    lut.reset();
    ubo.reset();
    context = nullptr;
  }
};

// A medium's replaced table and constants (or a superseded bake), freed by the first
// begin_accumulation of frame ≥ free_at once `bake` (if any) is done.
struct RetiredMedium {
  uint64_t free_at = 0;
  OwnedImage lut;
  OwnedBuffer ubo;
  std::unique_ptr<MediumBake> bake;
};

// A PointLightTable in a device-local storage buffer { GpuLightTable header; float data[]; },
// with what render_volume checks a light against.
class DeviceLightTable {
 public:
  const void* context = nullptr;  // the Impl that created it; null once released
  Attenuation attenuation;
  double range = 0.0;
  Medium medium;
  OwnedBuffer buffer;
  void release() {
    buffer.reset();
    context = nullptr;
  }
};

// The handles a context has handed out and not yet seen dropped (weak: the caller owns them).
template <class H>
class HandleRegistry {
 public:
  void add(const std::shared_ptr<H>& h) {
    std::erase_if(live_, [](const std::weak_ptr<H>& w) { return w.expired(); });
    live_.push_back(h);
  }
  // Frees the device resources of every handle still alive (the context is going away).
  void release_all() {
    for (const std::weak_ptr<H>& w : live_) {
      if (std::shared_ptr<H> h = w.lock()) h->release();
    }
    live_.clear();
  }

 private:
  std::vector<std::weak_ptr<H>> live_;
};

// ---- Impl ---------------------------------------------------------------------------------------

// The light-volume vertices of one frame: chunks of device memory, reused from the start when
// the slot comes round again (its previous frame has completed by then: "Frames in flight").
struct VertexArena {
  std::vector<OwnedBuffer> chunks;
  std::size_t chunk = 0;
  VkDeviceSize used = 0;
};

// The per-frame resources of one frame in flight.
struct FrameSlot {
  OwnedDescriptorPool pool;  // the frame's sets (frame, light, post, apply)
  VkDeviceSize ubo_offset = 0;
  std::shared_ptr<DeviceMedium> medium;  // kept alive while the slot may be in flight
  std::vector<std::shared_ptr<DeviceLightTable>> tables;  // the lights' tables, likewise
  VertexArena vertices;
  uint64_t static_triangles = 0;  // of this frame's static meshes (mesh_triangles)
};

struct IndexMesh {
  OwnedBuffer buffer;
  uint32_t count = 0;
};

// The context's state by owner: the pipelines (volume_pipelines.h), the full-resolution targets
// and the per-frame resources here, the passes that own theirs (post_pass.h for the quality knobs,
// adaptive_mesh_pass.h, shadow_prefilter_pass.h), the upload path (uploads.h) and the handles it
// has handed out; then the state of the frame being recorded.  Members are destroyed in reverse
// order: the passes before the pipelines and layouts they were created with.
class VolumetricContext::Impl {
 public:
  ContextCreateInfo info;
  VkPhysicalDeviceProperties props{};
  VkFormat ds_format = VK_FORMAT_UNDEFINED;
  // Quality knobs (RenderSettings).  `internal`: the volume passes render into the post pass's
  // internal targets and end_accumulation resolves / upsamples / filters into `accum`; otherwise
  // they render into accum / ds directly.
  RenderSettings settings;
  bool internal = false;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;

  VolumePipelines pipes;
  OwnedImage accum, ds;  // at max_extent
  // Per-frame uniforms: per slot the full-res frame block, the internal one, then one light block
  // per light (strides aligned for uniform-buffer offsets).
  OwnedBuffer ubo;
  VkDeviceSize frame_stride = 0, light_stride = 0, slot_stride = 0;
  std::vector<FrameSlot> slots;
  OwnedBuffer dummy_table;  // binding 4 of a light without an attenuation table (a zero header)
  std::map<std::pair<uint32_t, uint32_t>, IndexMesh> meshes;  // static index meshes by grid
  std::unique_ptr<PostPass> post;                  // `internal` only
  std::unique_ptr<AdaptiveMeshPass> adaptive;      // RenderSettings::adaptive_mesh_pixels, on first use
  std::unique_ptr<ShadowPrefilterPass> prefilter;  // VolumeDesc::prefilter, on first use
  std::unique_ptr<OriginalTablePass> original;     // InscatterTable::original_per_light, on first use
  Uploads uploads;
  std::unique_ptr<MediumBakePass> bake;           // create_medium / update_medium of a Medium, on first use
  HandleRegistry<DeviceMedium> media;             // create_medium's handles, released by ~Impl
  std::vector<RetiredMedium> retired;             // update_medium's replaced tables (freed by ~Impl at the latest)
  HandleRegistry<DeviceLightTable> light_tables;  // create_light_table's, likewise

  // Frame state.
  uint64_t frame_counter = 0;
  bool in_frame = false, ended = false;
  uint32_t slot = 0, last_slot = 0, lights_this_frame = 0;
  VkDescriptorSet frame_set = VK_NULL_HANDLE;  // of the volume passes (internal block with the knobs)
  VkDescriptorSet full_set = VK_NULL_HANDLE;   // of the full-res block (end / apply)
  Viewer viewer;
  std::shared_ptr<DeviceMedium> medium;
  VkExtent2D lo_extent{0, 0};  // this frame's internal extent
  // The volume passes' raster transform of this frame: world → clip (jittered with the knobs) and
  // the viewport size it maps NDC onto (W/s × H/s with the knobs); render_volume's scissor.
  glm::dmat4 raster_view_proj{1.0};
  glm::dvec2 raster_size{0.0};

  VkDevice dev() const { return info.device; }
  ~Impl();
  Result<void> init();
  Result<VkDescriptorSet> alloc_set(VkDescriptorSetLayout layout);
  Result<VkDescriptorBufferInfo> alloc_vertices(VkDeviceSize size);
  Result<IndexMesh*> mesh(uint32_t nx, uint32_t ny);
  // begin_accumulation's: frees the retired media whose frames have completed, then swaps in
  // `dm`'s pending table if its bake is done (volumetric_resources.cpp).
  Result<void> swap_ready_medium(DeviceMedium& dm);
  void begin_rendering(VkCommandBuffer cmd, bool clear);
  void set_viewport(VkCommandBuffer cmd);
  // `pipe`: stencil_resolve, or stencil_resolve_original for InscatterTable::original_per_light.
  void resolve_stencil_count(VkCommandBuffer cmd, int face, VolumePipeline pipe = VolumePipeline::stencil_resolve);
  void clamp_accumulation(VkCommandBuffer cmd);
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
Result<void> check_light(const VolumetricContext::Impl& m, VkCommandBuffer cmd, const ShadowMap& shadow,
                         const Light& light, const VolumeDesc& volume, LightPlan& p);
// The light block of a checked light, the faces' projections and windings (volumetric_light.cpp).
Result<void> pack_light(const VolumetricContext::Impl& m, const ShadowMap& shadow, const Light& light,
                        const VolumeDesc& volume, LightPlan& p);

}  // namespace media::vk

#endif  // POLYVOL_VULKAN_VOLUMETRIC_IMPL_H
