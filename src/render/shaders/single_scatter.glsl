// SPDX-License-Identifier: Apache-2.0
// The single-scattering integrand of one light at a medium point, shared by the ray-marching
// baseline (raymarch.comp) and the froxel in-scatter (froxel_inject.comp); a RenderLight block
// named `light` and a GpuMedium block named `medium` must be declared, and lit.glsl included,
// before including this.
//   directional  E Σ_i σ_s,i p_i(μ),                         μ = −v·l;
//   spot / omni  I Σ_i σ_s,i p_i(μ) f(φ) A(r) e^{−σ_t r},    μ = −v·ω, ω = (x − P)/r,
// with r clamped to ≥ min_distance, f the spot falloff (1 for omni; the smooth one too) and A the
// light's attenuation (1/r², or its model and range: lit.glsl); before the view path's e^{−σ_t t}
// and without the lit test.
#include "media/kernels/spot_falloff.h"

vec3 sigma_s_phase(float mu) {
  vec3 s = vec3(0.0);
  for (int i = 0; i < medium.lut_layout.x; ++i) {
    vec4 sp = medium.term_sigma_s[i], pr = medium.term_params[i];
    s += sp.rgb * phase_term_evaluate(int(sp.w), pr.x, pr.y, pr.z, pr.w, mu);
  }
  return s;
}

vec3 light_scatter(vec3 x, vec3 v) {
  int kind = light.core.params.x;
  if (kind == MEDIA_GPU_LIGHT_DIRECTIONAL) return sigma_s_phase(-dot(v, light.core.axis.xyz)) * light.core.intensity.rgb;
  vec3 dl = x - light.core.position.xyz;
  float r2 = max(dot(dl, dl), light.core.position.w * light.core.position.w);
  float r = sqrt(r2);
  vec3 w = dl / r;
  float f = kind == MEDIA_GPU_LIGHT_SPOT ? light_spot_falloff(dot(w, light.core.axis.xyz)) : 1.0;
  float a = light_plain_attenuation() ? f / r2 : f * light_attenuation(r, r2);
  return sigma_s_phase(-dot(v, w)) * a * exp(-medium.sigma_t.rgb * r) * light.core.intensity.rgb;
}
