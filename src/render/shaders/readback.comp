// SPDX-License-Identifier: Apache-2.0
// Copies a sampled RGBA image (texelFetch, level 0) into a storage buffer of vec4, row-major.
#version 450
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D src;
layout(std430, set = 0, binding = 1) writeonly buffer Dst { vec4 texels[]; };
layout(push_constant) uniform Push { ivec4 extent; } push;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x >= push.extent.x || p.y >= push.extent.y) return;
  texels[p.y * push.extent.x + p.x] = texelFetch(src, p, 0);
}
