// SPDX-License-Identifier: Apache-2.0
// begin_accumulation with internal MSAA: drawn once per sample k (the pipeline's static sample
// mask 1 << k, push constant x = k); sample k takes the caller's full-res depth under its
// position (standard 4× locations; 1× = the pixel centre) in the jittered low-res raster.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "volume_common.glsl"
layout(push_constant) uniform Push { ivec4 face; } push;
const vec2 kPos4[4] = vec2[4](vec2(0.375, 0.125), vec2(0.875, 0.375), vec2(0.125, 0.625), vec2(0.625, 0.875));
void main() {
  vec2 sp = floor(gl_FragCoord.xy) + (frame.knobs.z == 4 ? kPos4[push.face.x & 3] : vec2(0.5));
  vec2 full = (sp + frame.internal.zw) * frame.internal.x;
  ivec2 t = clamp(ivec2(floor(full)), ivec2(0), frame.cell.zw - 1);
  gl_FragDepth = texelFetch(scene_depth_full, t, 0).r;
}
