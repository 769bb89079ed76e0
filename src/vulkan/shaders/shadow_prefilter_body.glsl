// SPDX-License-Identifier: Apache-2.0
// One 1D pass of the shadow-map pre-filter (kernels/shadow_prefilter.h): texel (x, y) of layer z
// takes the order statistic of the window [i − r, i + r] (clamped) along one axis of the source;
// render_volume runs it along x (caller's map → temporary) and then along y (temporary → the
// filtered map its vertices pass samples).  Values are the source's stored depths, unchanged.
// PREFILTER_SRC_2D: the source is a 2D view (a simple map); otherwise a 2D-array view.
#include "media/kernels/prelude.h"
#include "media/kernels/shadow_prefilter.h"
layout(local_size_x = 8, local_size_y = 8) in;
#ifdef PREFILTER_SRC_2D
layout(set = 0, binding = 0) uniform sampler2D src;
#else
layout(set = 0, binding = 0) uniform sampler2DArray src;
#endif
layout(set = 0, binding = 1, r32f) uniform writeonly image2DArray dst;
// size: width, height, layers, radius r; mode: x axis (0 along x, 1 along y), y keeps_larger.
layout(push_constant) uniform Push { ivec4 size; ivec4 mode; } pc;

float fetch(ivec2 p, int layer) {
#ifdef PREFILTER_SRC_2D
  return texelFetch(src, p, 0).r;
#else
  return texelFetch(src, ivec3(p, layer), 0).r;
#endif
}

void main() {
  ivec3 g = ivec3(gl_GlobalInvocationID);
  if (g.x >= pc.size.x || g.y >= pc.size.y || g.z >= pc.size.z) return;
  bool along_x = pc.mode.x == 0;
  bool larger = pc.mode.y != 0;
  int lo, hi;
  shadow_prefilter_window(along_x ? g.x : g.y, pc.size.w, along_x ? pc.size.x : pc.size.y, lo, hi);
  ivec2 step = along_x ? ivec2(1, 0) : ivec2(0, 1);
  ivec2 base = along_x ? ivec2(0, g.y) : ivec2(g.x, 0);
  float acc = fetch(base + lo * step, g.z);
  for (int k = lo + 1; k <= hi; ++k) acc = shadow_prefilter_select(acc, fetch(base + k * step, g.z), larger);
  imageStore(dst, g, vec4(acc, 0.0, 0.0, 0.0));
}
