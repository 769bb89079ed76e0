// SPDX-License-Identifier: Apache-2.0
#version 450
// GPU side of tests/gpu_spot_test.cpp: the spotlight in-scatter with the custom falloff
// ((cos φ − cos θ_o)/(1 − cos θ_o))^N over a segment already clipped to the cone (the clip is
// tested on its own in gpu_cone_test), by Gauss–Legendre
// in s = 1.5 asinh(asinh((t − t0)/h)/1.5) (kernels/spot_inscatter.h) with the medium's phase sum
// from the hook media_point_sigma_s_phase (medium_lut.glsl).  The nodes and weights on [−1, 1]
// come from the host (media::quad::gauss_legendre) in a storage buffer.
#extension GL_GOOGLE_include_directive : require
#include "media/kernels/all.h"
#include "media/gpu_structs.h"

layout(local_size_x = 64) in;
struct Ray {
  vec4 origin;  // xyz, w: t_a
  vec4 dir;     // xyz (unit), w: t_b (the clipped segment [t_a, t_b])
};
layout(std430, binding = 0) readonly buffer In { Ray v[]; } inp;
layout(std430, binding = 1) writeonly buffer Out { vec4 v[]; } outp;
layout(std140, binding = 2) uniform MediumBlock { GpuMedium medium; };
layout(std430, binding = 3) readonly buffer Lights { GpuLight v[]; } lights;
layout(std430, binding = 4) readonly buffer Rule { vec2 v[]; } rule;  // (x_k, w_k)
layout(push_constant) uniform Push { uint n; uint nodes; } pc;

#include "media/glsl/medium_table.glsl"  // the medium hook (no table bound)

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.n) return;
  Ray r = inp.v[i];
  GpuLight s = lights.v[i];
  vec3 result = vec3(0.0);
  float c0 = r.origin.w, c1 = r.dir.w;
  if (c1 > c0) {
    vec3 v = r.dir.xyz;
    float t0, h;
    point_light_geometry(r.origin.xyz, v, s.position.xyz, t0, h);
    vec3 w_hat = spot_w_hat(r.origin.xyz, v, s.position.xyz);
    h = max(h, s.position.w);
    float av = dot(s.axis.xyz, v), aw = dot(s.axis.xyz, w_hat);
    float da = c0 - t0, db = c1 - t0;
    float ra = sqrt(h * h + da * da);
    for (int c = 0; c < 3; ++c) {
      float st = medium.sigma_t[c];
      float u = st * h;
      float sa, width, eza;
      int panels = spot_custom_interval(da, db, c1 - c0, false, h, u, sa, width, eza);
      float half_width = 0.5 * width / float(panels);
      float sum = 0.0;
      for (int p = 0; p < panels; ++p) {
        float mid = sa + float(2 * p + 1) * half_width;
        for (uint k = 0u; k < pc.nodes; ++k) {
          float mu;
          float wz = spot_custom_weight(mid + half_width * rule.v[k].x, eza, u, av, aw, s.axis.w, s.spot.x, mu);
          if (wz != 0.0) sum += rule.v[k].y * half_width * media_point_sigma_s_phase(c, mu) * wz;
        }
      }
      result[c] = s.intensity[c] * transmittance(st, c0 + ra) * sum / h;
    }
  }
  outp.v[i] = vec4(result, 0.0);
}
