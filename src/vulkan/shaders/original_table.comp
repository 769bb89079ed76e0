// SPDX-License-Identifier: Apache-2.0
// Builds the original library's per-light in-scatter table (InscatterTable::original_per_light,
// media/vulkan/volumetric.h) for this frame's eye: one workgroup per angle row, one invocation per
// sample t_j = t_a + j Δ/(N − 1) of the row's span in the range sphere; each evaluates the
// single-scattering integrand f(t_j) Δ/N (the medium's phase sum and transmittances, the kernels
// the medium path uses), an inclusive scan in shared memory sums them, and column k stores the
// LEFT sum Σ_{j<k} (column 0 = 0: L_s(eye → t_a) = 0).  Layers: 0 f, 1 f δ/r, 2 f h/r (the fixed
// spot falloff's cos φ terms, δ = t − t0).  The row's ray lies in any plane through the eye–light
// axis: only D = |P|, θ_y enter (t0 = D cos θ_y, h = D sin θ_y).
#version 450
#extension GL_GOOGLE_include_directive : require
#include "volume_common.glsl"
#include "volume_light.glsl"
#include "original_table_common.glsl"
layout(local_size_x = ORIGINAL_TABLE_SAMPLES) in;
layout(set = 2, binding = 0, rgba16f) uniform writeonly image2DArray original_out;
shared vec3 scan_sum[3][ORIGINAL_TABLE_SAMPLES];

void main() {
  const int n = ORIGINAL_TABLE_SAMPLES;
  int j = int(gl_LocalInvocationID.x), row = int(gl_WorkGroupID.y);
  int layers = int(original_block.sphere.y);
  float theta = MEDIA_PI * (float(row) + 0.5) / float(ORIGINAL_TABLE_ROWS);
  vec3 P = light.core.position.xyz;
  float D = media_length(P);
  float t0 = D * cos(theta);
  float h = light_distance_clamp(D * sin(theta), D, light.core.position.w);
  float ta, delta;
  original_span(t0, h, original_block.sphere.x, ta, delta);
  float t = ta + float(j) * delta / float(n - 1);
  float dl = t - t0;
  float r = sqrt(h * h + dl * dl);
  float mu = -dl / r;
  vec3 f;
  for (int c = 0; c < 3; ++c) {
    float st = medium.sigma_t[c];
    f[c] = media_point_sigma_s_phase(c, mu) * transmittance(st, t + r) * light.core.intensity[c] / (r * r);
  }
  f *= delta / float(n);
  // Only the layers stored are scanned (`layers` is uniform: the barriers stay in uniform flow).
  scan_sum[0][j] = f;
  if (layers > 1) {
    scan_sum[1][j] = f * (dl / r);
    scan_sum[2][j] = f * (h / r);
  }
  for (int off = 1; off < n; off *= 2) {  // Hillis–Steele inclusive scan
    barrier();
    vec3 a[3];
    for (int l = 0; l < layers; ++l) a[l] = j >= off ? scan_sum[l][j - off] : vec3(0.0);
    barrier();
    for (int l = 0; l < layers; ++l) scan_sum[l][j] += a[l];
  }
  barrier();
  for (int l = 0; l < layers; ++l) {
    // fp16's range: a sum beyond ±65504 saturates instead of becoming ±Inf.
    vec3 left = clamp(j > 0 ? scan_sum[l][j - 1] : vec3(0.0), vec3(-65504.0), vec3(65504.0));
    imageStore(original_out, ivec3(j, row, l), vec4(left, 0.0));
  }
}
