// SPDX-License-Identifier: Apache-2.0
#version 450
// GPU side of tests/gpu_directional_test.cpp: the directional in-scatter kernels of
// kernels/transmittance.h in fp32.
#extension GL_GOOGLE_include_directive : require
#include "media/kernels/all.h"

layout(local_size_x = 64) in;
struct Input {
  vec4 a;  // x: σ_s p [1/(length·sr)], y: σ_t, z: d, w: μ
  vec4 b;  // x: ℓ0 (light-path length at the eye)
};
layout(std430, binding = 0) readonly buffer In { Input v[]; } inp;
layout(std430, binding = 1) writeonly buffer Out { vec4 v[]; } outp;
layout(push_constant) uniform Push { uint n; } pc;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.n) return;
  float sp = inp.v[i].a.x, st = inp.v[i].a.y, d = inp.v[i].a.z, mu = inp.v[i].a.w, ell0 = inp.v[i].b.x;
  float T = transmittance(st, d);
  outp.v[i] = vec4(inscatter_directional(sp, st, d), inscatter_directional_t(sp, st, d, T),
                   inscatter_directional_extinct(sp, st, d, mu, ell0), exprel_neg(st * d));
}
