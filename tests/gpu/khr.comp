// SPDX-License-Identifier: Apache-2.0
#version 450
// GPU side of tests/gpu_khr_test.cpp: KHR_lights_punctual's light model in fp32 GLSL, from the
// shared kernels — the smooth spot falloff (kernels/spot_falloff.h), the range window
// (kernels/attenuation.h), the inner-cone split of a clipped segment and the ramp weight of the
// custom rule (kernels/spot_inscatter.h).
#extension GL_GOOGLE_include_directive : require
#include "media/kernels/all.h"

layout(local_size_x = 64) in;
struct Item {
  vec4 origin;  // xyz, w: c0 (the segment clipped to the outer cone)
  vec4 dir;     // xyz (unit), w: c1
  vec4 apex;    // xyz: the light, w: cos θ_o
  vec4 axis;    // xyz (unit), w: cos θ_i
  vec4 extra;   // x: sin θ_i, y: a cos φ to evaluate the falloff at, z: r, w: the range
  vec4 rule;    // x: s, y: e^{z_a}, z: u, w: h (one node of the custom rule, at distance h)
};
layout(std430, binding = 0) readonly buffer In { Item v[]; } inp;
layout(std430, binding = 1) writeonly buffer Out { vec4 v[]; } outp;  // 2 per item
layout(push_constant) uniform Push { uint n; } pc;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.n) return;
  Item it = inp.v[i];
  float f = spot_falloff_smooth(it.extra.y, it.apex.w, it.axis.w);
  float a = attenuation(MEDIA_ATTENUATION_WINDOWED_INVERSE_SQUARE, it.extra.z, it.extra.w, 0.0, 0.0, 0.0);
  float i0, i1;
  spot_smooth_split(it.origin.xyz, it.dir.xyz, it.origin.w, it.dir.w, it.apex.xyz, it.axis.xyz, it.apex.w, it.axis.w,
                    it.extra.x, i0, i1);
  // One node of the ramp rule: the weight with the smooth falloff (N = 2), times the window's A r².
  float h = it.rule.w;
  vec3 w_hat = spot_w_hat(it.origin.xyz, it.dir.xyz, it.apex.xyz);
  float av = dot(it.axis.xyz, it.dir.xyz), aw = dot(it.axis.xyz, w_hat);
  float mu;
  float w = spot_custom_weight_ramp(it.rule.x, it.rule.y, it.rule.z, av, aw, it.apex.w, it.axis.w, 2.0, mu) *
            spot_custom_attenuation_factor(it.rule.x, h, MEDIA_ATTENUATION_WINDOWED_INVERSE_SQUARE, it.extra.w, 0.0,
                                           0.0, 0.0);
  outp.v[2 * i] = vec4(f, a, i0, i1);
  outp.v[2 * i + 1] = vec4(w, mu, av, aw);
}
