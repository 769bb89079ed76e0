// SPDX-License-Identifier: Apache-2.0
// Ray-marching baseline: N shadow-tested samples per pixel along the view ray to the
// scene depth, midpoint rule t_k = (k + ½) Δt, Δt = t_scene/N.  Each sample's weight is the
// single-scattering integrand of the same kernels the volume uses:
//   directional  E Σ_i σ_s,i p_i(μ) e^{−σ_t t},                      μ = −v·l;
//   spot / omni  I Σ_i σ_s,i p_i(μ) f(φ) e^{−σ_t (t + r)} / r²,      μ = −v·ω, ω = (x − P)/r,
// with r clamped to ≥ min_distance, f the spot falloff (1 for omni; the smooth one too), 1/r² the
// light's A(r) where it has another attenuation or a range (lit.glsl), and the lit test of
// media/kernels/shadow_volume.h.  Error: O(Δt) at every lit/unlit transition (the integrand
// jumps), O(Δt²) elsewhere.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "media/kernels/prelude.h"
#include "media/kernels/spot_falloff.h"
#include "render_structs.h"
layout(local_size_x = 8, local_size_y = 8) in;
layout(std140, set = 0, binding = 0) uniform LightBlock { RenderLight light; };
layout(set = 0, binding = 1) uniform sampler2DArray shadow_faces;
layout(std140, set = 0, binding = 2) uniform MediumBlock { GpuMedium medium; };
layout(std140, set = 0, binding = 3) uniform FrameBlock { RaymarchFrame frame; };
layout(set = 0, binding = 4) uniform sampler2D scene_depth;
layout(std430, set = 0, binding = 5) writeonly buffer Out { vec4 result[]; };
#include "lit.glsl"

vec3 sigma_s_phase(float mu) {
  vec3 s = vec3(0.0);
  for (int i = 0; i < medium.lut_layout.x; ++i) {
    vec4 sp = medium.term_sigma_s[i], pr = medium.term_params[i];
    s += sp.rgb * phase_term_evaluate(int(sp.w), pr.x, pr.y, pr.z, pr.w, mu);
  }
  return s;
}

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x >= frame.extent.x || p.y >= frame.extent.y) return;
  float d = texelFetch(scene_depth, p, 0).r;
  vec2 ndc = (vec2(p) + 0.5) / vec2(frame.extent.xy) * 2.0 - 1.0;
  vec4 h = frame.inv_view_proj * vec4(ndc, d, 1.0);
  vec3 x_end = h.xyz / h.w;
  vec3 eye = frame.eye.xyz;
  float t_end = length(x_end - eye);
  vec3 v = (x_end - eye) / max(t_end, 1e-30);
  int n = frame.extent.z;
  float dt = t_end / float(n);
  int kind = light.core.params.x;
  vec3 st = medium.sigma_t.rgb;
  vec3 sum = vec3(0.0);
  for (int k = 0; k < n; ++k) {
    float t = (float(k) + 0.5) * dt;
    vec3 x = eye + t * v;
    if (!point_lit(x)) continue;
    if (kind == MEDIA_GPU_LIGHT_DIRECTIONAL) {
      sum += sigma_s_phase(-dot(v, light.core.axis.xyz)) * exp(-st * t);
    } else {
      vec3 dl = x - light.core.position.xyz;
      float r2 = max(dot(dl, dl), light.core.position.w * light.core.position.w);
      float r = sqrt(r2);
      vec3 w = dl / r;
      float f = kind == MEDIA_GPU_LIGHT_SPOT ? light_spot_falloff(dot(w, light.core.axis.xyz)) : 1.0;
      sum += sigma_s_phase(-dot(v, w)) * (light_plain_attenuation() ? f / r2 : f * light_attenuation(r, r2)) * exp(-st * (t + r));
    }
  }
  result[p.y * frame.extent.x + p.x] = vec4(sum * light.core.intensity.rgb * dt, 1.0);
}
