// SPDX-License-Identifier: Apache-2.0
#version 450
// Kernels timed by bench/gpu_kernels_bench.cpp: one evaluation per invocation.
#extension GL_GOOGLE_include_directive : require
#include "media/kernels/all.h"

layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer In { vec4 v[]; } inp;  // μ, g, σ_t, d
layout(std430, binding = 1) writeonly buffer Out { float v[]; } outp;
layout(push_constant) uniform Push { uint n; uint mode; } pc;  // mode 0: HG, 1: directional

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.n) return;
  vec4 a = inp.v[i];
  outp.v[i] = pc.mode == 0u ? phase_hg(a.x, a.y) : inscatter_directional(0.013 * phase_hg(a.x, a.y), a.z, a.w);
}
