// SPDX-License-Identifier: Apache-2.0
// render_volume's light checks and light-block packing (see volumetric_impl.h): what a light, its
// shadow map and its volume description become before anything is recorded.
#include "volumetric_impl.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "media/quadrature.h"
#include "media/vulkan/shadow_faces.h"

namespace media::vk {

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

// How many of A, B, C, D the kind reads (media/attenuation.h): the window its range A, the
// polynomial A, B, C, the inverse polynomial all four; none and inverse_square none.
int coefficient_count(AttenuationKind k) {
  switch (k) {
    case AttenuationKind::windowed_inverse_square: return 1;
    case AttenuationKind::polynomial: return 3;
    case AttenuationKind::inverse_polynomial: return 4;
    default: return 0;
  }
}

std::string describe(const Attenuation& a) {
  std::string s(to_string(a.kind));
  const double c[4] = {a.A, a.B, a.C, a.D};
  for (int i = 0; i < coefficient_count(a.kind); ++i) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%s%.9g", i == 0 ? "(" : ", ", c[i]);
    s += buf;
  }
  if (coefficient_count(a.kind) > 0) s += ")";
  return s;
}

bool same_attenuation(const Attenuation& a, const Attenuation& b) {
  if (a.kind != b.kind) return false;
  const double ca[4] = {a.A, a.B, a.C, a.D}, cb[4] = {b.A, b.B, b.C, b.D};
  for (int i = 0; i < coefficient_count(a.kind); ++i) {
    if (ca[i] != cb[i]) return false;
  }
  return true;
}

}  // namespace

// Cascaded directional shadow maps (ShadowMapKind::cascaded; volumetric.h): validates the
// cascades and fills the light block's face matrices, view axis and splits.
static Result<void> setup_cascades(const ShadowCascades& c, const glm::mat4& viewer_view_proj, gpu::VolumeLightBlock& lb,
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
  lb.core.params.z = faces;
  lb.cascade_axis = glm::vec4(glm::vec3(f), float(c.count));
  for (uint32_t k = 0; k <= c.count; ++k) lb.cascade_splits[k / 4][k % 4] = c.splits[k];
  return {};
}

// render_volume's checks of the call, the shadow map and the volume; the mesh grid.
Result<void> check_light(const VolumetricContext::Impl& m, VkCommandBuffer cmd, const ShadowMap& shadow,
                         const Light& light, const VolumeDesc& volume, LightPlan& p) {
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
  if ((light.type == LightType::omni) != (shadow.kind == ShadowMapKind::cube)) {
    return invalid("shadow_map.kind", "omni lights take a cube map, directional and spot lights a simple one");
  }
  if (shadow.kind == ShadowMapKind::cascaded && light.type != LightType::directional) {
    return invalid("shadow_map.kind", "cascaded maps are for directional lights only");
  }
  // Mesh grid: one vertex per texel, or a coarser grid (VolumeDesc::mesh_resolution, or the
  // settings' mesh_divisor) whose vertices carry the max forward depth of their footprint.
  uint32_t& mesh_x = p.mesh_x;
  uint32_t& mesh_y = p.mesh_y;
  mesh_x = shadow.extent.width;
  mesh_y = shadow.extent.height;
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
  p.coarse = mesh_x != shadow.extent.width || mesh_y != shadow.extent.height;
  p.adaptive = m.settings.adaptive_mesh_pixels > 0.0f;
  if (p.adaptive && volume.mesh_resolution != 0) {
    return unsupported("volume.mesh_resolution", std::to_string(volume.mesh_resolution) +
                                                     " with settings.adaptive_mesh_pixels > 0 (the adaptive mesh refines "
                                                     "the per-texel grid; use 0)");
  }
  if (!std::isfinite(volume.depth_bias)) return invalid("volume.depth_bias", "must be finite");
  if (std::string why = shadow_prefilter_problem(volume.prefilter, "volume.prefilter"); !why.empty()) {
    return Error{ErrorCode::invalid_data, why};
  }
  return {};
}

// The attenuation table of a spot or omni light: it must match the light and the frame's medium;
// inverse_square needs none (the medium-only table), anything else one.
static Result<void> check_attenuation_table(const VolumetricContext::Impl& m, const Light& light) {
  if (const DeviceLightTable* t = light.attenuation_table.get(); t) {
    if (!t->context) {
      return invalid("light.attenuation_table", "was released: the VolumetricContext that created it has been destroyed");
    }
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
  return {};
}

// The light block (volume_structs.h) of a checked call: the light's rules are the core types'
// (core_light), its GPU form pack_gpu_light's (media/vulkan/light.h); here the shadow faces'
// projections and windings, the spot rule's nodes, the mesh grid.
Result<void> pack_light(const VolumetricContext::Impl& m, const ShadowMap& shadow, const Light& light,
                        const VolumeDesc& volume, LightPlan& p) {
  const Medium& med = m.medium->medium;
  const glm::dvec3 eye(m.viewer.eye);
  gpu::VolumeLightBlock& lb = p.lb;
  int& faces = p.faces;
  glm::dmat4* face_proj = p.face_proj;
  const uint32_t mesh_x = p.mesh_x, mesh_y = p.mesh_y;
  CoreLight core;
  try {
    core = core_light(light);
  } catch (const ValidationError& e) {
    return Error{ErrorCode::invalid_data, e.what()};
  }
  const bool local = light.type != LightType::directional;
  if (local) {
    if (Result<void> r = check_attenuation_table(m, light); !r) return r;
  }
  const Rgb st = med.sigma_t();
  lb.core = pack_gpu_light(core, eye, gpu_distance_floor(std::max({st.r, st.g, st.b})),
                           local && light.attenuation_table != nullptr);
  face_proj[0] = glm::dmat4(shadow.light_view_proj);
  if (light.type == LightType::directional) {
    if (shadow.kind == ShadowMapKind::cascaded) {
      if (Result<void> r = setup_cascades(shadow.cascades, m.viewer.view_proj, lb, face_proj, faces); !r) return r;
    }
    // μ = −v·l varies per pixel: the GPU evaluates σ_s p(μ) from the medium's terms.
  } else if (light.type == LightType::spot) {
    if (light.falloff == SpotFalloff::fixed && !med.terms().empty() && m.medium->table_layers < 3 &&
        !light.attenuation_table) {
      return invalid("light.falloff", "fixed needs a 3-layer table (LutOptions::spot_layers)");
    }
    // The Gauss–Legendre rule of media/spot.h's custom path (and of fixed's fallback).
    const quad::GaussLegendreRule rule = quad::gauss_legendre(light.nodes);
    for (int k = 0; k < light.nodes; ++k) {
      lb.gl_rule[k / 2][2 * (k % 2)] = float(rule.x[std::size_t(k)]);
      lb.gl_rule[k / 2][2 * (k % 2) + 1] = float(rule.w[std::size_t(k)]);
    }
  } else {
    if (!(shadow.near_plane > 0.0f && shadow.far_plane > shadow.near_plane)) {
      return invalid("shadow_map.near_plane", "need 0 < near_plane < far_plane");
    }
    faces = 6;
    lb.core.params.z = 6;
    for (int f = 0; f < 6; ++f) {
      face_proj[f] = cube_face_view_proj(f, glm::dmat4(shadow.light_view_proj), shadow.near_plane, shadow.far_plane,
                                         shadow.reversed_z);
    }
  }
  lb.shadow = glm::vec4(float(mesh_x), float(mesh_y), volume.depth_bias, shadow.reversed_z ? 1.0f : 0.0f);
  lb.texels = glm::ivec4(int(shadow.extent.width), int(shadow.extent.height), p.coarse ? 1 : 0, 0);
  const glm::dmat4 vp(m.viewer.view_proj);
  const glm::dmat4 to_rel = glm::translate(glm::dmat4(1.0), -eye);
  VkFrontFace* front = p.front;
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
  return {};
}

}  // namespace media::vk
