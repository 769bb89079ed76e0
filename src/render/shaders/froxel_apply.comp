// SPDX-License-Identifier: Apache-2.0
// Froxel fog, pass 3 of 3: per pixel, the integrated in-scatter and transmittance
// (froxel_integrate.comp) at the scene depth — bilinear across the cell columns (centres at
// cell + ½; linear extrapolation in the border's half cells), linear in the slice coordinate s(z) of the pixel's view depth z between the stored
// boundaries (z past `far` reads the far boundary: no fog beyond the grid).
// Out: result[2p] = (L_in, 1), result[2p + 1] = (T, 1); the composite is L_in + C_scene · T.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "media/kernels/prelude.h"
#include "froxel_structs.h"
layout(local_size_x = 8, local_size_y = 8) in;
layout(std140, set = 0, binding = 0) uniform FrameBlock { FroxelFrame frame; };
layout(set = 0, binding = 1) uniform sampler2D scene_depth;
layout(std430, set = 0, binding = 2) readonly buffer Sums { vec4 sums[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Out { vec4 result[]; };
#include "froxel_common.glsl"

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x >= frame.extent.x || p.y >= frame.extent.y) return;
  float d = texelFetch(scene_depth, p, 0).r;
  vec2 uv = (vec2(p) + 0.5) / vec2(frame.extent.xy);
  vec4 h = frame.inv_view_proj * vec4(uv * 2.0 - 1.0, d, 1.0);
  float z = dot(frame.axis.xyz, h.xyz / h.w - frame.eye.xyz);
  float s = froxel_slice(z, frame.slices.x, frame.slices.y);
  int n = frame.grid.z;
  int k0 = min(int(floor(s)), n - 1);
  float fs = s - float(k0);
  // The pixels within half a cell of the border extrapolate linearly from the last two columns
  // (clamping there would be constant extrapolation: a first-order error band).
  vec2 c = uv * vec2(frame.grid.xy) - 0.5;
  ivec2 c0 = max(min(ivec2(floor(c)), frame.grid.xy - 2), ivec2(0));
  vec2 f = mix(vec2(0.0), c - vec2(c0), greaterThan(frame.grid.xy, ivec2(1)));
  vec3 l_in = vec3(0.0), tr = vec3(0.0);
  for (int q = 0; q < 4; ++q) {
    ivec2 o = ivec2(q & 1, q >> 1);
    ivec2 cc = min(c0 + o, frame.grid.xy - 1);
    vec2 wt = mix(1.0 - f, f, vec2(o));
    int base = 2 * (cc.y * frame.grid.x + cc.x) * (n + 1) + 2 * k0;
    l_in += wt.x * wt.y * mix(sums[base].rgb, sums[base + 2].rgb, fs);
    tr += wt.x * wt.y * mix(sums[base + 1].rgb, sums[base + 3].rgb, fs);
  }
  int o = 2 * (p.y * frame.extent.x + p.x);
  // Extrapolation can overshoot: keep L_in ≥ 0 and T ∈ [0, 1].
  result[o] = vec4(max(l_in, vec3(0.0)), 1.0);
  result[o + 1] = vec4(clamp(tr, vec3(0.0), vec3(1.0)), 1.0);
}
