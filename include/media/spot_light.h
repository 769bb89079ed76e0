// SPDX-License-Identifier: Apache-2.0
// The spotlight of the core: SpotFalloff, SpotLight with its rules (validate, the lit region), and
// the falloff's parameters for the ramp kernel (kernels/spot_falloff.h) — apart from the tables
// that integrate it.  media/spot.h (the in-scatter through a MediumLut or a PointLightTable, and
// its reference) builds on this; media/vulkan/light.h turns the renderer's light into a SpotLight
// without pulling either table builder.  The falloff modes and their integration: media/spot.h.
#ifndef MEDIA_SPOT_LIGHT_H
#define MEDIA_SPOT_LIGHT_H

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>

#include <glm/vec3.hpp>

#include "attenuation.h"
#include "color.h"
#include "errors.h"
#include "kernels/prelude.h"
#include "kernels/spot_falloff.h"

namespace media {

enum class SpotFalloff { none, fixed, custom, smooth };

inline const char* to_string(SpotFalloff f) {
  switch (f) {
    case SpotFalloff::none: return "none";
    case SpotFalloff::fixed: return "fixed";
    case SpotFalloff::custom: return "custom";
    case SpotFalloff::smooth: return "smooth";
  }
  return "unknown";
}

struct SpotLight {
  glm::dvec3 position{0.0};
  glm::dvec3 axis{0.0, 0.0, -1.0};  // unit
  double cos_outer = 0.9;           // cos θ_o of the cone half-angle, in [1e-4, 1)
  double cos_inner = 1.0;           // cos θ_i of the inner cone (SpotFalloff::smooth), in [cos θ_o, 1]
  Rgb intensity{1.0};
  double min_distance = 0.0;         // absolute floor of the h clamp, ≥ 0 (PointLight::min_distance)
  SpotFalloff falloff = SpotFalloff::fixed;
  double power = 1.0;  // N for SpotFalloff::custom, ≥ 0
  int nodes = 17;      // Gauss–Legendre nodes for SpotFalloff::custom (quality knob), 1…64
  Attenuation attenuation = Attenuation::inverse_square();  // A(r) (media/attenuation.h)
  double range = HUGE_VAL;  // the lit region r ≤ range (> 0; +∞: unbounded)

  // Throws ValidationError naming `field`.position, .axis, .cos_outer, … (the GPU light's checks
  // are these, as "light.…": media/vulkan/light.h).
  void validate(std::string_view field = "spot") const {
    const std::string f(field);
    require_finite_vec3(f + ".position", position);
    require_finite_vec3(f + ".axis", axis);
    const double al = kernels::media_length(axis);
    if (!(std::abs(al - 1.0) < 1e-6)) fail(f + ".axis.length", al, "must be a unit vector");
    if (!(cos_outer >= 1e-4 && cos_outer < 1.0)) {
      fail(f + ".cos_outer", cos_outer, "must lie in [1e-4, 1) (half-angle below 90 degrees, cone not degenerate)");
    }
    require_nonnegative(f + ".min_distance", min_distance);
    require_nonnegative(f + ".power", power);
    if (nodes < 1 || nodes > 64) fail(f + ".nodes", double(nodes), "must lie in [1, 64]");
    if (!(cos_inner >= cos_outer && cos_inner <= 1.0)) {
      fail(f + ".cos_inner", cos_inner, "must lie in [cos_outer, 1] (inner cone within the outer one)");
    }
    if (static_cast<int>(falloff) < 0 || static_cast<int>(falloff) > 3) {
      fail(f + ".falloff", double(static_cast<int>(falloff)), "is not a spot falloff");
    }
    for (int c = 0; c < 3; ++c) require_nonnegative(f + ".intensity", intensity[c]);
    attenuation.validate(f + ".attenuation");
    if (!(range > 0.0) || std::isnan(range)) fail(f + ".range", range, "must be > 0 (+inf: unbounded)");
  }
  // The radius beyond which nothing is lit: range, or the polynomial's cut-off if nearer.
  double lit_radius() const { return std::min(range, attenuation.cutoff_radius()); }
  // The attenuation's kink inside the lit region (the inverse polynomial's clamp radius), or 0.
  double kink_radius() const {
    const double r = attenuation.clamp_radius();
    return attenuation.kind == AttenuationKind::inverse_polynomial && r > 0.0 && std::isfinite(r) ? r : 0.0;
  }
  bool plain() const { return attenuation.kind == AttenuationKind::inverse_square && std::isinf(range); }
};

namespace detail {

// The custom rule's falloff for s: the exponent N and the top of the ramp, cos_full
// (kernels/spot_falloff.h spot_falloff_ramp): 1 but for the smooth falloff (cos θ_i, N = 2).
struct RuleFalloff {
  double n, cos_full;
};
inline RuleFalloff spot_rule_falloff(const SpotLight& s) {
  switch (s.falloff) {
    case SpotFalloff::none: return {0.0, 1.0};
    case SpotFalloff::fixed: return {1.0, 1.0};
    case SpotFalloff::custom: return {s.power, 1.0};
    case SpotFalloff::smooth: return {2.0, s.cos_inner};
  }
  return {0.0, 1.0};
}

}  // namespace detail

}  // namespace media

#endif  // MEDIA_SPOT_LIGHT_H
