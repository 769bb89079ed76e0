// SPDX-License-Identifier: Apache-2.0
// Froxel fog, pass 2 of 3: front-to-back integration along each cell column (i, j) of the
// scattering S_k (froxel_inject.comp) with the medium's σ_t, over the slice's length along the
// column's centre ray, L_k = (b_{k+1} − b_k)/cos θ, S taken constant within the slice and the
// extinction integrated exactly (the energy-conserving form of Hillaire, Frostbite 2015):
//   L_in(b_{k+1}) = L_in(b_k) + T(b_k) · S_k (1 − e^{−σ_t L_k})/σ_t,   T(b_{k+1}) = T(b_k) e^{−σ_t L_k}.
// Out, per column and boundary k = 0 … N: sums[2((j·X + i)(N + 1) + k)] = (L_in, 1), [… + 1] = (T, 1).
#version 450
#extension GL_GOOGLE_include_directive : require
#include "media/kernels/prelude.h"
#include "froxel_structs.h"
layout(local_size_x = 8, local_size_y = 8) in;
layout(std140, set = 0, binding = 0) uniform MediumBlock { GpuMedium medium; };
layout(std140, set = 0, binding = 1) uniform FrameBlock { FroxelFrame frame; };
layout(std430, set = 0, binding = 2) readonly buffer Cells { vec4 cells[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Sums { vec4 sums[]; };
#include "froxel_common.glsl"

void main() {
  ivec2 c = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(c, frame.grid.xy))) return;
  float cos_axis;
  froxel_ray(c, cos_axis);
  int n = frame.grid.z;
  int base = 2 * (c.y * frame.grid.x + c.x) * (n + 1);
  vec3 st = medium.sigma_t.rgb;
  vec3 l_in = vec3(0.0), tr = vec3(1.0);
  sums[base] = vec4(l_in, 1.0);
  sums[base + 1] = vec4(tr, 1.0);
  for (int k = 0; k < n; ++k) {
    float len = (froxel_depth(float(k + 1)) - froxel_depth(float(k))) / cos_axis;
    vec3 x = st * len;
    vec3 ext = exp(-x);
    // (1 − e^{−x})/x, by its series below 1e-3 (relative error < x²/24 there, cancellation-free).
    vec3 frac = mix((1.0 - ext) / max(x, vec3(1e-30)), 1.0 - 0.5 * x, lessThan(x, vec3(1e-3)));
    l_in += tr * cells[(k * frame.grid.y + c.y) * frame.grid.x + c.x].rgb * len * frac;
    tr *= ext;
    sums[base + 2 * (k + 1)] = vec4(l_in, 1.0);
    sums[base + 2 * (k + 1) + 1] = vec4(tr, 1.0);
  }
}
