// SPDX-License-Identifier: Apache-2.0
// begin_accumulation at an internal scale s > 1 (media/vulkan/volumetric.h, "Depth
// downsampling"): the scene depth a low-res pixel is tested against, always one of the real
// depths of its s × s block (never an average).  Non-finite depths propagate (the temporal
// filter rejects what they produce).
#version 450
#extension GL_GOOGLE_include_directive : require
#include "volume_common.glsl"
layout(location = 0) out vec4 out_depth;
void main() {
  int s = int(frame.internal.x);
  ivec2 P = ivec2(gl_FragCoord.xy);
  ivec2 last = frame.cell.zw - 1;
  ivec2 base = P * s;
  int mode = frame.knobs.x;
  bool rev = frame.viewport.z != 0.0;
  if (mode == MEDIA_VOLUME_DOWNSAMPLE_NEAREST) {
    out_depth = vec4(texelFetch(scene_depth_full, min(base + frame.cell.xy, last), 0).r, 0.0, 0.0, 0.0);
    return;
  }
  bool far = mode == MEDIA_VOLUME_DOWNSAMPLE_FARTHEST ||
             (mode == MEDIA_VOLUME_DOWNSAMPLE_CHECKERBOARD && ((P.x + P.y) & 1) == 1);
  float best = 0.0, best_fwd = far ? -1.0 : 2.0;
  for (int j = 0; j < s; ++j)
    for (int i = 0; i < s; ++i) {
      float d = texelFetch(scene_depth_full, min(base + ivec2(i, j), last), 0).r;
      if (isnan(d) || isinf(d)) {
        out_depth = vec4(d, 0.0, 0.0, 0.0);
        return;
      }
      float fwd = rev ? 1.0 - d : d;  // forward depth: larger is farther
      if (far ? fwd > best_fwd : fwd < best_fwd) {
        best_fwd = fwd;
        best = d;
      }
    }
  out_depth = vec4(best, 0.0, 0.0, 0.0);
}
