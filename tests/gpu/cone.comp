// SPDX-License-Identifier: Apache-2.0
#version 450
// GPU side of tests/gpu_cone_test.cpp: kernels/cone.h clip_segment_to_cone(_cs) in fp32.
#extension GL_GOOGLE_include_directive : require
#include "media/kernels/all.h"

layout(local_size_x = 64) in;
struct Input {
  vec4 origin;  // xyz, w: t_min
  vec4 dir;     // xyz, w: t_max
  vec4 apex;    // xyz, w: cos θ
  vec4 axis;    // xyz, w: sin θ
};
layout(std430, binding = 0) readonly buffer In { Input v[]; } inp;
layout(std430, binding = 1) writeonly buffer Out { vec4 v[]; } outp;
layout(push_constant) uniform Push { uint n; } pc;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.n) return;
  Input r = inp.v[i];
  float t0, t1, c0, c1;
  bool ok = clip_segment_to_cone_cs(r.origin.xyz, r.dir.xyz, r.origin.w, r.dir.w, r.apex.xyz, r.axis.xyz, r.apex.w,
                                    r.axis.w, t0, t1);
  bool okc = clip_segment_to_cone(r.origin.xyz, r.dir.xyz, r.origin.w, r.dir.w, r.apex.xyz, r.axis.xyz, r.apex.w,
                                  c0, c1);
  outp.v[2 * i] = vec4(ok ? 1.0 : 0.0, t0, t1, 0.0);
  outp.v[2 * i + 1] = vec4(okc ? 1.0 : 0.0, c0, c1, 0.0);
}
