// SPDX-License-Identifier: Apache-2.0
// The GPU bake of a medium-only table (VolumetricContext::create_medium / update_medium of a
// Medium; medium_bake_pass.h): one invocation per texel (ix, iz) writes every phase term of every
// table layer through kernels::point_tail_texel_r, in MediumLut::pack_rgba's layout — term i of
// table layer l at array layer l·groups + i/4, component i%4 (unused components 0).
#version 450
#extension GL_GOOGLE_include_directive : require
#include "media/kernels/prelude.h"
#include "media/gpu_structs.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(std140, set = 0, binding = 0) uniform Medium { GpuMedium medium; };
// The column map y(x_ix) (MediumLut::y_from_x, in double on the host), nx − 1 values (the last
// column is y = ∞).
layout(std430, set = 0, binding = 1) readonly buffer Columns { float column_y[]; };
layout(set = 0, binding = 2, rgba32f) uniform writeonly image2DArray table;
// shape: nx, nz, table layers (1 or 3), array layers per table layer; mode: x 1 = round to fp16.
layout(push_constant) uniform Push { ivec4 shape; ivec4 mode; } pc;

int g_type = 0;   // the term being baked: its GPU phase encoding
vec4 g_params = vec4(0.0);
float media_point_tail_phase(float mu) {
  return phase_term_evaluate(g_type, g_params.x, g_params.y, g_params.z, g_params.w, mu);
}
#include "media/kernels/point_tail.h"

vec4 stored(vec4 v) {
  if (pc.mode.x == 0) return v;
  return vec4(unpackHalf2x16(packHalf2x16(v.xy)), unpackHalf2x16(packHalf2x16(v.zw)));
}

void main() {
  ivec2 g = ivec2(gl_GlobalInvocationID.xy);
  int nx = pc.shape.x;
  int nz = pc.shape.y;
  if (g.x >= nx || g.y >= nz) return;
  int terms = medium.lut_layout.x;
  float y = g.x + 1 < nx ? column_y[g.x] : 0.0;
  for (int group = 0; group < pc.shape.w; ++group) {
    vec4 r0 = vec4(0.0);
    vec4 r1 = vec4(0.0);
    vec4 r2 = vec4(0.0);
    for (int c = 0; c < 4; ++c) {
      int i = 4 * group + c;
      if (i >= terms) break;
      g_type = int(medium.term_sigma_s[i].a);
      g_params = medium.term_params[i];
      float a = 0.0;
      float b = 0.0;
      float d = 0.0;
      point_tail_texel_r(g.x, g.y, nx, nz, y, medium.lut_shape.x, medium.lut_shape.y, a, b, d);
      r0[c] = a;
      r1[c] = b;
      r2[c] = d;
    }
    imageStore(table, ivec3(g, group), stored(r0));
    if (pc.shape.z == 3) {
      imageStore(table, ivec3(g, pc.shape.w + group), stored(r1));
      imageStore(table, ivec3(g, 2 * pc.shape.w + group), stored(r2));
    }
  }
}
