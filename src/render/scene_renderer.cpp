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
    vl.type = li.kind == LightKind::directional ? vk::LightType::directional
                                                : (li.kind == LightKind::spot ? vk::LightType::spot : vk::LightType::omni);
    vl.position = glm::vec3(li.position);
    vl.direction = glm::normalize(glm::vec3(li.direction));
    vl.intensity = glm::vec3(li.intensity);
    vl.cos_outer = float(li.cos_outer);
    vl.falloff = li.falloff;
    vl.power = float(li.power);
    vl.min_distance = float(li.min_distance);
    vl.attenuation = li.attenuation;
    vl.attenuation_table = light_tables[i];
    if (s.edit_volume) s.edit_volume(smap, vl);
  }
}

// The scene shader's light block (render_structs.h) of the first light.
gpu::RenderLight render_light_block(const Scene& scene, const Medium& medium, const LightSetup& light,
                                    const ShadowProjection& proj, const RenderSettings& s, const glm::mat4& view_proj,
                                    uint32_t N, uint32_t faces) {
  gpu::RenderLight rl{};
  const int kind = light.kind == LightKind::directional ? RENDER_LIGHT_DIRECTIONAL
                                                         : (light.kind == LightKind::spot ? RENDER_LIGHT_SPOT : RENDER_LIGHT_OMNI);
  const double spot_n = light.falloff == SpotFalloff::none ? 0.0 : (light.falloff == SpotFalloff::fixed ? 1.0 : light.power);
  rl.position = glm::vec4(glm::vec3(light.position), float(kind));
  rl.direction = glm::vec4(glm::normalize(glm::vec3(light.direction)), float(light.cos_outer));
  rl.intensity = glm::vec4(glm::vec3(light.intensity), float(spot_n));
  rl.shadow = glm::vec4(float(N), float(N), 0.0f, s.shadow_reversed_z ? 1.0f : 0.0f);
  rl.info = glm::vec4(float(faces), float(light.min_distance), float(s.surface_offset), 0.0f);
  rl.ambient = glm::vec4(glm::vec3(scene.ambient), 0.0f);
  rl.sigma_t = glm::vec4(glm::vec3(medium.sigma_t()), 0.0f);
  for (uint32_t f = 0; f < faces; ++f) rl.face_view_proj[f] = glm::mat4(proj.faces[f]);
  if (!proj.splits.empty()) {  // cascaded: the view depth d(x) = f·(x − eye), f the clip-w row
    const glm::dmat4 vpd(view_proj);
    const glm::dvec3 fw(vpd[0][3], vpd[1][3], vpd[2][3]);
    rl.info.w = 1.0f;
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
    // The table's h clamp no coarser than the light's (min_distance, which the reference and the
    // inverse-square path use): rays aimed at the light then see the same parallel ray.
    PointLightTableOptions opt;
    opt.h_min = std::min(min_distance, 1e-3 * std::min(range, att.cutoff_radius()));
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

Result<FrameResult> SceneRenderer::render(const Scene& scene, const std::vector<LightSetup>& lights_in,
                                          const RenderSettings& s) {
  Impl& im = *impl_;
  vk::HeadlessDevice& dev = *im.dev;
  const VkDevice d = dev.device();
  std::vector<LightSetup> lights;
  std::vector<std::shared_ptr<vk::DeviceLightTable>> light_tables;
  if (Result<void> r = prepare_lights(im, scene, lights_in, s, lights, light_tables); !r) return r.error();
  const LightSetup& light = lights[0];
  const uint32_t W = uint32_t(s.width), H = uint32_t(s.height), N = uint32_t(light.shadow_size);
  const double aspect = double(W) / double(H);
  const bool cascaded = s.cascades > 1 || s.cascaded_api;  // for the directional lights
  std::vector<ShadowProjection> projs;
  for (const LightSetup& l : lights) {
    projs.push_back(cascaded && l.kind == LightKind::directional
                        ? cascade_projection(scene, l, aspect, s.shadow_reversed_z, s.cascades, s.cascade_lambda)
                        : shadow_projection(scene, l, s.shadow_reversed_z));
  }
  const ShadowProjection& proj = projs[0];
  const uint32_t faces = uint32_t(proj.faces.size());
  glm::dmat4 jitter(1.0);
  jitter[3][0] = 2.0 * s.jitter_px.x / double(W);
  jitter[3][1] = 2.0 * s.jitter_px.y / double(H);
  const glm::mat4 view_proj = glm::mat4(jitter * scene.camera.view_proj(aspect, s.reversed_z));

  Garbage g;
  g.device = d;

  // ---- resources --------------------------------------------------------------------------------
  auto vbuf = vk::Buffer::create_from(dev, std::span<const Vertex>(scene.mesh.vertices), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  if (!vbuf) return vbuf.error();
  auto ibuf = vk::Buffer::create_from(dev, std::span<const std::uint32_t>(scene.mesh.indices), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
  if (!ibuf) return ibuf.error();

  const gpu::RenderLight rl = render_light_block(scene, im.medium, light, proj, s, view_proj, N, faces);
  auto light_ubo = vk::Buffer::create_from(dev, std::span<const gpu::RenderLight>(&rl, 1), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  if (!light_ubo) return light_ubo.error();

  const VkImageUsageFlags depth_usage =
      VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  Result<std::vector<LightShadow>> shadows = create_shadow_maps(dev, g, lights, projs, depth_usage);
  if (!shadows) return shadows.error();
  std::vector<LightShadow> ls = std::move(shadows).value();
  const VkImageView shadow_array_view_0 = ls[0].array_view;

  auto color = create_image(dev, g, VK_FORMAT_R16G16B16A16_SFLOAT, W, H, 1,
                            VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                                VK_IMAGE_USAGE_SAMPLED_BIT,
                            false);
  if (!color) return color.error();
  auto color_view = create_view(dev, g, color.value().image, VK_IMAGE_VIEW_TYPE_2D, VK_FORMAT_R16G16B16A16_SFLOAT,
                                VK_IMAGE_ASPECT_COLOR_BIT, 0, 1);
  if (!color_view) return color_view.error();
  auto depth = create_image(dev, g, VK_FORMAT_D32_SFLOAT, W, H, 1, depth_usage, false);
  if (!depth) return depth.error();
  auto depth_view = create_view(dev, g, depth.value().image, VK_IMAGE_VIEW_TYPE_2D, VK_FORMAT_D32_SFLOAT,
                                VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1);
  if (!depth_view) return depth_view.error();

  // The pipelines (SceneRenderer::Impl::pipes): made on the first frame that needs them.
  const bool march = s.raymarch_samples > 0;
  if (Result<void> r = im.pipes.ensure(dev, s.shadow_reversed_z, s.reversed_z, march); !r) return r.error();
  const VkSampler sampler = im.pipes.sampler;

  // Read-back buffers.
  const VkDeviceSize pixels = VkDeviceSize(W) * H;
  auto rb_noscatter = vk::Buffer::create(dev, pixels * 8);
  auto rb_final = vk::Buffer::create(dev, pixels * 8);
  auto rb_accum = vk::Buffer::create(dev, pixels * 16);
  auto rb_depth = vk::Buffer::create(dev, pixels * 4);
  for (auto* b : {&rb_noscatter, &rb_final, &rb_accum, &rb_depth}) {
    if (!*b) return b->error();
  }

  // ---- this frame's descriptor sets ---------------------------------------------------------------
  const VkPipelineLayout shadow_layout = im.pipes.shadow_layout, scene_layout = im.pipes.scene_layout;
  const VkPipeline shadow_pipe = im.pipes.shadow[s.shadow_reversed_z ? 1 : 0];
  const VkPipeline scene_pipe = im.pipes.scene[s.reversed_z ? 1 : 0];
  vk::ComputePipeline& rb_pipe = im.pipes.readback;
  vk::ComputePipeline& rm_pipe = im.pipes.raymarch;
  Result<VkDescriptorSet> set_r = scene_descriptor_set(d, g, im.pipes, light_ubo.value().handle(), shadow_array_view_0);
  if (!set_r) return set_r.error();
  const VkDescriptorSet scene_set = set_r.value();
  write_sampler(d, rb_pipe.descriptor_set(), 0, sampler, im.ctx->accumulation_view());
  if (auto r = rb_pipe.bind(1, rb_accum.value()); !r) return r.error();

  vk::Buffer rb_march, medium_ubo, frame_ubo;
  if (march) {
    gpu::RaymarchFrame fr{};
    fr.inv_view_proj = glm::inverse(view_proj);
    fr.eye = glm::vec4(glm::vec3(scene.camera.eye), 0.0f);
    fr.extent = glm::ivec4(int(W), int(H), s.raymarch_samples, 0);
    auto mu = vk::Buffer::create_from(dev, std::span<const gpu::GpuMedium>(&im.gpu_medium, 1), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    auto fu = vk::Buffer::create_from(dev, std::span<const gpu::RaymarchFrame>(&fr, 1), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    auto out = vk::Buffer::create(dev, pixels * 16);
    if (!mu) return mu.error();
    if (!fu) return fu.error();
    if (!out) return out.error();
    medium_ubo = std::move(mu).value();
    frame_ubo = std::move(fu).value();
    rb_march = std::move(out).value();
    for (auto r : {rm_pipe.bind(0, light_ubo.value()), rm_pipe.bind(2, medium_ubo), rm_pipe.bind(3, frame_ubo),
                   rm_pipe.bind(5, rb_march)}) {
      if (!r) return r.error();
    }
    write_sampler(d, rm_pipe.descriptor_set(), 1, sampler, shadow_array_view_0);
    write_sampler(d, rm_pipe.descriptor_set(), 4, sampler, depth_view.value());
  }

  // Timestamps (when the queue supports them).
  uint32_t ts_bits = 0;
  Result<VkQueryPool> pool_r = timestamp_pool(dev, g, kQueries, &ts_bits);
  if (!pool_r) return pool_r.error();
  const VkQueryPool qpool = pool_r.value();
  auto stamp = [&](VkCommandBuffer cb, uint32_t i) {
    if (qpool != VK_NULL_HANDLE) vkCmdWriteTimestamp2(cb, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, qpool, i);
  };

  // ---- the frame ----------------------------------------------------------------------------------
  vk::Viewer viewer;
  viewer.view_proj = view_proj;
  viewer.eye = glm::vec3(scene.camera.eye);
  viewer.extent = {W, H};
  viewer.reversed_z = s.reversed_z;
  vk::SceneDepth sdepth;
  sdepth.image = depth.value().image;
  sdepth.view = depth_view.value();
  std::vector<vk::ShadowMap> smaps(lights.size());
  std::vector<vk::Light> vls(lights.size());
  volume_inputs(lights, projs, ls, light_tables, s, smaps, vls);
  vk::VolumeDesc vd;
  vd.mesh_resolution = s.mesh_resolution;
  vd.depth_bias = float(s.volume_bias);
  vd.prefilter = s.prefilter;
  vk::ColorTarget target;
  target.image = color.value().image;
  target.view = color_view.value();

  const VkImage color_img = color.value().image, depth_img = depth.value().image;
  const float depth_clear_shadow = s.shadow_reversed_z ? 0.0f : 1.0f;
  const float depth_clear_camera = s.reversed_z ? 0.0f : 1.0f;
  Result<void> layer_result;
  // One submission per pass (so that a CPU device such as lavapipe, which defers rasterisation,
  // still gets honest per-pass wall times next to the timestamp queries).
  int stage = 0;
  const FrameRecord frame{scene, vbuf.value().handle(), ibuf.value().handle(), W, H, color_img, depth_img,
                          color_view.value(), depth_view.value(), ls, projs, shadow_pipe, scene_pipe, shadow_layout,
                          scene_layout, scene_set, view_proj, depth_clear_shadow, depth_clear_camera,
                          rb_noscatter.value().handle(), rb_depth.value().handle()};
  auto record = [&](VkCommandBuffer cb) {
   if (stage == 0) {
    if (qpool != VK_NULL_HANDLE) vkCmdResetQueryPool(cb, qpool, 0, kQueries);
    stamp(cb, 0);
    record_shadow_maps(cb, frame);
    stamp(cb, 1);
   }
   if (stage == 1) {
    record_lit_scene(cb, frame);
    stamp(cb, 2);
    record_scene_readback(cb, frame);
    stamp(cb, 3);
   }
   if (stage == 2) {
    // 3. The volume layer.
    vk::FrameOptions fo;
    fo.previous = im.has_previous ? &im.previous : nullptr;
    fo.reset_history = s.reset_history;
    if (layer_result) layer_result = im.ctx->begin_accumulation(cb, sdepth, viewer, im.device_medium, fo);
    const bool begun = layer_result.ok();
    for (std::size_t li = 0; li < ls.size() && layer_result; ++li) {
      layer_result = im.ctx->render_volume(cb, smaps[li], vls[li], vd);
    }
    // Close the frame even after a rejected render_volume (the context stays usable).
    if (begun) {
      Result<void> ended = im.ctx->end_accumulation(cb);
      if (layer_result) layer_result = ended;
    }
    stamp(cb, 4);
    vk::memory_barrier(cb, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_READ_BIT);
    const glm::ivec4 ext(int(W), int(H), 0, 0);
    if (layer_result) rb_pipe.record(cb, (W + 7) / 8, (H + 7) / 8, 1, &ext, 16);
    vk::memory_barrier(cb, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_READ_BIT,
                   VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT);
    stamp(cb, 5);
   }
   if (stage == 3) {
    if (layer_result) layer_result = im.ctx->apply_lighting(cb, target, vk::PostDesc{});
    stamp(cb, 6);
    vk::image_barrier(cb, color_img, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
            VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
            VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, 1);
    copy_image_to_buffer(cb, color_img, VK_IMAGE_ASPECT_COLOR_BIT, W, H, 1, rb_final.value().handle());
    stamp(cb, 7);
   }
   if (stage == 4) {
    // 4. The ray-marching baseline.
    if (march) {
      rm_pipe.record(cb, (W + 7) / 8, (H + 7) / 8, 1);
    }
    stamp(cb, 8);
   }
    vk::memory_barrier(cb, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                   VK_ACCESS_2_HOST_READ_BIT);
  };
  static const char* const stage_names[5] = {"shadow_maps", "scene+readback", "volume_accumulation+readback",
                                                 "apply_lighting+readback", "raymarch"};
  std::vector<PassTime> wall;
  for (stage = 0; stage < (march ? 5 : 4); ++stage) {
    if (!s.volume && (stage == 2 || stage == 3)) {
      wall.push_back({stage_names[stage], 0.0});
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (auto r = dev.submit_and_wait(record); !r) return r.error();
    if (!layer_result) return layer_result.error();
    wall.push_back({stage_names[stage], std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()});
  }

  // ---- read back ----------------------------------------------------------------------------------
  FrameResult out;
  if (s.volume) {
    im.previous = viewer;
    im.has_previous = true;
  }
  out.light = light;
  out.lights = lights;
  out.wall_ms = wall;
  if (s.volume) out.mesh_triangles = im.ctx->mesh_triangles();
  {
    auto h = rb_noscatter.value().download_vector<std::uint16_t>(pixels * 4);
    if (!h) return h.error();
    out.noscatter = rgb_from_rgba16f(h.value(), s.width, s.height);
    if (s.volume) {
      auto f = rb_final.value().download_vector<std::uint16_t>(pixels * 4);
      if (!f) return f.error();
      out.final_image = rgb_from_rgba16f(f.value(), s.width, s.height);
      auto a = rb_accum.value().download_vector<float>(pixels * 4);
      if (!a) return a.error();
      out.inscatter = rgb_from_rgba32f(a.value(), s.width, s.height);
    }
    if (march) {
      auto m = rb_march.download_vector<float>(pixels * 4);
      if (!m) return m.error();
      out.raymarch = rgb_from_rgba32f(m.value(), s.width, s.height);
    }
    auto dd = rb_depth.value().download_vector<float>(pixels);
    if (!dd) return dd.error();
    out.view.depth = std::move(dd).value();
    if (Result<void> r = read_shadows(ls, projs, s, out); !r) return r.error();
  }
  out.view.view_proj = view_proj;
  out.view.eye = glm::dvec3(glm::vec3(scene.camera.eye));
  out.view.width = s.width;
  out.view.height = s.height;
  out.view.reversed_z = s.reversed_z;
  read_timestamps(dev, qpool, ts_bits, march, out);
  return out;
}

}  // namespace media::render
