// SPDX-License-Identifier: Apache-2.0
#version 450
// Proves that every header in include/media/kernels is valid GLSL: the same source the C++ tests
// check.  Each kernel is called once so that glslc type-checks its body.
#extension GL_GOOGLE_include_directive : require
#include "media/kernels/all.h"
#include "media/kernels/light_table_lookup.h"
#include "media/kernels/shadow_prefilter.h"
#include "media/kernels/adaptive_mesh.h"
#include "media/gpu_structs.h"

layout(local_size_x = 64) in;
layout(std430, binding = 0) buffer Data { float v[]; } data;

// The point-light direct path's medium hook (kernels/point_inscatter.h): Σ_i σ_s,i,c p_i(μ).
float media_point_sigma_s_phase(int channel, float mu) { return (0.1 + 0.01 * float(channel)) * phase_hg(mu, 0.37); }
// The point-light table's data hook (kernels/light_table_lookup.h).
layout(std430, binding = 1) readonly buffer Table { GpuLightTable header; float data[]; } table;
float media_light_table_data(int index) { return table.data[index]; }

void main() {
  uint i = gl_GlobalInvocationID.x;
  float mu = data.v[i];
  float acc = 0.0;
  acc += phase_isotropic(mu) + phase_rayleigh(mu) + phase_hg(mu, 0.37);
  acc += phase_cornette_shanks(mu, 0.37) + phase_draine(mu, 0.37, 2.5);
  acc += phase_mie_hazy(mu) + phase_mie_murky(mu) + phase_jendersie_deon(mu, 12.0);
  acc += phase_gameworks_isotropic(mu) + phase_gameworks_rayleigh(mu) + phase_gameworks_hg(mu, 0.37);
  acc += phase_gameworks_mie_hazy(mu) + phase_gameworks_mie_murky(mu);
  acc += sample_isotropic(mu) + sample_rayleigh(mu) + sample_hg(mu, -0.3) + cdf_hg(mu, 0.5);
  acc += sample_mie_hazy(mu) + sample_mie_murky(mu);
  acc += transmittance(0.1, mu) + exprel_neg(mu) + optical_segment_integral(0.2, mu);
  acc += optical_segment_integral_t(0.2, mu, 0.5) + inscatter_directional_t(0.01, 0.015, mu, 0.3);
  acc += media_exprel_low(mu) + cdf_hg_nonnegative(mu, 0.3) + sample_hg_forward(mu, 0.7);
  acc += inscatter_directional(0.01, 0.015, mu) + inscatter_directional_extinct(0.01, 0.015, mu, 0.3, 2.0);
  {
    float t0, t1;
    vec3 o = vec3(mu, 0.2, -1.0);
    if (clip_segment_to_cone(o, normalize(vec3(0.1, mu, 1.0)), 0.0, 10.0, vec3(0.0), vec3(0.0, 0.0, 1.0), 0.9, t0, t1))
      acc += t1 - t0;
    if (clip_segment_to_cone_cs(o, vec3(0.0, 0.0, 1.0), -1.0, 10.0, vec3(0.1), vec3(0.0, 1.0, 0.0), 0.99, 0.141, t0, t1))
      acc += t1 - t0;
    acc += (inside_cone(o, vec3(0.0), vec3(0.0, 0.0, 1.0), mu) ? 1.0 : 0.0) + cone_sin_from_cos(mu);
    acc += inside_cone_cs(o, vec3(0.0), vec3(0.0, 0.0, 1.0), 0.9, 0.43) ? 1.0 : 0.0;
    acc += cone_signed_distance_cs(o, vec3(0.0), vec3(1.0, 0.0, 0.0), 0.5, 0.866);
  }
  float t0p, hp;
  point_light_geometry(vec3(0.0), vec3(1.0, 0.0, 0.0), vec3(mu, 1.0, 2.0), t0p, hp);
  acc += t0p + hp + point_y(mu, 2.0, 1.5) + point_lut_x_from_y(mu, 0.02, 0.5);
  acc += point_lut_z_from_uy(0.3, mu, 0.02) + point_lut_u_from_zy(0.5, mu, 0.02) + point_lut_depth_width(0.02, 0.5);
  acc += point_lut_envelope(0.3, mu, 0.02) + lut_uv_from_unit(mu, 512.0) + lut_unit_from_uv(mu, 512.0);
  {
    float hq, yqa, yqb, pqa, pqb, dyq, lq;
    point_segment_geometry(vec3(0.0), vec3(1.0, 0.0, 0.0), vec3(mu, 1.0, 2.0), 1e-3, 0.0, 5.0, false, hq, yqa, yqb,
                           pqa, pqb, dyq);
    float sa = point_endpoint_term(transmittance(0.1, pqa), 0.1 * hq, yqa, 0.02, 0.3);
    float sb = point_endpoint_term(transmittance(0.1, pqb), 0.1 * hq, yqb, 0.02, 0.2);
    if (!point_combine(sa, sb, 2.0, lq))
      lq = point_direct_segment(0, 0.1 * hq, point_xi_from_y(yqa), point_xi_width(yqa, yqb, dyq, false), 1.0, 8);
    acc += lq;
  }
  acc += attenuation(MEDIA_ATTENUATION_INVERSE_POLYNOMIAL, mu + 1.0, 1.0, 0.1, 0.01, 0.0);
  acc += attenuation_polynomial(mu, 0.1, 0.02, 0.003) + attenuation_inverse_square(mu + 2.0);
  acc += spot_falloff(mu, 0.8, 2.5) + spot_falloff_inside(mu, 0.8, 0.0);
  {
    float sa, sw, eza, smu;
    int np = spot_custom_interval(-0.3, 2.0, 2.3, false, 0.5, 0.01, sa, sw, eza);
    acc += float(np) + spot_custom_weight(sa + 0.5 * sw, eza, 0.01, 0.3, 0.9, 0.8, 2.5, smu) + smu + spot_asinh(mu);
  }
  {
    GpuLightTable g = table.header;
    LightTableShape shape = light_table_shape_unpack(g.radii, g.att, g.att_radii, g.columns, g.kink_w, g.sigma_t,
                                                     g.blocks, g.config, g.rows, g.offsets, g.alive, g.same);
    vec3 lt = light_table_segment(shape, 0.5 + mu, -1.0, 0.0, 2.0, true);
    float m0, m1, m2, m3, m4, t1, t2, w1;
    acc += light_table_exp_moments(mu + 1.0, m0, m1, m2, m3, m4);
    light_table_gauss2(m0, m1, m2, m3, t1, t2, w1);
    acc += lt.x + lt.y + lt.z + t1 + t2 + w1;
  }
  {
    int lo, hi;
    shadow_prefilter_window(int(i), 3, 17, lo, hi);
    bool larger = shadow_prefilter_keeps_larger(MEDIA_SHADOW_PREFILTER_MAX, mu > 0.0);
    acc += shadow_prefilter_select(mu, 0.25, larger) + float(lo + hi);
  }
  {
    int ax, ay, bx, by, cx, cy, eb, er, et, el;
    adaptive_cell_steps(1, 0, 4, 1, 0, 2, 3, 1, eb, er, et, el);
    adaptive_cell_triangle(int(i) % 4, 8, 16, 2, eb, er, et, el, ax, ay, bx, by, cx, cy);
    acc += float(ax + by + cx + adaptive_level(mu, 2.0) + adaptive_cell_triangles(2, eb, er, et, el) +
                 adaptive_tiles(int(i) + 2) + adaptive_footprint(2));
  }
  data.v[i] = acc;
}
