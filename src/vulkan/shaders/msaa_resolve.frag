// SPDX-License-Identifier: Apache-2.0
// end_accumulation with internal MSAA: the average of the accumulation's samples.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "volume_common.glsl"
layout(set = 1, binding = 3) uniform sampler2DMS accum_ms;
layout(location = 0) out vec4 out_color;
void main() {
  vec4 sum = vec4(0.0);
  int n = frame.knobs.z;
  for (int k = 0; k < n; ++k) sum += texelFetch(accum_ms, ivec2(gl_FragCoord.xy), k);
  out_color = vec4(sum.rgb / float(n), 0.0);
}
