// SPDX-License-Identifier: Apache-2.0
// L_s(eye → t) for the light of set 1 (media/vulkan/volumetric.h): directional closed form,
// omni via the medium-only table, spot via exact cone clipping + the table's G / G_sin / G_cos
// layers, the smooth spot split at its inner cone (local_light_inscatter).  Lights with an
// attenuation table (light.core.spot.y = 1: any attenuation model, the light's range): omni and
// spot without falloff (and the smooth spot's full-power piece) through the point-light table's
// lookup (kernels/light_table_lookup.h), spot fixed, custom and smooth's ramps by the custom rule
// with the factor A(r) r² (kernels/spot_inscatter.h), clipped to the table's range.  Include
// after volume_common.glsl.
layout(std140, set = 1, binding = 0) uniform LightUbo { VolumeLightBlock light; };
// The light's PointLightTable (VolumetricContext::create_light_table), or a dummy when it has
// none (every binding is written: lavapipe).
layout(std430, set = 1, binding = 4) readonly buffer LightTableBuf { GpuLightTable header; float data[]; } light_table;
float media_light_table_data(int index) { return light_table.data[index]; }

#include "media/kernels/transmittance.h"
#include "media/kernels/point_inscatter.h"
#include "media/kernels/cone.h"
#include "media/kernels/spot_falloff.h"
#include "media/kernels/spot_inscatter.h"
#include "media/kernels/light_table_lookup.h"


// The table fetch, σ_s-weighted sums and the medium hook (one GLSL definition, shared with the
// GPU tests); create_medium sets the manual-bilinear flag.
#define MEDIA_GLSL_LUT lut_tex
#include "media/glsl/medium_table.glsl"

// Point light (no falloff) over [t_a, t_b], t_b finite: media::inscatter_point on the GPU (the
// per-channel driver kernels::point_segment_channel, shared with the C++ path).
vec3 point_segment(vec3 v, float t_a, float t_b) {
  if (!(t_b > t_a)) return vec3(0.0);
  float h, ya, yb, pa, pb, dy;
  point_segment_geometry(vec3(0.0), v, light.core.position.xyz, light.core.position.w, t_a, t_b, false, h, ya, yb, pa, pb, dy);
  float w = medium.lut_shape.x, wb = medium.lut_shape.y;
  float wz = point_lut_depth_width(w, wb);
  float xa = point_lut_x_from_y(ya, w, wb), xb = point_lut_x_from_y(yb, w, wb);
  vec3 out_l;
  for (int c = 0; c < 3; ++c) {
    float l = point_segment_channel(c, medium.sigma_t[c], h, ya, yb, xa, xb, pa, pb, dy, false, wz);
    out_l[c] = light.core.intensity[c] * l / h;
  }
  return out_l;
}

// ---- Attenuation tables -------------------------------------------------------------------------
bool light_has_table() { return light.core.spot.y > 0.5; }

LightTableShape light_table_shape() {
  GpuLightTable g = light_table.header;
  return light_table_shape_unpack(g.radii, g.att, g.att_radii, g.columns, g.kink_w, g.sigma_t, g.blocks, g.config,
                                  g.rows, g.offsets, g.alive, g.same);
}

// Omni or spot without falloff over [t_a, t_b] through the table: PointLightTable::lookup_segment
// with h clamped by light_distance_clamp (and, inside, to the table's h_min).
vec3 table_segment(vec3 v, float t_a, float t_b) {
  if (!(t_b > t_a)) return vec3(0.0);
  float t0, h;
  point_light_geometry(vec3(0.0), v, light.core.position.xyz, t0, h);
  h = light_distance_clamp(h, media_length(light.core.position.xyz), light.core.position.w);
  return light.core.intensity.rgb * light_table_segment(light_table_shape(), h, t0, t_a, t_b, true);
}

// The spot frame of media/spot.h (detail::spot_frame): a·v and a·ŵ, ŵ the unit vector from the
// light to the ray's closest point (any unit vector ⊥ v for a ray through the light).
void spot_frame(vec3 v, out float av, out float aw) {
  vec3 w_hat = spot_w_hat(vec3(0.0), v, light.core.position.xyz);
  av = dot(light.core.axis.xyz, v);
  aw = dot(light.core.axis.xyz, w_hat);
}

// Gauss–Legendre node k ∈ [0, nodes) on [−1, 1] and its weight, from the light block
// (media::quad::gauss_legendre(nodes), written by the host).
vec2 spot_gl_node(int k) {
  vec4 q = light.gl_rule[k / 2];
  return (k & 1) == 0 ? q.xy : q.zw;
}

// media/spot.h detail::spot_custom_integral: ∫ Σ_i σ_s,i,c p_i(−tanh z) W(z) dz over the clipped
// segment (δ = t − t0), by Gauss–Legendre in s (kernels/spot_inscatter.h), falloff exponent n
// with its ramp's top at cos_full (1; the smooth falloff's cos θ_i).
// With an attenuation table, each node's weight gains A(r) r² (att_kind, att: the table's model).
float spot_custom_integral(int c, float av, float aw, float co, float cos_full, float n, float da, float db,
                           float dt, float h, float u, int att_kind, vec4 att) {
  float sa, width, e_za;
  int panels = spot_custom_interval(da, db, dt, false, h, u, sa, width, e_za);
  int nodes = light.core.params.w;
  float half_width = 0.5 * width / float(panels);
  float sum = 0.0;
  for (int p = 0; p < panels; ++p) {
    float mid = sa + float(2 * p + 1) * half_width;
    for (int k = 0; k < nodes; ++k) {
      vec2 xw = spot_gl_node(k);
      float mu;
      float sk = mid + half_width * xw.x;
      float wt = spot_custom_weight_ramp(sk, e_za, u, av, aw, co, cos_full, n, mu);
      if (wt == 0.0) continue;
      wt *= spot_custom_attenuation_factor(sk, h, att_kind, att.x, att.y, att.z, att.w);
      sum += xw.y * half_width * media_point_sigma_s_phase(c, mu) * wt;
    }
  }
  return sum;
}

// Spotlight over the clipped [t_a, t_b] (a falloff; media::inscatter_spot):
//  - fixed falloff (N = 1) without a table: the three tails per endpoint, with media's
//    conditioning test (4·κ_limit); a channel that fails it falls back to the custom rule, N = 1;
//  - custom falloff N: the custom rule;
//  - smooth falloff (a ramp piece of local_light_inscatter's split): the custom rule with N = 2
//    and the ramp's top at cos θ_i (light.core.spot.z);
//  - either with an attenuation table (media/spot.h inscatter_spot_custom_clipped with an
//    attenuation): the custom rule on the pieces within the table's range, split at the inverse
//    polynomial's clamp radius, each with A(r) r² at the nodes (fixed: N = 1, light.core.spot.x).
// One function with ONE call of spot_custom_integral: the driver inlines every call site, and
// each site of that rule (with its phase evaluation) was ~15 % of the shader's compile time.
vec3 spot_segment(vec3 v, float t_a, float t_b) {
  if (!(t_b > t_a)) return vec3(0.0);
  float h, ya, yb, pa, pb, dy;
  point_segment_geometry(vec3(0.0), v, light.core.position.xyz, light.core.position.w, t_a, t_b, false, h, ya, yb, pa, pb, dy);
  float t0 = dot(light.core.position.xyz, v);
  float av, aw;
  spot_frame(v, av, aw);
  float co = light.core.axis.w;
  bool table = light_has_table();
  bool tails = !table && light.core.params.y == MEDIA_GPU_FALLOFF_FIXED;
  bool smooth_spot = light.core.params.y == MEDIA_GPU_FALLOFF_SMOOTH;
  vec3 out_l = vec3(0.0);
  bool rule[3] = bool[3](true, true, true);  // channels left to the custom rule
  if (tails) {
    float inv = 1.0 / (1.0 - co);
    float w = medium.lut_shape.x, wb = medium.lut_shape.y;
    float wz = point_lut_depth_width(w, wb);
    float xs[2] = float[2](point_lut_x_from_y(ya, w, wb), point_lut_x_from_y(yb, w, wb));
    float ys[2] = float[2](ya, yb);
    float ps[2] = float[2](pa, pb);
    for (int c = 0; c < 3; ++c) {
      float st = medium.sigma_t[c];
      float u = st * h;
      float val[2] = float[2](0.0, 0.0), mag[2] = float[2](0.0, 0.0);
      for (int e = 0; e < 2; ++e) {
        float ee = transmittance(st, ps[e]);
        if (ee == 0.0) continue;
        float z = point_lut_z_from_uy(u, ys[e], wz);
        float a1, as, ac;
        float r1 = medium_lut_weighted(0, xs[e], z, c, a1);
        float rs = medium_lut_weighted(1, xs[e], z, c, as);
        float rc = medium_lut_weighted(2, xs[e], z, c, ac);
        float fe = ee * point_lut_envelope(u, ys[e], wz) * inv;
        float m_e;
        val[e] = spot_fixed_endpoint(fe, av, aw, co, r1, rs, rc, a1, as, ac, m_e);
        mag[e] = m_e;
      }
      float l;
      if (spot_fixed_combine(val[0], mag[0], val[1], mag[1], MEDIA_POINT_KAPPA_LIMIT, l)) {
        out_l[c] = light.core.intensity[c] * l / h;
        rule[c] = false;
      }
    }
    if (!rule[0] && !rule[1] && !rule[2]) return out_l;
  }
  // The custom rule: one piece [t_a, t_b] with inverse-square attenuation, or the table's pieces.
  float d[4];
  int np = 1, att_kind = MEDIA_ATTENUATION_INVERSE_SQUARE;
  vec4 att = vec4(0.0);
  d[0] = t_a - t0;
  d[1] = t_b - t0;
  if (table) {
    GpuLightTable g = light_table.header;
    np = spot_range_pieces(h, g.radii.y, g.att_radii.y, t_a - t0, t_b - t0, false, d[0], d[1], d[2], d[3]);
    att_kind = g.config.x;
    att = g.att;
  }
  float n = tails ? 1.0 : (smooth_spot ? 2.0 : light.core.spot.x);
  float cos_full = smooth_spot ? light.core.spot.z : 1.0;
  for (int k = 0; k < np; ++k) {
    float dk = d[k], dk1 = d[k + 1];
    // The segment's own Δt where the piece keeps both of its ends (always without a table).
    float dt = np == 1 && dk == t_a - t0 && dk1 == t_b - t0 ? t_b - t_a : dk1 - dk;
    float ra = sqrt(h * h + dk * dk);
    for (int c = 0; c < 3; ++c) {
      if (!rule[c]) continue;
      float st = medium.sigma_t[c];
      float ea = transmittance(st, table ? (t0 + dk) + ra : pa);
      if (ea == 0.0) continue;
      float q = spot_custom_integral(c, av, aw, co, cos_full, n, dk, dk1, dt, h, st * h, att_kind, att);
      // (The tails' fallback keeps its own product order, ea·∫ first.)
      out_l[c] += tails ? light.core.intensity[c] * (ea * q) / h : light.core.intensity[c] * ea * q / h;
    }
  }
  return out_l;
}

// Directional light: L(0 → t), or with `slice` L(t_a → clamp(t, t_a, t_b)) (a cascade's slice,
// below).  One call site of the phase sum for both (every call site is compiled separately).
vec3 directional_inscatter(vec3 v, float t, bool slice, float ta, float tb) {
  float mu = -dot(v, light.core.axis.xyz);  // μ = −v·l (docs/design.md §4.2)
  vec3 l;
  for (int c = 0; c < 3; ++c) {
    float p = media_point_sigma_s_phase(c, mu);
    l[c] = slice ? inscatter_directional_slice(p, medium.sigma_t[c], t, ta, tb)
                 : inscatter_directional(p, medium.sigma_t[c], t);
  }
  return light.core.intensity.rgb * l;
}

// L_s(eye → t) along the unit pixel ray v, omni and spot lights.  One call site per segment rule
// (the driver inlines every call: two sites of a rule would compile it twice).  The smooth
// falloff (media/spot.h detail::spot_smooth_inscatter): the outer cone's [c0, c1] split at the
// inner cone (kernels/spot_inscatter.h spot_smooth_split) into the full-power piece [f0, f1],
// by the falloff-free path, and the ramp pieces [c0, f0] and [f1, c1], by spot_segment.
vec3 local_light_inscatter(vec3 v, float t) {
  int type = light.core.params.x;
  float c0 = 0.0, c1 = t;
  if (type != MEDIA_GPU_LIGHT_OMNI &&
      !clip_segment_to_cone_cs(vec3(0.0), v, 0.0, t, light.core.position.xyz, light.core.axis.xyz, light.core.axis.w,
                               light.core.intensity.a, c0, c1)) {
    return vec3(0.0);
  }
  bool full = type == MEDIA_GPU_LIGHT_OMNI || light.core.params.y == MEDIA_GPU_FALLOFF_NONE;
  bool smooth_spot = type == MEDIA_GPU_LIGHT_SPOT && light.core.params.y == MEDIA_GPU_FALLOFF_SMOOTH;
  float f0 = c0, f1 = c1;
  if (smooth_spot) {
    spot_smooth_split(vec3(0.0), v, c0, c1, light.core.position.xyz, light.core.axis.xyz, light.core.axis.w,
                      light.core.spot.z, light.core.spot.w, f0, f1);
  }
  vec3 out_l = vec3(0.0);
  if (full || smooth_spot) out_l = light_has_table() ? table_segment(v, f0, f1) : point_segment(v, f0, f1);
  if (full) return out_l;
  // Ramp pieces: [c0, c1] whole for fixed and custom; smooth's two on either side of [f0, f1].
  for (int k = 0; k < (smooth_spot ? 2 : 1); ++k) {
    float a = k == 0 ? c0 : f1, b = smooth_spot && k == 0 ? f0 : c1;
    out_l += spot_segment(v, a, b);
  }
  return out_l;
}

// ---- Cascaded directional shadow maps (ShadowMapKind::cascaded, media/vulkan/volumetric.h) ----
// Cascade k's mesh and stencil resolve account G_k(t) = L(t_k → clamp(t, t_k, t_{k+1})), the
// in-scatter restricted to the ray's part in the view-depth slice [d_k, d_{k+1}):
// t_k = d_k / (f·v), f the viewer's clip-w row (eye-relative).  `precise` and one formula for
// every pass: a pixel's faces and resolve see the same t_k bits.  Not cascaded
// (cascade_axis.w = 0): L(0 → t).
float cascade_split(int k) { return light.cascade_splits[k / 4][k % 4]; }

float cascade_ray_distance(vec3 v, float d) {
  precise float fv = dot(light.cascade_axis.xyz, v);
  if (!(d > 0.0)) return 0.0;
  return fv > 0.0 ? d / fv : uintBitsToFloat(0x7f800000u);  // +∞: the slice starts beyond the ray
}

#ifdef POLYVOL_ORIGINAL_TABLE
// ---- The original library's per-light table (InscatterTable::original_per_light) -------------
// The variant of the faces and the resolve that read the table original_table.comp built this
// frame instead of the medium table (media/vulkan/volumetric.h has the definition).
#include "original_table_common.glsl"
layout(set = 2, binding = 1) uniform sampler2DArray original_table;

// Layer `layer`'s cumulative sum at t on the ray of row coordinate u = θ/π whose span is
// [ta, ta + delta]: column coordinate (t − ta)/Δ onto the column centres, bilinear (the sampler),
// clamped to the span's ends (0 before it, the whole span's sum after it).
vec3 original_fetch(int layer, float u, float ta, float delta, float t) {
  float x = clamp((t - ta) / delta, 0.0, 1.0);
  return textureLod(original_table, vec3(lut_uv_from_unit(x, float(ORIGINAL_TABLE_SAMPLES)), u, float(layer)), 0.0).rgb;
}

// L_s(eye → t) of an omni or spot light from the table: omni one read; spot the segment clipped
// to the cone, read at both ends, falloff none layer 0, fixed (cos φ − cos θ_o)/(1 − cos θ_o)
// from layers 0–2 (cos φ = (a·v) δ/r + (a·ŵ) h/r).
vec3 original_local_inscatter(vec3 v, float t) {
  vec3 P = light.core.position.xyz;
  float t0, h;
  point_light_geometry(vec3(0.0), v, P, t0, h);
  float u = atan(h, t0) / MEDIA_PI;
  float ta, delta;
  original_span(t0, light_distance_clamp(h, media_length(P), light.core.position.w), original_block.sphere.x, ta, delta);
  if (!(delta > 0.0)) return vec3(0.0);
  if (light.core.params.x == MEDIA_GPU_LIGHT_OMNI) return original_fetch(0, u, ta, delta, t);
  float co = light.core.axis.w, c0 = 0.0, c1 = t;
  if (!clip_segment_to_cone_cs(vec3(0.0), v, 0.0, t, P, light.core.axis.xyz, co, light.core.intensity.a, c0, c1)) {
    return vec3(0.0);
  }
  vec3 g[3];
  int layers = light.core.params.y == MEDIA_GPU_FALLOFF_NONE ? 1 : 3;
  for (int l = 0; l < layers; ++l) g[l] = original_fetch(l, u, ta, delta, c1) - original_fetch(l, u, ta, delta, c0);
  if (layers == 1) return g[0];
  float av, aw;
  spot_frame(v, av, aw);
  return (av * g[1] + aw * g[2] - co * g[0]) / (1.0 - co);
}
#endif

vec3 volume_inscatter(vec3 v, float t, int cascade) {
#ifdef POLYVOL_ORIGINAL_TABLE
  if (light.core.params.x != MEDIA_GPU_LIGHT_DIRECTIONAL) return original_local_inscatter(v, t);
#else
  if (light.core.params.x != MEDIA_GPU_LIGHT_DIRECTIONAL) return local_light_inscatter(v, t);
#endif
  bool slice = light.cascade_axis.w > 0.0;
  float ta = 0.0, tb = 0.0;
  if (slice) {
    ta = cascade_ray_distance(v, cascade_split(cascade));
    tb = cascade_ray_distance(v, cascade_split(cascade + 1));
  }
  return directional_inscatter(v, t, slice, ta, tb);
}
