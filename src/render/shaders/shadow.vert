// SPDX-License-Identifier: Apache-2.0
// Depth-only shadow pass: one face (push constant: world → light clip).
#version 450
layout(location = 0) in vec3 position;
layout(push_constant) uniform Push { mat4 view_proj; } push;
void main() { gl_Position = push.view_proj * vec4(position, 1.0); }
