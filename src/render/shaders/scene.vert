// SPDX-License-Identifier: Apache-2.0
// The lit scene from the camera: world position, normal and albedo to the fragment shader.
#version 450
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 albedo;
layout(push_constant) uniform Push { mat4 view_proj; vec4 eye; } push;
layout(location = 0) out vec3 world_position;
layout(location = 1) out vec3 world_normal;
layout(location = 2) out vec3 surface_albedo;
void main() {
  world_position = position;
  world_normal = normal;
  surface_albedo = albedo;
  gl_Position = push.view_proj * vec4(position, 1.0);
}
