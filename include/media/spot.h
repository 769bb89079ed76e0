// SPDX-License-Identifier: Apache-2.0
// Spotlights (docs/design.md §4.4): a point light restricted to a cone, with four falloff modes;
// their in-scatter through the tables (MediumLut, PointLightTable) and its reference.  The light
// itself (SpotFalloff, SpotLight and its validate) is media/spot_light.h, which needs no table.
//
// The segment [t_a, t_b] is first clipped exactly to the forward cone (kernels/cone.h).  On the
// clipped segment, with ŵ the unit vector from the light to the ray's closest point and a the
// spot axis, the direction from the light to x(ξ) is ω = sin ξ v + cos ξ ŵ, so
//   cos φ = (a·v) sin ξ + (a·ŵ) cos ξ,
// and the falloff f = ((cos φ − cos θ_o)/(1 − cos θ_o))^N (0 outside the cone) is integrated as
//   none   (f = 1):      the point-light lookups at the clipped ends;
//   fixed  (N = 1):      three tails G, G_sin, G_cos (table layers 0, 1, 2):
//                        ∫ f … = [(a·v) G_sin + (a·ŵ) G_cos − cos θ_o G] / (1 − cos θ_o),
//                        with the same exact conditioning check as point lights (the custom
//                        rule with N = 1 where the combination cancels);
//   custom (any N ≥ 0):  Gauss–Legendre with `nodes` nodes (the quality knob; 17 by default) in
//                        z = asinh((t − t0)/h), where the integrand is analytic in the strip
//                        |Im z| < π/2 whatever the phase function or optical depth, with the
//                        nodes spaced in s = 1.5 asinh(z/1.5) to compress the long tails
//                        (kernels/spot_inscatter.h has the derivation and the error bound).
//                        Measured in tests/spot_test.cpp: ≤ 3.3e-7 relative at 17 nodes for
//                        N = 0…8.
//   smooth (glTF):       KHR_lights_punctual's f = clamp((cos φ − cos θ_o)/(cos θ_i − cos θ_o), 0, 1)²
//                        (kernels/spot_falloff.h): the clipped segment is clipped again to the
//                        inner cone θ_i (kernels/spot_inscatter.h spot_smooth_split); the
//                        full-power piece inside it takes the point-light path (falloff none), the
//                        ramp pieces on either side the custom rule with N = 2 and the ramp's top
//                        at cos θ_i, so no rule sees the kink at the inner cone.  θ_i = θ_o is the
//                        hard-edged cone (bit-identical to none), θ_i = 0 the ramp over the cone.
//                        docs/lights.md has the glTF mapping and the unit conversion.
//
// Other renderers' conventions.  Blender Cycles 3.4's spot lamp emits I cos φ inside the cone —
// neither of these falloffs, but their combination with the same I:
//   L_cycles = cos θ_o L_none + (1 − cos θ_o) L_fixed,
// since cos θ_o + (1 − cos θ_o) (cos φ − cos θ_o)/(1 − cos θ_o) = cos φ (tests/input_domain_test.cpp
// checks it against a direct quadrature of I cos φ; an outside comparison with Cycles reproduced
// it exactly).
//
// The h clamp: h_eff = max(h, min_distance, 1e-6 |P − o|) (kernels::light_distance_clamp; the
// default min_distance is 0).  t_a restricts only the lit part of the ray: the extinction
// e^{−σ_t (t + r)} still counts from the origin (t = 0); for an eye outside the medium pass the
// entry point as the origin.
//
// Attenuation models other than inverse-square (SpotLight::attenuation, media/attenuation.h) and
// a finite range (SpotLight::range, the lit region r ≤ range: what a PointLightTable spans):
//   none                 a PointLightTable's lookups at the clipped ends — inscatter_spot(table, …)
//                        (the MediumLut overload has no table for them and fails);
//   fixed and custom     the custom rule with the factor A(r) r² at its nodes (N = 1 for fixed, its
//                        fallback rule; the 3-layer table's G_sin/G_cos hold 1/r² only), the
//                        segment clipped to the range and split at the attenuation's kink
//                        (kernels/spot_inscatter.h, spot_range_pieces); measured in
//                        tests/spot_test.cpp against the reference, which integrates A(r) directly.
// The GPU renderer takes the same paths (media/vulkan/volumetric.h, Light::attenuation_table).
//
// Why not Newton–Cotes (composite Simpson/Boole in ξ, docs/design.md §4.4): on the same test
// set Boole with 17 evaluations reaches only 2.9e-2 in ξ and 7.9e-3 in z; its error h⁶ g⁽⁶⁾ needs
// the integrand to be nearly a low-degree polynomial per panel, which the extinction near ξ → π/2
// (in ξ) and the phase peak (in both) are not.  Gauss–Legendre in z converges geometrically.
#ifndef MEDIA_SPOT_H
#define MEDIA_SPOT_H

#include <cmath>
#include <string>
#include <string_view>

#include "attenuation.h"
#include "kernels/cone.h"
#include "kernels/spot_falloff.h"
#include "kernels/spot_inscatter.h"
#include "media/tables/point_light_table.h"
#include "media/tables/medium_lut.h"
#include "quadrature.h"
#include "spot_light.h"  // SpotFalloff, SpotLight

namespace media {

// Reference in double: adaptive Gauss–Kronrod in t over the clipped segment of
// I Σ σ_s,i p_i(μ) f(φ) e^{−σ_t (t + r)}/r², falloff from the geometry directly (the smooth
// falloff's inner-cone crossings are cuts of the quadrature: an adaptive rule's error estimate
// misses a kink inside a panel, by 1e-5 measured).
Rgb compute_spot_inscatter_reference(const Medium& m, const SpotLight& s, glm::dvec3 origin, glm::dvec3 dir,
                                     double t_a, double t_b);

// The custom-falloff in-scatter over a segment [c0, c1] already clipped to the cone (the table is
// not needed: the quadrature reads only the medium).
Rgb inscatter_spot_custom_clipped(const Medium& m, const SpotLight& s, glm::dvec3 origin, glm::dvec3 dir, double c0,
                                  double c1);

// The spotlight in-scatter through the table (fixed needs a 3-layer table; smooth: its full-power
// piece through the table's point layer, its ramps by the custom rule).  With another attenuation
// or a finite range: fixed, custom and smooth by the custom rule (above; smooth's full-power piece
// with N = 0); none fails (it needs a PointLightTable, the overload below).
Rgb inscatter_spot(const MediumLut& lut, const SpotLight& s, glm::dvec3 origin, glm::dvec3 dir, double t_a,
                   double t_b);
// The spotlight in-scatter of any attenuation: none through `table` (its lookups at the clipped
// ends, h clamped by kernels::light_distance_clamp and then to the table's h_min), fixed and custom by the custom
// rule with the table's range, smooth by both (the full-power piece by the lookups, the ramps by
// the rule).  s.attenuation must be the table's (ValidationError
// "spot.attenuation" otherwise); s.range is replaced by table.range().
Rgb inscatter_spot(const PointLightTable& table, const SpotLight& s, glm::dvec3 origin, glm::dvec3 dir, double t_a,
                   double t_b);

// ---- implementation -----------------------------------------------------------------------------

namespace detail {

struct SpotFrame {
  double t0, h, av, aw;  // closest approach, distance, a·v, a·ŵ
};

// ŵ: the unit vector from the light to the ray's closest point (any unit vector ⊥ v when the ray
// passes through the light).
inline glm::dvec3 spot_w_hat(const SpotLight& s, glm::dvec3 o, glm::dvec3 v) {
  return kernels::spot_w_hat(o, v, s.position);
}

inline SpotFrame spot_frame(const SpotLight& s, glm::dvec3 o, glm::dvec3 v) {
  SpotFrame f;
  kernels::point_light_geometry(o, v, s.position, f.t0, f.h);
  f.h = clamped_light_distance(f.h, s.position, o, s.min_distance, "spot");
  f.av = glm::dot(s.axis, v);
  f.aw = glm::dot(s.axis, spot_w_hat(s, o, v));
  return f;
}


// Gauss–Legendre rules with 1…64 nodes on [−1, 1], built once (thread-safe static init).
inline const quad::GaussLegendreRule& spot_gl_rule(int n) {
  static const std::vector<quad::GaussLegendreRule> rules = [] {
    std::vector<quad::GaussLegendreRule> r(65);
    for (int k = 1; k <= 64; ++k) r[std::size_t(k)] = quad::gauss_legendre(k);
    return r;
  }();
  return rules[std::size_t(n)];
}

// ∫_{z_a}^{z_b} Σ_i σ_s,i,c p_i(−tanh z) W(z) dz for channel c (kernels/spot_inscatter.h: nodes in
// s = c asinh(z/c)), for the
// clipped segment δ ∈ [δ_a, δ_b] (δ = t − t0), u = σ_t,c h, falloff exponent n.
inline double spot_custom_integral(const Medium& m, int c, const SpotFrame& fr, double cos_outer, double cos_full,
                                   double n, int nodes, double da, double db, double dt, bool b_inf, double u,
                                   const Attenuation& att = Attenuation::inverse_square()) {
  const int kind = static_cast<int>(att.kind);
  double sa, width, e_za;
  const int panels = kernels::spot_custom_interval(da, db, dt, b_inf, fr.h, u, sa, width, e_za);
  const quad::GaussLegendreRule& rule = spot_gl_rule(nodes);
  const double half = 0.5 * width / panels;
  double sum = 0.0;
  for (int p = 0; p < panels; ++p) {
    const double mid = sa + (2 * p + 1) * half;
    for (std::size_t k = 0; k < rule.x.size(); ++k) {
      double mu;
      const double sk = mid + half * rule.x[k];
      double w = kernels::spot_custom_weight_ramp(sk, e_za, u, fr.av, fr.aw, cos_outer, cos_full, n, mu);
      if (w == 0.0) continue;
      w *= kernels::spot_custom_attenuation_factor(sk, fr.h, kind, att.A, att.B, att.C, att.D);
      double sp = 0.0;
      for (const PhaseTerm& t : m.terms()) sp += t.sigma_s[c] * t.phase.evaluate(mu, m.mode());
      sum += rule.w[k] * half * sp * w;
    }
  }
  return sum;
}

// The smooth falloff over [c0, c1], already clipped to the outer cone (kernels/spot_inscatter.h
// spot_smooth_split): the full-power piece inside the inner cone by full(i0, i1) (the point-light
// path), the ramp pieces on either side by the custom rule.
template <class Full>
Rgb spot_smooth_inscatter(const Medium& m, const SpotLight& s, glm::dvec3 o, glm::dvec3 v, double c0, double c1,
                          Full full) {
  double i0, i1;
  kernels::spot_smooth_split(o, v, c0, c1, s.position, s.axis, s.cos_outer, s.cos_inner,
                             kernels::cone_sin_from_cos(s.cos_inner), i0, i1);
  Rgb out(0.0);
  if (i0 > c0) out += inscatter_spot_custom_clipped(m, s, o, v, c0, i0);
  if (i1 > i0) out += full(i0, i1);
  if (c1 > i1) out += inscatter_spot_custom_clipped(m, s, o, v, i1, c1);
  return out;
}

// A full-power piece without a PointLightTable (the MediumLut overload): the point-light path for
// inverse-square without range, else the custom rule with N = 0 (a hard-edged cone), which
// carries the attenuation and the range.
inline Rgb spot_full_power_piece(const MediumLut& lut, const SpotLight& s, glm::dvec3 o, glm::dvec3 v, double a,
                                 double b);

}  // namespace detail

inline Rgb compute_spot_inscatter_reference(const Medium& m, const SpotLight& s, glm::dvec3 o, glm::dvec3 v,
                                            double t_a, double t_b) {
  s.validate();
  validate_ray(o, v, t_a, t_b);
  double c0, c1;
  if (!kernels::clip_segment_to_cone(o, v, t_a, t_b, s.position, s.axis, s.cos_outer, c0, c1) || !(c1 > c0)) {
    return Rgb(0.0);
  }
  const detail::SpotFrame fr = detail::spot_frame(s, o, v);
  const Rgb st = m.sigma_t();
  const detail::RuleFalloff rf = detail::spot_rule_falloff(s);
  const bool inv_sq = s.attenuation.kind == AttenuationKind::inverse_square;
  const double lit = s.lit_radius();
  if (std::isfinite(lit)) {  // nothing beyond the lit radius
    if (!(fr.h < lit)) return Rgb(0.0);
    const double X = std::sqrt((lit - fr.h) * (lit + fr.h));
    c0 = std::max(c0, fr.t0 - X);
    c1 = std::min(c1, fr.t0 + X);
    if (!(c1 > c0)) return Rgb(0.0);
  }
  Rgb out(0.0);
  for (int c = 0; c < 3; ++c) {
    // The light–point vector with the clamped distance h (as for point lights: a ray closer than
    // the clamp is treated as passing at the clamp distance): x − P = δ v + h ŵ.
    const glm::dvec3 w_hat = detail::spot_w_hat(s, o, v);
    auto f = [&](double t) {
      // In units of h where the distances are squared (r/h = √(1 + (δ/h)²)): no overflow.
      const double dl = t - fr.t0;
      const double r = kernels::media_hypot(dl, fr.h), rh = r / fr.h;
      const double cphi = glm::dot(s.axis, (dl / r) * v + (fr.h / r) * w_hat);
      const double fall = kernels::spot_falloff_ramp(cphi, s.cos_outer, rf.cos_full, rf.n);
      const double a = inv_sq ? 1.0 / (rh * rh) : (r <= lit ? s.attenuation.evaluate(r) * fr.h * fr.h : 0.0);
      return m.sigma_s_phase(-dl / r)[c] * fall * std::exp(-st[c] * (t + r)) * a;
    };
    std::vector<double> cuts = {c0};
    // The lit radius and the attenuation's kink: r = ρ at δ = ±√(ρ² − h²).
    for (double rk : {lit, s.kink_radius()}) {
      if (rk > fr.h && std::isfinite(rk)) {
        const double K = std::sqrt((rk - fr.h) * (rk + fr.h));
        for (double ct : {fr.t0 - K, fr.t0 + K}) {
          if (ct > c0 && ct < c1) cuts.push_back(ct);
        }
      }
    }
    // The smooth falloff's kink at the inner cone (a cut only: the integrand stays the geometry's).
    if (s.falloff == SpotFalloff::smooth && s.cos_inner > s.cos_outer && s.cos_inner < 1.0) {
      double i0, i1;
      if (kernels::clip_segment_to_cone(o, v, c0, c1, s.position, s.axis, s.cos_inner, i0, i1)) {
        for (double ct : {i0, i1}) {
          if (ct > c0 && ct < c1) cuts.push_back(ct);
        }
      }
    }
    for (double k : {-100.0, -10.0, -3.0, -1.0, -0.3, 0.0, 0.3, 1.0, 3.0, 10.0, 100.0}) {
      const double ct = fr.t0 + k * fr.h;
      if (ct > c0 && ct < c1) cuts.push_back(ct);
    }
    if (st[c] > 0.0) {
      for (double k : {1.0, 4.0, 16.0}) {
        if (c0 + k / st[c] < c1) cuts.push_back(c0 + k / st[c]);
      }
    }
    cuts.push_back(c1);
    std::sort(cuts.begin(), cuts.end());
    double sum = 0.0;
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      if (cuts[i + 1] > cuts[i]) sum += quad::gauss_kronrod(f, cuts[i], cuts[i + 1], 1e-12, 1e-300, 4000).value;
    }
    out[c] = checked_product("spot.intensity", s.intensity[c], sum / fr.h, fr.h);
  }
  return out;
}

inline Rgb inscatter_spot_custom_clipped(const Medium& m, const SpotLight& s, glm::dvec3 o, glm::dvec3 v, double c0,
                                         double c1) {
  s.validate();
  validate_ray(o, v, c0, c1);
  const detail::SpotFrame fr = detail::spot_frame(s, o, v);
  const double h = fr.h;
  const detail::RuleFalloff rf = detail::spot_rule_falloff(s);
  if (!s.plain()) {
    // Another attenuation or a finite range: the pieces within the lit radius, split at the kink
    // (kernels/spot_inscatter.h), each by the rule with the factor A(r) r².
    double d[4];
    const bool inf = std::isinf(c1);
    const int np = kernels::spot_range_pieces(h, s.lit_radius(), s.kink_radius(), c0 - fr.t0,
                                              inf ? HUGE_VAL : c1 - fr.t0, inf, d[0], d[1], d[2], d[3]);
    const Rgb st = m.sigma_t();
    Rgb out(0.0);
    for (int k = 0; k < np; ++k) {
      const double da = d[k], db = d[k + 1];
      const bool b_inf = std::isinf(db);
      // The segment's own Δt where a piece keeps both of its ends (exact for fp32 inputs).
      const double dt = np == 1 && da == c0 - fr.t0 && !b_inf && db == c1 - fr.t0 ? c1 - c0 : db - da;
      const double ra = kernels::media_hypot(h, da);
      for (int c = 0; c < 3; ++c) {
        const double ea = std::exp(-st[c] * ((fr.t0 + da) + ra));
        if (ea == 0.0 || s.intensity[c] == 0.0) continue;
        out[c] += checked_product("spot.intensity", s.intensity[c],
                                  ea * detail::spot_custom_integral(m, c, fr, s.cos_outer, rf.cos_full, rf.n, s.nodes,
                                                                    da, db, dt, b_inf, st[c] * h, s.attenuation),
                                  h);
      }
    }
    return out;
  }
  const double da = c0 - fr.t0, db = c1 - fr.t0;
  const bool b_inf = std::isinf(c1);
  const double ra = kernels::media_hypot(h, da);
  const Rgb st = m.sigma_t();
  Rgb out(0.0);
  for (int c = 0; c < 3; ++c) {
    const double ea = std::exp(-st[c] * (c0 + ra));
    if (ea == 0.0 || s.intensity[c] == 0.0) continue;
    const double integral = detail::spot_custom_integral(m, c, fr, s.cos_outer, rf.cos_full, rf.n, s.nodes, da, db,
                                                         c1 - c0, b_inf, st[c] * h);
    out[c] = checked_product("spot.intensity", s.intensity[c], ea * integral, h);
  }
  return out;
}

inline Rgb inscatter_spot(const MediumLut& lut, const SpotLight& s, glm::dvec3 o, glm::dvec3 v, double t_a,
                          double t_b) {
  s.validate();
  check_point_segment(lut.medium(), s.position, s.min_distance, o, v, t_a, t_b);
  double c0, c1;
  if (!kernels::clip_segment_to_cone(o, v, t_a, t_b, s.position, s.axis, s.cos_outer, c0, c1) || !(c1 > c0)) {
    return Rgb(0.0);
  }
  if (s.falloff == SpotFalloff::smooth) {
    return detail::spot_smooth_inscatter(lut.medium(), s, o, v, c0, c1, [&](double a, double b) {
      return detail::spot_full_power_piece(lut, s, o, v, a, b);
    });
  }
  if (!s.plain()) {
    if (s.falloff == SpotFalloff::none) {
      fail("spot.attenuation", double(static_cast<int>(s.attenuation.kind)),
           "falloff none with an attenuation other than inverse_square (or a finite range) needs a PointLightTable "
           "(inscatter_spot(const PointLightTable&, ...))");
    }
    return inscatter_spot_custom_clipped(lut.medium(), s, o, v, c0, c1);
  }
  if (s.falloff == SpotFalloff::none) return detail::spot_full_power_piece(lut, s, o, v, c0, c1);
  const Medium& m = lut.medium();
  const detail::SpotFrame fr = detail::spot_frame(s, o, v);
  const double h = fr.h;
  const double da = c0 - fr.t0, db = c1 - fr.t0;
  const bool b_inf = std::isinf(c1);
  const double ra = kernels::media_hypot(h, da);
  const double rb = b_inf ? HUGE_VAL : kernels::media_hypot(h, db);
  const double ya = kernels::point_y(da, ra, h);
  const double yb = b_inf ? HUGE_VAL : kernels::point_y(db, rb, h);
  const Rgb st = m.sigma_t();
  Rgb out(0.0);

  if (s.falloff == SpotFalloff::custom) return inscatter_spot_custom_clipped(m, s, o, v, c0, c1);

  // Fixed falloff: three tails per endpoint.
  if (lut.layers() < 3) fail("lut.layers", double(lut.layers()), "the fixed spotlight falloff needs a 3-layer table");
  const int nt = lut.channels();
  const double wp = lut.peak_width(), wb = lut.back_peak_width(), wz = lut.depth_width();
  const double xa = kernels::point_lut_x_from_y(ya, wp, wb);
  const double xbv = b_inf ? 1.0 : kernels::point_lut_x_from_y(yb, wp, wb);
  const double inv = 1.0 / (1.0 - s.cos_outer);
  std::vector<double> r1(static_cast<std::size_t>(nt)), rs(static_cast<std::size_t>(nt)), rc(static_cast<std::size_t>(nt));
  for (int c = 0; c < 3; ++c) {
    const double u = st[c] * h;
    double val[2] = {0.0, 0.0}, mag[2] = {0.0, 0.0};
    for (int e = 0; e < 2; ++e) {
      if (e == 1 && b_inf) break;
      const double y = e == 0 ? ya : yb, x = e == 0 ? xa : xbv;
      const double ee = std::exp(-st[c] * (e == 0 ? c0 + ra : c1 + rb));
      if (ee == 0.0) continue;
      const double z = kernels::point_lut_z_from_uy(u, y, wz);
      lut.lookup(lut_layer_one, x, z, r1.data());
      lut.lookup(lut_layer_sin, x, z, rs.data());
      lut.lookup(lut_layer_cos, x, z, rc.data());
      double s1 = 0, ss = 0, sc = 0, a1 = 0, as = 0, ac = 0;
      for (int i = 0; i < nt; ++i) {
        const double sg = m.terms()[std::size_t(i)].sigma_s[c];
        const std::size_t k = std::size_t(i);
        s1 += sg * r1[k], ss += sg * rs[k], sc += sg * rc[k];
        a1 += sg * std::abs(r1[k]), as += sg * std::abs(rs[k]), ac += sg * std::abs(rc[k]);
      }
      const double fe = ee * kernels::point_lut_envelope(u, y, wz) * inv;
      val[e] = kernels::spot_fixed_endpoint(fe, fr.av, fr.aw, s.cos_outer, s1, ss, sc, a1, as, ac, mag[e]);
    }
    double l;
    if (!kernels::spot_fixed_combine(val[0], mag[0], val[1], mag[1], lut.conditioning_limit(), l)) {
      // Ill-conditioned (grazing the cone edge, or a short segment): the custom rule with N = 1.
      const double ea = std::exp(-st[c] * (c0 + ra));  // 0: so is the integrand (and u may be huge)
      l = ea == 0.0 ? 0.0
                    : ea * detail::spot_custom_integral(m, c, fr, s.cos_outer, 1.0, 1.0, s.nodes, da, db, c1 - c0,
                                                        b_inf, u);
    }
    out[c] = checked_product("spot.intensity", s.intensity[c], l, h);
  }
  return out;
}

inline Rgb inscatter_spot(const PointLightTable& table, const SpotLight& s_in, glm::dvec3 o, glm::dvec3 v, double t_a,
                          double t_b) {
  SpotLight s = s_in;
  s.range = table.range();
  s.validate();
  validate_ray(o, v, t_a, t_b);
  const Attenuation& ta = table.attenuation();
  if (ta.kind != s.attenuation.kind || ta.A != s.attenuation.A || ta.B != s.attenuation.B || ta.C != s.attenuation.C ||
      ta.D != s.attenuation.D) {
    fail("spot.attenuation", double(static_cast<int>(s.attenuation.kind)),
         "differs from the PointLightTable's (built for " + std::string(to_string(ta.kind)) + ")");
  }
  double c0, c1;
  if (!kernels::clip_segment_to_cone(o, v, t_a, t_b, s.position, s.axis, s.cos_outer, c0, c1) || !(c1 > c0)) {
    return Rgb(0.0);
  }
  double t0, h;
  kernels::point_light_geometry(o, v, s.position, t0, h);
  h = clamped_light_distance(h, s.position, o, s.min_distance, "spot");
  auto full_power = [&](double a, double b) { return table.lookup_segment(s.intensity, h, t0, a, b); };
  if (s.falloff == SpotFalloff::none) return full_power(c0, c1);
  if (s.falloff == SpotFalloff::smooth) return detail::spot_smooth_inscatter(table.medium(), s, o, v, c0, c1, full_power);
  // fixed (N = 1) and custom: the custom rule with the attenuation factor and the table's range.
  if (s.falloff == SpotFalloff::fixed) {
    s.falloff = SpotFalloff::custom;
    s.power = 1.0;
  }
  return inscatter_spot_custom_clipped(table.medium(), s, o, v, c0, c1);
}

inline Rgb detail::spot_full_power_piece(const MediumLut& lut, const SpotLight& s, glm::dvec3 o, glm::dvec3 v,
                                         double a, double b) {
  if (s.plain()) {
    PointLight p;
    p.position = s.position;
    p.intensity = s.intensity;
    p.min_distance = s.min_distance;
    return inscatter_point(lut, p, o, v, a, b);
  }
  SpotLight hard = s;
  hard.falloff = SpotFalloff::custom;
  hard.power = 0.0;
  return inscatter_spot_custom_clipped(lut.medium(), hard, o, v, a, b);
}

}  // namespace media

#endif  // MEDIA_SPOT_H
