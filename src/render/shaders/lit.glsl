// SPDX-License-Identifier: Apache-2.0
// The lit test of media/kernels/shadow_volume.h over the faces of `light` (a RenderLight block
// named `light` and a sampler2DArray `shadow_faces` must be declared before including this).
#include "media/kernels/shadow_volume.h"
#include "media/kernels/attenuation.h"
#include "media/kernels/spot_falloff.h"

bool face_lit(int f, vec3 x) {
  vec4 c = light.face_view_proj[f] * vec4(x, 1.0);
  if (!shadow_volume_in_square(c.x, c.y, c.w)) return false;
  bool reversed = light.shadow.w != 0.0;
  float nx = light.shadow.x, ny = light.shadow.y;
  float zeta = shadow_volume_forward_depth(c.z / c.w, reversed);
  float s = shadow_volume_uv_from_ndc(c.x / c.w), t = shadow_volume_uv_from_ndc(c.y / c.w);
  int i0, j0, di, dj;
  float a, b, w0, w1, w2;
  shadow_volume_cell(s, nx, i0, a);
  shadow_volume_cell(t, ny, j0, b);
  shadow_volume_triangle(a, b, di, dj, w0, w1, w2);
  float bias = light.shadow.z;
  float d0 = shadow_volume_texel_depth(texelFetch(shadow_faces, ivec3(i0, j0, f), 0).r, bias, reversed);
  float d1 = shadow_volume_texel_depth(texelFetch(shadow_faces, ivec3(i0 + di, j0 + dj, f), 0).r, bias, reversed);
  float d2 = shadow_volume_texel_depth(texelFetch(shadow_faces, ivec3(i0 + 1, j0 + 1, f), 0).r, bias, reversed);
  return shadow_volume_below(zeta, shadow_volume_depth(d0, d1, d2, w0, w1, w2));
}

bool point_lit(vec3 x) {
  int n = light.core.params.z;
  if (light.info.y > 0.0) {  // cascaded: the cascade of x's view-depth slice decides
    float d = dot(light.cascade_axis.xyz, x) + light.cascade_axis.w;
    for (int f = 0; f < n; ++f) {
      if (d >= light.cascade_splits[f / 4][f % 4] && d < light.cascade_splits[(f + 1) / 4][(f + 1) % 4]) return face_lit(f, x);
    }
    return false;
  }
  for (int f = 0; f < n; ++f) {
    if (face_lit(f, x)) return true;
  }
  return false;
}

// The spot falloff exponent of the surface light and the ray march: 0 (a hard cone) without
// falloff, else N (1 for fixed).
float light_falloff_exponent() {
  return light.core.params.y == MEDIA_GPU_FALLOFF_NONE ? 0.0 : light.core.spot.x;
}

// The spot falloff at cos φ (the volume's: kernels/spot_falloff.h), 0 outside the cone.
float light_spot_falloff(float cos_phi) {
  if (light.core.params.y == MEDIA_GPU_FALLOFF_SMOOTH) {
    return spot_falloff_smooth(cos_phi, light.core.axis.w, light.core.spot.z);
  }
  return spot_falloff(cos_phi, light.core.axis.w, light_falloff_exponent());
}

// Plain inverse square without a range: the surface light divides by r² itself (bit for bit as
// before the attenuation models), else light_attenuation.
bool light_plain_attenuation() {
  return int(light.info.z) == MEDIA_ATTENUATION_INVERSE_SQUARE && light.info.w == 0.0;
}

// A(r) of a spot/omni light at r (clamped, > 0), 0 beyond its lit radius: the attenuation
// kernel of the volume's table (kernels/attenuation.h); plain inverse square as 1/r² of the
// squared distance itself (r2, what the scene shaders have always divided by).
float light_attenuation(float r, float r2) {
  int kind = int(light.info.z);
  if (light.info.w > 0.0 && r > light.info.w) return 0.0;
  if (kind == MEDIA_ATTENUATION_INVERSE_SQUARE) return 1.0 / r2;
  vec4 a = light.attenuation;
  return attenuation(kind, r, a.x, a.y, a.z, a.w);
}

// The light's irradiance direction and value at x (no shadow): `to_light` unit, returns E·(A(r)
// falloff etc.) per channel, before the cosine.
vec3 light_irradiance(vec3 x, out vec3 to_light) {
  int kind = light.core.params.x;
  if (kind == MEDIA_GPU_LIGHT_DIRECTIONAL) {
    to_light = -light.core.axis.xyz;
    return light.core.intensity.rgb;
  }
  vec3 d = light.core.position.xyz - x;
  float r2 = max(dot(d, d), light.core.position.w * light.core.position.w);
  float r = sqrt(r2);
  to_light = d / r;
  vec3 e = light_plain_attenuation()
               ? light.core.intensity.rgb / r2 * exp(-light.sigma_t.rgb * r)
               : light.core.intensity.rgb * light_attenuation(r, r2) * exp(-light.sigma_t.rgb * r);
  if (kind == MEDIA_GPU_LIGHT_SPOT) e *= light_spot_falloff(dot(-to_light, light.core.axis.xyz));
  return e;
}
