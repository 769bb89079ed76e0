// SPDX-License-Identifier: Apache-2.0
// The single-scattering integrand of one light at a medium point, shared by the ray-marching
// baseline (raymarch.comp) and the froxel in-scatter (froxel_inject.comp); a RenderLight block
// named `light` and a GpuMedium block named `medium` must be declared before including this.
//   directional  Σ_i σ_s,i p_i(μ),                       μ = −v·l;
//   spot / omni  Σ_i σ_s,i p_i(μ) f(φ) e^{−σ_t r} / r²,   μ = −v·ω, ω = (x − P)/r,
// with r clamped to ≥ min_distance and f the spot falloff (1 for omni); times the light's I or E
// (light.intensity), before the view path's e^{−σ_t t} and without the lit test.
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
  int kind = int(light.position.w);
  if (kind == RENDER_LIGHT_DIRECTIONAL) return sigma_s_phase(-dot(v, light.direction.xyz)) * light.intensity.rgb;
  vec3 dl = x - light.position.xyz;
  float r2 = max(dot(dl, dl), light.info.y * light.info.y);
  float r = sqrt(r2);
  vec3 w = dl / r;
  float f = kind == RENDER_LIGHT_SPOT ? spot_falloff(dot(w, light.direction.xyz), light.direction.w, light.intensity.w) : 1.0;
  return sigma_s_phase(-dot(v, w)) * (f / r2) * exp(-medium.sigma_t.rgb * r) * light.intensity.rgb;
}
