// SPDX-License-Identifier: Apache-2.0
// The Vulkan scene renderer (see scene_renderer.h).  Plain Vulkan 1.3 (dynamic rendering,
// synchronization2); buffers and compute pipelines from src/vulkan/compute.h, the rest from vk_util.h.
#include "scene_renderer.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <chrono>
#include <functional>

#include "compute.h"
#include "media/half.h"
#include "render_shaders.h"
#include "render_structs.h"
#include "scene_pipelines.h"
#include "scene_stages.h"

namespace media::render {

namespace {

// Owned Vulkan objects of one frame (destroyed in reverse order of creation, then the images).
struct Garbage {
  VkDevice device = VK_NULL_HANDLE;
  std::vector<vk::OwnedImage> images;
  std::vector<std::function<void()>> items;
  ~Garbage() {
    if (device != VK_NULL_HANDLE) vkDeviceWaitIdle(device);
    for (auto it = items.rbegin(); it != items.rend(); ++it) (*it)();
  }
};

struct Image {
  VkImage image = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
};

Result<Image> create_image(vk::HeadlessDevice& dev, Garbage& g, VkFormat format, uint32_t w, uint32_t h,
                           uint32_t layers, VkImageUsageFlags usage, bool cube) {
  vk::ImageSpec spec;
  spec.format = format;
  spec.extent = {w, h};
  spec.layers = layers;
  spec.usage = usage;
  spec.flags = cube ? VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT : 0;
  spec.with_view = false;
  Result<vk::OwnedImage> img = vk::OwnedImage::create(dev.physical_device(), dev.device(), spec);
  if (!img) return img.error();
  g.images.push_back(std::move(img).value());
  return Image{g.images.back().image, g.images.back().memory};
}

Result<VkImageView> create_view(vk::HeadlessDevice& dev, Garbage& g, VkImage image, VkImageViewType type,
                                VkFormat format, VkImageAspectFlags aspect, uint32_t base_layer, uint32_t layers) {
  Result<VkImageView> view = vk::create_view(dev.device(), image, type, format, aspect, base_layer, layers);
  if (!view) return view;
  VkDevice d = dev.device();
  g.items.push_back([d, v = view.value()] { vkDestroyImageView(d, v, nullptr); });
  return view;
}

constexpr uint32_t kQueries = 9;  // the frame's timestamps

// Cascade splits as the GPU gets them (float), for the library, the scene shading and the reference.
std::vector<float> float_splits(const ShadowProjection& pj) {
  std::vector<float> f;
  for (double z : pj.splits) f.push_back(float(z));
  return f;
}

// One shadow map per light: the image, a view per face, the 2D-array view of the faces, the
// context's view and a read-back buffer.
Result<std::vector<LightShadow>> create_shadow_maps(vk::HeadlessDevice& dev, Garbage& g,
                                                   const std::vector<LightSetup>& lights,
                                                   const std::vector<ShadowProjection>& projs,
                                                   VkImageUsageFlags depth_usage) {
  std::vector<LightShadow> ls(lights.size());
  for (std::size_t i = 0; i < lights.size(); ++i) {
    LightShadow& L = ls[i];
    L.n = uint32_t(lights[i].shadow_size);
    L.faces = uint32_t(projs[i].faces.size());
    auto shadow = create_image(dev, g, VK_FORMAT_D32_SFLOAT, L.n, L.n, L.faces, depth_usage, projs[i].cube);
    if (!shadow) return shadow.error();
    L.image = shadow.value().image;
    for (uint32_t f = 0; f < L.faces; ++f) {
      auto v = create_view(dev, g, L.image, VK_IMAGE_VIEW_TYPE_2D, VK_FORMAT_D32_SFLOAT, VK_IMAGE_ASPECT_DEPTH_BIT, f, 1);
      if (!v) return v.error();
      L.face_views.push_back(v.value());
    }
    auto av = create_view(dev, g, L.image, VK_IMAGE_VIEW_TYPE_2D_ARRAY, VK_FORMAT_D32_SFLOAT, VK_IMAGE_ASPECT_DEPTH_BIT, 0,
                          L.faces);
    if (!av) return av.error();
    L.array_view = av.value();
    // The context takes a 2D view (simple) or a 2D-array view of the six faces (cube) or of the
    // cascades (cascaded).
    const bool array = projs[i].cube || !projs[i].splits.empty();
    auto cv = create_view(dev, g, L.image, array ? VK_IMAGE_VIEW_TYPE_2D_ARRAY : VK_IMAGE_VIEW_TYPE_2D,
                          VK_FORMAT_D32_SFLOAT, VK_IMAGE_ASPECT_DEPTH_BIT, 0, L.faces);
    if (!cv) return cv.error();
    L.ctx_view = cv.value();
    auto rb = vk::Buffer::create(dev, VkDeviceSize(L.n) * L.n * L.faces * 4);
    if (!rb) return rb.error();
    L.readback = std::move(rb).value();
  }
  return ls;
}

// A pool of `count` timestamp queries when the queue supports timestamps (its valid bits in
// *ts_bits), else VK_NULL_HANDLE.
Result<VkQueryPool> timestamp_pool(vk::HeadlessDevice& dev, Garbage& g, uint32_t count, uint32_t* ts_bits) {
  const VkDevice d = dev.device();
  *ts_bits = 0;
  {
    uint32_t n = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(dev.physical_device(), &n, nullptr);
    std::vector<VkQueueFamilyProperties> qf(n);
    vkGetPhysicalDeviceQueueFamilyProperties(dev.physical_device(), &n, qf.data());
    if (dev.queue_family() < n) *ts_bits = qf[dev.queue_family()].timestampValidBits;
  }
  VkQueryPool qpool = VK_NULL_HANDLE;
  if (*ts_bits > 0) {
    VkQueryPoolCreateInfo qi{};
    qi.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
    qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qi.queryCount = count;
    POLYVOL_VK_CHECK(vkCreateQueryPool(d, &qi, nullptr, &qpool));
    g.items.push_back([d, qpool] { vkDestroyQueryPool(d, qpool, nullptr); });
  }
  return qpool;
}

// The context's view of each light and of its shadow map (media/vulkan/volumetric.h), with the
// settings' edit_volume applied.
void volume_inputs(const std::vector<LightSetup>& lights, const std::vector<ShadowProjection>& projs,
                   const std::vector<LightShadow>& ls,
                   const std::vector<std::shared_ptr<vk::DeviceLightTable>>& light_tables, const RenderSettings& s,
                   std::vector<vk::ShadowMap>& smaps, std::vector<vk::Light>& vls) {
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const ShadowProjection& pj = projs[i];
    const LightSetup& li = lights[i];
    vk::ShadowMap& smap = smaps[i];
    smap.kind = pj.cube ? vk::ShadowMapKind::cube : vk::ShadowMapKind::simple;
    smap.image = ls[i].image;
    smap.view = ls[i].ctx_view;
    smap.extent = {ls[i].n, ls[i].n};
    smap.light_view_proj = glm::mat4(pj.cube ? pj.light_view : pj.faces[0]);
    smap.near_plane = float(pj.near_plane);
    smap.far_plane = float(pj.far_plane);
    smap.reversed_z = s.shadow_reversed_z;
    if (!pj.splits.empty()) {
      smap.kind = vk::ShadowMapKind::cascaded;
      smap.cascades.count = uint32_t(pj.faces.size());
      for (std::size_t f = 0; f < pj.faces.size(); ++f) smap.cascades.light_view_proj[f] = glm::mat4(pj.faces[f]);
      const std::vector<float> sp = float_splits(pj);
      for (std::size_t k = 0; k < sp.size(); ++k) smap.cascades.splits[k] = sp[k];
    }
    vk::Light& vl = vls[i];
    vl = volume_light(li);
    vl.attenuation_table = light_tables[i];
    if (s.edit_volume) s.edit_volume(smap, vl);
  }
}

// The scene shader's light block (render_structs.h) of the first light.  Throws ValidationError
// for a light core_light refuses.
gpu::RenderLight render_light_block(const Scene& scene, const Medium& medium, const LightSetup& light,
                                    const ShadowProjection& proj, const RenderSettings& s, const glm::mat4& view_proj,
                                    uint32_t N, uint32_t faces) {
  gpu::RenderLight rl{};
  // The light as the volume renderer packs it, in world space; the surface light's r clamp is
  // the volume's h clamp floor (media::vk::gpu_distance_floor), so that a surface point at the
  // light stays finite.
  const Rgb st = medium.sigma_t();
  rl.core = vk::pack_gpu_light(vk::core_light(volume_light(light)), glm::dvec3(0.0),
                               vk::gpu_distance_floor(std::max({st.r, st.g, st.b})), false);
  rl.core.params.z = int(faces);
  rl.shadow = glm::vec4(float(N), float(N), 0.0f, s.shadow_reversed_z ? 1.0f : 0.0f);
  rl.info = glm::vec4(float(s.surface_offset), 0.0f, float(int(light.attenuation.kind)), 0.0f);
  // The surface light's A(r) and lit region are the volume's: the light's attenuation, and the
  // range its table realises (plain inverse square: unbounded).
  if (!light.plain_attenuation()) rl.info.w = float(std::min(light.range, light.attenuation.cutoff_radius()));
  const Attenuation& a = light.attenuation;
  rl.attenuation = glm::vec4(float(a.A), float(a.B), float(a.C), float(a.D));
  rl.ambient = glm::vec4(glm::vec3(scene.ambient), 0.0f);
  rl.sigma_t = glm::vec4(glm::vec3(medium.sigma_t()), 0.0f);
  for (uint32_t f = 0; f < faces; ++f) rl.face_view_proj[f] = glm::mat4(proj.faces[f]);
  if (!proj.splits.empty()) {  // cascaded: the view depth d(x) = f·(x − eye), f the clip-w row
    const glm::dmat4 vpd(view_proj);
    const glm::dvec3 fw(vpd[0][3], vpd[1][3], vpd[2][3]);
    rl.info.y = 1.0f;
    rl.cascade_axis = glm::vec4(glm::vec3(fw), float(-glm::dot(fw, glm::dvec3(glm::vec3(scene.camera.eye)))));
    const std::vector<float> sp = float_splits(proj);
    for (std::size_t k = 0; k < sp.size(); ++k) rl.cascade_splits[k / 4][k % 4] = sp[k];
  }
  return rl;
}

// The shadow faces as read back, per light (FrameResult::light_shadows; shadows = the first).
Result<void> read_shadows(const std::vector<LightShadow>& ls, const std::vector<ShadowProjection>& projs,
                          const RenderSettings& s, FrameResult& out) {
  for (std::size_t li = 0; li < ls.size(); ++li) {
    const uint32_t n = ls[li].n, nf = ls[li].faces;
    auto sd_ = ls[li].readback.download_vector<float>(std::size_t(n) * n * nf);
    if (!sd_) return sd_.error();
    ShadowSet set;
    set.reversed_z = s.shadow_reversed_z;
    set.bias = double(float(s.volume_bias));
    set.prefilter = s.prefilter;
    for (float z : float_splits(projs[li])) set.cascade_splits.push_back(double(z));
    for (uint32_t f2 = 0; f2 < nf; ++f2) {
      ShadowFace sf;
      sf.view_proj = glm::mat4(projs[li].faces[f2]);
      sf.width = sf.height = int(n);
      sf.depth.assign(sd_.value().begin() + std::ptrdiff_t(f2) * n * n,
                      sd_.value().begin() + std::ptrdiff_t(f2 + 1) * n * n);
      set.faces.push_back(std::move(sf));
    }
    out.light_shadows.push_back(std::move(set));
  }
  out.shadows = out.light_shadows[0];
  return {};
}

// The GPU times of the frame's passes (FrameResult::gpu_ms) from its timestamps, when it has them.
void read_timestamps(vk::HeadlessDevice& dev, VkQueryPool qpool, uint32_t ts_bits, bool march, FrameResult& out) {
  const VkDevice d = dev.device();
  if (qpool != VK_NULL_HANDLE) {
    std::array<std::uint64_t, kQueries> ts{};
    const uint32_t used = march ? 9 : 8;  // query 8 is written only with the baseline
    if (vkGetQueryPoolResults(d, qpool, 0, used, sizeof(ts), ts.data(), sizeof(std::uint64_t),
                              VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT) == VK_SUCCESS) {
      const double period_ms = double(dev.properties().limits.timestampPeriod) * 1e-6;
      const std::uint64_t mask = ts_bits >= 64 ? ~0ull : ((1ull << ts_bits) - 1);
      auto span_ms = [&](uint32_t a, uint32_t b) { return double((ts[b] - ts[a]) & mask) * period_ms; };
      out.gpu_ms = {{"shadow_maps", span_ms(0, 1)},      {"scene", span_ms(1, 2)},
                    {"readback_copies", span_ms(2, 3)},  {"volume_accumulation", span_ms(3, 4)},
                    {"accumulation_readback", span_ms(4, 5)}, {"apply_lighting", span_ms(5, 6)},
                    {"final_copy", span_ms(6, 7)}};
      if (march) out.gpu_ms.push_back({"raymarch", span_ms(7, 8)});
    }
  }
}

// The scene pass's set (from a pool of its own, freed with the frame): the light block and the
// first light's shadow faces.
Result<VkDescriptorSet> scene_descriptor_set(VkDevice d, Garbage& g, const FramePipelines& pipes, VkBuffer light_ubo,
                                             VkImageView shadow_view) {
  VkDescriptorPool pool;
  VkDescriptorSet scene_set;
  VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1}, {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1}};
  VkDescriptorPoolCreateInfo pi{};
  pi.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  pi.maxSets = 1;
  pi.poolSizeCount = 2;
  pi.pPoolSizes = sizes;
  POLYVOL_VK_CHECK(vkCreateDescriptorPool(d, &pi, nullptr, &pool));
  g.items.push_back([d, pool] { vkDestroyDescriptorPool(d, pool, nullptr); });
  VkDescriptorSetAllocateInfo ai{};
  ai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
  ai.descriptorPool = pool;
  ai.descriptorSetCount = 1;
  ai.pSetLayouts = &pipes.scene_set_layout;
  POLYVOL_VK_CHECK(vkAllocateDescriptorSets(d, &ai, &scene_set));
  VkDescriptorBufferInfo bi{light_ubo, 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet w{};
  w.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
  w.dstSet = scene_set;
  w.dstBinding = 0;
  w.descriptorCount = 1;
  w.descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
  w.pBufferInfo = &bi;
  vkUpdateDescriptorSets(d, 1, &w, 0, nullptr);
  write_sampler(d, scene_set, 1, pipes.sampler, shadow_view);
  return scene_set;
}

}  // namespace

struct SceneRenderer::Impl {
  vk::HeadlessDevice* dev = nullptr;
  Medium medium;
  std::unique_ptr<vk::VolumetricContext> ctx;
  std::shared_ptr<vk::DeviceMedium> device_medium;
  gpu::GpuMedium gpu_medium{};
  VkExtent2D max_extent{0, 0};
  bool has_previous = false;
  vk::Viewer previous;  // the last frame's viewer (FrameOptions::previous of the temporal filter)
  // The lights' attenuation tables, built once per (attenuation, range).
  struct Table {
    Attenuation att;
    double range = 0.0;
    double table_range = 0.0;  // PointLightTable::range()
    double min_distance = 0.0;
    std::shared_ptr<vk::DeviceLightTable> device;
  };
  std::vector<Table> tables;
  std::unique_ptr<FroxelPass> froxels;  // the froxel baseline (made on first use), its history
  FramePipelines pipes;  // destroyed first (declared last); the device outlives the renderer
  Result<const Table*> table_for(const Attenuation& att, double range, double min_distance);
};

Result<const SceneRenderer::Impl::Table*> SceneRenderer::Impl::table_for(const Attenuation& att, double range,
                                                                        double min_distance) {
  for (const Table& t : tables) {
    if (t.att.kind == att.kind && t.att.A == att.A && t.att.B == att.B && t.att.C == att.C && t.att.D == att.D &&
        t.range == range && t.min_distance == min_distance) {
      return &t;
    }
  }
  Table t;
  t.att = att;
  t.range = range;
  t.min_distance = min_distance;
  try {
    // The table's h clamp: the light's absolute floor min_distance (which the reference and the
    // inverse-square path use: rays aimed at the light then see the same parallel ray), kept within
    // [1e-6, 1e-3] of the lit radius R.  With min_distance = 0 (the default: the relative clamp
    // 1e-6 |P − eye| only) that is 1e-6 R, the relative clamp of an eye at the table's range — a
    // rule in units of the scene, so a scaled scene gets the scaled table.
    PointLightTableOptions opt;
    const double lit = std::min(range, att.cutoff_radius());
    opt.h_min = std::clamp(min_distance, 1e-6 * lit, 1e-3 * lit);
    const PointLightTable table(medium, att, range, opt);
    t.table_range = table.range();
    auto dt = ctx->create_light_table(table);
    if (!dt) return dt.error();
    t.device = std::move(dt).value();
  } catch (const ValidationError& e) {
    return Error{ErrorCode::invalid_data, std::string("render: light attenuation table: ") + e.what()};
  }
  tables.push_back(std::move(t));
  return &tables.back();
}

SceneRenderer::SceneRenderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SceneRenderer::~SceneRenderer() = default;

// The shared part of both create()s: the context on `device`, then the medium's upload (with
// its table or without) and the ray-marching baseline's constants.
static Result<std::unique_ptr<SceneRenderer::Impl>> create_impl(
    vk::HeadlessDevice& device, const Medium& medium, const MediumLut* lut, VkExtent2D max_extent, uint32_t max_lights,
    const vk::RenderSettings& quality) {
  auto impl = std::make_unique<SceneRenderer::Impl>();
  impl->dev = &device;
  impl->medium = medium;
  impl->max_extent = max_extent;
  vk::ContextCreateInfo ci;
  ci.physical_device = device.physical_device();
  ci.device = device.device();
  ci.queue_family = device.queue_family();
  ci.upload_queue = device.queue();
  ci.max_extent = max_extent;
  ci.enabled_features = &device.enabled_features();
  ci.max_lights_per_frame = std::max<uint32_t>(1, max_lights);
  ci.settings = quality;
  auto ctx = vk::VolumetricContext::create(ci);
  if (!ctx) return ctx.error();
  impl->ctx = std::move(ctx).value();
  auto dm = lut ? impl->ctx->create_medium(*lut) : impl->ctx->create_medium(medium);
  if (!dm) return dm.error();
  impl->device_medium = std::move(dm).value();
  auto gm = vk::make_gpu_medium(medium, lut);
  if (!gm) return gm.error();
  impl->gpu_medium = gm.value();
  return impl;
}

// render's checks of the settings and the lights; the lights as rendered (the settings' shadow
// size; for a spot/omni light with another attenuation or a finite range, the range its table
// realises) and their attenuation tables (null: inverse-square through the medium's table).
static Result<void> prepare_lights(SceneRenderer::Impl& im, const Scene& scene, const std::vector<LightSetup>& lights_in,
                                   const RenderSettings& s, std::vector<LightSetup>& lights,
                                   std::vector<std::shared_ptr<vk::DeviceLightTable>>& light_tables) {
  if (s.width < 1 || s.height < 1 || uint32_t(s.width) > im.max_extent.width ||
      uint32_t(s.height) > im.max_extent.height) {
    return Error{ErrorCode::invalid_data, "render: size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                                              " exceeds the renderer's maximum extent"};
  }
  if (scene.mesh.indices.empty()) return Error{ErrorCode::invalid_data, "render: the scene has no triangles"};
  if (lights_in.empty()) return Error{ErrorCode::invalid_data, "render: no light"};
  if (s.raymarch_samples > 0 && lights_in.size() != 1) {
    return Error{ErrorCode::invalid_data, "render: the ray-marching baseline takes exactly one light"};
  }
  if (s.froxels.enabled && lights_in.size() != 1) {
    return Error{ErrorCode::invalid_data, "render: the froxel baseline takes exactly one light"};
  }
  if (s.froxels.enabled) {
    if (Result<void> r = validate_froxels(s.froxels, scene.camera.far_plane); !r) return r;
  }
  lights = lights_in;
  // Spot/omni lights with another attenuation (or a finite range): their tables, and the range
  // they realise written back (the reference integrates over the same r ≤ range).
  light_tables.assign(lights.size(), nullptr);
  for (std::size_t i = 0; i < lights.size(); ++i) {
    LightSetup& l = lights[i];
    if (s.shadow_size > 0) l.shadow_size = s.shadow_size;
    if (l.shadow_size < 2) return Error{ErrorCode::invalid_data, "render: shadow_size must be >= 2"};
    if (l.plain_attenuation()) continue;
    double range = l.range;
    if (!(range < HUGE_VAL)) {  // the shadow map's reach
      if (l.kind == LightKind::omni) {
        range = l.far_plane * std::sqrt(3.0);
      } else {
        const double ts = 1.05 * std::tan(std::acos(std::clamp(l.cos_outer, -1.0, 1.0)));
        range = l.far_plane * std::sqrt(1.0 + 2.0 * ts * ts);
      }
    }
    Result<const SceneRenderer::Impl::Table*> t = im.table_for(l.attenuation, range, double(float(l.min_distance)));
    if (!t) return t.error();
    l.range = t.value()->table_range;
    light_tables[i] = t.value()->device;
  }
  if (s.cascades < 1 || s.cascades > int(vk::max_cascades)) {
    return Error{ErrorCode::invalid_data, "render: cascades " + std::to_string(s.cascades) + " must lie in [1, " +
                                              std::to_string(vk::max_cascades) + "]"};
  }
  if (!(s.cascade_lambda >= 0.0 && s.cascade_lambda <= 1.0)) {
    return Error{ErrorCode::invalid_data, "render: cascade_lambda " + std::to_string(s.cascade_lambda) +
                                              " must lie in [0, 1]"};
  }
  return {};
}

Result<std::unique_ptr<SceneRenderer>> SceneRenderer::create(vk::HeadlessDevice& device, const MediumLut& lut,
                                                             VkExtent2D max_extent, uint32_t max_lights,
                                                             const vk::RenderSettings& quality) {
  auto impl = create_impl(device, lut.medium(), &lut, max_extent, max_lights, quality);
  if (!impl) return impl.error();
  return std::unique_ptr<SceneRenderer>(new SceneRenderer(std::move(impl).value()));
}

Result<std::unique_ptr<SceneRenderer>> SceneRenderer::create(vk::HeadlessDevice& device, const Medium& medium,
                                                             VkExtent2D max_extent, uint32_t max_lights,
                                                             const vk::RenderSettings& quality) {
  // The ray-marching baseline's constants carry the table's shape (make_gpu_medium): a scattering
  // medium comes with its MediumLut (create(lut)), though the context could bake one itself.
  if (!medium.terms().empty()) {
    return Error{ErrorCode::invalid_data, "medium.terms: " + std::to_string(medium.terms().size()) +
                                              " phase terms: a scattering medium needs its table (create(MediumLut))"};
  }
  auto impl = create_impl(device, medium, nullptr, max_extent, max_lights, quality);
  if (!impl) return impl.error();
  return std::unique_ptr<SceneRenderer>(new SceneRenderer(std::move(impl).value()));
}

Result<FrameResult> SceneRenderer::render(const Scene& scene, const RenderSettings& s) {
  return render(scene, scene.light(s.light), s);
}

Result<FrameResult> SceneRenderer::render(const Scene& scene, const LightSetup& light_in, const RenderSettings& s) {
  return render(scene, std::vector<LightSetup>{light_in}, s);
}

namespace {

// One frame's state, filled stage by stage (SceneRenderer::render).  The Garbage is declared
// first, so that it is destroyed last (after the buffers; it waits for the device).
struct Frame {
  Garbage g;
  std::vector<LightSetup> lights;
  std::vector<std::shared_ptr<vk::DeviceLightTable>> light_tables;
  std::vector<ShadowProjection> projs;
  uint32_t W = 0, H = 0;
  glm::mat4 view_proj{1.0f};
  bool march = false;
  vk::Buffer vbuf, ibuf, light_ubo;
  std::vector<LightShadow> ls;
  Image color, depth;
  VkImageView color_view = VK_NULL_HANDLE, depth_view = VK_NULL_HANDLE;
  vk::Buffer rb_noscatter, rb_final, rb_accum, rb_depth, rb_march, medium_ubo, frame_ubo, rb_table;
  VkDescriptorSet scene_set = VK_NULL_HANDLE;
  VkQueryPool qpool = VK_NULL_HANDLE;
  uint32_t ts_bits = 0;
  vk::Viewer viewer;
};

// Stage "plan": the lights as rendered (prepare_lights), their shadow projections, the camera.
Result<void> plan_frame(SceneRenderer::Impl& im, const Scene& scene, const std::vector<LightSetup>& lights_in,
                        const RenderSettings& s, Frame& f) {
  if (Result<void> r = prepare_lights(im, scene, lights_in, s, f.lights, f.light_tables); !r) return r.error();
  f.W = uint32_t(s.width);
  f.H = uint32_t(s.height);
  const double aspect = double(f.W) / double(f.H);
  const bool cascaded = s.cascades > 1 || s.cascaded_api;  // for the directional lights
  for (const LightSetup& l : f.lights) {
    f.projs.push_back(cascaded && l.kind == LightKind::directional
                          ? cascade_projection(scene, l, aspect, s.shadow_reversed_z, s.cascades, s.cascade_lambda)
                          : shadow_projection(scene, l, s.shadow_reversed_z));
  }
  glm::dmat4 jitter(1.0);
  jitter[3][0] = 2.0 * s.jitter_px.x / double(f.W);
  jitter[3][1] = 2.0 * s.jitter_px.y / double(f.H);
  f.view_proj = glm::mat4(jitter * scene.camera.view_proj(aspect, s.reversed_z));
  f.march = s.raymarch_samples > 0;
  f.viewer.view_proj = f.view_proj;
  f.viewer.eye = glm::vec3(scene.camera.eye);
  f.viewer.extent = {f.W, f.H};
  f.viewer.reversed_z = s.reversed_z;
  return {};
}

template <class T>
Result<void> take(Result<T> r, T& out) {
  if (!r) return r.error();
  out = std::move(r).value();
  return {};
}

// A w × h render target and its 2D view.
Result<void> create_target(vk::HeadlessDevice& dev, Garbage& g, VkFormat format, VkImageAspectFlags aspect, uint32_t w,
                           uint32_t h, VkImageUsageFlags usage, Image& image, VkImageView& view) {
  if (Result<void> r = take(create_image(dev, g, format, w, h, 1, usage, false), image); !r) return r;
  return take(create_view(dev, g, image.image, VK_IMAGE_VIEW_TYPE_2D, format, aspect, 0, 1), view);
}

// Stage "resources": the mesh, the scene's light block, the shadow maps, the colour and depth
// targets, the pipelines (made once) and the read-back buffers.
Result<void> create_frame_resources(SceneRenderer::Impl& im, const Scene& scene, const RenderSettings& s, Frame& f) {
  vk::HeadlessDevice& dev = *im.dev;
  Garbage& g = f.g;
  const uint32_t W = f.W, H = f.H;
  for (Result<void> r :
       {take(vk::Buffer::create_from(dev, std::span<const Vertex>(scene.mesh.vertices), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT),
             f.vbuf),
        take(vk::Buffer::create_from(dev, std::span<const std::uint32_t>(scene.mesh.indices),
                                     VK_BUFFER_USAGE_INDEX_BUFFER_BIT),
             f.ibuf)}) {
    if (!r) return r;
  }
  gpu::RenderLight rl;
  try {
    rl = render_light_block(scene, im.medium, f.lights[0], f.projs[0], s, f.view_proj,
                            uint32_t(f.lights[0].shadow_size), uint32_t(f.projs[0].faces.size()));
  } catch (const ValidationError& e) {  // the light's rules (media::vk::core_light)
    return Error{ErrorCode::invalid_data, e.what()};
  }
  if (Result<void> r = take(vk::Buffer::create_from(dev, std::span<const gpu::RenderLight>(&rl, 1),
                                                    VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT),
                            f.light_ubo);
      !r) {
    return r;
  }
  const VkImageUsageFlags depth_usage =
      VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  if (Result<void> r = take(create_shadow_maps(dev, g, f.lights, f.projs, depth_usage), f.ls); !r) return r;
  const VkImageUsageFlags color_usage =
      VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
  if (Result<void> r = create_target(dev, g, VK_FORMAT_R16G16B16A16_SFLOAT, VK_IMAGE_ASPECT_COLOR_BIT, W, H, color_usage,
                                      f.color, f.color_view);
      !r) {
    return r;
  }
  if (Result<void> r = create_target(dev, g, VK_FORMAT_D32_SFLOAT, VK_IMAGE_ASPECT_DEPTH_BIT, W, H, depth_usage, f.depth,
                                      f.depth_view);
      !r) {
    return r;
  }
  // The pipelines (SceneRenderer::Impl::pipes): made on the first frame that needs them.
  if (Result<void> r = im.pipes.ensure(dev, s.shadow_reversed_z, s.reversed_z, f.march); !r) return r.error();
  const VkDeviceSize pixels = VkDeviceSize(W) * H;
  for (Result<void> r : {take(vk::Buffer::create(dev, pixels * 8), f.rb_noscatter),
                         take(vk::Buffer::create(dev, pixels * 8), f.rb_final),
                         take(vk::Buffer::create(dev, pixels * 16), f.rb_accum),
                         take(vk::Buffer::create(dev, pixels * 4), f.rb_depth),
                         take(vk::Buffer::create(dev, s.original_table ? kOriginalTableBytes : 16), f.rb_table)}) {
    if (!r) return r;
  }
  return {};
}

// Stage "bindings": the scene pass's set, the read-back and ray-march pipelines' bindings, the
// timestamp pool.
Result<void> bind_frame(SceneRenderer::Impl& im, const Scene& scene, const RenderSettings& s, Frame& f) {
  vk::HeadlessDevice& dev = *im.dev;
  const VkDevice d = dev.device();
  const VkSampler sampler = im.pipes.sampler;
  const VkImageView shadow_array_view_0 = f.ls[0].array_view;
  if (Result<void> r = take(scene_descriptor_set(d, f.g, im.pipes, f.light_ubo.handle(), shadow_array_view_0),
                            f.scene_set);
      !r) {
    return r;
  }
  write_sampler(d, im.pipes.readback.descriptor_set(), 0, sampler, im.ctx->accumulation_view());
  if (auto r = im.pipes.readback.bind(1, f.rb_accum); !r) return r.error();
  if (f.march) {
    vk::ComputePipeline& rm_pipe = im.pipes.raymarch;
    gpu::RaymarchFrame fr{};
    fr.inv_view_proj = glm::inverse(f.view_proj);
    fr.eye = glm::vec4(glm::vec3(scene.camera.eye), 0.0f);
    fr.extent = glm::ivec4(int(f.W), int(f.H), s.raymarch_samples, 0);
    for (Result<void> r :
         {take(vk::Buffer::create_from(dev, std::span<const gpu::GpuMedium>(&im.gpu_medium, 1),
                                       VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT),
               f.medium_ubo),
          take(vk::Buffer::create_from(dev, std::span<const gpu::RaymarchFrame>(&fr, 1), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT),
               f.frame_ubo),
          take(vk::Buffer::create(dev, VkDeviceSize(f.W) * f.H * 16), f.rb_march)}) {
      if (!r) return r;
    }
    for (auto r : {rm_pipe.bind(0, f.light_ubo), rm_pipe.bind(2, f.medium_ubo), rm_pipe.bind(3, f.frame_ubo),
                   rm_pipe.bind(5, f.rb_march)}) {
      if (!r) return r.error();
    }
    write_sampler(d, rm_pipe.descriptor_set(), 1, sampler, shadow_array_view_0);
    write_sampler(d, rm_pipe.descriptor_set(), 4, sampler, f.depth_view);
  }
  if (s.froxels.enabled) {
    if (!im.froxels) {
      if (Result<void> r = take(FroxelPass::create(dev), im.froxels); !r) return r;
    }
    const FroxelInputs in{sampler, shadow_array_view_0, f.depth_view, &f.light_ubo, &im.gpu_medium, f.view_proj,
                          glm::vec3(scene.camera.eye), f.W, f.H, scene.camera.far_plane};
    if (Result<void> r = im.froxels->prepare(s.froxels, in, s.reset_history); !r) return r;
  }
  // Timestamps (when the queue supports them).
  return take(timestamp_pool(dev, f.g, kQueries, &f.ts_bits), f.qpool);
}

// Stage "volume": the volume layer of the frame — begin_accumulation, each light's
// render_volume, end_accumulation — and the accumulation's read-back.
Result<void> record_volume(SceneRenderer::Impl& im, VkCommandBuffer cb, const RenderSettings& s, Frame& f) {
  vk::SceneDepth sdepth;
  sdepth.image = f.depth.image;
  sdepth.view = f.depth_view;
  std::vector<vk::ShadowMap> smaps(f.lights.size());
  std::vector<vk::Light> vls(f.lights.size());
  volume_inputs(f.lights, f.projs, f.ls, f.light_tables, s, smaps, vls);
  vk::VolumeDesc vd;
  vd.mesh_resolution = s.mesh_resolution;
  vd.depth_bias = float(s.volume_bias);
  vd.prefilter = s.prefilter;
  if (s.original_table) vd.inscatter_table = vk::InscatterTable::original_per_light;
  vk::FrameOptions fo;
  fo.previous = im.has_previous ? &im.previous : nullptr;
  fo.reset_history = s.reset_history;
  Result<void> result = im.ctx->begin_accumulation(cb, sdepth, f.viewer, im.device_medium, fo);
  const bool begun = result.ok();
  for (std::size_t li = 0; li < f.ls.size() && result; ++li) result = im.ctx->render_volume(cb, smaps[li], vls[li], vd);
  // Close the frame even after a rejected render_volume (the context stays usable).
  if (begun) {
    Result<void> ended = im.ctx->end_accumulation(cb);
    if (result) result = ended;
  }
  return result;
}

// Stages 0–5 recorded and submitted one by one (so that a CPU device such as lavapipe, which
// defers rasterisation, still gets honest per-pass wall times next to the timestamp queries):
// shadow maps; the lit scene and its read-back; the volume layer and its read-back; apply_lighting
// and the final copy; the ray-marching baseline; the froxel baseline (froxels.h).
Result<std::vector<PassTime>> run_stages(SceneRenderer::Impl& im, const Scene& scene, const RenderSettings& s,
                                         Frame& f) {
  vk::HeadlessDevice& dev = *im.dev;
  const FrameRecord frame{scene, f.vbuf.handle(), f.ibuf.handle(), f.W, f.H, f.color.image, f.depth.image,
                          f.color_view, f.depth_view, f.ls, f.projs, im.pipes.shadow[s.shadow_reversed_z ? 1 : 0],
                          im.pipes.scene[s.reversed_z ? 1 : 0], im.pipes.shadow_layout, im.pipes.scene_layout,
                          f.scene_set, f.view_proj, s.shadow_reversed_z ? 0.0f : 1.0f, s.reversed_z ? 0.0f : 1.0f,
                          f.rb_noscatter.handle(), f.rb_depth.handle()};
  auto stamp = [&](VkCommandBuffer cb, uint32_t i) {
    if (f.qpool != VK_NULL_HANDLE) vkCmdWriteTimestamp2(cb, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, f.qpool, i);
  };
  Result<void> layer_result;
  int stage = 0;
  auto record = [&](VkCommandBuffer cb) {
    if (stage == 0) {
      if (f.qpool != VK_NULL_HANDLE) vkCmdResetQueryPool(cb, f.qpool, 0, kQueries);
      stamp(cb, 0);
      record_shadow_maps(cb, frame);
      stamp(cb, 1);
    } else if (stage == 1) {
      record_lit_scene(cb, frame);
      stamp(cb, 2);
      record_scene_readback(cb, frame);
      stamp(cb, 3);
    } else if (stage == 2) {
      layer_result = record_volume(im, cb, s, f);
      stamp(cb, 4);
      vk::memory_barrier(cb, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                         VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_READ_BIT);
      const glm::ivec4 ext(int(f.W), int(f.H), 0, 0);
      if (layer_result) im.pipes.readback.record(cb, (f.W + 7) / 8, (f.H + 7) / 8, 1, &ext, 16);
      const VkImage table = s.original_table ? im.ctx->original_table_image(0) : VK_NULL_HANDLE;
      if (layer_result && table) record_original_table_readback(cb, table, f.rb_table.handle());
      vk::memory_barrier(cb, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_READ_BIT,
                         VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT);
      stamp(cb, 5);
    } else if (stage == 3) {
      vk::ColorTarget target;
      target.image = f.color.image;
      target.view = f.color_view;
      if (layer_result) layer_result = im.ctx->apply_lighting(cb, target, vk::PostDesc{});
      stamp(cb, 6);
      vk::image_barrier(cb, f.color.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                        VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                        VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, 1);
      copy_image_to_buffer(cb, f.color.image, VK_IMAGE_ASPECT_COLOR_BIT, f.W, f.H, 1, f.rb_final.handle());
      stamp(cb, 7);
    } else if (stage == 4) {
      if (f.march) im.pipes.raymarch.record(cb, (f.W + 7) / 8, (f.H + 7) / 8, 1);
      stamp(cb, 8);
    } else {
      im.froxels->record(cb);
    }
    vk::memory_barrier(cb, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                       VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
  };
  static const char* const stage_names[6] = {"shadow_maps", "scene+readback", "volume_accumulation+readback",
                                             "apply_lighting+readback", "raymarch", "froxels"};
  std::vector<PassTime> wall;
  for (stage = 0; stage < 6; ++stage) {
    if ((stage == 4 && !f.march) || (stage == 5 && !s.froxels.enabled)) continue;
    if (!s.volume && (stage == 2 || stage == 3)) {
      wall.push_back({stage_names[stage], 0.0});
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (auto r = dev.submit_and_wait(record); !r) return r.error();
    if (!layer_result) return layer_result.error();
    wall.push_back(
        {stage_names[stage], std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()});
  }
  return wall;
}

// Stage "read back": the frame's images, depth, shadow faces and GPU times into a FrameResult.
Result<FrameResult> read_frame(SceneRenderer::Impl& im, const Scene& scene, const RenderSettings& s, Frame& f,
                               std::vector<PassTime> wall) {
  FrameResult out;
  if (s.volume) {
    im.previous = f.viewer;
    im.has_previous = true;
  }
  out.light = f.lights[0];
  out.lights = f.lights;
  out.wall_ms = std::move(wall);
  if (s.volume) out.mesh_triangles = im.ctx->mesh_triangles();
  const std::size_t pixels = std::size_t(f.W) * f.H;
  auto h = f.rb_noscatter.download_vector<std::uint16_t>(pixels * 4);
  if (!h) return h.error();
  out.noscatter = rgb_from_rgba16f(h.value(), s.width, s.height);
  if (s.volume) {
    auto fin = f.rb_final.download_vector<std::uint16_t>(pixels * 4);
    if (!fin) return fin.error();
    out.final_image = rgb_from_rgba16f(fin.value(), s.width, s.height);
    auto a = f.rb_accum.download_vector<float>(pixels * 4);
    if (!a) return a.error();
    out.inscatter = rgb_from_rgba32f(a.value(), s.width, s.height);
  }
  if (s.volume && s.original_table && im.ctx->original_table_image(0)) {
    auto t = f.rb_table.download_vector<std::uint16_t>(kOriginalTableBytes / 2);
    if (!t) return t.error();
    out.original_table = std::move(t).value();
  }
  if (f.march) {
    auto m = f.rb_march.download_vector<float>(pixels * 4);
    if (!m) return m.error();
    out.raymarch = rgb_from_rgba32f(m.value(), s.width, s.height);
  }
  auto dd = f.rb_depth.download_vector<float>(pixels);
  if (!dd) return dd.error();
  out.view.depth = std::move(dd).value();
  if (Result<void> r = read_shadows(f.ls, f.projs, s, out); !r) return r.error();
  out.view.view_proj = f.view_proj;
  out.view.eye = glm::dvec3(glm::vec3(scene.camera.eye));
  out.view.width = s.width;
  out.view.height = s.height;
  out.view.reversed_z = s.reversed_z;
  read_timestamps(*im.dev, f.qpool, f.ts_bits, f.march, out);
  if (s.froxels.enabled) {
    double ms = 0.0;
    if (Result<void> r = im.froxels->read(out.noscatter, out.froxels, out.froxels_final, ms); !r) return r.error();
    if (!out.gpu_ms.empty()) out.gpu_ms.push_back({"froxels", ms});
  }
  return out;
}

}  // namespace

// The frame's named stages: plan, resources, bindings, the recorded passes (run_stages), read back.
Result<FrameResult> SceneRenderer::render(const Scene& scene, const std::vector<LightSetup>& lights_in,
                                          const RenderSettings& s) {
  Impl& im = *impl_;
  Frame f;
  f.g.device = im.dev->device();
  if (Result<void> r = plan_frame(im, scene, lights_in, s, f); !r) return r.error();
  if (Result<void> r = create_frame_resources(im, scene, s, f); !r) return r.error();
  if (Result<void> r = bind_frame(im, scene, s, f); !r) return r.error();
  Result<std::vector<PassTime>> wall = run_stages(im, scene, s, f);
  if (!wall) return wall.error();
  return read_frame(im, scene, s, f, std::move(wall).value());
}

}  // namespace media::render
