// SPDX-License-Identifier: Apache-2.0
// GLSL helpers over media/gpu_structs.h for shaders that read the medium-only point/spot table:
// the table lookup (hardware or manual bilinear), the σ_s-weighted channel sum, the medium hook
// media_point_sigma_s_phase (kernels/point_inscatter.h) and the point-light in-scatter.
// Include after media/kernels/all.h and media/gpu_structs.h, with these names declared first:
//   GpuMedium medium;           (e.g. a member of a uniform block)
//   sampler2DArray medium_lut;  (the table, packed as in GpuMedium's comment)
//
// The table fetch, the weighted sums and the medium hook are media/glsl/medium_table.glsl (shared
// with the renderer).
#ifndef POLYVOL_TESTS_GPU_MEDIUM_LUT_GLSL
#define POLYVOL_TESTS_GPU_MEDIUM_LUT_GLSL

#define MEDIA_GLSL_LUT medium_lut
#include "media/glsl/medium_table.glsl"

// The point-light in-scatter over [t_a, t_b] (t_b = ∞ when b_inf), the GLSL twin of the C++
// media::inscatter_point: the same driver (kernels::point_segment_channel), only the lookups differ.
vec3 medium_inscatter_point(GpuLight light, vec3 o, vec3 v, float t_a, float t_b, bool b_inf) {
  float h, ya, yb, pa, pb, dy;
  point_segment_geometry(o, v, light.position.xyz, light.position.w, t_a, t_b, b_inf, h, ya, yb, pa, pb, dy);
  float w = medium.lut_shape.x, wb = medium.lut_shape.y;
  float wz = point_lut_depth_width(w, wb);
  float xa = point_lut_x_from_y(ya, w, wb);
  float xb = b_inf ? 1.0 : point_lut_x_from_y(yb, w, wb);
  vec3 result = vec3(0.0);
  for (int c = 0; c < 3; ++c) {
    float l = point_segment_channel(c, medium.sigma_t[c], h, ya, yb, xa, xb, pa, pb, dy, b_inf, wz);
    result[c] = light.intensity[c] * l / h;
  }
  return result;
}

#endif
