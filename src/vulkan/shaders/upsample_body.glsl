// SPDX-License-Identifier: Apache-2.0
// end_accumulation at an internal scale (media/vulkan/volumetric.h, RenderSettings): the
// low-res (resolved) accumulation → the full-res accumulation image, by point, bilinear or
// bilateral upsampling; with TEMPORAL also the full-res history (reprojected, neighbourhood-
// clipped, depth-rejected, NaN-safe) fed by this frame's jittered samples.  Full-res frame block.
//
// Low-res sample P was rendered on the ray of full-res position c_P = s·P + k + 0.5 (k the
// frame's sub-pixel cell: frame.cell.xy) against the depth lo_depth[P].
#include "volume_common.glsl"
layout(set = 1, binding = 0) uniform sampler2D lo_tex;
layout(set = 1, binding = 1) uniform sampler2D lo_depth;
layout(location = 0) out vec4 out_accum;
#ifdef TEMPORAL
layout(set = 1, binding = 2) uniform sampler2D history;
layout(location = 1) out vec4 out_history;
#endif

bool finite3(vec3 v) { return !any(isnan(v)) && !any(isinf(v)); }
bool finite1(float v) { return !isnan(v) && !isinf(v); }
// View depth (clip w) of full-res pixel position p at stored depth z: 1/|W·(p, z, 1)|.
float view_depth(vec2 p, float z) {
  return 1.0 / abs(frame.dist_w.w + p.x * frame.dist_w.x + p.y * frame.dist_w.y + z * frame.dist_w.z);
}

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  int s = int(frame.internal.x);
  ivec2 k = frame.cell.xy;
  ivec2 lo_last = (frame.cell.zw + s - 1) / s - 1;
  float z = texelFetch(scene_depth, p, 0).r;
  vec2 pc = vec2(p) + 0.5;
  float d = view_depth(pc, z);
  int mode = frame.knobs.y;

  vec3 cur = vec3(0.0);
  vec2 f = vec2(p - k) / float(s);  // position in low-res sample units
  ivec2 P0 = ivec2(floor(f));
  if (mode == MEDIA_VOLUME_UPSAMPLE_POINT) {
    vec3 c = texelFetch(lo_tex, min(p / s, lo_last), 0).rgb;
    if (finite3(c)) cur = c;
  } else {
    vec2 a = f - vec2(P0);
    float wsum = 0.0, best = 1e30;
    vec3 sum = vec3(0.0), best_c = vec3(0.0);
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        ivec2 P = clamp(P0 + ivec2(i, j), ivec2(0), lo_last);
        vec3 c = texelFetch(lo_tex, P, 0).rgb;
        float zi = texelFetch(lo_depth, P, 0).r;
        if (!finite3(c) || !finite1(zi)) continue;
        float w = (i == 1 ? a.x : 1.0 - a.x) * (j == 1 ? a.y : 1.0 - a.y);
        if (mode == MEDIA_VOLUME_UPSAMPLE_BILATERAL) {
          float di = view_depth(vec2(s * P + k) + 0.5, zi);
          float r = abs(di - d) / (frame.internal.y * d);
          if (r < best) { best = r; best_c = c; }
          w *= exp(-r * r);
        }
        wsum += w;
        sum += w * c;
      }
    if (wsum > 1e-4) cur = sum / wsum;
    else if (mode == MEDIA_VOLUME_UPSAMPLE_BILATERAL) cur = best_c;  // no sample within σ: the best match
    if (!finite3(cur)) cur = vec3(0.0);
  }
#ifndef TEMPORAL
  out_accum = vec4(cur, 0.0);
#else
  // This frame's exact sample of pixel p, if its jittered ray was p's centre.
  bool hit = all(greaterThanEqual(p, k)) && all(equal((p - k) % s, ivec2(0)));
  vec3 c = vec3(0.0);
  if (hit) {
    c = texelFetch(lo_tex, min((p - k) / s, lo_last), 0).rgb;
    hit = finite3(c);  // a non-finite sample is rejected (never enters the history)
  }
  // Reprojected history (nearest texel), its depth check and validity.
  bool valid = false;
  vec3 h = vec3(0.0);
  if ((frame.knobs.w & MEDIA_VOLUME_FLAG_HISTORY) != 0 && finite1(z)) {
    // q = previous clip × (1/w_c of this frame): the previous view depth is q.w / iw.
    vec4 q = frame.reproject * vec4(pc, z, 1.0);
    float iw = frame.dist_w.w + pc.x * frame.dist_w.x + pc.y * frame.dist_w.y + z * frame.dist_w.z;
    float w_prev = q.w / iw;
    if (w_prev > 0.0) {
      vec2 ndc = q.xy / q.w;
      vec2 pp = (ndc * 0.5 + 0.5) * frame.temporal.zw;
      ivec2 ip = ivec2(floor(pp));
      if (all(greaterThanEqual(pp, vec2(0.0))) && all(lessThan(ip, ivec2(frame.temporal.zw)))) {
        vec4 hv = texelFetch(history, ip, 0);
        if (hv.a >= 0.0 && finite3(hv.rgb) && finite1(hv.a)) {
          vec2 ndc_h = (vec2(ip) + 0.5) / frame.temporal.zw * 2.0 - 1.0;
          float dp = 1.0 / abs(dot(frame.prev_w, vec4(ndc_h, hv.a, 1.0)));
          valid = abs(dp - w_prev) <= frame.temporal.y * w_prev;
          h = hv.rgb;
        }
      }
    }
  }
  if (valid) {  // clip to the current 3 × 3 low-res neighbourhood (finite samples)
    ivec2 Pn = ivec2(floor(f + 0.5));
    vec3 mn = vec3(1e30), mx = vec3(-1e30);
    for (int j = -1; j <= 1; ++j)
      for (int i = -1; i <= 1; ++i) {
        vec3 cn = texelFetch(lo_tex, clamp(Pn + ivec2(i, j), ivec2(0), lo_last), 0).rgb;
        if (!finite3(cn)) continue;
        mn = min(mn, cn);
        mx = max(mx, cn);
      }
    vec3 margin = frame.post.y * (mx - mn);  // RenderSettings::temporal_clip_margin
    if (mn.x <= mx.x) h = clamp(h, mn - margin, mx + margin);
  }
  vec3 o;
  float oa;
  if (hit) {
    o = valid ? mix(h, c, frame.temporal.x) : c;
    oa = z;
  } else if (valid) {
    o = h;
    oa = z;
  } else {
    o = cur;
    oa = -1.0;  // no exact sample yet
  }
  if (!finite3(o)) { o = vec3(0.0); oa = -1.0; }
  if (!finite1(z)) oa = -1.0;
  out_accum = vec4(o, 0.0);
  out_history = vec4(o, oa);
#endif
}
