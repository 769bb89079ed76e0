// SPDX-License-Identifier: Apache-2.0
// The volume renderer's light (media/vulkan/volumetric.h), its rules and its GPU form, without
// Vulkan (pure functions; tests/light_packing_test.cpp checks them without a device):
//   Light           what render_volume takes: float members and the light's attenuation table;
//   core_light      the same light as the core's types (media::SpotLight, media::PointLight, a unit
//                   direction and an irradiance), checked by THEIR validate() — one set of rules for
//                   the C++ in-scatter functions and the GPU renderer (ValidationError "light.…");
//   pack_gpu_light  the media::gpu::GpuLight of a core light: what the renderer's per-light block
//                   embeds (media/vulkan/volume_structs.h) and what the GPU kernel tests read.
#ifndef MEDIA_VULKAN_LIGHT_H
#define MEDIA_VULKAN_LIGHT_H

#include <algorithm>
#include <cmath>
#include <memory>

#include <glm/glm.hpp>

#include "media/attenuation.h"
#include "media/color.h"
#include "media/errors.h"
#include "media/gpu_structs.h"
#include "media/kernels/prelude.h"
#include "media/point_light.h"  // PointLight (not the table builders: media/tables/medium_lut.h, media/tables/point_light_table.h)
#include "media/spot_light.h"   // SpotFalloff, SpotLight

namespace media::vk {

enum class LightType { directional, spot, omni };
// A PointLightTable uploaded to the device (VolumetricContext::create_light_table).
class DeviceLightTable;

struct Light {
  LightType type = LightType::spot;
  glm::vec3 position{0.0f};           // spot, omni
  glm::vec3 direction{0.0f, -1.0f, 0.0f};  // directional: the direction light travels; spot: the axis
                                      // (finite, non-zero; normalised here)
  glm::vec3 intensity{1.0f};          // directional: irradiance E; spot/omni: intensity I (finite, ≥ 0)
  float cos_outer = 0.9f;             // spot: cos θ_o in [1e-4, 1)
  // spot: none, fixed (linear in cos φ; a 3-layer table), custom (exponent `power`), smooth
  // (KHR_lights_punctual's, between cos_inner and cos_outer), each as media::inscatter_spot computes it (media/spot.h, kernels/spot_inscatter.h).
  SpotFalloff falloff = SpotFalloff::fixed;
  // spot, smooth falloff: cos θ_i of the inner cone, in [cos_outer, 1] (SpotLight::cos_inner):
  // full power inside it, the squared ramp to the outer cone; = cos_outer is the hard-edged cone.
  // The default 1 is SpotLight's (the ramp over the whole cone); other falloffs ignore it.
  float cos_inner = 1.0f;
  float power = 1.0f;                 // spot, custom falloff exponent N >= 0
  int nodes = 17;                     // spot: Gauss–Legendre nodes of the custom rule (and of fixed's
                                      // fallback), 1…64; SpotLight::nodes (quality knob)
  // spot, omni: A(r) (media/attenuation.h).  inverse_square (the default) takes the medium-only
  // table of create_medium and needs nothing else; any other model needs attenuation_table.
  Attenuation attenuation = Attenuation::inverse_square();
  // spot, omni: the light's PointLightTable (create_light_table), built for this attenuation and
  // the frame's medium; required unless attenuation is inverse_square (then optional: it makes
  // the light's range the table's).  With a table the lit region is also bounded by the table's
  // range() (r ≤ range, the light volume still bounds it too), and
  //   omni, spot falloff none   take the table's lookups at the segment's ends (one source with
  //                             the C++ PointLightTable::lookup_segment, kernels/light_table_lookup.h);
  //   spot fixed and custom     the custom rule with A(r) r² at its nodes (fixed: N = 1),
  //                             clipped to the range and split at the attenuation's kink
  //                             (media/spot.h, inscatter_spot(const PointLightTable&, …));
  //   spot smooth               its full-power piece (inside the inner cone) by the lookups, its
  //                             ramps by the custom rule (N = 2) as above.
  // Errors (ErrorCode::invalid_data): "light.attenuation_table" when it is null for another
  // model, was created by another context, or was built for another attenuation or medium.
  std::shared_ptr<DeviceLightTable> attenuation_table;
  // spot, omni: the absolute floor of the clamp of the ray–light distance h,
  //   h_eff = max(h, min_distance, 1e-6 |P − eye|)   (kernels::light_distance_clamp), ≥ 0.
  // The default 0 is the core's (PointLight / SpotLight::min_distance): the unit-free relative
  // clamp only, the same picture at every scene scale.  For an eye within one mean free path of
  // the light the GPU also keeps h ≥ gpu_distance_floor(σ_t) (below), so that an eye exactly at
  // the light gives finite values.
  float min_distance = 0.0f;
};
// Light types and shadow maps: directional and spot take a simple map, omni a cube map;
// directional lights may take a cascaded one instead.

// A Light as the core's types.
struct CoreLight {
  LightType type = LightType::spot;
  SpotLight spot;                         // spot
  PointLight point;                       // omni
  Attenuation attenuation = Attenuation::inverse_square();  // spot (= spot.attenuation), omni
  glm::dvec3 direction{0.0, -1.0, 0.0};   // directional: the unit direction light travels
  Rgb irradiance{1.0};                    // directional: E
};

// The core form of `l`, validated by SpotLight::validate("light") (spot), PointLight::validate
// ("light") and Attenuation::validate("light.attenuation") (omni), or, for a directional light,
// a finite non-zero direction and a finite intensity ≥ 0.  Throws ValidationError naming the
// field ("light.cos_outer", "light.direction", …).
inline CoreLight core_light(const Light& l) {
  auto unit = [](const glm::vec3& d) {
    const glm::dvec3 v(d);
    require_finite_vec3("light.direction", v);
    if (!(kernels::media_length(v) > 0.0)) fail_vec3("light.direction", v.x, v.y, v.z, "must be non-zero");
    return kernels::media_normalize(v);
  };
  const Rgb intensity(glm::dvec3(l.intensity));
  CoreLight c;
  c.type = l.type;
  if (l.type == LightType::directional) {
    c.direction = unit(l.direction);
    for (int i = 0; i < 3; ++i) require_nonnegative("light.intensity", intensity[i]);
    c.irradiance = intensity;
    return c;
  }
  c.attenuation = l.attenuation;
  if (l.type == LightType::spot) {
    SpotLight& s = c.spot;
    s.position = glm::dvec3(l.position);
    s.axis = unit(l.direction);
    s.cos_outer = double(l.cos_outer);
    s.cos_inner = double(l.cos_inner);
    s.intensity = intensity;
    s.min_distance = double(l.min_distance);
    s.falloff = l.falloff;
    s.power = double(l.power);
    s.nodes = l.nodes;
    s.attenuation = l.attenuation;
    s.validate("light");
  } else {
    PointLight& p = c.point;
    p.position = glm::dvec3(l.position);
    p.intensity = intensity;
    p.min_distance = double(l.min_distance);
    p.validate("light");
    l.attenuation.validate("light.attenuation");
  }
  return c;
}

// The core light of a SpotLight / PointLight (with its attenuation) as the C++ in-scatter
// functions take it, validated as above (ValidationError "light.…").
inline CoreLight core_light(const SpotLight& s) {
  s.validate("light");
  CoreLight c;
  c.type = LightType::spot;
  c.spot = s;
  c.attenuation = s.attenuation;
  return c;
}
inline CoreLight core_light(const PointLight& p, const Attenuation& attenuation = Attenuation::inverse_square()) {
  p.validate("light");
  attenuation.validate("light.attenuation");
  CoreLight c;
  c.type = LightType::omni;
  c.point = p;
  c.attenuation = attenuation;
  return c;
}

// The GPU's floor of the h clamp in a medium of largest extinction sigma_t_max: 1e-6 mean free
// paths, the relative clamp's value for an eye one mean free path from the light (so it changes
// nothing for an eye farther away, and for a nearer one only rays passing within 1e-6 mean free
// paths of the light), and at least 1e-18 (h² stays a normal fp32 number).  Every pixel ray
// starts at the eye, so with min_distance = 0 and the eye exactly at the light the core's clamp
// is h_eff = 0 for every pixel — the core refuses such a ray, the GPU cannot refuse a pixel.
inline double gpu_distance_floor(double sigma_t_max) {
  return std::max(sigma_t_max > 0.0 ? 1e-6 / sigma_t_max : 0.0, 1e-18);
}

// The GpuLight of `c`: positions relative to `origin` (the renderer's eye; formed in double),
// min_distance raised to `h_floor` (gpu_distance_floor; 0: unchanged), params.z = 1 face (the
// renderer sets its omni light's 6 and a cascaded light's count), spot.y = 1 with an attenuation
// table (spot, omni), spot.zw = cos θ_i, sin θ_i (smooth falloff only: every other light packs
// as before).
inline gpu::GpuLight pack_gpu_light(const CoreLight& c, const glm::dvec3& origin, double h_floor, bool has_table) {
  gpu::GpuLight g{};
  if (c.type == LightType::directional) {
    g.params = glm::ivec4(MEDIA_GPU_LIGHT_DIRECTIONAL, 0, 1, 0);
    g.axis = glm::vec4(glm::vec3(c.direction), 0.0f);
    g.intensity = glm::vec4(glm::vec3(c.irradiance), 0.0f);
    return g;
  }
  const bool spot = c.type == LightType::spot;
  const glm::dvec3 position = spot ? c.spot.position : c.point.position;
  const double min_distance = std::max(spot ? c.spot.min_distance : c.point.min_distance, h_floor);
  g.position = glm::vec4(glm::vec3(position - origin), float(min_distance));
  g.intensity = glm::vec4(glm::vec3(spot ? c.spot.intensity : c.point.intensity), 0.0f);
  g.spot = glm::vec4(spot ? 1.0f : 0.0f, has_table ? 1.0f : 0.0f, 0.0f, 0.0f);
  if (!spot) {
    g.params = glm::ivec4(MEDIA_GPU_LIGHT_OMNI, 0, 1, 0);
    return g;
  }
  const SpotLight& s = c.spot;
  const double co = s.cos_outer;
  g.axis = glm::vec4(glm::vec3(s.axis), float(co));
  g.intensity.a = float(std::sqrt((1.0 - co) * (1.0 + co)));
  const int falloff = s.falloff == SpotFalloff::none     ? MEDIA_GPU_FALLOFF_NONE
                      : s.falloff == SpotFalloff::fixed  ? MEDIA_GPU_FALLOFF_FIXED
                      : s.falloff == SpotFalloff::custom ? MEDIA_GPU_FALLOFF_CUSTOM
                                                         : MEDIA_GPU_FALLOFF_SMOOTH;
  g.params = glm::ivec4(MEDIA_GPU_LIGHT_SPOT, falloff, 1, s.nodes);
  if (s.falloff == SpotFalloff::custom) g.spot.x = float(s.power);
  if (s.falloff == SpotFalloff::smooth) {  // the inner cone as the outer: cos and sin, sin in double
    const double ci = s.cos_inner;
    g.spot.z = float(ci);
    g.spot.w = float(std::sqrt((1.0 - ci) * (1.0 + ci)));
  }
  return g;
}

}  // namespace media::vk

#endif  // MEDIA_VULKAN_LIGHT_H
