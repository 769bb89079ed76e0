// SPDX-License-Identifier: Apache-2.0
// Compositing with dual-source blending: C = src0·1 + C_dst·src1, src0 = exposure·L_in,
// src1 = T = e^{−σ_t s} per channel, s the eye–scene distance.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "volume_common.glsl"
layout(set = 1, binding = 0) uniform sampler2D accumulation;
layout(location = 0, index = 0) out vec4 out_inscatter;
layout(location = 0, index = 1) out vec4 out_transmittance;
void main() {
  vec2 p = gl_FragCoord.xy;
  float s = pixel_scene_distance(p);
  vec3 l = texelFetch(accumulation, ivec2(p), 0).rgb * frame.post.x;
  out_inscatter = vec4(l, 0.0);
  out_transmittance = vec4(exp(-medium.sigma_t.rgb * s), 1.0);
}
