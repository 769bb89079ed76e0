// SPDX-License-Identifier: Apache-2.0
// The bake of the medium-only point/spot table (media/tables/medium_lut.h; parameterisation and edge
// limits: kernels/point_light.h), one source for both bakes:
//   - MediumLut::build (lut/medium_lut.cpp, double) takes the column geometry, the finest panel
//     scales, the nodes and the edge values from here, and shares each column's nodes across
//     its rows (the phase values once per column, one exp per node and row);
//   - the GPU bake (src/vulkan/shaders/medium_bake.comp, float; VolumetricContext::create_medium
//     of a Medium) evaluates point_tail_texel per texel: the same panels with that texel's own u
//     (u_min = u_max = u), a fixed bound of MEDIA_POINT_TAIL_PANELS panels per end.
//
// The tail T_w(u, y) = ∫_0^Θ p(−sin ξ′) w(ξ′) e^{−u D(φ)} dφ over the offset φ = ξ′ − ξ(y) ∈ [0, Θ],
// Θ = 2 atan(1/y), D(φ) = y(ξ′) − y = sin(φ/2)/(sin(θ/2) sin(Θ/2)), θ = Θ − φ, is integrated by
// 8-point Gauss–Legendre on panels geometric (ratio 3) from each end of [0, Θ] to its middle
// Θ/2: [0, a0], [a0, 3a0], [3a0, 9a0], … (lut/medium_lut.cpp's ColumnRule has the reasoning and
// the measured ≲ 1e-10 rule error).  Nodes with u D > 60 add nothing (e^{−60} ≈ 1e-26).
//
// The phase function is a hook: in C++ a callable `phase(mu)` (the first argument), in GLSL a
// function `float media_point_tail_phase(float mu)` the including shader defines (the term it
// bakes).
#ifndef MEDIA_KERNELS_POINT_TAIL_H
#define MEDIA_KERNELS_POINT_TAIL_H

#include "point_inscatter.h"  // gauss_legendre8
#include "point_light.h"
#include "prelude.h"

// Panels per end of the GPU rule: with ratio 3, 3^31 ≈ 6e14 spans every finest scale the
// documented domain needs (φ_0 ≳ 1e-10 Θ at 16384 rows, θ_0 = min(w_b, u/10)); a start below
// Θ/2 · 3^{1 − 32} is raised to it, which moves less than 1e-14 Θ p of the integral.
#define MEDIA_POINT_TAIL_PANELS 32
// u D above this adds nothing: e^{−60} ≈ 1e-26 of a node's weight.
#define MEDIA_POINT_TAIL_EXP_CUT 60.0

MEDIA_BEGIN_KERNELS

// A column's constants: Θ = 2 atan(1/y) (formed as 2 atan2(1, y): y = ∞ gives 0), α_y = ξ(y) + π/2
// = 2 atan y and sin(Θ/2).
MEDIA_KERNEL void point_tail_column(Real y, MEDIA_OUT(Real) big_theta, MEDIA_OUT(Real) alpha_y,
                                    MEDIA_OUT(Real) s_half) {
#ifdef __cplusplus
  big_theta = Real(2) * atan2(Real(1), y);
#else
  big_theta = 2.0 * atan(1.0, y);
#endif
  alpha_y = Real(2) * atan(y);
  s_half = sin(Real(0.5) * big_theta);
}

// The finest panel at each end for rows u ∈ [u_min, u_max] (u_min: the smallest positive u, 0
// where there is none): φ_0 = min((α_y + 2w)/2, 1/(u_max (1 + y²)), Θ/2) — the exponential's decay
// scale and the forward lobe — and θ_0 = min(w_b, u_min/10), the backward lobe and the
// e^{−2u/θ} onset (below θ_0 the exponential is ≤ e^{−20}).  θ_0 is not floored nor clamped here
// (each bake applies its own floor, then min(·, Θ/2)).
MEDIA_KERNEL void point_tail_starts(Real y, Real w, Real wb, Real u_min, Real u_max, Real alpha_y, Real half_theta,
                                    MEDIA_OUT(Real) phi0, MEDIA_OUT(Real) theta0) {
  phi0 = Real(0.5) * (alpha_y + Real(2) * w);
  if (u_max > Real(0)) phi0 = min(phi0, Real(1) / (u_max * (Real(1) + y * y)));
  phi0 = min(phi0, half_theta);
  theta0 = wb;
  if (u_min > Real(0)) theta0 = min(theta0, Real(0.1) * u_min);
}

// One node at offset φ (θ = Θ − φ from the backward pole): μ = −sin ξ′ (from the small side of
// whichever pole is nearer: cos(α_y + φ) near the forward one, −cos θ near the backward one), the
// exponent's factor D, and cos ξ′ = sin θ (sin ξ′ = −μ).
MEDIA_KERNEL void point_tail_node(Real phi, Real theta, Real alpha_y, Real half_theta, Real s_half, MEDIA_OUT(Real) mu,
                                  MEDIA_OUT(Real) d, MEDIA_OUT(Real) cos_xi) {
  mu = phi < half_theta ? cos(alpha_y + phi) : -cos(theta);
  d = sin(Real(0.5) * phi) / (sin(Real(0.5) * theta) * s_half);
  cos_xi = sin(theta);
}

// The z = 1 edge (u = ∞, Watson's lemma): R = p w (1 + y)(w_z + y)/(1 + y²), p = p(μ(y)) and w the
// layer's tail weight at ξ(y).
MEDIA_KERNEL Real point_tail_edge_watson(Real p, Real w, Real y, Real wz) {
  return p * w * (Real(1) + y) * (wz + y) / (Real(1) + y * y);
}

// ψ(k) = ∫_0^∞ e^{−kq}/(1 + q)² dq = ∫_0^1 e^{−k s/(1 − s)} ds (s = q/(1 + q)), the x = 1 edge's
// factor R = p(−1) w(π/2) (1 + k) ψ(k), by the panel rule above in s: geometric from s = 0 (the
// decay, scale 1/k) and from σ = 1 − s = 0 (the onset e^{k − k/σ}, scale k).  Each end's first
// panel is [0, min(1/(2k), 1/2)] and [0, min(k/10, 1/2)], floored at 3^{1 − 32}/2 (below, the
// integrand is ≤ e^{−10} or the piece holds ≤ 1e-15).
MEDIA_KERNEL Real point_tail_psi(Real k) {
  Real total = Real(0);
  for (int e = 0; e < 2; ++e) {
    Real a0 = e == 0 ? (k > Real(1) ? Real(0.5) / k : Real(0.5)) : min(Real(0.1) * k, Real(0.5));
    a0 = max(a0, Real(0.5) * pow(Real(3), Real(1 - MEDIA_POINT_TAIL_PANELS)));
    Real lo = Real(0);
    Real hi = a0;
    for (int i = 0; i < MEDIA_POINT_TAIL_PANELS; ++i) {
      Real mid = Real(0.5) * (lo + hi);
      Real hw = Real(0.5) * (hi - lo);
      for (int j = 0; j < 8; ++j) {
        Real node = Real(0);
        Real weight = Real(0);
        gauss_legendre8(hw, j, node, weight);
        Real t = mid + node;
        Real s = e == 0 ? t : Real(1) - t;
        Real sigma = e == 0 ? Real(1) - t : t;
        Real a = k * s / sigma;
        if (a <= Real(MEDIA_POINT_TAIL_EXP_CUT)) total += weight * exp(-a);
      }
      if (hi >= Real(0.5)) break;
      lo = hi;
      hi = min(Real(3) * hi, Real(0.5));
    }
  }
  return total;
}

#ifdef __cplusplus
#define MEDIA_POINT_TAIL_PHASE(mu) phase(mu)
template <typename Real, typename Phase>
inline void point_tail_texel(Phase&& phase, Real u, Real y, Real w, Real wb, Real& t0, Real& t1, Real& t2)
#else
#define MEDIA_POINT_TAIL_PHASE(mu) media_point_tail_phase(mu)
float media_point_tail_phase(float mu);
void point_tail_texel(float u, float y, float w, float wb, out float t0, out float t1, out float t2)
#endif
// The tails T_1, T_sin, T_cos (layers 0, 1, 2) of one phase term at (u, y), y finite, u ≥ 0, by
// the panel rule above with this texel's own finest scales.
{
  Real big_theta = Real(0);
  Real alpha_y = Real(0);
  Real s_half = Real(0);
  point_tail_column(y, big_theta, alpha_y, s_half);
  Real half_theta = Real(0.5) * big_theta;
  Real phi0 = Real(0);
  Real theta0 = Real(0);
  point_tail_starts(y, w, wb, u, u, alpha_y, half_theta, phi0, theta0);
  Real floor0 = half_theta * pow(Real(3), Real(1 - MEDIA_POINT_TAIL_PANELS));
  phi0 = max(phi0, floor0);
  theta0 = min(max(theta0, floor0), half_theta);
  t0 = Real(0);
  t1 = Real(0);
  t2 = Real(0);
  for (int e = 0; e < 2; ++e) {  // e = 0: panels from φ = 0; e = 1: from θ = 0
    Real lo = Real(0);
    Real hi = e == 0 ? phi0 : theta0;
    for (int i = 0; i < MEDIA_POINT_TAIL_PANELS; ++i) {
      Real mid = Real(0.5) * (lo + hi);
      Real hw = Real(0.5) * (hi - lo);
      Real p0 = Real(0);  // the panel's sums, added to the totals once (pairwise: 8 + 64 terms)
      Real p1 = Real(0);
      Real p2 = Real(0);
      for (int j = 0; j < 8; ++j) {
        Real node = Real(0);
        Real weight = Real(0);
        gauss_legendre8(hw, j, node, weight);
        Real s = mid + node;
        Real phi = e == 0 ? s : big_theta - s;
        Real theta = e == 0 ? big_theta - s : s;
        Real mu = Real(0);
        Real d = Real(0);
        Real cos_xi = Real(0);
        point_tail_node(phi, theta, alpha_y, half_theta, s_half, mu, d, cos_xi);
        Real a = u * d;
        if (a <= Real(MEDIA_POINT_TAIL_EXP_CUT)) {
          Real pv = weight * MEDIA_POINT_TAIL_PHASE(mu) * (u > Real(0) ? exp(-a) : Real(1));
          p0 += pv;
          p1 -= pv * mu;
          p2 += pv * cos_xi;
        }
      }
      t0 += p0;
      t1 += p1;
      t2 += p2;
      if (hi >= half_theta) break;
      lo = hi;
      hi = min(Real(3) * hi, half_theta);
    }
  }
}

#ifdef __cplusplus
template <typename Real, typename Phase>
inline void point_tail_texel_r(Phase&& phase, int ix, int iz, int nx, int nz, Real y, Real w, Real wb, Real& r0,
                               Real& r1, Real& r2)
#else
void point_tail_texel_r(int ix, int iz, int nx, int nz, float y, float w, float wb, out float r0, out float r1,
                        out float r2)
#endif
// R = T/F of texel (ix, iz) of an nx × nz table (layers 0, 1, 2) of one phase term, y = the
// column's y (MediumLut::y_from_x; any value for ix = nx − 1, where y = ∞): the x = 1 column and
// the z = 1 row from their limits (kernels/point_light.h), every other texel from
// point_tail_texel at u = point_lut_u_from_zy(z, y, w_z).
{
  Real wz = point_lut_depth_width(w, wb);
  // k = point_lut_k_from_z(z) at z = iz/(nz − 1), with t = z/(1 − z) = iz/(nz − 1 − iz) formed from
  // the integers: 1 − z in float would carry (nz − 1)·2^-24 relative next to the u = ∞ edge
  // (moving u by 4× that), where the double bake's k is exact to 1e-15.
  Real t = Real(iz) / Real(max(nz - 1 - iz, 1));
  Real sk = t * t / (Real(1) + t);
  Real k = sk * sk;
  if (ix == nx - 1) {  // y = ∞: R = p(−1) w(π/2) (1 + k) ψ(k), w(π/2) = 1, 1, 0
    Real k_factor = iz == nz - 1 ? Real(1) : (Real(1) + k) * point_tail_psi(k);
    r0 = MEDIA_POINT_TAIL_PHASE(Real(-1)) * k_factor;
    r1 = r0;
    r2 = Real(0);
  } else if (iz == nz - 1) {  // u = ∞: Watson's lemma
    Real xi = Real(2) * atan(y) - Real(0.5 * MEDIA_PI);
    Real p = MEDIA_POINT_TAIL_PHASE(-sin(xi));
    r0 = point_tail_edge_watson(p, Real(1), y, wz);
    r1 = point_tail_edge_watson(p, sin(xi), y, wz);
    r2 = point_tail_edge_watson(p, cos(xi), y, wz);
  } else {
    Real u = k / (wz + y);  // point_lut_u_from_zy
    Real t0 = Real(0);
    Real t1 = Real(0);
    Real t2 = Real(0);
#ifdef __cplusplus
    point_tail_texel(phase, u, y, w, wb, t0, t1, t2);
#else
    point_tail_texel(u, y, w, wb, t0, t1, t2);
#endif
    Real env = point_lut_envelope(u, y, wz);
    r0 = t0 / env;
    r1 = t1 / env;
    r2 = t2 / env;
  }
}
#undef MEDIA_POINT_TAIL_PHASE

#ifdef __cplusplus
// The float bake's error bound (point_tail_texel_r in fp32 against the exact texel), relative to
// the layer-0 texel R of a term whose phase function has κ = max |d ln p/dμ| over [−1, 1]
// (3|g|/(1 − |g|)² for HG), ε = 2^-24, the float transcendentals (exp, sin, cos, atan, pow)
// within 4 ulp (C++ libm and lavapipe are; the Vulkan spec allows more, a GPU's own driver may
// need its own figure).  Per node, relative: the weight hw·w_k and the node φ = mid ± hw·x_k 3ε
// (the first panel's nodes near 0 cancel, but there u D ≤ 1/2); D from three sines, a product and
// a quotient ≤ 22ε, which the exponential turns into an absolute u D · 22ε ≤ 60 · 22ε = 1320ε
// (the cut-off u D ≤ 60); μ = cos(α_y + φ) or −cos θ within 12ε absolute, so the phase value
// within 16ε (its own formula) + 12κε.  The sum: pairwise per panel, γ_8 + γ_64 ≈ 72ε of the sum
// of the magnitudes, which for every layer is at most the layer-0 sum (|w| ≤ 1: the sin and cos
// layers are held to the layer-0 texel).  The texel's position: u from the row's integers
// (k ≤ 10ε, w_z + y ≤ 6ε: 18ε) and y, w, w_b rounded to float (ε each) move R by ≤ 18ε +
// (2 + κ)ε (R = T/F has logarithmic slopes ≤ 1 in u, and ≤ κ in ln y through p(μ(y))); the
// envelope's quotient 6ε.  So ≤ (72 + 3 + 1320 + 16 + 18 + 2 + 6)ε + 13κε < (1500 + 13κ)ε,
// rounded up to 2000ε for ψ's rule on the x = 1 column and the layers' products.  Measured
// (PointLut.TailKernelMatchesTheBuild): ≤ 0.15 of it.  Strongly peaked lobes (|g| → 1, κ ~
// 3/(1 − |g|)²) are beyond fp32: μ cannot resolve their peak (the bound exceeds 1 at |g| ≳ 0.9993).
inline double point_tail_fp32_bound(double kappa) { return 0x1p-24 * (2000.0 + 13.0 * kappa); }
#endif

MEDIA_END_KERNELS

#endif  // MEDIA_KERNELS_POINT_TAIL_H
