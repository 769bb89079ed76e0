// SPDX-License-Identifier: Apache-2.0
// The point light of the core (its position, intensity and distance clamp, with its rules), apart
// from the tables that integrate it: media/tables/medium_lut.h (MediumLut, inscatter_point) and
// media/tables/point_light_table.h (PointLightTable) take it, media/vulkan/light.h turns the renderer's light
// into it without pulling either table builder.
#ifndef MEDIA_POINT_LIGHT_H
#define MEDIA_POINT_LIGHT_H

#include <string>
#include <string_view>

#include <glm/vec3.hpp>

#include "color.h"
#include "errors.h"

namespace media {

struct PointLight {
  glm::dvec3 position{0.0};
  Rgb intensity{1.0};  // radiant intensity I per channel [W/sr or any radiometric unit], ≥ 0
  // The absolute floor of the clamp of the ray–light distance h (a ray through the light
  // diverges): h_eff = max(h, min_distance, 1e-6 |P − o|) — kernels::light_distance_clamp, whose
  // comment says why.  The default 0 leaves only the unit-free relative clamp (rays within 1 µrad
  // of the light seen from the ray's origin); set it for a ray that starts at the light.
  double min_distance = 0.0;

  // Throws ValidationError naming `field`.position / .intensity / .min_distance.
  void validate(std::string_view field = "light") const {
    const std::string f(field);
    require_finite_vec3(f + ".position", position);
    for (int c = 0; c < 3; ++c) require_nonnegative(f + ".intensity", intensity[c]);
    require_nonnegative(f + ".min_distance", min_distance);
  }
};

}  // namespace media

#endif  // MEDIA_POINT_LIGHT_H
