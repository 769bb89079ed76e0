// VolumetricContext: resources, pipelines and the per-frame passes (media/vulkan/volumetric.h).
#include "media/vulkan/volumetric.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include "media/gpu_structs.h"
#include "media/kernels/phase.h"
#include "media/quadrature.h"
#include "media/vulkan/volume_bounds.h"
#include "media/vulkan/volume_structs.h"
#include "polyvol_volume_shaders.h"
#include "volume_mesh.h"
#include "media/kernels/adaptive_mesh.h"
#include "shadow_prefilter_pass.h"
#include "vk_util.h"

namespace media::vk {

namespace {

Error invalid(const std::string& field, const std::string& why) {
  return Error{ErrorCode::invalid_data, field + ": " + why};
}
// "usage 0x4 (TRANSFER_DST)"-style text for messages.
std::string usage_text(VkImageUsageFlags u) {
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

Error unsupported(const std::string& field, const std::string& why) {
  return Error{ErrorCode::unsupported, field + ": " + why};
}

VkDeviceSize align_up(VkDeviceSize v, VkDeviceSize a) { return (v + a - 1) / a * a; }

Result<OwnedImage> make_image(VkPhysicalDevice pd, VkDevice dev, VkFormat format, VkExtent2D extent, uint32_t layers,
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

bool sampleable_layout(VkImageLayout l) {
  return l == VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL || l == VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL ||
         l == VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL || l == VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL ||
         l == VK_IMAGE_LAYOUT_GENERAL || l == VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_STENCIL_ATTACHMENT_OPTIMAL;
}

glm::mat4 to_float(const glm::dmat4& m) { return glm::mat4(m); }

int gpu_phase_type(const PhaseFunction& p, PhaseMode mode, glm::vec4& params, bool& ok) {
  params = glm::vec4(0.0f);
  ok = true;
  const bool gw = mode == PhaseMode::gameworks;
  switch (p.type) {
    case PhaseType::isotropic: return gw ? MEDIA_GPU_PHASE_GAMEWORKS_ISOTROPIC : MEDIA_GPU_PHASE_ISOTROPIC;
    case PhaseType::rayleigh: return gw ? MEDIA_GPU_PHASE_GAMEWORKS_RAYLEIGH : MEDIA_GPU_PHASE_RAYLEIGH;
    case PhaseType::henyey_greenstein:
      params.x = float(p.g);
      return gw ? MEDIA_GPU_PHASE_GAMEWORKS_HG : MEDIA_GPU_PHASE_HG;
    case PhaseType::mie_hazy: return gw ? MEDIA_GPU_PHASE_GAMEWORKS_MIE_HAZY : MEDIA_GPU_PHASE_MIE_HAZY;
    case PhaseType::mie_murky: return gw ? MEDIA_GPU_PHASE_GAMEWORKS_MIE_MURKY : MEDIA_GPU_PHASE_MIE_MURKY;
    case PhaseType::cornette_shanks: params.x = float(p.g); return MEDIA_GPU_PHASE_CORNETTE_SHANKS;
    case PhaseType::draine:
      params.x = float(p.g);
      params.y = float(p.alpha);
      return MEDIA_GPU_PHASE_DRAINE;
    case PhaseType::jendersie_deon: {
      double ghg, gd, a, wd;
      kernels::jendersie_deon_params(p.diameter_um, ghg, gd, a, wd);
      params = glm::vec4(float(ghg), float(gd), float(a), float(wd));
      return MEDIA_GPU_PHASE_HG_DRAINE_MIX;
    }
    default: ok = false; return 0;
  }
}

constexpr VkFormat accum_format = VK_FORMAT_R32G32B32A32_SFLOAT;
constexpr VkFormat depth_lo_format = VK_FORMAT_R32_SFLOAT;

double radical_inverse(uint32_t i, uint32_t base) {
  double f = 1.0, r = 0.0;
  for (; i > 0; i /= base) {
    f /= base;
    r += f * double(i % base);
  }
  return r;
}

// The s × s sub-pixel cells in the order a Halton(2, 3) sequence first visits them.
std::vector<glm::ivec2> jitter_cells(int s) {
  std::vector<glm::ivec2> cells;
  std::vector<bool> seen(std::size_t(s * s), false);
  for (uint32_t i = 1; int(cells.size()) < s * s && i < 100000; ++i) {
    const int x = std::min(s - 1, int(radical_inverse(i, 2) * s)), y = std::min(s - 1, int(radical_inverse(i, 3) * s));
    if (!seen[std::size_t(y * s + x)]) {
      seen[std::size_t(y * s + x)] = true;
      cells.emplace_back(x, y);
    }
  }
  return cells;
}

}  // namespace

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

namespace {

// Whether two media give the same in-scatter (what a table built for one would serve the other
// with): σ_t, σ_s and Σ σ_s,i p_i(μ) at a few μ, to 1e-9 relative.
bool same_medium(const Medium& a, const Medium& b) {
  auto close = [](double x, double y) { return std::abs(x - y) <= 1e-9 * std::max(std::abs(x), std::abs(y)); };
  for (int c = 0; c < 3; ++c) {
    if (!close(a.sigma_t()[c], b.sigma_t()[c]) || !close(a.sigma_s()[c], b.sigma_s()[c])) return false;
  }
  for (double mu : {-1.0, -0.6, -0.1, 0.0, 0.3, 0.8, 0.97, 1.0}) {
    const Rgb pa = a.sigma_s_phase(mu), pb = b.sigma_s_phase(mu);
    for (int c = 0; c < 3; ++c) {
      if (!close(pa[c], pb[c])) return false;
    }
  }
  return true;
}

std::string describe(const Attenuation& a) {
  std::string s(to_string(a.kind));
  if (a.kind == AttenuationKind::polynomial || a.kind == AttenuationKind::inverse_polynomial) {
    char buf[128];
    if (a.kind == AttenuationKind::polynomial) std::snprintf(buf, sizeof buf, "(%.9g, %.9g, %.9g)", a.A, a.B, a.C);
    else std::snprintf(buf, sizeof buf, "(%.9g, %.9g, %.9g, %.9g)", a.A, a.B, a.C, a.D);
    s += buf;
  }
  return s;
}

bool same_attenuation(const Attenuation& a, const Attenuation& b) {
  if (a.kind != b.kind) return false;
  if (a.kind != AttenuationKind::polynomial && a.kind != AttenuationKind::inverse_polynomial) return true;
  return a.A == b.A && a.B == b.B && a.C == b.C && (a.kind == AttenuationKind::polynomial || a.D == b.D);
}

}  // namespace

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

VolumetricContext::Impl::~Impl() {
  VkDevice d = dev();
  if (!d) return;
  for (VkPipeline p : {levels_pipe, refine_pipe, refine_cube_pipe, indices_pipe}) if (p) vkDestroyPipeline(d, p, nullptr);
  if (adaptive_pl) vkDestroyPipelineLayout(d, adaptive_pl, nullptr);
  if (adaptive_layout) vkDestroyDescriptorSetLayout(d, adaptive_layout, nullptr);
  for (auto& s : slots) {
    if (s.adaptive_pool) vkDestroyDescriptorPool(d, s.adaptive_pool, nullptr);
  }
  for (auto& s : slots) {
    if (s.pool) vkDestroyDescriptorPool(d, s.pool, nullptr);
  }
  for (auto& [f, p] : apply_pipes) vkDestroyPipeline(d, p, nullptr);
  for (VkPipeline p : {copy_pipe, mesh_pipe, resolve_pipe, clamp_pipe, vertices_pipe, vertices_cube_pipe, down_pipe, resolve_ms_pipe,
                       upsample_pipe}) if (p) vkDestroyPipeline(d, p, nullptr);
  for (VkPipeline p : copy_ms_pipes) if (p) vkDestroyPipeline(d, p, nullptr);
  if (post_pl) vkDestroyPipelineLayout(d, post_pl, nullptr);
  if (post_layout) vkDestroyDescriptorSetLayout(d, post_layout, nullptr);
  if (volume_pl) vkDestroyPipelineLayout(d, volume_pl, nullptr);
  if (apply_pl) vkDestroyPipelineLayout(d, apply_pl, nullptr);
  for (VkDescriptorSetLayout l : {frame_layout, light_layout, apply_layout}) if (l) vkDestroyDescriptorSetLayout(d, l, nullptr);
  if (nearest) vkDestroySampler(d, nearest, nullptr);
  if (upload_pool) vkDestroyCommandPool(d, upload_pool, nullptr);
}

// The fixed-function state of each graphics pipeline kind (see PipelineKind).
Result<VkPipeline> VolumetricContext::Impl::make_pipeline(std::span<const uint32_t> vs, std::span<const uint32_t> fs,
                                                          VkPipelineLayout layout, PipelineKind kind,
                                                          VkFormat color_format, VkSampleCountFlagBits raster_samples,
                                                          uint32_t sample_mask, uint32_t color_count) {
  GraphicsPipelineDesc g;
  g.vert = vs;
  g.frag = fs;
  g.layout = layout;
  g.depth_clamp = kind == PipelineKind::volume_mesh;
  g.samples = raster_samples;
  g.sample_mask = sample_mask;
  g.color_count = color_count;
  g.color_format = color_format;
  VkPipelineDepthStencilStateCreateInfo& ds_state = g.depth_stencil;
  const VkStencilOpState keep{VK_STENCIL_OP_KEEP, VK_STENCIL_OP_KEEP, VK_STENCIL_OP_KEEP, VK_COMPARE_OP_ALWAYS,
                              0xff, 0xff, 0};
  ds_state.front = ds_state.back = keep;
  if (kind == PipelineKind::depth_copy) {
    ds_state.depthTestEnable = VK_TRUE;
    ds_state.depthWriteEnable = VK_TRUE;
    ds_state.depthCompareOp = VK_COMPARE_OP_ALWAYS;
  } else if (kind == PipelineKind::volume_mesh) {
    ds_state.depthTestEnable = VK_TRUE;
    ds_state.depthWriteEnable = VK_FALSE;
    ds_state.stencilTestEnable = VK_TRUE;
    ds_state.front.depthFailOp = VK_STENCIL_OP_DECREMENT_AND_WRAP;
    ds_state.back.depthFailOp = VK_STENCIL_OP_INCREMENT_AND_WRAP;
    g.extra_dynamic = {VK_DYNAMIC_STATE_DEPTH_COMPARE_OP, VK_DYNAMIC_STATE_FRONT_FACE};
  } else if (kind == PipelineKind::stencil_resolve) {
    // Signed resolve (resolve_stencil_count): each draw adds c·L(eye → scene) where the stencil
    // EQUALS the (dynamic) reference c mod 256 and zeroes it there; c is a push constant.
    ds_state.stencilTestEnable = VK_TRUE;
    const VkStencilOpState reset{VK_STENCIL_OP_KEEP, VK_STENCIL_OP_ZERO, VK_STENCIL_OP_KEEP, VK_COMPARE_OP_EQUAL,
                                 0xff, 0xff, 1};
    ds_state.front = ds_state.back = reset;
    g.extra_dynamic = {VK_DYNAMIC_STATE_STENCIL_REFERENCE};
  }
  VkPipelineColorBlendAttachmentState& att = g.blend;
  att.colorWriteMask = kind == PipelineKind::depth_copy
                           ? 0u
                           : (VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT |
                              VK_COLOR_COMPONENT_A_BIT);
  if (kind == PipelineKind::accumulation_clamp) {  // dst = max(src = 0, dst) (the blend factors are ignored)
    att.blendEnable = VK_TRUE;
    att.srcColorBlendFactor = att.dstColorBlendFactor = VK_BLEND_FACTOR_ONE;
    att.srcAlphaBlendFactor = att.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    att.colorBlendOp = att.alphaBlendOp = VK_BLEND_OP_MAX;
  } else if (kind == PipelineKind::volume_mesh || kind == PipelineKind::stencil_resolve) {
    att.blendEnable = VK_TRUE;
    att.srcColorBlendFactor = att.dstColorBlendFactor = VK_BLEND_FACTOR_ONE;
    att.srcAlphaBlendFactor = att.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    att.colorBlendOp = att.alphaBlendOp = VK_BLEND_OP_ADD;
  } else if (kind == PipelineKind::apply) {
    att.blendEnable = VK_TRUE;
    att.srcColorBlendFactor = VK_BLEND_FACTOR_ONE;
    att.dstColorBlendFactor = VK_BLEND_FACTOR_SRC1_COLOR;
    att.colorBlendOp = VK_BLEND_OP_ADD;
    att.srcAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;
    att.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    att.alphaBlendOp = VK_BLEND_OP_ADD;
  }
  if (kind == PipelineKind::depth_copy || kind == PipelineKind::volume_mesh || kind == PipelineKind::stencil_resolve) {
    g.depth_format = g.stencil_format = ds_format;
  }
  return create_graphics_pipeline(dev(), g);
}

Result<VkPipeline> VolumetricContext::Impl::make_compute_pipeline(std::span<const uint32_t> cs, VkPipelineLayout layout) {
  return create_compute_pipeline(dev(), cs, layout ? layout : volume_pl);
}

Result<bool> VolumetricContext::Impl::init() {
  VkDevice d = dev();
  vkGetPhysicalDeviceProperties(info.physical_device, &props);
  for (VkFormat f : {VK_FORMAT_D32_SFLOAT_S8_UINT, VK_FORMAT_D24_UNORM_S8_UINT}) {
    VkFormatProperties fp;
    vkGetPhysicalDeviceFormatProperties(info.physical_device, f, &fp);
    if (fp.optimalTilingFeatures & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT) {
      ds_format = f;
      break;
    }
  }
  if (ds_format == VK_FORMAT_UNDEFINED) return unsupported("depth-stencil format", "neither D32S8 nor D24S8 is offered");
  if (samples != VK_SAMPLE_COUNT_1_BIT) {
    VkImageFormatProperties ip{};
    VkResult r = vkGetPhysicalDeviceImageFormatProperties(info.physical_device, ds_format, VK_IMAGE_TYPE_2D,
                                                          VK_IMAGE_TILING_OPTIMAL,
                                                          VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, 0, &ip);
    if (r != VK_SUCCESS || !(ip.sampleCounts & VkSampleCountFlags(samples))) {
      return unsupported("settings.msaa_samples", "not offered for the depth-stencil format");
    }
    if (!(props.limits.standardSampleLocations) && samples == VK_SAMPLE_COUNT_4_BIT) {
      return unsupported("settings.msaa_samples", "the device has no standard sample locations");
    }
    if (samples != VK_SAMPLE_COUNT_4_BIT) {
      return unsupported("settings.msaa_samples", "only 4 samples (standard locations) are implemented besides 1");
    }
  }

  auto si = vk_struct<VkSamplerCreateInfo>(VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO);
  si.magFilter = si.minFilter = VK_FILTER_NEAREST;
  si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  POLYVOL_VK_CHECK(vkCreateSampler(d, &si, nullptr, &nearest));

  auto layout = [&](std::vector<VkDescriptorType> types, VkShaderStageFlags stages, VkDescriptorSetLayout* out) {
    std::vector<VkDescriptorSetLayoutBinding> b(types.size());
    for (uint32_t i = 0; i < types.size(); ++i) b[i] = {i, types[i], 1, stages, nullptr};
    auto li = vk_struct<VkDescriptorSetLayoutCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO);
    li.bindingCount = uint32_t(b.size());
    li.pBindings = b.data();
    return vkCreateDescriptorSetLayout(d, &li, nullptr, out);
  };
  const VkShaderStageFlags vf = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  const VkDescriptorType ubo_t = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, img_t = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                         ssbo_t = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  // Every binding of every set is written before the set is bound: Mesa 22.3's lavapipe reads
  // each combined-image-sampler of a bound set at bind time and crashes on an unwritten one
  // (docs/renderer.md, "lavapipe").
  // Frame set: block, medium, scene depth (at the pass's resolution), the caller's full-res depth.
  POLYVOL_VK_CHECK(layout({ubo_t, ubo_t, img_t, img_t, img_t}, vf, &frame_layout));
  // Light set: block, shadow map, the mesh's vertices (written by the compute pass), and the
  // mesh's index buffer read as a storage buffer (volume_mesh.vert fetches its triangle's three
  // vertices for the exact ray–plane intersection of volume_face.frag).
  // Binding 4: the light's attenuation table (DeviceLightTable), or dummy_table.
  POLYVOL_VK_CHECK(layout({ubo_t, img_t, ssbo_t, ssbo_t, ssbo_t}, vf | VK_SHADER_STAGE_COMPUTE_BIT, &light_layout));
  POLYVOL_VK_CHECK(layout({img_t}, vf, &apply_layout));
  VkPushConstantRange pc{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, 16};
  VkDescriptorSetLayout vl[2] = {frame_layout, light_layout};
  auto pli = vk_struct<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
  pli.setLayoutCount = 2;
  pli.pSetLayouts = vl;
  pli.pushConstantRangeCount = 1;
  pli.pPushConstantRanges = &pc;
  POLYVOL_VK_CHECK(vkCreatePipelineLayout(d, &pli, nullptr, &volume_pl));
  VkDescriptorSetLayout al[2] = {frame_layout, apply_layout};
  pli.pSetLayouts = al;
  pli.pushConstantRangeCount = 0;
  POLYVOL_VK_CHECK(vkCreatePipelineLayout(d, &pli, nullptr, &apply_pl));

  auto mk = [&](std::span<const uint32_t> vs, std::span<const uint32_t> fs, PipelineKind kind, VkPipeline* out) -> Result<bool> {
    Result<VkPipeline> p = make_pipeline(vs, fs, volume_pl, kind, accum_format, samples);
    if (!p) return p.error();
    *out = p.value();
    return true;
  };
  if (auto r = mk(fullscreen_vert_spirv, depth_copy_frag_spirv, PipelineKind::depth_copy, &copy_pipe); !r) return r;
  if (auto r = mk(volume_mesh_vert_spirv, volume_face_frag_spirv, PipelineKind::volume_mesh, &mesh_pipe); !r) return r;
  for (auto [cs, out] : {std::pair{volume_vertices_comp_spirv, &vertices_pipe},
                         std::pair{volume_vertices_cube_comp_spirv, &vertices_cube_pipe}}) {
    Result<VkPipeline> p = make_compute_pipeline(cs);
    if (!p) return p.error();
    *out = p.value();
  }
  if (auto r = mk(fullscreen_vert_spirv, volume_resolve_frag_spirv, PipelineKind::stencil_resolve, &resolve_pipe); !r) return r;
  {
    Result<VkPipeline> p = make_pipeline(fullscreen_vert_spirv, accumulation_clamp_frag_spirv, volume_pl,
                                         PipelineKind::accumulation_clamp,
                                         accum_format, VK_SAMPLE_COUNT_1_BIT);
    if (!p) return p.error();
    clamp_pipe = p.value();
  }

  // Accumulation target and depth-stencil at max_extent.
  {
    Result<OwnedImage> a = make_image(info.physical_device, d, accum_format, info.max_extent, 1,
                                    VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                                        VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                                    VK_IMAGE_ASPECT_COLOR_BIT);
    if (!a) return a.error();
    accum = std::move(a).value();
    Result<OwnedImage> z = make_image(info.physical_device, d, ds_format, info.max_extent, 1,
                                    VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                                    VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT);
    if (!z) return z.error();
    ds = std::move(z).value();
  }
  // Per-frame uniforms and descriptor pools.
  const VkDeviceSize al_ubo = std::max<VkDeviceSize>(props.limits.minUniformBufferOffsetAlignment, 16);
  frame_stride = align_up(sizeof(gpu::VolumeFrameBlock), al_ubo);
  light_stride = align_up(sizeof(gpu::VolumeLightBlock), al_ubo);
  slot_stride = 2 * frame_stride + light_stride * info.max_lights_per_frame;  // full-res + internal block
  {
    Result<OwnedBuffer> b = OwnedBuffer::host(info.physical_device, d, slot_stride * info.frames_in_flight,
                                           VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    if (!b) return b.error();
    ubo = std::move(b).value();
  }
  slots.resize(info.frames_in_flight);
  for (uint32_t i = 0; i < info.frames_in_flight; ++i) {
    const uint32_t n = info.max_lights_per_frame;
    VkDescriptorPoolSize sizes[3] = {{ubo_t, 4 + n}, {img_t, n + 20}, {ssbo_t, 3 * n}};
    auto pi = vk_struct<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
    pi.maxSets = n + 8;
    pi.poolSizeCount = 3;
    pi.pPoolSizes = sizes;
    POLYVOL_VK_CHECK(vkCreateDescriptorPool(d, &pi, nullptr, &slots[i].pool));
    slots[i].ubo_offset = slot_stride * i;
  }
  auto cpi = vk_struct<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
  cpi.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  cpi.queueFamilyIndex = info.queue_family;
  POLYVOL_VK_CHECK(vkCreateCommandPool(d, &cpi, nullptr, &upload_pool));
  {
    Result<OwnedBuffer> b = OwnedBuffer::host(info.physical_device, d, sizeof(gpu::GpuLightTable) + 16,
                                           VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    if (!b) return b.error();
    dummy_table = std::move(b).value();
    std::memset(dummy_table.mapped, 0, sizeof(gpu::GpuLightTable) + 16);
  }
  if (internal) return init_knobs();
  return true;
}

// The internal targets and passes of the quality knobs (RenderSettings).
Result<bool> VolumetricContext::Impl::init_knobs() {
  VkDevice d = dev();
  const uint32_t s = uint32_t(settings.internal_scale);
  const VkExtent2D lo{(info.max_extent.width + s - 1) / s, (info.max_extent.height + s - 1) / s};
  const VkImageUsageFlags ca = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
  auto img = [&](OwnedImage& out, VkFormat f, VkExtent2D e, VkImageUsageFlags u, VkImageAspectFlags a,
                 VkSampleCountFlagBits n) -> Result<bool> {
    Result<OwnedImage> r = make_image(info.physical_device, d, f, e, 1, u, a, n);
    if (!r) return r.error();
    out = std::move(r).value();
    return true;
  };
  const bool ms = samples != VK_SAMPLE_COUNT_1_BIT;
  if (auto r = img(depth_lo, depth_lo_format, lo, ca, VK_IMAGE_ASPECT_COLOR_BIT, VK_SAMPLE_COUNT_1_BIT); !r) return r;
  const VkImageUsageFlags src = ms ? 0u : VkImageUsageFlags(VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  if (auto r = img(accum_ms, accum_format, lo, ca | src, VK_IMAGE_ASPECT_COLOR_BIT,
                   samples); !r) return r;
  if (auto r = img(ds_ms, ds_format, lo, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                   VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT, samples); !r) return r;
  if (ms) {
    if (auto r = img(lo_res, accum_format, lo, ca | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, VK_IMAGE_ASPECT_COLOR_BIT,
                     VK_SAMPLE_COUNT_1_BIT); !r) return r;
  }
  if (settings.temporal) {
    for (OwnedImage& h : history) {
      if (auto r = img(h, accum_format, info.max_extent, ca, VK_IMAGE_ASPECT_COLOR_BIT, VK_SAMPLE_COUNT_1_BIT); !r) return r;
    }
    cells = jitter_cells(int(s));
  }
  // Post set: 0 the internal accumulation (1 sample), 1 its depth, 2 the history, 3 the MSAA target.
  {
    std::vector<VkDescriptorSetLayoutBinding> b(4);
    for (uint32_t i = 0; i < 4; ++i) {
      b[i] = {i, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
    }
    auto li = vk_struct<VkDescriptorSetLayoutCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO);
    li.bindingCount = 4;
    li.pBindings = b.data();
    POLYVOL_VK_CHECK(vkCreateDescriptorSetLayout(d, &li, nullptr, &post_layout));
    VkDescriptorSetLayout pl[2] = {frame_layout, post_layout};
    auto pli = vk_struct<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
    pli.setLayoutCount = 2;
    pli.pSetLayouts = pl;
    POLYVOL_VK_CHECK(vkCreatePipelineLayout(d, &pli, nullptr, &post_pl));
  }
  auto pipe = [&](std::span<const uint32_t> fs, VkPipelineLayout l, PipelineKind kind, VkFormat f, VkSampleCountFlagBits n,
                  uint32_t mask, uint32_t count, VkPipeline* out) -> Result<bool> {
    Result<VkPipeline> p = make_pipeline(fullscreen_vert_spirv, fs, l, kind, f, n, mask, count);
    if (!p) return p.error();
    *out = p.value();
    return true;
  };
  if (auto r = pipe(depth_downsample_frag_spirv, volume_pl, PipelineKind::depth_downsample, depth_lo_format, VK_SAMPLE_COUNT_1_BIT, ~0u, 1, &down_pipe);
      !r) return r;
  if (ms) {
    copy_ms_pipes.assign(std::size_t(samples), VK_NULL_HANDLE);
    for (uint32_t k = 0; k < uint32_t(samples); ++k) {
      if (auto r = pipe(depth_copy_ms_frag_spirv, volume_pl, PipelineKind::depth_copy, accum_format, samples, 1u << k, 1, &copy_ms_pipes[k]); !r) {
        return r;
      }
    }
    if (auto r = pipe(msaa_resolve_frag_spirv, post_pl, PipelineKind::msaa_resolve, accum_format, VK_SAMPLE_COUNT_1_BIT, ~0u, 1, &resolve_ms_pipe);
        !r) return r;
  }
  if (auto r = pipe(settings.temporal ? std::span<const uint32_t>(temporal_frag_spirv)
                                      : std::span<const uint32_t>(upsample_frag_spirv),
                    post_pl, PipelineKind::upsample, accum_format, VK_SAMPLE_COUNT_1_BIT, ~0u, settings.temporal ? 2u : 1u, &upsample_pipe);
      !r) return r;
  return true;
}

Result<VkDescriptorSet> VolumetricContext::Impl::post_set(VkImageView b0, VkImageView b1, VkImageView b2,
                                                          VkImageView b3) {
  Result<VkDescriptorSet> set = alloc_set(post_layout);
  if (!set) return set.error();
  VkDescriptorImageInfo ii[4] = {{nearest, b0, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
                                 {nearest, b1, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
                                 {nearest, b2, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
                                 {nearest, b3, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}};
  VkWriteDescriptorSet w[4]{};
  for (uint32_t i = 0; i < 4; ++i) {
    w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    w[i].dstSet = set.value();
    w[i].dstBinding = i;
    w[i].descriptorCount = 1;
    w[i].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    w[i].pImageInfo = &ii[i];
  }
  vkUpdateDescriptorSets(dev(), 4, w, 0, nullptr);
  return set.value();
}

Result<VkDescriptorSet> VolumetricContext::Impl::alloc_set(VkDescriptorSetLayout layout) {
  auto ai = vk_struct<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
  ai.descriptorPool = slots[slot].pool;
  ai.descriptorSetCount = 1;
  ai.pSetLayouts = &layout;
  VkDescriptorSet s = VK_NULL_HANDLE;
  POLYVOL_VK_CHECK(vkAllocateDescriptorSets(dev(), &ai, &s));
  return s;
}

// A region of the frame's vertex arena, aligned for a storage-buffer descriptor.
Result<VkDescriptorBufferInfo> VolumetricContext::Impl::alloc_vertices(VkDeviceSize size) {
  VertexArena& a = slots[slot].vertices;
  const VkDeviceSize al = std::max<VkDeviceSize>(props.limits.minStorageBufferOffsetAlignment, 16);
  while (a.chunk < a.chunks.size() && align_up(a.used, al) + size > a.chunks[a.chunk].size) {
    ++a.chunk;
    a.used = 0;
  }
  if (a.chunk == a.chunks.size()) {
    const VkDeviceSize chunk_size = std::max<VkDeviceSize>(size, VkDeviceSize(4) << 20);
    Result<OwnedBuffer> b = OwnedBuffer::device_local(info.physical_device, dev(), chunk_size,
                                                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "light-volume vertices");
    if (!b) return b.error();
    a.chunks.push_back(std::move(b).value());
    a.used = 0;
  }
  const VkDeviceSize off = align_up(a.used, al);
  a.used = off + size;
  return VkDescriptorBufferInfo{a.chunks[a.chunk].buffer, off, size};
}

// The adaptive mesh's set layout (levels, draws, static part, generated indices, frame block),
// pipeline layout, pipelines and per-slot draws buffers and pools: on first use.
Result<bool> VolumetricContext::Impl::init_adaptive() {
  if (indices_pipe) return true;
  VkDevice d = dev();
  if (!adaptive_layout) {
    VkDescriptorSetLayoutBinding b[5];
    for (uint32_t i = 0; i < 5; ++i) {
      b[i] = {i, i == 4 ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
              VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    }
    auto li = vk_struct<VkDescriptorSetLayoutCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO);
    li.bindingCount = 5;
    li.pBindings = b;
    POLYVOL_VK_CHECK(vkCreateDescriptorSetLayout(d, &li, nullptr, &adaptive_layout));
  }
  if (!adaptive_pl) {
    VkPushConstantRange pc{VK_SHADER_STAGE_COMPUTE_BIT, 0, 32};
    VkDescriptorSetLayout sl[3] = {frame_layout, light_layout, adaptive_layout};
    auto pli = vk_struct<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
    pli.setLayoutCount = 3;
    pli.pSetLayouts = sl;
    pli.pushConstantRangeCount = 1;
    pli.pPushConstantRanges = &pc;
    POLYVOL_VK_CHECK(vkCreatePipelineLayout(d, &pli, nullptr, &adaptive_pl));
  }
  const VkDeviceSize al = std::max<VkDeviceSize>(props.limits.minStorageBufferOffsetAlignment, 16);
  draws_stride = align_up(sizeof(VkDrawIndirectCommand) * MEDIA_VOLUME_MAX_FACES, al);
  for (FrameSlot& s : slots) {
    const uint32_t n = info.max_lights_per_frame;
    if (!s.adaptive_pool) {
      VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 4 * n}, {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, n}};
      auto pi = vk_struct<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
      pi.maxSets = n;
      pi.poolSizeCount = 2;
      pi.pPoolSizes = sizes;
      POLYVOL_VK_CHECK(vkCreateDescriptorPool(d, &pi, nullptr, &s.adaptive_pool));
    }
    if (!s.draws.buffer) {
      Result<OwnedBuffer> b = OwnedBuffer::host(info.physical_device, d, draws_stride * n,
                                             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
      if (!b) return b.error();
      s.draws = std::move(b).value();
    }
  }
  for (auto [cs, out] : {std::pair{volume_adaptive_levels_comp_spirv, &levels_pipe},
                         std::pair{volume_adaptive_refine_comp_spirv, &refine_pipe},
                         std::pair{volume_adaptive_refine_cube_comp_spirv, &refine_cube_pipe},
                         std::pair{volume_adaptive_indices_comp_spirv, &indices_pipe}}) {
    if (*out) continue;
    Result<VkPipeline> p = make_compute_pipeline(cs, adaptive_pl);
    if (!p) return p.error();
    *out = p.value();
  }
  return true;
}

Result<IndexMesh*> VolumetricContext::Impl::mesh(uint32_t nx, uint32_t ny) {
  auto key = std::make_pair(nx, ny);
  auto it = meshes.find(key);
  if (it != meshes.end()) return &it->second;
  std::vector<uint32_t> idx = volume_mesh_indices(nx, ny);
  Result<OwnedBuffer> b = OwnedBuffer::host(info.physical_device, dev(), idx.size() * sizeof(uint32_t),
                                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  if (!b) return b.error();
  IndexMesh m;
  m.buffer = std::move(b).value();
  m.count = uint32_t(idx.size());
  std::memcpy(m.buffer.mapped, idx.data(), idx.size() * sizeof(uint32_t));
  return &(meshes[key] = std::move(m));
}

void VolumetricContext::Impl::set_viewport(VkCommandBuffer cmd, float w, float h, VkExtent2D scissor) {
  VkViewport v{0.0f, 0.0f, w, h, 0.0f, 1.0f};
  VkRect2D sc{{0, 0}, scissor};
  vkCmdSetViewport(cmd, 0, 1, &v);
  vkCmdSetScissor(cmd, 0, 1, &sc);
}

// The volume passes' viewport: the full viewer extent, or W/s × H/s (fractional for sizes not
// divisible by s: low-res pixel P then covers full-res [sP, sP + s) exactly).
void VolumetricContext::Impl::set_viewport(VkCommandBuffer cmd) {
  if (!internal) {
    set_viewport(cmd, float(viewer.extent.width), float(viewer.extent.height), viewer.extent);
    return;
  }
  const float s = float(settings.internal_scale);
  set_viewport(cmd, float(viewer.extent.width) / s, float(viewer.extent.height) / s, lo_extent);
}

void VolumetricContext::Impl::begin_color(VkCommandBuffer cmd, std::initializer_list<VkImageView> views,
                                          VkExtent2D extent, bool load) {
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

void VolumetricContext::Impl::begin_rendering(VkCommandBuffer cmd, bool clear) {
  auto ca = vk_struct<VkRenderingAttachmentInfo>(VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO);
  ca.imageView = internal ? accum_ms.view : accum.view;
  ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  ca.loadOp = clear ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD;
  ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  auto da = vk_struct<VkRenderingAttachmentInfo>(VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO);
  da.imageView = internal ? ds_ms.view : ds.view;
  da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
  da.loadOp = clear ? VK_ATTACHMENT_LOAD_OP_DONT_CARE : VK_ATTACHMENT_LOAD_OP_LOAD;
  da.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  VkRenderingAttachmentInfo sa = da;
  sa.loadOp = clear ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD;
  auto ri = vk_struct<VkRenderingInfo>(VK_STRUCTURE_TYPE_RENDERING_INFO);
  ri.renderArea = {{0, 0}, internal ? lo_extent : viewer.extent};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &ca;
  ri.pDepthAttachment = &da;
  ri.pStencilAttachment = &sa;
  vkCmdBeginRendering(cmd, &ri);
  set_viewport(cmd);
}

// The stencil resolve of one light (one cascade): adds c·L(eye → scene) where the stencil holds
// the signed 8-bit count c of volume faces behind the scene (back +1, front −1, wrapping), and
// leaves the stencil 0.  A closed volume gives c ∈ {0, 1} in exact arithmetic, but rounding at
// the scene surface does not: a front face within depth rounding of the scene can fail the depth
// test while its back face passes (c = −1), and two of a cube map's six volumes (one shared
// count) can both count a scene point as inside, or coincident faces at a silhouette flip
// together (|c| = 2 or more) — a resolve of ±1 only left those pixels at ∓2 L_s, a "black hole".
// So every count |c| ≤ kMaxResolvedCount is resolved, one EQUAL draw per value (±1 first, the
// common case), each adding exactly c·L (no cancellation) and zeroing its pixels.  Only the
// stencil REFERENCE changes between the draws: lavapipe compiles a new fragment-shader variant
// for each stencil compare/write mask (seconds for this shader), not for a new reference; the
// draws for counts that no pixel holds cost only their scissored stencil test.
constexpr int kMaxResolvedCount = 8;

void VolumetricContext::Impl::resolve_stencil_count(VkCommandBuffer cmd, int face) {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, resolve_pipe);
  for (int n = 1; n <= kMaxResolvedCount; ++n) {
    for (int c : {n, -n}) {
      const glm::ivec4 push(face, c, 0, 0);
      vkCmdPushConstants(cmd, volume_pl, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
      vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, uint32_t(c) & 0xffu);
      vkCmdDraw(cmd, 3, 1, 0, 0);
    }
  }
}

// Where the accumulation becomes final (end_accumulation, after every light and any
// resolve/upsample): negative values — fp32 cancellation of the ± sums, ≲ 1e-3 of the pixel's
// largest term — are clamped to 0 by one full-screen blend pass, dst = max(0, dst), so no
// negative radiance reaches accumulation_view() or apply_lighting.
void VolumetricContext::Impl::clamp_accumulation(VkCommandBuffer cmd) {
  auto mb = vk_struct<VkMemoryBarrier2>(VK_STRUCTURE_TYPE_MEMORY_BARRIER_2);
  mb.srcStageMask = mb.dstStageMask = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
  mb.srcAccessMask = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
  auto di = vk_struct<VkDependencyInfo>(VK_STRUCTURE_TYPE_DEPENDENCY_INFO);
  di.memoryBarrierCount = 1;
  di.pMemoryBarriers = &mb;
  vkCmdPipelineBarrier2(cmd, &di);
  begin_color(cmd, {accum.view}, viewer.extent, true);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, clamp_pipe);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
}

// ---- VolumetricContext --------------------------------------------------------------------------

VolumetricContext::VolumetricContext(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
VolumetricContext::~VolumetricContext() = default;
VkImage VolumetricContext::accumulation_image() const { return impl_->accum.image; }
VkImageView VolumetricContext::accumulation_view() const { return impl_->accum.view; }
VkImage VolumetricContext::internal_image() const {
  if (!impl_->internal) return impl_->accum.image;
  return impl_->samples != VK_SAMPLE_COUNT_1_BIT ? impl_->lo_res.image : impl_->accum_ms.image;
}
VkExtent2D VolumetricContext::internal_extent() const {
  return impl_->internal ? impl_->lo_extent : impl_->viewer.extent;
}
const RenderSettings& VolumetricContext::settings() const { return impl_->settings; }

uint64_t VolumetricContext::mesh_triangles() const {
  const Impl& m = *impl_;
  if (m.slots.empty()) return 0;
  const FrameSlot& s = m.slots[m.last_slot];
  uint64_t n = s.static_triangles;
  for (const auto& [off, faces] : s.adaptive_draws) {
    const auto* cmd = reinterpret_cast<const VkDrawIndirectCommand*>(static_cast<const char*>(s.draws.mapped) + off);
    for (int f = 0; f < faces; ++f) n += cmd[f].vertexCount / 3;
  }
  return n;
}

// The checks of RenderSettings shared by create() and update_settings(): the first problem, as
// invalid_data naming the field and value.
static std::optional<Error> settings_problem(const RenderSettings& rs) {
  auto check = [&]() -> Result<bool> {
    if (rs.internal_scale != 1 && rs.internal_scale != 2 && rs.internal_scale != 4) {
      return invalid("settings.internal_scale", std::to_string(rs.internal_scale) + " (1, 2 or 4)");
    }
    if (int(rs.depth_downsample) < 0 || int(rs.depth_downsample) > 3) return invalid("settings.depth_downsample", "unknown");
    if (int(rs.upsample) < 0 || int(rs.upsample) > 2) return invalid("settings.upsample", "unknown");
    if (!(rs.bilateral_sigma > 0.0f) || !std::isfinite(rs.bilateral_sigma)) {
      return invalid("settings.bilateral_sigma", "must be finite and > 0");
    }
    if (!(rs.temporal_blend > 0.0f && rs.temporal_blend <= 1.0f)) return invalid("settings.temporal_blend", "must lie in (0, 1]");
    if (!(rs.temporal_depth_tolerance > 0.0f) || !std::isfinite(rs.temporal_depth_tolerance)) {
      return invalid("settings.temporal_depth_tolerance", "must be finite and > 0");
    }
    if (rs.mesh_divisor < 1) return invalid("settings.mesh_divisor", "must be >= 1");
    if (!(rs.adaptive_mesh_pixels >= 0.0f) || !std::isfinite(rs.adaptive_mesh_pixels)) {
      return invalid("settings.adaptive_mesh_pixels", std::to_string(rs.adaptive_mesh_pixels) +
                                                          " must be finite and >= 0 (0 = off)");
    }
    if (rs.adaptive_mesh_pixels > 0.0f && rs.mesh_divisor != 1) {
      return invalid("settings.adaptive_mesh_pixels", std::to_string(rs.adaptive_mesh_pixels) +
                                                          " needs mesh_divisor = 1 (it refines the per-texel mesh), not " +
                                                          std::to_string(rs.mesh_divisor));
    }
    if (!(rs.temporal_clip_margin >= 0.0f) || !std::isfinite(rs.temporal_clip_margin)) {
      return invalid("settings.temporal_clip_margin", "must be finite and >= 0");
    }
    if (rs.msaa_samples != 1 && rs.msaa_samples != 2 && rs.msaa_samples != 4 && rs.msaa_samples != 8) {
      return invalid("settings.msaa_samples", std::to_string(rs.msaa_samples) + " (1, 2, 4 or 8)");
    }
    return true;
  };
  Result<bool> r = check();
  if (!r) return r.error();
  return std::nullopt;
}

Result<bool> VolumetricContext::update_settings(const RenderSettings& next) {
  Impl& m = *impl_;
  if (m.in_frame) return invalid("update_settings", "called between begin_accumulation and end_accumulation");
  if (std::optional<Error> e = settings_problem(next)) return *e;
  const RenderSettings& cur = m.settings;
  auto fixed = [&](const char* field, auto a, auto b) -> std::optional<Error> {
    if (a == b) return std::nullopt;
    return Error{ErrorCode::invalid_data, std::string("settings.") + field + ": " + std::to_string((long long)b) +
                                              " differs from the context's " + std::to_string((long long)a) +
                                              " (it sizes the context's targets and pipelines: create a new context)"};
  };
  if (auto e = fixed("internal_scale", cur.internal_scale, next.internal_scale)) return *e;
  if (auto e = fixed("msaa_samples", cur.msaa_samples, next.msaa_samples)) return *e;
  if (auto e = fixed("temporal", int(cur.temporal), int(next.temporal))) return *e;
  m.settings = next;
  return true;
}

Result<std::unique_ptr<VolumetricContext>> VolumetricContext::create(const ContextCreateInfo& info) {
  if (!info.physical_device) return invalid("info.physical_device", "is VK_NULL_HANDLE");
  if (!info.device) return invalid("info.device", "is VK_NULL_HANDLE");
  if (info.max_extent.width == 0 || info.max_extent.height == 0) return invalid("info.max_extent", "must be non-zero");
  if (info.frames_in_flight < 1) return invalid("info.frames_in_flight", "must be >= 1");
  if (info.max_lights_per_frame < 1) return invalid("info.max_lights_per_frame", "must be >= 1");
  if (!info.enabled_features) {
    return invalid("info.enabled_features", "must point to the VkPhysicalDeviceFeatures2 chain used at vkCreateDevice");
  }
  if (!info.enabled_features->features.depthClamp) {
    return unsupported("enabled_features.depthClamp", "must be enabled (the volume mesh relies on depth clamp)");
  }
  if (!info.enabled_features->features.dualSrcBlend) {
    return unsupported("enabled_features.dualSrcBlend", "must be enabled (apply_lighting)");
  }
  const VkPhysicalDeviceVulkan13Features* f13 = nullptr;
  for (auto* p = static_cast<const VkBaseInStructure*>(info.enabled_features->pNext); p; p = p->pNext) {
    if (p->sType == VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES) {
      f13 = reinterpret_cast<const VkPhysicalDeviceVulkan13Features*>(p);
    }
  }
  if (!f13) return invalid("info.enabled_features.pNext", "must hold VkPhysicalDeviceVulkan13Features");
  if (!f13->dynamicRendering) return unsupported("enabled_features.dynamicRendering", "must be enabled");
  if (!f13->synchronization2) return unsupported("enabled_features.synchronization2", "must be enabled");
  const RenderSettings& rs = info.settings;
  if (std::optional<Error> e = settings_problem(rs)) return *e;
  auto impl = std::make_unique<Impl>();
  impl->info = info;
  impl->info.enabled_features = nullptr;
  impl->settings = rs;
  impl->internal = rs.internal_scale > 1 || rs.msaa_samples > 1 || rs.temporal;
  impl->samples = VkSampleCountFlagBits(rs.msaa_samples);
  if (rs.msaa_samples > 1) {
    // The device must offer the count for RGBA32F (attachment + sampled: the custom resolve
    // reads it) and for the depth-stencil format (checked in init once that format is chosen).
    VkImageFormatProperties ip{};
    VkResult r = vkGetPhysicalDeviceImageFormatProperties(
        info.physical_device, accum_format, VK_IMAGE_TYPE_2D, VK_IMAGE_TILING_OPTIMAL,
        VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT, 0, &ip);
    if (r != VK_SUCCESS || !(ip.sampleCounts & VkSampleCountFlags(rs.msaa_samples))) {
      return unsupported("settings.msaa_samples", std::to_string(rs.msaa_samples) + " samples not offered for RGBA32F");
    }
  }
  if (Result<bool> r = impl->init(); !r) return r.error();
  return std::unique_ptr<VolumetricContext>(new VolumetricContext(std::move(impl)));
}

// Records `record` into a one-time command buffer of the context's upload pool, submits it to
// info.upload_queue, waits, and frees it (whatever happens; the caller's staging buffer outlives it).
template <class Record>
static Result<bool> submit_upload(VolumetricContext::Impl& m, const char* what, Record&& record) {
  auto cai = vk_struct<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
  cai.commandPool = m.upload_pool;
  cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  cai.commandBufferCount = 1;
  VkCommandBuffer cmd;
  POLYVOL_VK_CHECK(vkAllocateCommandBuffers(m.dev(), &cai, &cmd));
  auto bi = vk_struct<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  vkBeginCommandBuffer(cmd, &bi);
  record(cmd);
  vkEndCommandBuffer(cmd);
  auto fi = vk_struct<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
  VkFence fence;
  vkCreateFence(m.dev(), &fi, nullptr, &fence);
  auto sub = vk_struct<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO);
  sub.commandBufferCount = 1;
  sub.pCommandBuffers = &cmd;
  VkResult r = vkQueueSubmit(m.info.upload_queue, 1, &sub, fence);
  if (r == VK_SUCCESS) r = vkWaitForFences(m.dev(), 1, &fence, VK_TRUE, UINT64_MAX);
  vkDestroyFence(m.dev(), fence, nullptr);
  vkFreeCommandBuffers(m.dev(), m.upload_pool, 1, &cmd);
  if (r != VK_SUCCESS) return vulkan_error(std::string("vkQueueSubmit/vkWaitForFences (") + what + ")", r);
  return true;
}

namespace {

// A DeviceMedium's table image (RGBA32F, `layers` 2D-array layers of nx × nz) uploaded through
// info.upload_queue.
Result<bool> upload_medium_table(VolumetricContext::Impl& m, DeviceMedium& dm, uint32_t nx, uint32_t nz,
                                 uint32_t layers, const std::vector<float>& texels) {
  Result<OwnedImage> im = make_image(m.info.physical_device, m.dev(), VK_FORMAT_R32G32B32A32_SFLOAT, {nx, nz}, layers,
                                   VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, VK_IMAGE_ASPECT_COLOR_BIT);
  if (!im) return im.error();
  dm.lut = std::move(im).value();
  if (layers == 1) {  // a 2D-array view even for one layer (the shader's sampler2DArray)
    vkDestroyImageView(m.dev(), dm.lut.view, nullptr);
    auto vi = vk_struct<VkImageViewCreateInfo>(VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO);
    vi.image = dm.lut.image;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
    vi.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    POLYVOL_VK_CHECK(vkCreateImageView(m.dev(), &vi, nullptr, &dm.lut.view));
  }
  Result<OwnedBuffer> staging = OwnedBuffer::host(m.info.physical_device, m.dev(), texels.size() * sizeof(float),
                                               VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  if (!staging) return staging.error();
  OwnedBuffer sb = std::move(staging).value();
  std::memcpy(sb.mapped, texels.data(), texels.size() * sizeof(float));
  return submit_upload(m, "LUT upload", [&](VkCommandBuffer cmd) {
    image_barrier(cmd, dm.lut.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_COPY_BIT,
                  VK_ACCESS_2_TRANSFER_WRITE_BIT);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, layers};
    region.imageExtent = {nx, nz, 1};
    vkCmdCopyBufferToImage(cmd, sb.buffer, dm.lut.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    image_barrier(cmd, dm.lut.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  });
}

}  // namespace

Result<std::shared_ptr<DeviceMedium>> VolumetricContext::create_medium(const Medium& medium) {
  Impl& m = *impl_;
  if (!m.info.upload_queue) return invalid("info.upload_queue", "is VK_NULL_HANDLE (create_medium needs it)");
  if (!medium.terms().empty()) {
    return invalid("medium.terms", std::to_string(medium.terms().size()) +
                                       " phase terms: a scattering medium needs its table (create_medium(MediumLut))");
  }
  auto dm = std::make_shared<DeviceMedium>();
  dm->medium = medium;
  gpu::GpuMedium g{};
  const Rgb st = medium.sigma_t();
  g.sigma_t = glm::vec4(float(st[0]), float(st[1]), float(st[2]), 0.0f);
  g.lut_shape = glm::vec4(1.0f, 1.0f, 1.0f, 1.0f);
  g.lut_layout = glm::ivec4(0, 1, 0, MEDIA_GPU_LUT_MANUAL_BILINEAR);
  Result<OwnedBuffer> ub = OwnedBuffer::host(m.info.physical_device, m.dev(), sizeof(g), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  if (!ub) return ub.error();
  dm->ubo = std::move(ub).value();
  std::memcpy(dm->ubo.mapped, &g, sizeof(g));
  // No table: one zero texel keeps the frame's descriptor set complete (render_volume draws
  // nothing for this medium, so no shader reads it).
  if (Result<bool> up = upload_medium_table(m, *dm, 1, 1, 1, std::vector<float>(4, 0.0f)); !up) return up.error();
  return dm;
}

Result<std::shared_ptr<DeviceMedium>> VolumetricContext::create_medium(const MediumLut& lut) {
  Impl& m = *impl_;
  if (!m.info.upload_queue) return invalid("info.upload_queue", "is VK_NULL_HANDLE (create_medium needs it)");
  const Medium& med = lut.medium();
  if (med.terms().empty()) return create_medium(med);
  const int nt = lut.channels();
  if (nt > MEDIA_GPU_MAX_TERMS) {
    return unsupported("lut.medium.terms", std::to_string(nt) + " terms (at most " +
                                               std::to_string(MEDIA_GPU_MAX_TERMS) + " on the GPU)");
  }
  auto dm = std::make_shared<DeviceMedium>();
  dm->medium = med;
  dm->table_layers = lut.layers();
  gpu::GpuMedium g{};
  const Rgb st = med.sigma_t();
  g.sigma_t = glm::vec4(float(st[0]), float(st[1]), float(st[2]), 0.0f);
  g.lut_shape = glm::vec4(float(lut.peak_width()), float(lut.back_peak_width()), float(lut.nx()), float(lut.nz()));
  g.lut_layout = glm::ivec4(nt, lut.layers(), lut.rgba_groups(), MEDIA_GPU_LUT_MANUAL_BILINEAR);
  for (int i = 0; i < nt; ++i) {
    const PhaseTerm& t = med.terms()[std::size_t(i)];
    glm::vec4 params;
    bool ok;
    const int type = gpu_phase_type(t.phase, med.mode(), params, ok);
    if (!ok) return unsupported("lut.medium.terms[" + std::to_string(i) + "].phase", "this phase type has no GPU form");
    g.term_sigma_s[i] = glm::vec4(float(t.sigma_s[0]), float(t.sigma_s[1]), float(t.sigma_s[2]), float(type));
    g.term_params[i] = params;
  }
  Result<OwnedBuffer> ub = OwnedBuffer::host(m.info.physical_device, m.dev(), sizeof(g), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  if (!ub) return ub.error();
  dm->ubo = std::move(ub).value();
  std::memcpy(dm->ubo.mapped, &g, sizeof(g));

  // The table as RGBA32F array layers (MediumLut::pack_rgba: layer L·groups + i/4, component i%4).
  const Result<bool> up = upload_medium_table(m, *dm, uint32_t(lut.nx()), uint32_t(lut.nz()),
                                              uint32_t(lut.rgba_array_layers()), lut.pack_rgba());
  if (!up) return up.error();
  return dm;
}

Result<std::shared_ptr<DeviceLightTable>> VolumetricContext::create_light_table(const PointLightTable& table) {
  Impl& m = *impl_;
  if (!m.info.upload_queue) return invalid("info.upload_queue", "is VK_NULL_HANDLE (create_light_table needs it)");
  const PointLightTable::GpuPacked packed = table.pack_gpu();
  const VkDeviceSize bytes = packed.bytes();
  auto dt = std::make_shared<DeviceLightTable>();
  dt->context = &m;
  dt->attenuation = table.attenuation();
  dt->range = table.range();
  dt->medium = table.medium();
  // Device-local storage buffer, filled from a staging buffer.
  {
    Result<OwnedBuffer> b = OwnedBuffer::device_local(m.info.physical_device, m.dev(), bytes,
                                                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                                      "a light table");
    if (!b) return b.error();
    dt->buffer = std::move(b).value();
  }
  Result<OwnedBuffer> staging = OwnedBuffer::host(m.info.physical_device, m.dev(), bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  if (!staging) return staging.error();
  OwnedBuffer sb = std::move(staging).value();
  std::memcpy(sb.mapped, &packed.header, sizeof(packed.header));
  std::memcpy(static_cast<char*>(sb.mapped) + sizeof(packed.header), packed.data.data(),
              packed.data.size() * sizeof(float));
  const Result<bool> up = submit_upload(m, "light table upload", [&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, 0, bytes};
    vkCmdCopyBuffer(cmd, sb.buffer, dt->buffer.buffer, 1, &region);
    auto bb = vk_struct<VkBufferMemoryBarrier2>(VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2);
    bb.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
    bb.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
    bb.dstStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    bb.dstAccessMask = VK_ACCESS_2_SHADER_STORAGE_READ_BIT;
    bb.srcQueueFamilyIndex = bb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    bb.buffer = dt->buffer.buffer;
    bb.offset = 0;
    bb.size = VK_WHOLE_SIZE;
    auto di = vk_struct<VkDependencyInfo>(VK_STRUCTURE_TYPE_DEPENDENCY_INFO);
    di.bufferMemoryBarrierCount = 1;
    di.pBufferMemoryBarriers = &bb;
    vkCmdPipelineBarrier2(cmd, &di);
  });
  if (!up) return up.error();
  return dt;
}

// The frame block of a viewer projection `vp` over a W × H pixel grid (pixel → NDC 2p/W − 1).
static gpu::VolumeFrameBlock frame_block(const glm::dmat4& vp, glm::dvec3 eye, double W, double H, bool reversed) {
  glm::dmat4 vinv(1.0);  // pixel (p_x, p_y, z, 1) → NDC
  vinv[0][0] = 2.0 / W;
  vinv[1][1] = 2.0 / H;
  vinv[3][0] = -1.0;
  vinv[3][1] = -1.0;
  const glm::dmat4 mm = glm::inverse(vp) * vinv;
  gpu::VolumeFrameBlock fb{};
  fb.rel_to_clip = to_float(vp * glm::translate(glm::dmat4(1.0), eye));
  glm::dvec3 a[4];
  for (int k = 0; k < 4; ++k) {
    a[k] = glm::dvec3(mm[k]) - eye * mm[k][3];
    fb.dist_a[k] = glm::vec4(glm::vec3(a[k]), 0.0f);
  }
  fb.dist_w = glm::vec4(float(mm[0][3]), float(mm[1][3]), float(mm[2][3]), float(mm[3][3]));
  const double zmid = 0.5;
  const double wc = mm[0][3] * 0.5 * W + mm[1][3] * 0.5 * H + mm[2][3] * zmid + mm[3][3];
  const double sgn = wc < 0.0 ? -1.0 : 1.0;
  fb.ray_dir[0] = glm::vec4(glm::vec3(sgn * (a[3] + zmid * a[2])), 0.0f);
  fb.ray_dir[1] = glm::vec4(glm::vec3(sgn * a[0]), 0.0f);
  fb.ray_dir[2] = glm::vec4(glm::vec3(sgn * a[1]), 0.0f);
  fb.viewport = glm::vec4(float(W), float(H), reversed ? 1.0f : 0.0f, 0.0f);
  fb.post = glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
  fb.internal = glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
  return fb;
}

static bool valid_viewer_matrix(const Viewer& v) {
  const double det = glm::determinant(glm::dmat4(v.view_proj));
  return std::isfinite(det) && det != 0.0;
}

Result<bool> VolumetricContext::begin_accumulation(VkCommandBuffer cmd, const SceneDepth& depth, const Viewer& viewer,
                                                   const std::shared_ptr<DeviceMedium>& medium,
                                                   const FrameOptions& options) {
  Impl& m = *impl_;
  if (!cmd) return invalid("cmd", "is VK_NULL_HANDLE");
  if (m.in_frame) return invalid("begin_accumulation", "called twice without end_accumulation");
  if (!medium) return invalid("medium", "is null");
  if (!depth.image || !depth.view) return invalid("scene_depth.view", "is VK_NULL_HANDLE");
  if (!sampleable_layout(depth.layout)) return invalid("scene_depth.layout", "must be a layout the shader can sample");
  if (!(depth.usage & VK_IMAGE_USAGE_SAMPLED_BIT)) {
    return invalid("scene_depth.usage", usage_text(depth.usage) + " lacks VK_IMAGE_USAGE_SAMPLED_BIT (the depth is sampled)");
  }
  if (viewer.extent.width == 0 || viewer.extent.height == 0 || viewer.extent.width > m.info.max_extent.width ||
      viewer.extent.height > m.info.max_extent.height) {
    return invalid("viewer.extent", std::to_string(viewer.extent.width) + "x" + std::to_string(viewer.extent.height) +
                                        " must be non-zero and within max_extent");
  }
  const glm::dmat4 vp(viewer.view_proj);
  if (!valid_viewer_matrix(viewer)) return invalid("viewer.view_proj", "is singular or not finite");
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(viewer.eye[i])) return invalid("viewer.eye", "must be finite");
  }
  const bool use_prev = m.settings.temporal && options.previous && !options.reset_history;
  if (use_prev) {
    const Viewer& pv = *options.previous;
    if (!valid_viewer_matrix(pv)) return invalid("options.previous.view_proj", "is singular or not finite");
    if (pv.extent.width == 0 || pv.extent.height == 0 || pv.extent.width > m.info.max_extent.width ||
        pv.extent.height > m.info.max_extent.height) {
      return invalid("options.previous.extent", "must be non-zero and within max_extent");
    }
  }

  m.slot = uint32_t(m.frame_counter % m.info.frames_in_flight);
  ++m.frame_counter;
  FrameSlot& slot = m.slots[m.slot];
  POLYVOL_VK_CHECK(vkResetDescriptorPool(m.dev(), slot.pool, 0));
  if (slot.adaptive_pool) POLYVOL_VK_CHECK(vkResetDescriptorPool(m.dev(), slot.adaptive_pool, 0));
  slot.static_triangles = 0;
  slot.adaptive_draws.clear();
  m.last_slot = m.slot;
  slot.medium = medium;
  slot.tables.clear();
  slot.vertices.chunk = 0;
  slot.vertices.used = 0;
  m.medium = medium;
  m.viewer = viewer;
  m.lights_this_frame = 0;

  // Frame constants (double on the host): the full-res block at the slot's start, the internal
  // (jittered, low-res) block after it.
  const glm::dvec3 eye(viewer.eye);
  const double W = viewer.extent.width, H = viewer.extent.height;
  const int s = m.settings.internal_scale;
  gpu::VolumeFrameBlock fb = frame_block(vp, eye, W, H, viewer.reversed_z);
  m.raster_view_proj = vp;
  m.raster_size = glm::dvec2(W, H);
  auto* base = static_cast<char*>(m.ubo.mapped) + slot.ubo_offset;
  if (m.internal) {
    m.lo_extent = {(viewer.extent.width + uint32_t(s) - 1) / uint32_t(s),
                   (viewer.extent.height + uint32_t(s) - 1) / uint32_t(s)};
    // The sub-pixel cell this frame's low-res samples take: the jitter sequence (temporal) or the
    // cell at the block centre (s/2, rounded down-right).  Low-res sample P is then the ray of
    // full-res pixel centre sP + k + 0.5, i.e. the unjittered low-res position P + 0.5 + o.
    m.cell = m.settings.temporal ? m.cells[m.jitter_index % m.cells.size()] : glm::ivec2(s / 2);
    if (m.settings.temporal) ++m.jitter_index;
    const glm::dvec2 o = (glm::dvec2(m.cell) + 0.5) / double(s) - 0.5;
    const double Wl = W / s, Hl = H / s;
    glm::dmat4 jit(1.0);  // NDC shift −2o/(W/s): jittered raster position = unjittered − o
    jit[3][0] = -2.0 * o.x / Wl;
    jit[3][1] = -2.0 * o.y / Hl;
    gpu::VolumeFrameBlock lb = frame_block(jit * vp, eye, Wl, Hl, viewer.reversed_z);
    m.raster_view_proj = jit * vp;
    m.raster_size = glm::dvec2(Wl, Hl);
    const int flags = (m.settings.temporal ? MEDIA_VOLUME_FLAG_TEMPORAL : 0);
    m.history_valid = use_prev && m.have_history;
    for (gpu::VolumeFrameBlock* b : {&fb, &lb}) {
      b->internal = glm::vec4(float(s), m.settings.bilateral_sigma, float(o.x), float(o.y));
      b->knobs = glm::ivec4(m.settings.temporal ? MEDIA_VOLUME_DOWNSAMPLE_NEAREST : int(m.settings.depth_downsample),
                            int(m.settings.upsample), int(m.samples), flags | (m.history_valid ? MEDIA_VOLUME_FLAG_HISTORY : 0));
      b->cell = glm::ivec4(m.cell.x, m.cell.y, int(viewer.extent.width), int(viewer.extent.height));
      b->temporal = glm::vec4(m.settings.temporal_blend, m.settings.temporal_depth_tolerance, 0.0f, 0.0f);
      b->post.y = m.settings.temporal_clip_margin;
    }
    if (m.history_valid) {
      const Viewer& pv = *options.previous;
      glm::dmat4 vinv(1.0);
      vinv[0][0] = 2.0 / W;
      vinv[1][1] = 2.0 / H;
      vinv[3][0] = -1.0;
      vinv[3][1] = -1.0;
      const glm::dmat4 pvp(pv.view_proj);
      fb.reproject = to_float(pvp * glm::inverse(vp) * vinv);
      const glm::dmat4 pinv = glm::inverse(pvp);
      fb.prev_w = glm::vec4(float(pinv[0][3]), float(pinv[1][3]), float(pinv[2][3]), float(pinv[3][3]));
      fb.temporal.z = float(pv.extent.width);
      fb.temporal.w = float(pv.extent.height);
    }
    std::memcpy(base + m.frame_stride, &lb, sizeof(lb));
  }
  std::memcpy(base, &fb, sizeof(fb));

  // Frame sets: full-res (binding 3 = the caller's depth) and, with the knobs, internal
  // (binding 3 = the downsampled depth).  Binding 4 is the caller's depth in both.
  auto frame_set = [&](VkDeviceSize off, VkImageView depth_view, VkImageLayout depth_layout) -> Result<VkDescriptorSet> {
    Result<VkDescriptorSet> set = m.alloc_set(m.frame_layout);
    if (!set) return set.error();
    VkDescriptorBufferInfo bfr{m.ubo.buffer, slot.ubo_offset + off, sizeof(gpu::VolumeFrameBlock)};
    VkDescriptorBufferInfo bmed{medium->ubo.buffer, 0, sizeof(gpu::GpuMedium)};
    VkDescriptorImageInfo ilut{m.nearest, medium->lut.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkDescriptorImageInfo idep{m.nearest, depth_view, depth_layout};
    VkDescriptorImageInfo ifull{m.nearest, depth.view, depth.layout};
    VkWriteDescriptorSet w[5]{};
    for (uint32_t i = 0; i < 5; ++i) {
      w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
      w[i].dstSet = set.value();
      w[i].dstBinding = i;
      w[i].descriptorCount = 1;
      w[i].descriptorType = i < 2 ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    }
    w[0].pBufferInfo = &bfr;
    w[1].pBufferInfo = &bmed;
    w[2].pImageInfo = &ilut;
    w[3].pImageInfo = &idep;
    w[4].pImageInfo = &ifull;
    vkUpdateDescriptorSets(m.dev(), 5, w, 0, nullptr);
    return set.value();
  };
  Result<VkDescriptorSet> fs = frame_set(0, depth.view, depth.layout);
  if (!fs) return fs.error();
  m.full_set = m.frame_set = fs.value();
  if (m.internal) {
    Result<VkDescriptorSet> ls = frame_set(m.frame_stride, m.depth_lo.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    if (!ls) return ls.error();
    m.frame_set = ls.value();
  }

  // Barriers: the caller's depth (no layout change), our attachments (contents discarded).
  image_barrier(cmd, depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, depth.layout, depth.layout,
                VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  const VkImage color = m.internal ? m.accum_ms.image : m.accum.image;
  const VkImage ds = m.internal ? m.ds_ms.image : m.ds.image;
  if (m.internal) {  // the downsampled depth, then readable by the depth copy and the passes
    image_barrier(cmd, m.depth_lo.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                  VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    m.begin_color(cmd, {m.depth_lo.view}, m.lo_extent);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.down_pipe);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.volume_pl, 0, 1, &m.frame_set, 0, nullptr);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    vkCmdEndRendering(cmd);
    image_barrier(cmd, m.depth_lo.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                  VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                  VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  }
  image_barrier(cmd, color, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT,
                VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  image_barrier(cmd, ds, VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT,
                VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
  m.begin_rendering(cmd, true);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.volume_pl, 0, 1, &m.frame_set, 0, nullptr);
  if (m.copy_ms_pipes.empty()) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.copy_pipe);
    vkCmdDraw(cmd, 3, 1, 0, 0);
  } else {  // one draw per sample: each sample's depth is the full-res depth under it
    for (uint32_t k = 0; k < m.copy_ms_pipes.size(); ++k) {
      const glm::ivec4 push(int(k), 0, 0, 0);
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.copy_ms_pipes[k]);
      vkCmdPushConstants(cmd, m.volume_pl, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push),
                         &push);
      vkCmdDraw(cmd, 3, 1, 0, 0);
    }
  }
  vkCmdEndRendering(cmd);
  m.in_frame = true;
  m.ended = false;
  return true;
}

// Cascaded directional shadow maps (ShadowMapKind::cascaded; volumetric.h): validates the
// cascades and fills the light block's face matrices, view axis and splits.
static Result<bool> setup_cascades(const ShadowCascades& c, const glm::mat4& viewer_view_proj, gpu::VolumeLightBlock& lb,
                                   glm::dmat4* face_proj, int& faces) {
  auto num = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", x);
    return std::string(buf);
  };
  if (c.count < 1 || c.count > max_cascades) {
    return invalid("shadow_map.cascades.count", std::to_string(c.count) + " must lie in [1, " +
                                                    std::to_string(max_cascades) + "]");
  }
  for (uint32_t k = 0; k <= c.count; ++k) {
    const float z = c.splits[k];
    const std::string field = "shadow_map.cascades.splits[" + std::to_string(k) + "]";
    if (std::isnan(z) || (std::isinf(z) && !(k == c.count && z > 0.0f))) {
      return invalid(field, num(z) + " must be finite (only the last split may be +inf)");
    }
    if (k == 0 && !(z >= 0.0f)) return invalid(field, num(z) + " must be >= 0 (a view depth)");
    if (k > 0 && !(z > c.splits[k - 1])) {
      return invalid(field, num(z) + " must exceed splits[" + std::to_string(k - 1) + "] = " + num(c.splits[k - 1]) +
                                " (splits strictly increasing)");
    }
  }
  for (uint32_t k = 0; k < c.count; ++k) {
    const glm::dmat4 p(c.light_view_proj[k]);
    const double det = glm::determinant(p);
    if (!std::isfinite(det) || det == 0.0) {
      return invalid("shadow_map.cascades.light_view_proj[" + std::to_string(k) + "]", "is singular or not finite");
    }
    face_proj[k] = p;
  }
  // The viewer's clip-w row: w(eye + X) − w(eye) = f·X for eye-relative X.
  const glm::dvec3 f(viewer_view_proj[0][3], viewer_view_proj[1][3], viewer_view_proj[2][3]);
  if (!(glm::length(f) > 0.0) || !std::isfinite(glm::length(f))) {
    return invalid("viewer.view_proj", "cascades need a perspective viewer (its clip-w row is zero or not finite)");
  }
  faces = int(c.count);
  lb.params.z = faces;
  lb.cascade_axis = glm::vec4(glm::vec3(f), float(c.count));
  for (uint32_t k = 0; k <= c.count; ++k) lb.cascade_splits[k / 4][k % 4] = c.splits[k];
  return true;
}

Result<bool> VolumetricContext::render_volume(VkCommandBuffer cmd, const ShadowMap& shadow, const Light& light,
                                              const VolumeDesc& volume) {
  Impl& m = *impl_;
  if (!m.in_frame) return invalid("render_volume", "called outside begin_accumulation/end_accumulation");
  if (!cmd) return invalid("cmd", "is VK_NULL_HANDLE");
  if (m.lights_this_frame >= m.info.max_lights_per_frame) {
    return invalid("render_volume", "more than info.max_lights_per_frame lights in one frame");
  }
  if (!shadow.image || !shadow.view) return invalid("shadow_map.view", "is VK_NULL_HANDLE");
  if (!sampleable_layout(shadow.layout)) return invalid("shadow_map.layout", "must be a layout the shader can sample");
  if (!(shadow.usage & VK_IMAGE_USAGE_SAMPLED_BIT)) {
    return invalid("shadow_map.usage", usage_text(shadow.usage) + " lacks VK_IMAGE_USAGE_SAMPLED_BIT (the mesh pass samples it)");
  }
  if (shadow.extent.width < 2 || shadow.extent.height < 2) {
    return invalid("shadow_map.extent", std::to_string(shadow.extent.width) + "x" +
                                            std::to_string(shadow.extent.height) + ": at least 2x2 texels");
  }
  if (shadow.kind == ShadowMapKind::dual_paraboloid) {
    return unsupported("shadow_map.kind", "dual_paraboloid (not polygonal; use a cube map for omni lights)");
  }
  if ((light.type == LightType::omni) != (shadow.kind == ShadowMapKind::cube)) {
    return invalid("shadow_map.kind", "omni lights take a cube map, directional and spot lights a simple one");
  }
  if (shadow.kind == ShadowMapKind::cascaded && light.type != LightType::directional) {
    return invalid("shadow_map.kind", "cascaded maps are for directional lights only");
  }
  // Mesh grid: one vertex per texel, or a coarser grid (VolumeDesc::mesh_resolution, or the
  // settings' mesh_divisor) whose vertices carry the max forward depth of their footprint.
  uint32_t mesh_x = shadow.extent.width, mesh_y = shadow.extent.height;
  {
    int req = volume.mesh_resolution;
    if (req == 0 && m.settings.mesh_divisor > 1) req = std::max(2, int(shadow.extent.width) / m.settings.mesh_divisor);
    if (req != 0 && req < 2) return invalid("volume.mesh_resolution", std::to_string(req) + ": at least 2 (0 = per texel)");
    if (req > int(shadow.extent.width)) {
      return unsupported("volume.mesh_resolution", std::to_string(req) + " exceeds the shadow map's " +
                                                       std::to_string(shadow.extent.width) + " texels");
    }
    if (req != 0 && req < int(shadow.extent.width)) {
      mesh_x = uint32_t(req);
      mesh_y = uint32_t(std::clamp(int(std::lround(double(req) * shadow.extent.height / shadow.extent.width)), 2,
                                   int(shadow.extent.height)));
    }
  }
  const bool coarse = mesh_x != shadow.extent.width || mesh_y != shadow.extent.height;
  const bool adaptive = m.settings.adaptive_mesh_pixels > 0.0f;
  if (adaptive && volume.mesh_resolution != 0) {
    return unsupported("volume.mesh_resolution", std::to_string(volume.mesh_resolution) +
                                                     " with settings.adaptive_mesh_pixels > 0 (the adaptive mesh refines "
                                                     "the per-texel grid; use 0)");
  }
  if (!std::isfinite(volume.depth_bias)) return invalid("volume.depth_bias", "must be finite");
  if (std::string why = shadow_prefilter_problem(volume.prefilter, "volume.prefilter"); !why.empty()) {
    return Error{ErrorCode::invalid_data, why};
  }
  for (int c = 0; c < 3; ++c) {
    if (!(light.intensity[c] >= 0.0f) || !std::isfinite(light.intensity[c])) {
      return invalid("light.intensity", "must be finite and >= 0");
    }
  }
  const Medium& med = m.medium->medium;
  const glm::dvec3 eye(m.viewer.eye);
  gpu::VolumeLightBlock lb{};
  int faces = 1;
  glm::dmat4 face_proj[6];
  if (light.type == LightType::directional) {
    const glm::dvec3 l(light.direction);
    if (!(glm::length(l) > 0.0)) return invalid("light.direction", "must be non-zero");
    const glm::dvec3 ln = glm::normalize(l);
    lb.params = glm::ivec4(MEDIA_VOLUME_LIGHT_DIRECTIONAL, 0, 1, 0);
    lb.axis = glm::vec4(glm::vec3(ln), 0.0f);
    face_proj[0] = glm::dmat4(shadow.light_view_proj);
    if (shadow.kind == ShadowMapKind::cascaded) {
      if (Result<bool> r = setup_cascades(shadow.cascades, m.viewer.view_proj, lb, face_proj, faces); !r) return r;
    }
    // μ = −v·l varies per pixel: the GPU evaluates σ_s p(μ) from the medium's terms.
  } else {
    // Attenuation: inverse_square through the medium-only table, anything through the light's
    // attenuation table (which must match the light and the frame's medium).
    try {
      light.attenuation.validate("light.attenuation");
    } catch (const ValidationError& e) {
      return Error{ErrorCode::invalid_data, e.what()};
    }
    if (const DeviceLightTable* t = light.attenuation_table.get(); t) {
      if (t->context != &m) return invalid("light.attenuation_table", "was created by another VolumetricContext");
      if (!same_attenuation(t->attenuation, light.attenuation)) {
        return invalid("light.attenuation_table", "was built for attenuation " + describe(t->attenuation) +
                                                      ", the light has " + describe(light.attenuation));
      }
      if (!same_medium(t->medium, m.medium->medium)) {
        return invalid("light.attenuation_table",
                       "was built for a different medium than begin_accumulation's (sigma_t " +
                           std::to_string(t->medium.sigma_t()[1]) + " vs " +
                           std::to_string(m.medium->medium.sigma_t()[1]) + " in green, or its phase terms)");
      }
    } else if (light.attenuation.kind != AttenuationKind::inverse_square) {
      return invalid("light.attenuation_table", "is null: attenuation " + describe(light.attenuation) +
                                                    " needs a table (VolumetricContext::create_light_table)");
    }
    if (!(light.min_distance > 0.0f)) return invalid("light.min_distance", "must be > 0");
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(light.position[i])) return invalid("light.position", "must be finite");
    }
    const glm::dvec3 rel = glm::dvec3(light.position) - eye;
    lb.position = glm::vec4(glm::vec3(rel), light.min_distance);
    if (light.type == LightType::spot) {
      if (!(light.cos_outer >= 1e-4f && light.cos_outer < 1.0f)) {
        return invalid("light.cos_outer", std::to_string(light.cos_outer) + " must lie in [1e-4, 1)");
      }
      if (!(glm::length(light.direction) > 0.0f)) return invalid("light.direction", "must be non-zero");
      if (light.falloff == SpotFalloff::custom && !(light.power >= 0.0f && std::isfinite(light.power))) {
        return invalid("light.power", "must be finite and >= 0");
      }
      if (light.falloff != SpotFalloff::none && (light.nodes < 1 || light.nodes > MEDIA_VOLUME_MAX_NODES)) {
        return invalid("light.nodes", std::to_string(light.nodes) + " must lie in [1, 64]");
      }
      if (light.falloff == SpotFalloff::fixed && !med.terms().empty() && m.medium->table_layers < 3 &&
          !light.attenuation_table) {
        return invalid("light.falloff", "fixed needs a 3-layer table (LutOptions::spot_layers)");
      }
      const glm::dvec3 ax = glm::normalize(glm::dvec3(light.direction));
      const double co = light.cos_outer;
      lb.axis = glm::vec4(glm::vec3(ax), float(co));
      lb.intensity.a = float(std::sqrt((1.0 - co) * (1.0 + co)));
      const int falloff = light.falloff == SpotFalloff::none    ? MEDIA_GPU_FALLOFF_NONE
                          : light.falloff == SpotFalloff::fixed ? MEDIA_GPU_FALLOFF_FIXED
                                                                : MEDIA_GPU_FALLOFF_CUSTOM;
      lb.params = glm::ivec4(MEDIA_VOLUME_LIGHT_SPOT, falloff, 1, light.nodes);
      lb.spot = glm::vec4(light.falloff == SpotFalloff::custom ? light.power : 1.0f, 0.0f, 0.0f, 0.0f);
      // The Gauss–Legendre rule of media/spot.h's custom path (and of fixed's fallback).
      const quad::GaussLegendreRule rule = quad::gauss_legendre(light.nodes);
      for (int k = 0; k < light.nodes; ++k) {
        lb.gl_rule[k / 2][2 * (k % 2)] = float(rule.x[std::size_t(k)]);
        lb.gl_rule[k / 2][2 * (k % 2) + 1] = float(rule.w[std::size_t(k)]);
      }
      face_proj[0] = glm::dmat4(shadow.light_view_proj);
    } else {
      if (!(shadow.near_plane > 0.0f && shadow.far_plane > shadow.near_plane)) {
        return invalid("shadow_map.near_plane", "need 0 < near_plane < far_plane");
      }
      faces = 6;
      lb.params = glm::ivec4(MEDIA_VOLUME_LIGHT_OMNI, 0, 6, 0);
      for (int f = 0; f < 6; ++f) {
        face_proj[f] = cube_face_view_proj(f, glm::dmat4(shadow.light_view_proj), shadow.near_plane, shadow.far_plane,
                                           shadow.reversed_z);
      }
    }
  }
  lb.intensity = glm::vec4(light.intensity, lb.intensity.a);
  // The attenuation table flag (checked above; the spot branch has written lb.spot.x).
  if (light.type != LightType::directional && light.attenuation_table) lb.spot.y = 1.0f;
  lb.shadow = glm::vec4(float(mesh_x), float(mesh_y), volume.depth_bias, shadow.reversed_z ? 1.0f : 0.0f);
  lb.texels = glm::ivec4(int(shadow.extent.width), int(shadow.extent.height), coarse ? 1 : 0, 0);
  const glm::dmat4 vp(m.viewer.view_proj);
  const glm::dmat4 to_rel = glm::translate(glm::dmat4(1.0), -eye);
  VkFrontFace front[6];
  for (int f = 0; f < faces; ++f) {
    const double det = glm::determinant(face_proj[f]);
    if (!std::isfinite(det) || det == 0.0) return invalid("shadow_map.light_view_proj", "is singular or not finite");
    const glm::dmat4 inv = glm::inverse(face_proj[f]);
    lb.ndc_to_rel[f] = to_float(to_rel * inv);
    double s = glm::determinant(vp * inv) > 0.0 ? 1.0 : -1.0;
    if (shadow.reversed_z) s = -s;
    if (m.viewer.reversed_z) s = -s;
    front[f] = s > 0.0 ? VK_FRONT_FACE_COUNTER_CLOCKWISE : VK_FRONT_FACE_CLOCKWISE;
  }
  // A medium without phase terms (a vacuum, a pure absorber) scatters nothing: L_s = 0 for every
  // light, so the validated light's volume is skipped (apply_lighting still applies T).
  if (med.terms().empty()) {
    ++m.lights_this_frame;
    return true;
  }

  FrameSlot& slot = m.slots[m.slot];
  const VkDeviceSize off = slot.ubo_offset + 2 * m.frame_stride + m.light_stride * m.lights_this_frame;
  std::memcpy(static_cast<char*>(m.ubo.mapped) + off, &lb, sizeof(lb));
  const uint32_t vertex_count =
      uint32_t(faces) * 2u * (mesh_x + 2u) * (mesh_y + 2u);
  Result<VkDescriptorBufferInfo> verts = m.alloc_vertices(VkDeviceSize(vertex_count) * 16u);
  if (!verts) return verts.error();
  Result<VkDescriptorSet> set = m.alloc_set(m.light_layout);
  if (!set) return set.error();
  VkDescriptorSet ls = set.value();
  VkDescriptorBufferInfo bl{m.ubo.buffer, off, sizeof(gpu::VolumeLightBlock)};
  VkDescriptorImageInfo ish{m.nearest, shadow.view, shadow.layout};
  // VolumeDesc::prefilter: the caller's map → the pass's filtered image (shadow_prefilter_pass.h),
  // which the vertices pass then samples at binding 1 instead (none: nothing recorded here).
  if (volume.prefilter.kind != ShadowPrefilterKind::none) {
    if (!m.prefilter) {
      Result<std::unique_ptr<ShadowPrefilterPass>> p = ShadowPrefilterPass::create(
          m.info.physical_device, m.dev(), uint32_t(m.slots.size()), m.info.max_lights_per_frame);
      if (!p) return p.error();
      m.prefilter = std::move(p).value();
    }
    image_barrier(cmd, shadow.image, VK_IMAGE_ASPECT_DEPTH_BIT, shadow.layout, shadow.layout,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    const bool array = shadow.kind == ShadowMapKind::cube || shadow.kind == ShadowMapKind::cascaded;
    Result<VkImageView> fv = m.prefilter->record(cmd, m.slot, m.frame_counter, m.nearest, shadow.view, shadow.layout,
                                                 array, shadow.extent, uint32_t(faces), volume.prefilter,
                                                 shadow.reversed_z);
    if (!fv) return fv.error();
    ish = VkDescriptorImageInfo{m.nearest, fv.value(), VK_IMAGE_LAYOUT_GENERAL};
  }
  Result<IndexMesh*> mesh = m.mesh(mesh_x, mesh_y);
  if (!mesh) return mesh.error();
  VkDescriptorBufferInfo bidx{mesh.value()->buffer.buffer, 0, VkDeviceSize(mesh.value()->count) * sizeof(uint32_t)};
  // The adaptive mesh (RenderSettings::adaptive_mesh_pixels): per face a region of `cap` indices
  // (the full mesh's count bounds every level assignment) that the passes fill, and its draw
  // command; the mesh draw reads that region at binding 3 instead of the static mesh.
  VkDescriptorSet as = VK_NULL_HANDLE;
  VkDeviceSize draw_off = 0;
  uint32_t tiles = 0, fixed_count = 0;
  const uint32_t cap = mesh.value()->count;
  if (adaptive) {
    if (Result<bool> r = m.init_adaptive(); !r) return r;
    auto key = std::make_pair(mesh_x, mesh_y);
    auto it = m.border_meshes.find(key);
    if (it == m.border_meshes.end()) {
      std::vector<uint32_t> idx = volume_mesh_border_indices(mesh_x, mesh_y);
      Result<OwnedBuffer> b = OwnedBuffer::host(m.info.physical_device, m.dev(), idx.size() * sizeof(uint32_t),
                                             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
      if (!b) return b.error();
      IndexMesh bm;
      bm.buffer = std::move(b).value();
      bm.count = uint32_t(idx.size());
      std::memcpy(bm.buffer.mapped, idx.data(), idx.size() * sizeof(uint32_t));
      it = m.border_meshes.emplace(key, std::move(bm)).first;
    }
    fixed_count = it->second.count;
    tiles = uint32_t(kernels::adaptive_tiles(int(mesh_x)) * kernels::adaptive_tiles(int(mesh_y)));
    Result<VkDescriptorBufferInfo> lev = m.alloc_vertices(VkDeviceSize(faces) * tiles * 4u);
    if (!lev) return lev.error();
    Result<VkDescriptorBufferInfo> gen = m.alloc_vertices(VkDeviceSize(faces) * cap * 4u);
    if (!gen) return gen.error();
    bidx = gen.value();
    draw_off = m.draws_stride * m.lights_this_frame;
    auto ai = vk_struct<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
    ai.descriptorPool = slot.adaptive_pool;
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &m.adaptive_layout;
    POLYVOL_VK_CHECK(vkAllocateDescriptorSets(m.dev(), &ai, &as));
    const VkDescriptorBufferInfo ab[5] = {
        lev.value(),
        {slot.draws.buffer, draw_off, sizeof(VkDrawIndirectCommand) * uint32_t(faces)},
        {it->second.buffer.buffer, 0, VkDeviceSize(fixed_count) * sizeof(uint32_t)},
        gen.value(),
        {m.ubo.buffer, slot.ubo_offset + (m.internal ? m.frame_stride : 0), sizeof(gpu::VolumeFrameBlock)}};
    VkWriteDescriptorSet aw[5]{};
    for (uint32_t i = 0; i < 5; ++i) {
      aw[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
      aw[i].dstSet = as;
      aw[i].dstBinding = i;
      aw[i].descriptorCount = 1;
      aw[i].descriptorType = i == 4 ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      aw[i].pBufferInfo = &ab[i];
    }
    vkUpdateDescriptorSets(m.dev(), 5, aw, 0, nullptr);
    slot.adaptive_draws.emplace_back(draw_off, faces);
  } else {
    slot.static_triangles += uint64_t(faces) * (cap / 3u);
  }
  // Binding 4: the attenuation table (spot/omni with one), else the dummy — always written.
  const DeviceLightTable* table = light.type != LightType::directional ? light.attenuation_table.get() : nullptr;
  VkDescriptorBufferInfo btab{table ? table->buffer.buffer : m.dummy_table.buffer, 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet w[5]{};
  for (uint32_t i = 0; i < 5; ++i) {
    w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    w[i].dstSet = ls;
    w[i].dstBinding = i;
    w[i].descriptorCount = 1;
  }
  w[0].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
  w[0].pBufferInfo = &bl;
  w[1].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  w[1].pImageInfo = &ish;
  w[2].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  w[2].pBufferInfo = &verts.value();
  w[3].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  w[3].pBufferInfo = &bidx;
  w[4].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  w[4].pBufferInfo = &btab;
  vkUpdateDescriptorSets(m.dev(), 5, w, 0, nullptr);
  if (table) slot.tables.push_back(light.attenuation_table);  // alive while the frame may be in flight
  ++m.lights_this_frame;

  // The mesh's vertices: the shadow map (caller's writes → our compute reads) → the arena.
  image_barrier(cmd, shadow.image, VK_IMAGE_ASPECT_DEPTH_BIT, shadow.layout, shadow.layout,
                VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  VkDescriptorSet sets[2] = {m.frame_set, ls};
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE,
                    shadow.kind == ShadowMapKind::cube || shadow.kind == ShadowMapKind::cascaded ? m.vertices_cube_pipe
                                                                                                : m.vertices_pipe);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.volume_pl, 0, 2, sets, 0, nullptr);
  vkCmdDispatch(cmd, (vertex_count + 63u) / 64u, 1, 1);
  if (adaptive) {  // levels → (refined vertices, indices): shaders/volume_adaptive_body.glsl
    auto cb = vk_struct<VkMemoryBarrier2>(VK_STRUCTURE_TYPE_MEMORY_BARRIER_2);
    cb.srcStageMask = cb.dstStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
    cb.srcAccessMask = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
    cb.dstAccessMask = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
    auto cd = vk_struct<VkDependencyInfo>(VK_STRUCTURE_TYPE_DEPENDENCY_INFO);
    cd.memoryBarrierCount = 1;
    cd.pMemoryBarriers = &cb;
    struct {
      glm::ivec4 n;
      glm::vec4 f;
    } push{glm::ivec4(int(fixed_count), int(cap), 0, 0), glm::vec4(m.settings.adaptive_mesh_pixels, 0.0f, 0.0f, 0.0f)};
    VkDescriptorSet asets[3] = {m.frame_set, ls, as};
    vkCmdPipelineBarrier2(cmd, &cd);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.levels_pipe);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.adaptive_pl, 0, 3, asets, 0, nullptr);
    vkCmdPushConstants(cmd, m.adaptive_pl, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
    vkCmdDispatch(cmd, (uint32_t(faces) * tiles + 63u) / 64u, 1, 1);
    vkCmdPipelineBarrier2(cmd, &cd);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE,
                      shadow.kind == ShadowMapKind::cube || shadow.kind == ShadowMapKind::cascaded ? m.refine_cube_pipe
                                                                                                  : m.refine_pipe);
    vkCmdDispatch(cmd, (uint32_t(faces) * mesh_x * mesh_y + 63u) / 64u, 1, 1);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.indices_pipe);
    vkCmdDispatch(cmd, (uint32_t(faces) * (tiles + fixed_count / 3u) + 63u) / 64u, 1, 1);
    // (and the host: mesh_triangles reads the draw commands once the frame has completed)
    cb.dstStageMask = VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT |
                      VK_PIPELINE_STAGE_2_HOST_BIT;
    cb.dstAccessMask = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT |
                       VK_ACCESS_2_HOST_READ_BIT;
    vkCmdPipelineBarrier2(cmd, &cd);
  }
  auto vb = vk_struct<VkBufferMemoryBarrier2>(VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2);
  vb.srcStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
  vb.srcAccessMask = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
  vb.dstStageMask = VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT;
  vb.dstAccessMask = VK_ACCESS_2_SHADER_STORAGE_READ_BIT;
  vb.srcQueueFamilyIndex = vb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  vb.buffer = verts.value().buffer;
  vb.offset = verts.value().offset;
  vb.size = verts.value().range;
  // Our attachments: the previous passes' writes before this light's mesh and resolve.
  auto mb = vk_struct<VkMemoryBarrier2>(VK_STRUCTURE_TYPE_MEMORY_BARRIER_2);
  mb.srcStageMask = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
  mb.srcAccessMask = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  mb.dstStageMask = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT |
                    VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
  mb.dstAccessMask = VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
                     VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  auto di = vk_struct<VkDependencyInfo>(VK_STRUCTURE_TYPE_DEPENDENCY_INFO);
  di.memoryBarrierCount = 1;
  di.pMemoryBarriers = &mb;
  di.bufferMemoryBarrierCount = 1;
  di.pBufferMemoryBarriers = &vb;
  vkCmdPipelineBarrier2(cmd, &di);

  m.begin_rendering(cmd, false);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.volume_pl, 0, 2, sets, 0, nullptr);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.mesh_pipe);
  vkCmdSetDepthCompareOp(cmd, m.viewer.reversed_z ? VK_COMPARE_OP_GREATER : VK_COMPARE_OP_LESS);
  // Non-indexed: vertex k of the draw is corner k % 3 of triangle k / 3 (volume_mesh.vert reads
  // the index buffer itself, so each triangle's provoking vertex can carry its exact plane).
  // Cube faces share one stencil count and one resolve (one L_s); cascade f has its own G_f, so
  // each cascade's mesh is followed by its own resolve (which resets the count to 0).
  const bool per_face_resolve = shadow.kind == ShadowMapKind::cascaded;
  auto resolve = [&](int f) { m.resolve_stencil_count(cmd, f); };
  // Scissor (media/vulkan/volume_bounds.h): each face's mesh and its resolve touch only the
  // pixels the face's frustum covers on screen — exact (nothing outside can hold a fragment or a
  // non-zero stencil count), and a small light no longer pays for a full-screen resolve.  Cube
  // faces share one resolve: the union of their rectangles.  An empty rectangle (the volume is
  // off screen) skips the face's draws.
  const glm::ivec2 target = m.internal ? glm::ivec2(int(m.lo_extent.width), int(m.lo_extent.height))
                                       : glm::ivec2(int(m.viewer.extent.width), int(m.viewer.extent.height));
  PixelRect rects[6], all{};
  for (int f = 0; f < faces; ++f) {
    rects[f] = light_volume_screen_rect(m.raster_view_proj, m.raster_size, target, face_proj[f]);
    all = union_of(all, rects[f]);
  }
  auto scissor = [&](const PixelRect& r) {
    const VkRect2D sc{{r.x0, r.y0}, {uint32_t(r.x1 - r.x0), uint32_t(r.y1 - r.y0)}};
    vkCmdSetScissor(cmd, 0, 1, &sc);
  };
  if (!per_face_resolve && !all.empty()) scissor(all);
  bool mesh_bound = true;
  for (int f = 0; f < faces; ++f) {
    if (rects[f].empty()) continue;
    if (per_face_resolve) scissor(rects[f]);
    if (!mesh_bound) {  // back from the resolve pipeline (static depth state): re-set
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.mesh_pipe);
      vkCmdSetDepthCompareOp(cmd, m.viewer.reversed_z ? VK_COMPARE_OP_GREATER : VK_COMPARE_OP_LESS);
      mesh_bound = true;
    }
    glm::ivec4 push(f, 0, 0, 0);
    vkCmdPushConstants(cmd, m.volume_pl, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
    vkCmdSetFrontFace(cmd, front[f]);
    if (adaptive) {
      vkCmdDrawIndirect(cmd, slot.draws.buffer, draw_off + sizeof(VkDrawIndirectCommand) * uint32_t(f), 1,
                        sizeof(VkDrawIndirectCommand));
    } else {
      vkCmdDraw(cmd, mesh.value()->count, 1, 0, 0);
    }
    if (per_face_resolve) {
      resolve(f);
      mesh_bound = false;
    }
  }
  if (!per_face_resolve && !all.empty()) resolve(0);
  vkCmdEndRendering(cmd);
  return true;
}

Result<bool> VolumetricContext::end_accumulation(VkCommandBuffer cmd) {
  Impl& m = *impl_;
  if (!m.in_frame) return invalid("end_accumulation", "called without begin_accumulation");
  if (!cmd) return invalid("cmd", "is VK_NULL_HANDLE");
  if (m.internal) {
    const VkPipelineStageFlags2 att = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
    const VkPipelineStageFlags2 frag = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
    const VkAccessFlags2 aw = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, sr = VK_ACCESS_2_SHADER_SAMPLED_READ_BIT;
    const VkImageLayout CA = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, RO = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    const bool ms = m.samples != VK_SAMPLE_COUNT_1_BIT;
    image_barrier(cmd, m.accum_ms.image, VK_IMAGE_ASPECT_COLOR_BIT, CA, RO, att, aw, frag | VK_PIPELINE_STAGE_2_COPY_BIT,
                  sr | (ms ? 0 : VK_ACCESS_2_TRANSFER_READ_BIT));
    const OwnedImage& lo = ms ? m.lo_res : m.accum_ms;
    if (ms) {  // custom resolve: the average of the samples
      Result<VkDescriptorSet> rset = m.post_set(m.depth_lo.view, m.depth_lo.view, m.depth_lo.view, m.accum_ms.view);
      if (!rset) return rset.error();
      image_barrier(cmd, m.lo_res.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, CA,
                    VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT, att,
                    aw);
      m.begin_color(cmd, {m.lo_res.view}, m.lo_extent);
      VkDescriptorSet sets[2] = {m.frame_set, rset.value()};
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.resolve_ms_pipe);
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.post_pl, 0, 2, sets, 0, nullptr);
      vkCmdDraw(cmd, 3, 1, 0, 0);
      vkCmdEndRendering(cmd);
      image_barrier(cmd, m.lo_res.image, VK_IMAGE_ASPECT_COLOR_BIT, CA, RO, att, aw, frag | VK_PIPELINE_STAGE_2_COPY_BIT,
                    sr | VK_ACCESS_2_TRANSFER_READ_BIT);
    }
    // Upsampling (+ temporal filter) into the full-res accumulation (and the next history).
    const bool temporal = m.settings.temporal;
    const uint32_t prev = m.history_cur ^ 1u;
    if (temporal) {
      for (uint32_t h : {prev, m.history_cur}) {
        const bool read = h == prev;
        if (read && m.history_ready[h]) continue;  // left readable by the previous frame
        image_barrier(cmd, m.history[h].image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, read ? RO : CA,
                      VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT,
                      read ? frag : att, read ? sr : aw);
        m.history_ready[h] = false;
      }
    }
    Result<VkDescriptorSet> uset =
        m.post_set(lo.view, m.depth_lo.view, temporal ? m.history[prev].view : m.depth_lo.view, m.depth_lo.view);
    if (!uset) return uset.error();
    image_barrier(cmd, m.accum.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, CA,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT, att, aw);
    if (temporal) m.begin_color(cmd, {m.accum.view, m.history[m.history_cur].view}, m.viewer.extent);
    else m.begin_color(cmd, {m.accum.view}, m.viewer.extent);
    VkDescriptorSet sets[2] = {m.full_set, uset.value()};
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.upsample_pipe);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.post_pl, 0, 2, sets, 0, nullptr);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    vkCmdEndRendering(cmd);
    if (temporal) {
      image_barrier(cmd, m.history[m.history_cur].image, VK_IMAGE_ASPECT_COLOR_BIT, CA, RO, att, aw, frag, sr);
      m.history_ready[m.history_cur] = true;
      m.history_cur = prev;
      m.have_history = true;
    }
  }
  m.clamp_accumulation(cmd);
  image_barrier(cmd, m.accum.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
  m.in_frame = false;
  m.ended = true;
  return true;
}

Result<bool> VolumetricContext::apply_lighting(VkCommandBuffer cmd, const ColorTarget& target, const PostDesc& post) {
  Impl& m = *impl_;
  if (!m.ended) return invalid("apply_lighting", "needs end_accumulation first");
  if (!cmd) return invalid("cmd", "is VK_NULL_HANDLE");
  if (!target.image || !target.view) return invalid("target.view", "is VK_NULL_HANDLE");
  if (!(target.usage & VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT)) {
    return invalid("target.usage", usage_text(target.usage) + " lacks VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT (it is blended into)");
  }
  if (target.layout != VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL && target.layout != VK_IMAGE_LAYOUT_ATTACHMENT_OPTIMAL &&
      target.layout != VK_IMAGE_LAYOUT_GENERAL) {
    return invalid("target.layout", "must be COLOR_ATTACHMENT_OPTIMAL, ATTACHMENT_OPTIMAL or GENERAL");
  }
  if (!(post.exposure >= 0.0f) || !std::isfinite(post.exposure)) return invalid("post.exposure", "must be finite and >= 0");
  VkFormatProperties fp;
  vkGetPhysicalDeviceFormatProperties(m.info.physical_device, target.format, &fp);
  if (!(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT)) {
    return unsupported("target.format", "is not a blendable colour-attachment format");
  }
  auto it = m.apply_pipes.find(target.format);
  if (it == m.apply_pipes.end()) {
    Result<VkPipeline> p = m.make_pipeline(fullscreen_vert_spirv, apply_lighting_frag_spirv, m.apply_pl, PipelineKind::apply, target.format);
    if (!p) return p.error();
    it = m.apply_pipes.emplace(target.format, p.value()).first;
  }
  // exposure: the frame block's post.x (written here: the UBO is read when this executes).
  const float exposure = post.exposure;
  std::memcpy(static_cast<char*>(m.ubo.mapped) + m.slots[m.slot].ubo_offset + offsetof(gpu::VolumeFrameBlock, post),
              &exposure, sizeof(float));
  Result<VkDescriptorSet> set = m.alloc_set(m.apply_layout);
  if (!set) return set.error();
  VkDescriptorImageInfo ia{m.nearest, m.accum.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  auto w = vk_struct<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET);
  w.dstSet = set.value();
  w.dstBinding = 0;
  w.descriptorCount = 1;
  w.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  w.pImageInfo = &ia;
  vkUpdateDescriptorSets(m.dev(), 1, &w, 0, nullptr);
  image_barrier(cmd, target.image, VK_IMAGE_ASPECT_COLOR_BIT, target.layout, target.layout,
                VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT | VK_ACCESS_2_MEMORY_READ_BIT,
                VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  auto ca = vk_struct<VkRenderingAttachmentInfo>(VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO);
  ca.imageView = target.view;
  ca.imageLayout = target.layout;
  ca.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
  ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  auto ri = vk_struct<VkRenderingInfo>(VK_STRUCTURE_TYPE_RENDERING_INFO);
  ri.renderArea = {{0, 0}, m.viewer.extent};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &ca;
  vkCmdBeginRendering(cmd, &ri);
  m.set_viewport(cmd, float(m.viewer.extent.width), float(m.viewer.extent.height), m.viewer.extent);
  VkDescriptorSet sets[2] = {m.full_set, set.value()};
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, it->second);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.apply_pl, 0, 2, sets, 0, nullptr);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
  m.ended = false;
  return true;
}

}  // namespace media::vk
