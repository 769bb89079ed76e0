// SPDX-License-Identifier: Apache-2.0
// The ray and light-distance checks shared by the point and spot entry points (media/tables/medium_lut.h,
// media/spot.h, media/tables/point_light_table.h).
#ifndef MEDIA_LIGHT_RAY_H
#define MEDIA_LIGHT_RAY_H

#include <cmath>
#include <string>
#include <string_view>

#include "color.h"
#include "errors.h"
#include "kernels/point_light.h"

namespace media {

// The ray arguments of the point and spot entry points: origin finite, dir a unit vector (|dir|
// within 1e-6 of 1, measured with kernels::media_length), 0 ≤ t_a ≤ t_b, t_a finite (t_b = +∞ is
// fine in any medium: the 1/r² tail converges).  ValidationError "origin", "dir", "t_a" or "t_b".
inline void validate_ray(const glm::dvec3& origin, const glm::dvec3& dir, double t_a, double t_b) {
  require_finite_vec3("origin", origin);
  require_finite_vec3("dir", dir);
  const double l = kernels::media_length(dir);
  if (!(std::abs(l - 1.0) <= 1e-6)) fail("dir.length", l, "must be a unit vector");
  require_nonnegative("t_a", t_a);
  if (!(t_b >= t_a)) fail("t_b", t_b, "must be >= t_a = " + format_value(t_a));
}

// h_eff of a light at `position` for the ray (o, v) (kernels::light_distance_clamp), refused
// where it is 0: a ray starting at the light with min_distance = 0, whose in-scatter diverges.
inline double clamped_light_distance(double h, const glm::dvec3& position, const glm::dvec3& o, double min_distance,
                                     std::string_view field) {
  const double he = kernels::light_distance_clamp(h, kernels::media_length(position - o), min_distance);
  if (!(he > 0.0)) {
    fail(std::string(field) + ".min_distance", min_distance,
         "must be > 0 for a ray that starts at the light through it (the in-scatter diverges)");
  }
  return he;
}

// The arguments of PointLightTable::lookup_segment: intensity and h finite and ≥ 0, t0 and t_begin
// finite, t_end ≥ t_begin (+∞ allowed: the table's range bounds the lit part).
inline void validate_table_segment(const Rgb& intensity, double h, double t0, double t_begin, double t_end) {
  for (int c = 0; c < 3; ++c) require_nonnegative("intensity", intensity[c]);
  require_nonnegative("h", h);
  require_finite("t0", t0);
  require_finite("t_begin", t_begin);
  if (!(t_end >= t_begin)) fail("t_end", t_end, "must be >= t_begin = " + format_value(t_begin));
}

// I_c · L_c per channel, refused naming `field` where a product overflows (checked_product).
inline Rgb times_intensity(std::string_view field, const Rgb& intensity, const Rgb& per_unit) {
  return {checked_product(field, intensity.r, per_unit.r), checked_product(field, intensity.g, per_unit.g),
          checked_product(field, intensity.b, per_unit.b)};
}

}  // namespace media

#endif  // MEDIA_LIGHT_RAY_H
