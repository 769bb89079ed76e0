// SPDX-License-Identifier: Apache-2.0
// glTF 2.0 KHR_lights_punctual lights as polyvol's lights: one pure function per light type, for
// a glTF loader to call with the values it read (world-space position and direction already
// resolved from the node; docs/lights.md has the whole mapping).
//
// Units.  glTF's intensities are photometric: point and spot lights in candela (lm/sr),
// directional lights in lux (lm/m²); `color` is linear RGB (not sRGB-encoded), a factor per
// channel.  polyvol's are radiometric, per channel: a point or spot light's radiant intensity I
// [W/sr] (PointLight::intensity, SpotLight::intensity), a directional light's irradiance E [W/m²]
// at normal incidence (the radiance per unit irradiance of media/inscatter.h times E).  The
// conversion is the SI definition of the candela, 683 lm/W (the luminous efficacy of 540 THz
// light, ~555 nm):
//   I_c = color_c · intensity [cd] / 683  [W/sr],     E_c = color_c · intensity [lx] / 683  [W/m²].
// This is the convention of Blender's glTF importer/exporter and of the Khronos sample viewer's
// physical units; it treats each RGB channel as if its light had the efficacy of 555 nm light
// (no spectral weighting), which is what a linear-RGB renderer can do.  Only the overall scale
// depends on it: the renderer's PNGs are exposed to the image (src/render/image.h), the EXRs carry
// the radiometric values.
//
// The light model (KHR_lights_punctual's "recommended implementation", exactly):
//   spot falloff   f = clamp((cos φ − cos θ_o)/(cos θ_i − cos θ_o), 0, 1)²   (SpotFalloff::smooth)
//   range          A(r) = clamp(1 − (r/range)⁴, 0, 1)/r²                     (windowed_inverse_square)
//   no range       A(r) = 1/r²                                               (inverse_square)
// Angles: 0 ≤ innerConeAngle ≤ outerConeAngle ≤ π/2 (the specification asks inner < outer;
// inner = outer is accepted as the hard-edged cone).  polyvol's cones need cos θ_o ≥ 1e-4
// (SpotLight::validate), so outerConeAngle within 0.0057° of π/2 is narrowed to acos(1e-4).
// Bad values throw ValidationError naming the glTF field, e.g.
// "KHR_lights_punctual.spot.outerConeAngle = 2: must lie in (0, pi/2]".
#ifndef MEDIA_KHR_LIGHTS_H
#define MEDIA_KHR_LIGHTS_H

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include <glm/vec3.hpp>

#include "attenuation.h"
#include "errors.h"
#include "media/tables/medium_lut.h"
#include "spot.h"

namespace media::khr {

inline constexpr double kLumensPerWatt = 683.0;  // the candela's definition (SI)

namespace detail {

inline std::string field(const char* name) { return std::string("KHR_lights_punctual.") + name; }

// color · intensity / 683, each channel checked (finite, ≥ 0).
inline Rgb radiometric(const glm::dvec3& color, double intensity) {
  for (int c = 0; c < 3; ++c) {
    if (!(color[c] >= 0.0 && std::isfinite(color[c]))) fail(field("color"), color[c], "must be finite and >= 0");
  }
  if (!(intensity >= 0.0 && std::isfinite(intensity))) fail(field("intensity"), intensity, "must be finite and >= 0");
  return Rgb(color * (intensity / kLumensPerWatt));
}

inline glm::dvec3 unit_direction(const glm::dvec3& d) {
  require_finite_vec3(field("direction"), d);
  const double l = kernels::media_length(d);
  if (!(l > 0.0)) fail(field("direction.length"), l, "must be > 0 (the node's -Z axis)");
  return kernels::media_normalize(d);
}

}  // namespace detail

// The attenuation of a point or spot light's `range` (nullopt: the property is absent).
inline Attenuation attenuation_from_gltf(std::optional<double> range) {
  if (!range) return Attenuation::inverse_square();
  if (!(*range > 0.0 && *range <= kMaxCoefficient)) {
    fail(detail::field("range"), *range, "must be > 0 and finite (omit it for an unbounded light)");
  }
  return Attenuation::windowed_inverse_square(*range);
}

struct GltfPointLight {
  PointLight light;         // intensity in W/sr
  Attenuation attenuation;  // inverse_square, or the range window
  double range = HUGE_VAL;  // the lit region (a PointLightTable's range when finite)
};

inline GltfPointLight point_from_gltf(const glm::dvec3& color, double intensity_cd, std::optional<double> range,
                                      const glm::dvec3& position) {
  GltfPointLight p;
  require_finite_vec3(detail::field("position"), position);
  p.light.position = position;
  p.light.intensity = detail::radiometric(color, intensity_cd);
  p.attenuation = attenuation_from_gltf(range);
  p.range = range ? *range : HUGE_VAL;
  return p;
}

// A spot light (SpotLight::falloff = smooth, cos_inner/cos_outer from the angles, attenuation
// and range from `range`); direction: where the light points (the node's −Z), any length > 0.
inline SpotLight spot_from_gltf(const glm::dvec3& color, double intensity_cd, std::optional<double> range,
                                double inner_cone_angle, double outer_cone_angle, const glm::dvec3& position,
                                const glm::dvec3& direction) {
  constexpr double kHalfPi = 1.57079632679489661923;
  if (!(outer_cone_angle > 0.0 && outer_cone_angle <= kHalfPi)) {
    fail(detail::field("spot.outerConeAngle"), outer_cone_angle, "must lie in (0, pi/2]");
  }
  if (!(inner_cone_angle >= 0.0 && inner_cone_angle <= outer_cone_angle)) {
    fail(detail::field("spot.innerConeAngle"), inner_cone_angle,
         "must lie in [0, outerConeAngle = " + std::to_string(outer_cone_angle) + "]");
  }
  require_finite_vec3(detail::field("position"), position);
  SpotLight s;
  s.position = position;
  s.axis = detail::unit_direction(direction);
  s.intensity = detail::radiometric(color, intensity_cd);
  s.falloff = SpotFalloff::smooth;
  s.cos_outer = std::max(std::cos(outer_cone_angle), 1e-4);
  s.cos_inner = std::max(std::cos(inner_cone_angle), s.cos_outer);
  s.attenuation = attenuation_from_gltf(range);
  s.range = range ? *range : HUGE_VAL;
  s.validate();
  return s;
}

struct GltfDirectionalLight {
  Rgb irradiance{0.0};        // E in W/m² per channel
  glm::dvec3 direction{0.0};  // unit, the direction light travels (the node's −Z)
};

inline GltfDirectionalLight directional_from_gltf(const glm::dvec3& color, double intensity_lux,
                                                  const glm::dvec3& direction) {
  return {detail::radiometric(color, intensity_lux), detail::unit_direction(direction)};
}

}  // namespace media::khr

#endif  // MEDIA_KHR_LIGHTS_H
