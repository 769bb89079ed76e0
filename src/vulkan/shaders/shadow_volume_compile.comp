// SPDX-License-Identifier: Apache-2.0
// Compile test: kernels/shadow_volume.h is valid GLSL (built by src/vulkan/renderer.cmake).
#version 450
#extension GL_GOOGLE_include_directive : require
#include "media/kernels/shadow_volume.h"
layout(local_size_x = 1) in;
layout(std430, binding = 0) buffer Out { float v[]; } o;
void main() {
  int i0, j0, di, dj;
  float a, b, w0, w1, w2;
  shadow_volume_cell(0.37, 17.0, i0, a);
  shadow_volume_cell(0.61, 9.0, j0, b);
  shadow_volume_triangle(a, b, di, dj, w0, w1, w2);
  float z = shadow_volume_depth(shadow_volume_texel_depth(0.3, 1e-3, false), 0.4, 0.5, w0, w1, w2);
  bool lit = shadow_volume_in_square(0.1, 0.2, 1.0) &&
             shadow_volume_below(shadow_volume_forward_depth(0.2, true), z);
  o.v[0] = lit ? shadow_volume_vertex_ndc(3.0, 17.0) : float(shadow_volume_vertex_texel(18, 17) + i0 + di + dj);
}
