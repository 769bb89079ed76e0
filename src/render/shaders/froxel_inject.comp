// SPDX-License-Identifier: Apache-2.0
// Froxel fog, pass 1 of 3: the in-scattering coefficient of each cell (i, j, k), the average of
// the single-scattering integrand (single_scatter.glsl) times the lit test (lit.glsl) over `taps`
// points stratified in depth along the column's centre ray, tap m at slice coordinate
// k + (m + j)/taps (j: the frame's jitter).  With the history on, blended with the previous
// frame's value at the cell centre's reprojected position (trilinear in the previous grid):
// S = mix(S_history, S_new, w).  Out: cells[(k·Y + j)·X + i] = (S, 1).
#version 450
#extension GL_GOOGLE_include_directive : require
#include "media/kernels/prelude.h"
#include "media/kernels/spot_falloff.h"
#include "froxel_structs.h"
layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(std140, set = 0, binding = 0) uniform LightBlock { RenderLight light; };
layout(set = 0, binding = 1) uniform sampler2DArray shadow_faces;
layout(std140, set = 0, binding = 2) uniform MediumBlock { GpuMedium medium; };
layout(std140, set = 0, binding = 3) uniform FrameBlock { FroxelFrame frame; };
layout(std430, set = 0, binding = 4) readonly buffer History { vec4 history[]; };
layout(std430, set = 0, binding = 5) writeonly buffer Cells { vec4 cells[]; };
#include "lit.glsl"
#include "single_scatter.glsl"
#include "froxel_common.glsl"

vec4 history_at(ivec3 c) {
  ivec3 g = frame.grid.xyz;
  c = clamp(c, ivec3(0), g - 1);
  return history[(c.z * g.y + c.y) * g.x + c.x];
}

// The history at world point x (the previous frame's grid), w = 0 where x was outside it.
vec4 reprojected(vec3 x) {
  vec4 clip = frame.prev_view_proj * vec4(x, 1.0);
  if (!(clip.w > 0.0)) return vec4(0.0);
  vec2 ndc = clip.xy / clip.w;
  if (any(greaterThan(abs(ndc), vec2(1.0)))) return vec4(0.0);
  float z = dot(frame.prev_axis.xyz, x - frame.prev_eye.xyz);
  if (z > frame.slices.y) return vec4(0.0);
  vec3 c = vec3((ndc * 0.5 + 0.5) * vec2(frame.grid.xy), froxel_slice(z, frame.slices.x, frame.slices.y)) - 0.5;
  ivec3 c0 = ivec3(floor(c));
  vec3 f = c - vec3(c0);
  vec4 r = vec4(0.0);
  for (int n = 0; n < 8; ++n) {
    ivec3 o = ivec3(n & 1, (n >> 1) & 1, n >> 2);
    vec3 wt = mix(1.0 - f, f, vec3(o));
    r += wt.x * wt.y * wt.z * history_at(c0 + o);
  }
  return vec4(r.rgb, 1.0);
}

void main() {
  ivec3 c = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(c, frame.grid.xyz))) return;
  float cos_axis;
  vec3 v = froxel_ray(c.xy, cos_axis);
  vec3 eye = frame.eye.xyz;
  int taps = frame.grid.w;
  vec3 s = vec3(0.0);
  for (int m = 0; m < taps; ++m) {
    vec3 x = eye + v * (froxel_depth(float(c.z) + (float(m) + frame.slices.w) / float(taps)) / cos_axis);
    if (frame.extent.w == 0 || point_lit(x)) s += light_scatter(x, v);
  }
  s /= float(taps);
  if (frame.extent.z != 0) {
    vec4 h = reprojected(eye + v * (froxel_depth(float(c.z) + 0.5) / cos_axis));
    if (h.w > 0.0) s = mix(h.rgb, s, frame.temporal.x);
  }
  cells[(c.z * frame.grid.y + c.y) * frame.grid.x + c.x] = vec4(s, 1.0);
}
