// SPDX-License-Identifier: Apache-2.0
#version 450
// GPU side of tests/gpu_spot_test.cpp, fixed falloff: the three table tails G, G_sin, G_cos at
// both ends of a segment already clipped to the cone (kernels/spot_inscatter.h
// spot_fixed_endpoint / spot_fixed_combine, the table through medium_lut.glsl's fetch).  Writes
// the combined value and a flag: w = 1 where the combination was accepted (the table path), 0
// where the caller would integrate directly (that path is tested by the custom-falloff test).
#extension GL_GOOGLE_include_directive : require
#include "media/kernels/all.h"
#include "media/gpu_structs.h"

layout(local_size_x = 64) in;
struct Ray {
  vec4 origin;  // xyz, w: t_a (clipped)
  vec4 dir;     // xyz (unit), w: t_b (clipped)
};
layout(std430, binding = 0) readonly buffer In { Ray v[]; } inp;
layout(std430, binding = 1) writeonly buffer Out { vec4 v[]; } outp;
layout(std140, binding = 2) uniform MediumBlock { GpuMedium medium; };
layout(std430, binding = 3) readonly buffer Lights { GpuLight v[]; } lights;
layout(binding = 4) uniform sampler2DArray medium_lut;
layout(push_constant) uniform Push { uint n; } pc;

#include "medium_lut.glsl"

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.n) return;
  Ray r = inp.v[i];
  GpuLight s = lights.v[i];
  vec3 v = r.dir.xyz;
  float t_a = r.origin.w, t_b = r.dir.w;
  float h, ya, yb, pa, pb, dy;
  point_segment_geometry(r.origin.xyz, v, s.position.xyz, s.position.w, t_a, t_b, false, h, ya, yb, pa, pb, dy);
  vec3 w_hat = spot_w_hat(r.origin.xyz, v, s.position.xyz);
  float av = dot(s.axis.xyz, v), aw = dot(s.axis.xyz, w_hat), co = s.axis.w;
  float w = medium.lut_shape.x, wb = medium.lut_shape.y, inv = 1.0 / (1.0 - co);
  float wz = point_lut_depth_width(w, wb);
  float xs[2] = float[2](point_lut_x_from_y(ya, w, wb), point_lut_x_from_y(yb, w, wb));
  float ys[2] = float[2](ya, yb);
  float ps[2] = float[2](pa, pb);
  vec3 result = vec3(0.0);
  float accepted = 1.0;
  for (int c = 0; c < 3; ++c) {
    float st = medium.sigma_t[c];
    float u = st * h;
    float val[2] = float[2](0.0, 0.0), mag[2] = float[2](0.0, 0.0);
    for (int e = 0; e < 2; ++e) {
      float ee = transmittance(st, ps[e]);
      if (ee == 0.0) continue;
      float z = point_lut_z_from_uy(u, ys[e], wz);
      float a1, as, ac;
      float s1 = medium_lut_weighted(0, xs[e], z, c, a1);
      float ss = medium_lut_weighted(1, xs[e], z, c, as);
      float sc = medium_lut_weighted(2, xs[e], z, c, ac);
      float fe = ee * point_lut_envelope(u, ys[e], wz) * inv;
      float m_e;
      val[e] = spot_fixed_endpoint(fe, av, aw, co, s1, ss, sc, a1, as, ac, m_e);
      mag[e] = m_e;
    }
    float l;
    if (!spot_fixed_combine(val[0], mag[0], val[1], mag[1], 2.0, l)) accepted = 0.0;
    result[c] = s.intensity[c] * l / h;
  }
  outp.v[i] = vec4(result, accepted);
}
