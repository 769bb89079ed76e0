// SPDX-License-Identifier: Apache-2.0
// begin_accumulation: the caller's scene depth into the context's depth-stencil attachment.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "volume_common.glsl"
void main() { gl_FragDepth = texelFetch(scene_depth, ivec2(gl_FragCoord.xy), 0).r; }
