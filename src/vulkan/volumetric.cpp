// SPDX-License-Identifier: Apache-2.0
// VolumetricContext: the frame — begin_accumulation and render_volume — over the state of
// volumetric_impl.h (media/vulkan/volumetric.h).
#include "volumetric_impl.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>

#include "media/quadrature.h"
#include "media/vulkan/volume_bounds.h"

namespace media::vk {

// ---- VolumetricContext --------------------------------------------------------------------------

VolumetricContext::VolumetricContext(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
VolumetricContext::~VolumetricContext() = default;
VkImage VolumetricContext::accumulation_image() const { return impl_->accum.image; }
VkImageView VolumetricContext::accumulation_view() const { return impl_->accum.view; }
VkImage VolumetricContext::internal_image() const {
  if (!impl_->internal) return impl_->accum.image;
  return impl_->samples != VK_SAMPLE_COUNT_1_BIT ? impl_->post->lo_res.image : impl_->post->accum_ms.image;
}
VkExtent2D VolumetricContext::internal_extent() const {
  return impl_->internal ? impl_->lo_extent : impl_->viewer.extent;
}
const RenderSettings& VolumetricContext::settings() const { return impl_->settings; }

uint64_t VolumetricContext::mesh_triangles() const {
  const Impl& m = *impl_;
  if (m.slots.empty()) return 0;
  const uint64_t n = m.slots[m.last_slot].static_triangles;
  return m.adaptive ? n + m.adaptive->triangles(m.last_slot) : n;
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

// begin_accumulation's argument checks (nothing recorded or changed on failure).
static Result<void> check_frame(const VolumetricContext::Impl& m, VkCommandBuffer cmd, const SceneDepth& depth,
                                const Viewer& viewer, const std::shared_ptr<DeviceMedium>& medium,
                                const FrameOptions& options) {
  if (!cmd) return invalid("cmd", "is VK_NULL_HANDLE");
  if (m.in_frame) return invalid("begin_accumulation", "called twice without end_accumulation");
  if (!medium) return invalid("medium", "is null");
  if (!medium->context) {
    return invalid("medium", "was released: the VolumetricContext that created it has been destroyed");
  }
  // Its resources live as long as their own context, which may go while this one's frame runs.
  if (medium->context != &m) return invalid("medium", "was created by another VolumetricContext");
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
  return {};
}

// A frame set: the frame block at `off` of the slot's uniforms, the medium, binding 3 = `depth_view`
// (the caller's depth, or the downsampled one with the knobs), binding 4 = the caller's depth.
static Result<VkDescriptorSet> write_frame_set(VolumetricContext::Impl& m, const FrameSlot& slot,
                                              const DeviceMedium& medium, const SceneDepth& depth, VkDeviceSize off,
                                              VkImageView depth_view, VkImageLayout depth_layout) {
  Result<VkDescriptorSet> set = m.alloc_set(m.pipes.frame_layout.get());
  if (!set) return set.error();
  const VkSampler nearest = m.pipes.nearest.get();
  constexpr VkDescriptorType ubo = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, sampled = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  const DescriptorWrite w[5] = {
      {ubo, {m.ubo.buffer, slot.ubo_offset + off, sizeof(gpu::VolumeFrameBlock)}, {}},
      {ubo, {medium.ubo.buffer, 0, sizeof(gpu::GpuMedium)}, {}},
      {sampled, {}, {nearest, medium.lut.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}},
      {sampled, {}, {nearest, depth_view, depth_layout}},
      {sampled, {}, {nearest, depth.view, depth.layout}}};
  write_set(m.dev(), set.value(), w);
  return set.value();
}

// The frame's first commands: the caller's depth (no layout change) and our attachments (contents
// discarded); with the knobs the downsampled depth; then the depth copy into our depth-stencil.
static void record_frame_start(VolumetricContext::Impl& m, VkCommandBuffer cmd, const SceneDepth& depth) {
  image_barrier(cmd, depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, depth.layout, depth.layout,
                VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  const VkImage color = m.internal ? m.post->accum_ms.image : m.accum.image;
  const VkImage ds = m.internal ? m.post->ds_ms.image : m.ds.image;
  const VkPipelineLayout volume_pl = m.pipes.volume_pl.get();
  if (m.internal) m.post->record_depth_downsample(cmd, volume_pl, m.frame_set, m.lo_extent);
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
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, volume_pl, 0, 1, &m.frame_set, 0, nullptr);
  // With MSAA one draw per sample (the post pass's); otherwise one.
  if (!(m.internal && m.post->record_depth_copies(cmd, volume_pl))) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.pipes[VolumePipeline::depth_copy]);
    vkCmdDraw(cmd, 3, 1, 0, 0);
  }
  vkCmdEndRendering(cmd);
}

Result<void> VolumetricContext::begin_accumulation(VkCommandBuffer cmd, const SceneDepth& depth, const Viewer& viewer,
                                                   const std::shared_ptr<DeviceMedium>& medium,
                                                   const FrameOptions& options) {
  Impl& m = *impl_;
  if (Result<void> r = check_frame(m, cmd, depth, viewer, medium, options); !r) return r;
  if (Result<void> r = m.swap_ready_medium(*medium); !r) return r;  // update_medium's table, once baked
  const glm::dmat4 vp(viewer.view_proj);
  const bool use_prev = m.settings.temporal && options.previous && !options.reset_history;

  m.slot = uint32_t(m.frame_counter % m.info.frames_in_flight);
  ++m.frame_counter;
  FrameSlot& slot = m.slots[m.slot];
  POLYVOL_VK_CHECK(vkResetDescriptorPool(m.dev(), slot.pool.get(), 0));
  if (m.adaptive) {
    if (Result<void> r = m.adaptive->begin_frame(m.slot); !r) return r;
  }
  slot.static_triangles = 0;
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
    const glm::ivec2 cell = m.post->next_cell(m.settings.temporal, s);
    const glm::dvec2 o = (glm::dvec2(cell) + 0.5) / double(s) - 0.5;
    const double Wl = W / s, Hl = H / s;
    glm::dmat4 jit(1.0);  // NDC shift −2o/(W/s): jittered raster position = unjittered − o
    jit[3][0] = -2.0 * o.x / Wl;
    jit[3][1] = -2.0 * o.y / Hl;
    gpu::VolumeFrameBlock lb = frame_block(jit * vp, eye, Wl, Hl, viewer.reversed_z);
    m.raster_view_proj = jit * vp;
    m.raster_size = glm::dvec2(Wl, Hl);
    const int flags = (m.settings.temporal ? MEDIA_VOLUME_FLAG_TEMPORAL : 0);
    const bool history_valid = use_prev && m.post->have_history();
    for (gpu::VolumeFrameBlock* b : {&fb, &lb}) {
      b->internal = glm::vec4(float(s), m.settings.bilateral_sigma, float(o.x), float(o.y));
      b->knobs = glm::ivec4(m.settings.temporal ? MEDIA_VOLUME_DOWNSAMPLE_NEAREST : int(m.settings.depth_downsample),
                            int(m.settings.upsample), int(m.samples), flags | (history_valid ? MEDIA_VOLUME_FLAG_HISTORY : 0));
      b->cell = glm::ivec4(cell.x, cell.y, int(viewer.extent.width), int(viewer.extent.height));
      b->temporal = glm::vec4(m.settings.temporal_blend, m.settings.temporal_depth_tolerance, 0.0f, 0.0f);
      b->post.y = m.settings.temporal_clip_margin;
    }
    if (history_valid) {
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
  Result<VkDescriptorSet> fs = write_frame_set(m, slot, *medium, depth, 0, depth.view, depth.layout);
  if (!fs) return fs.error();
  m.full_set = m.frame_set = fs.value();
  if (m.internal) {
    Result<VkDescriptorSet> ls = write_frame_set(m, slot, *medium, depth, m.frame_stride, m.post->depth_lo.view,
                                                 VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    if (!ls) return ls.error();
    m.frame_set = ls.value();
  }
  record_frame_start(m, cmd, depth);
  m.in_frame = true;
  m.ended = false;
  return {};
}

namespace {

// What the light's passes record from: its set, its vertices, its mesh (static or adaptive).
struct LightDraw {
  VkDescriptorSet ls = VK_NULL_HANDLE;
  VkDescriptorBufferInfo verts{};
  uint32_t vertex_count = 0, mesh_count = 0;
  AdaptiveMeshPass::Light adaptive;  // with the adaptive mesh
  VkDescriptorSet original = VK_NULL_HANDLE;  // set 2 of InscatterTable::original_per_light
};


}  // namespace

// The light's uniforms, vertex arena region, set (its shadow map — pre-filtered when asked —, mesh
// and attenuation table) and, with the adaptive mesh, the passes' set and draw region.
static Result<void> prepare_light(VolumetricContext::Impl& m, VkCommandBuffer cmd, const ShadowMap& shadow,
                                  const Light& light, const VolumeDesc& volume, const LightPlan& p, LightDraw& d) {
  const gpu::VolumeLightBlock& lb = p.lb;
  const bool adaptive = p.adaptive;
  const uint32_t mesh_x = p.mesh_x, mesh_y = p.mesh_y;
  const int faces = p.faces;
  FrameSlot& slot = m.slots[m.slot];
  const VkDeviceSize off = slot.ubo_offset + 2 * m.frame_stride + m.light_stride * m.lights_this_frame;
  std::memcpy(static_cast<char*>(m.ubo.mapped) + off, &lb, sizeof(lb));
  const uint32_t vertex_count = uint32_t(faces) * 2u * (mesh_x + 2u) * (mesh_y + 2u);
  d.vertex_count = vertex_count;
  Result<VkDescriptorBufferInfo> verts = m.alloc_vertices(VkDeviceSize(vertex_count) * 16u);
  if (!verts) return verts.error();
  Result<VkDescriptorSet> set = m.alloc_set(m.pipes.light_layout.get());
  if (!set) return set.error();
  VkDescriptorSet& ls = d.ls;
  ls = set.value();
  d.verts = verts.value();
  VkDescriptorBufferInfo bl{m.ubo.buffer, off, sizeof(gpu::VolumeLightBlock)};
  const VkSampler nearest = m.pipes.nearest.get();
  VkDescriptorImageInfo ish{nearest, shadow.view, shadow.layout};
  // VolumeDesc::prefilter: the caller's map → the pass's filtered image (shadow_prefilter_pass.h),
  // which the vertices pass then samples at binding 1 instead (none: nothing recorded here).
  if (volume.prefilter.kind != ShadowPrefilterKind::none) {
    if (!m.prefilter) {
      Result<std::unique_ptr<ShadowPrefilterPass>> pass = ShadowPrefilterPass::create(
          m.info.physical_device, m.dev(), uint32_t(m.slots.size()), m.info.max_lights_per_frame);
      if (!pass) return pass.error();
      m.prefilter = std::move(pass).value();
    }
    image_barrier(cmd, shadow.image, VK_IMAGE_ASPECT_DEPTH_BIT, shadow.layout, shadow.layout,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    const bool array = shadow.kind == ShadowMapKind::cube || shadow.kind == ShadowMapKind::cascaded;
    Result<VkImageView> fv = m.prefilter->record(cmd, m.slot, m.frame_counter, nearest, shadow.view, shadow.layout,
                                                 array, shadow.extent, uint32_t(faces), volume.prefilter,
                                                 shadow.reversed_z);
    if (!fv) return fv.error();
    ish = VkDescriptorImageInfo{nearest, fv.value(), VK_IMAGE_LAYOUT_GENERAL};
  }
  Result<IndexMesh*> mesh = m.mesh(mesh_x, mesh_y);
  if (!mesh) return mesh.error();
  VkDescriptorBufferInfo bidx{mesh.value()->buffer.buffer, 0, VkDeviceSize(mesh.value()->count) * sizeof(uint32_t)};
  // The adaptive mesh (RenderSettings::adaptive_mesh_pixels): per face a region of `cap` indices
  // (the full mesh's count bounds every level assignment) that the passes fill, and its draw
  // command; the mesh draw reads that region at binding 3 instead of the static mesh.
  const uint32_t cap = mesh.value()->count;
  d.mesh_count = cap;
  if (adaptive) {
    if (!m.adaptive) {
      Result<std::unique_ptr<AdaptiveMeshPass>> pass =
          AdaptiveMeshPass::create(m.info.physical_device, m.dev(), m.props.limits, m.pipes.frame_layout.get(),
                                   m.pipes.light_layout.get(), uint32_t(m.slots.size()), m.info.max_lights_per_frame);
      if (!pass) return pass.error();
      m.adaptive = std::move(pass).value();
    }
    const VkDescriptorBufferInfo frame_block{m.ubo.buffer, slot.ubo_offset + (m.internal ? m.frame_stride : 0),
                                             sizeof(gpu::VolumeFrameBlock)};
    Result<AdaptiveMeshPass::Light> al =
        m.adaptive->prepare(m.slot, m.lights_this_frame, mesh_x, mesh_y, faces, cap, frame_block,
                            [&m](VkDeviceSize size) { return m.alloc_vertices(size); });
    if (!al) return al.error();
    d.adaptive = *al;
    bidx = d.adaptive.indices;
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
  return {};
}

// The light's passes: vertices (and the adaptive mesh's levels, refinement and indices), then per
// face the mesh draw into the stencil count and the resolve, scissored to the face's screen rectangle.
static void record_light(VolumetricContext::Impl& m, VkCommandBuffer cmd, const ShadowMap& shadow, const LightPlan& p,
                         const LightDraw& d) {
  const bool adaptive = p.adaptive;
  const int faces = p.faces;
  const glm::dmat4* face_proj = p.face_proj;
  const VkFrontFace* front = p.front;
  const VkDescriptorBufferInfo& verts = d.verts;
  const VkDescriptorSet ls = d.ls;
  const uint32_t vertex_count = d.vertex_count;
  const VkPipelineLayout volume_pl = m.pipes.volume_pl.get();
  const bool layered = shadow.kind == ShadowMapKind::cube || shadow.kind == ShadowMapKind::cascaded;
  // The mesh's vertices: the shadow map (caller's writes → our compute reads) → the arena.
  image_barrier(cmd, shadow.image, VK_IMAGE_ASPECT_DEPTH_BIT, shadow.layout, shadow.layout,
                VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  VkDescriptorSet sets[2] = {m.frame_set, ls};
  const VolumePipeline mesh_pipe = d.original ? VolumePipeline::volume_mesh_original : VolumePipeline::volume_mesh;
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE,
                    m.pipes[layered ? VolumePipeline::vertices_cube : VolumePipeline::vertices]);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, volume_pl, 0, 2, sets, 0, nullptr);
  vkCmdDispatch(cmd, (vertex_count + 63u) / 64u, 1, 1);
  // levels → (refined vertices, indices): shaders/volume_adaptive_body.glsl
  if (adaptive) m.adaptive->record(cmd, m.frame_set, ls, d.adaptive, layered, m.settings.adaptive_mesh_pixels);
  auto vb = vk_struct<VkBufferMemoryBarrier2>(VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2);
  vb.srcStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
  vb.srcAccessMask = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
  vb.dstStageMask = VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT;
  vb.dstAccessMask = VK_ACCESS_2_SHADER_STORAGE_READ_BIT;
  vb.srcQueueFamilyIndex = vb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  vb.buffer = verts.buffer;
  vb.offset = verts.offset;
  vb.size = verts.range;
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
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, volume_pl, 0, 2, sets, 0, nullptr);
  if (d.original) {  // sets 0 and 1 stay bound: original_pl is volume_pl plus set 2
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.pipes.original_pl.get(), 2, 1, &d.original, 0,
                            nullptr);
  }
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.pipes[mesh_pipe]);
  vkCmdSetDepthCompareOp(cmd, m.viewer.reversed_z ? VK_COMPARE_OP_GREATER : VK_COMPARE_OP_LESS);
  // Non-indexed: vertex k of the draw is corner k % 3 of triangle k / 3 (volume_mesh.vert reads
  // the index buffer itself, so each triangle's provoking vertex can carry its exact plane).
  // Cube faces share one stencil count and one resolve (one L_s); cascade f has its own G_f, so
  // each cascade's mesh is followed by its own resolve (which resets the count to 0).
  const bool per_face_resolve = shadow.kind == ShadowMapKind::cascaded;
  auto resolve = [&](int f) {
    m.resolve_stencil_count(cmd, f, d.original ? VolumePipeline::stencil_resolve_original : VolumePipeline::stencil_resolve);
  };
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
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.pipes[mesh_pipe]);
      vkCmdSetDepthCompareOp(cmd, m.viewer.reversed_z ? VK_COMPARE_OP_GREATER : VK_COMPARE_OP_LESS);
      mesh_bound = true;
    }
    glm::ivec4 push(f, 0, 0, 0);
    vkCmdPushConstants(cmd, volume_pl, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
    vkCmdSetFrontFace(cmd, front[f]);
    if (adaptive) {
      AdaptiveMeshPass::draw(cmd, d.adaptive, f);
    } else {
      vkCmdDraw(cmd, d.mesh_count, 1, 0, 0);
    }
    if (per_face_resolve) {
      resolve(f);
      mesh_bound = false;
    }
  }
  if (!per_face_resolve && !all.empty()) resolve(0);
  vkCmdEndRendering(cmd);
}

// The original_per_light pipelines and pass, on first use.
static Result<void> prepare_original(VolumetricContext::Impl& m) {
  if (m.original) return {};
  if (Result<void> r = m.pipes.create_original(); !r) return r;
  Result<std::unique_ptr<OriginalTablePass>> pass = OriginalTablePass::create(
      m.info.physical_device, m.dev(), m.pipes, uint32_t(m.slots.size()), m.info.max_lights_per_frame);
  if (!pass) return pass.error();
  m.original = std::move(pass).value();
  return {};
}

Result<void> VolumetricContext::render_volume(VkCommandBuffer cmd, const ShadowMap& shadow, const Light& light,
                                              const VolumeDesc& volume) {
  Impl& m = *impl_;
  LightPlan plan;
  if (Result<void> r = check_light(m, cmd, shadow, light, volume, plan); !r) return r.error();
  if (Result<void> r = pack_light(m, shadow, light, volume, plan); !r) return r.error();
  const Medium& med = m.medium->medium;
  // A medium without phase terms (a vacuum, a pure absorber) scatters nothing: L_s = 0 for every
  // light, so the validated light's volume is skipped (apply_lighting still applies T).
  if (med.terms().empty()) {
    ++m.lights_this_frame;
    return {};
  }
  // InscatterTable::original_per_light (omni, spot): checked before anything is recorded.
  const bool original = volume.inscatter_table == InscatterTable::original_per_light && light.type != LightType::directional;
  double radius = 0.0;
  int layers = 0;
  if (original) {
    Result<int> l = original_table_layers(light);
    if (!l) return l.error();
    layers = l.value();
    Result<double> rr = original_table_radius(plan.face_proj, plan.faces, glm::dvec3(light.position));
    if (!rr) return rr.error();
    radius = rr.value();
    if (Result<void> r = prepare_original(m); !r) return r;
  }
  LightDraw draw;
  if (Result<void> r = prepare_light(m, cmd, shadow, light, volume, plan, draw); !r) return r;
  if (original) {
    Result<VkDescriptorSet> set = m.original->record(cmd, m.slot, m.frame_counter, m.lights_this_frame - 1, m.frame_set,
                                                     draw.ls, float(radius), layers);
    if (!set) return set.error();
    draw.original = set.value();
  }
  record_light(m, cmd, shadow, plan, draw);
  return {};
}

VkImage VolumetricContext::original_table_image(uint32_t light) const {
  const Impl& m = *impl_;
  return m.original ? m.original->image(m.last_slot, m.frame_counter, light) : VK_NULL_HANDLE;
}

}  // namespace media::vk
