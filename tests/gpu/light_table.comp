// SPDX-License-Identifier: Apache-2.0
#version 450
// GPU side of tests/gpu_light_table_test.cpp: the point-light table lookup of any attenuation
// model (kernels/light_table_lookup.h, fp32) over segments (h, t0, t_begin, t_end).
#extension GL_GOOGLE_include_directive : require
#include "media/kernels/prelude.h"
#include "media/gpu_structs.h"
#include "media/kernels/light_table_lookup.h"

layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer In { vec4 v[]; } inp;    // h, t0, t_begin, t_end
layout(std430, binding = 1) writeonly buffer Out { vec4 v[]; } outp; // per segment: L, E(x_a), E(x_b)
layout(std430, binding = 2) readonly buffer Table { GpuLightTable header; float data[]; } table;
layout(push_constant) uniform Push { uint n; } pc;

float media_light_table_data(int index) { return table.data[index]; }

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.n) return;
  vec4 s = inp.v[i];
  GpuLightTable g = table.header;
  LightTableShape shape = light_table_shape_unpack(g.radii, g.att, g.att_radii, g.columns, g.kink_w, g.sigma_t,
                                                   g.blocks, g.config, g.rows, g.offsets, g.alive, g.same);
  vec3 l = light_table_segment(shape, s.x, s.y, s.z, s.w, true);
  // The two endpoint terms as the segment saw them (diagnostics).
  vec3 ea = vec3(0.0), eb = vec3(0.0);
  if (s.w > s.z && s.x < shape.range_user && s.x >= 0.0) {
    LightTableRow row = light_table_row(shape, max(s.x, shape.h_min), true);
    float xa = clamp(s.z - s.y, -row.x_user, row.x_user), xb = clamp(s.w - s.y, -row.x_user, row.x_user);
    if (xb > xa) {
      ea = light_table_endpoint(shape, row, xa, s.y, true);
      eb = light_table_endpoint(shape, row, xb, s.y, true);
    }
  }
  outp.v[3 * i] = vec4(l, 0.0);
  outp.v[3 * i + 1] = vec4(ea, 0.0);
  outp.v[3 * i + 2] = vec4(eb, 0.0);
}
