// SPDX-License-Identifier: Apache-2.0
// Diffuse shading from one light with the shadow-volume lit test (the same definition as the
// light volume: media/kernels/shadow_volume.h), inverse-square + spot falloff + light-path
// extinction for spot/omni, plus a small ambient term so shadowed surfaces read.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "media/kernels/prelude.h"
#include "media/kernels/spot_falloff.h"
#include "render_structs.h"
layout(std140, set = 0, binding = 0) uniform LightBlock { RenderLight light; };
layout(set = 0, binding = 1) uniform sampler2DArray shadow_faces;
#include "lit.glsl"
layout(push_constant) uniform Push { mat4 view_proj; vec4 eye; } push;
layout(location = 0) in vec3 world_position;
layout(location = 1) in vec3 world_normal;
layout(location = 2) in vec3 surface_albedo;
layout(location = 0) out vec4 color;
void main() {
  vec3 n = normalize(world_normal);
  if (dot(n, push.eye.xyz - world_position) < 0.0) n = -n;  // thin geometry: shade the side seen
  vec3 to_light;
  vec3 e = light_irradiance(world_position, to_light);
  float cos_theta = dot(n, to_light);
  vec3 direct = vec3(0.0);
  if (cos_theta > 0.0 && point_lit(world_position + light.info.x * n)) direct = e * cos_theta;
  color = vec4(surface_albedo * (direct * MEDIA_INV_PI + light.ambient.rgb), 1.0);
}
