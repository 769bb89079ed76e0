// SPDX-License-Identifier: Apache-2.0
#version 450
// GPU side of tests/gpu_point_test.cpp (and the point-LUT benchmark): the point-light in-scatter
// through the medium-only table as a sampler2DArray.
#extension GL_GOOGLE_include_directive : require
#include "media/kernels/all.h"
#include "media/gpu_structs.h"

layout(local_size_x = 64) in;
struct Ray {
  vec4 origin;  // xyz, w: t_a
  vec4 dir;     // xyz (unit), w: t_b (< 0: ∞)
};
layout(std430, binding = 0) readonly buffer In { Ray v[]; } inp;
layout(std430, binding = 1) writeonly buffer Out { vec4 v[]; } outp;
layout(std140, binding = 2) uniform MediumBlock { GpuMedium medium; GpuLight light; };
layout(binding = 3) uniform sampler2DArray medium_lut;
layout(push_constant) uniform Push { uint n; } pc;

#include "medium_lut.glsl"

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.n) return;
  Ray r = inp.v[i];
  bool b_inf = r.dir.w < 0.0;
  outp.v[i] = vec4(medium_inscatter_point(light, r.origin.xyz, r.dir.xyz, r.origin.w, b_inf ? 0.0 : r.dir.w, b_inf), 0.0);
}
