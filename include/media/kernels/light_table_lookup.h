// SPDX-License-Identifier: Apache-2.0
// The point-light table's lookup (media/tables/point_light_table.h, the "flexible path" of docs/design.md §4.3):
// one source for the C++ PointLightTable::lookup_segment (double) and the Vulkan renderer (GLSL,
// fp32; src/vulkan/shaders/volume_light.glsl).  The table's build (the tails, λ and its
// derivatives) stays in C++; what a lookup needs is here:
//   - the shape (LightTableShape: radii, column warp, row blocks, the attenuation, σ_t per
//     channel, offsets into the flat data), unpacked on the GPU from gpu::GpuLightTable
//     (media/gpu_structs.h) by light_table_shape_unpack;
//   - the row of a ray (light_table_row: η, ρ, the chord, the 4-point Lagrange stencil in the row
//     coordinate), the point of an endpoint (light_table_point: p = x + r, Δp to the exit, q, s,
//     the cell and the piece), λ there (light_table_lambda: Hermite in s per cell, Lagrange
//     across the rows, and the kink term's log T), the closed-form Gauss-2 prefactor Π
//     (light_table_prefactor, with light_table_exp_moments and light_table_smooth_factor for
//     every attenuation model), the endpoint term e^{−σ_t (t + r)} T = e^{λ − σ_t (t + r)} Π
//     (+ e^{log T_kink − σ_t (t + r + Δp)} before a kink), and the segment (light_table_segment).
// The table's data are read through a hook, as kernels/point_inscatter.h reads the medium:
//   - C++: a callable data(int index) → value, passed as the first argument;
//   - GLSL: the including shader defines  float media_light_table_data(int index);
// Data layout (PointLightTable::pack_gpu writes it, the C++ table stores the same in double):
//   coefficients of block b at coef_offset[b] + ((row · (N − 1) + cell) · 3 + channel) · 4 + k,
//   λ = Σ_k c_k a^k on the cell (a ∈ [0, 1]); the inner block's kink values (log T at the kink
//   nodes) at kink_offset + (row · 2 + k) · 3 + channel, k = 0 (q = −ρ), 1 (q = +ρ).
//
// ---- fp32 (GLSL) error analysis -------------------------------------------------------------------
// ε = 2^-24.  Vulkan's precision: +, −, · correctly rounded; x/y 2.5 ulp; exp(x) 3 + 2|x| ulp;
// log(x) 3 ulp outside [0.5, 2], 2^-21 absolute inside; sqrt as 1/inversesqrt (2 ulp + 1).
// 1. The moments m_k(z) = ∫_0^1 t^k e^{−zt} dt, k = 0 … 4, of the Gauss-2 rule.  The C++ table
//    used to take them from the Maclaurin series below z = 0.2 and the upward recurrence
//    m_k = (k m_{k−1} − e^{−z})/z above: the recurrence amplifies the relative error of m_0 by
//    A_k(z) = k! m_0/(z^k m_k) (the product of k m_{k−1}/(z m_k) over the steps) — 3.2e3 for m_3
//    and 1.5e4 for m_4 at z = 0.2 (≈ 1e-3 in fp32) — and the series, an alternating sum, loses
//    Σ|terms|/m_k (e^z-like: at z = 2 the fp32 series of degree 14 still errs by 24ε on m_3).
//    Here both precisions use, below z = 6, the DOWNWARD recurrence
//        m_{k−1} = (z m_k + e^{−z})/k,   started at k = K with m_K ≈ e^{−z}/(K + 1):
//    a sum of two positive terms, so the relative error of m_{k−1} is at most the larger of
//    m_k's and e^{−z}'s plus this step's ≤ 3.5 roundings (1 mul, 1 add, 1 division), never
//    amplified; the start's relative error (< 1: e^{−z}/(K + 1) ≤ m_K ≤ 1/(K + 1)) is damped by
//    z m_k/(k m_{k−1}) ≤ z/k per step, to ≤ 4! z^{K−4}/K! at m_4: K = 10, 14, 28 in fp32 for
//    z below 0.25, 1, 6 (≤ 1.6e-9, 0.03ε), K = 16, 22, 40 in double (≤ 7e-18).  At and above
//    z = 6 the upward recurrence, whose amplification there is A_4(6) = 1.4 and falls towards 1
//    as z grows (m_k → k!/z^{k+1}).  So for every z ≥ 0: relative error of each m_k
//    ≤ ρ_m = δ_exp(z) + 3.5 · 6 ε below 6 (six steps can stack before the damping, z/k ≥ 1/2,
//    wins), ≤ 1.4 (δ_exp + 4 · 3.5 ε) above; δ_exp(z) = (3 + 2z) · 2ε, e^{−z} entering only
//    through e^{−z}/(k m_{k−1}) ≤ 1 (for large z e^{−z} ≪ k m_{k−1} and its error stops
//    mattering).  Measured against long double (host expf): ≤ 4.5ε for z ∈ [0, 6), ≤ 9.2ε up to
//    z = 20 (the upward path alone: 1.1e5ε at z = 0.1).
// 2. Gauss-2 from the moments: μ_k = m_k/m_0 (ρ_m + 2.5 ulp), V = μ_2 − μ_1² loses at most a
//    factor (μ_2 + μ_1²)/V ≤ 7 (z = 0: 7/12 over 1/12; z → ∞: 3), a = N/V, N = μ_3 − μ_1 μ_2
//    likewise ≤ 5, and a² − 4b ≤ 3; the nodes' and weight's errors follow from these condition
//    numbers (tests/gpu_light_table_test.cpp evaluates the resulting first-order bound with the
//    exact sensitivities ∂Π/∂m_k of each lookup, by central differences in double).
// 3. The coordinates: q = log(p/h) carries ≤ 2^-21 + 3ε|q| absolute, w = q/η (or the piece's
//    linear map) 4ε|w| more, s = atanh(w tanh β)/β (here 0.5 log1p(2y/(1 − y)), dy/dw tanh β)
//    ≤ 2.4 · that + 8ε; idx = (s + 1)/Δs turns δs into δa = δs/Δs (Δs = 2/127: ×63.5).  What
//    the lookup then errs by is |∂λ/∂s| δs — λ's own slope, NOT T's: Π is evaluated at the exact
//    p, so the steep parts of T (the extinction, the exit) cost nothing here.  Likewise the row
//    coordinate: |∂λ/∂y| δy, δy ≤ (rows − 1)(8ε + the η error).
// 4. λ itself: the stored coefficients are fp32 (relative ε each) and the Hermite/Lagrange sums
//    add ≤ 7 roundings: δλ ≤ 8ε Σ_rows |w_j| Σ_k |c_jk|, plus the weights' 6ε.
// 5. The exit: Δp_exit = (X − x)(1 + (X + x)/(R + r)) with X = √(R² − h²) from fp32 R and h
//    (δX ≤ εR²/X + 2εX) — near the exit a relative error 2εX/(X − x); this is the input's own
//    conditioning (x = t − t0 carries ε|t| already) and shows up only where the endpoint term is
//    small.  Before a kink, Δp = p_end − p likewise (δ ≤ 3ε p_end).
// 6. The exponent λ − σ_t (t + r): absolute error δλ + ε(|λ| + 3σ_t (|t0| + |x| + r)), times exp's
//    3 + 2|arg| ulp: the usual ≈ ε σ_t (t + r) of every fp32 in-scatter (kernels/point_inscatter.h).
// tests/gpu_light_table_test.cpp sums 1 … 6 per endpoint (with the exact sensitivities of λ and
// Π from the double kernel on the same packed data) and bounds a segment by
// (E_a η_a + E_b η_b)/(E_a − E_b), E = the endpoint terms, η their relative bounds.
#ifndef MEDIA_KERNELS_LIGHT_TABLE_LOOKUP_H
#define MEDIA_KERNELS_LIGHT_TABLE_LOOKUP_H

#include "prelude.h"
#include "attenuation.h"

#ifdef __cplusplus
#include <type_traits>
#include <glm/vec4.hpp>
// A struct templated on Real in C++, a plain struct in GLSL; MEDIA_LT(T) names it in both.
#define MEDIA_LT_STRUCT(name) template <typename Real> struct name
#define MEDIA_LT(name) name<Real>
#define MEDIA_LT_IN(T) const T&
// Functions reading the table's data: a callable `data` in C++, the shader's hook in GLSL.
#define MEDIA_LT_DATA_KERNEL template <typename Real, typename Data> inline
#define MEDIA_LT_DATA_PARAM Data&& data,
#define MEDIA_LT_DATA_ARG data,
#define MEDIA_LT_FETCH(i) Real(data(i))
#define MEDIA_LT_VEC4 glm::vec<4, Real>
#define MEDIA_LT_IVEC4 glm::ivec4
#else
#define MEDIA_LT_STRUCT(name) struct name
#define MEDIA_LT(name) name
#define MEDIA_LT_IN(T) T
#define MEDIA_LT_DATA_KERNEL
#define MEDIA_LT_DATA_PARAM
#define MEDIA_LT_DATA_ARG
#define MEDIA_LT_FETCH(i) media_light_table_data(i)
#define MEDIA_LT_VEC4 vec4
#define MEDIA_LT_IVEC4 ivec4
float media_light_table_data(int index);
#endif

MEDIA_BEGIN_KERNELS

#ifdef __cplusplus
// Whether the kernel runs in fp32 (picks the moment recurrence's start, below).
template <typename Real> inline bool light_table_is_fp32(Real) { return std::is_same_v<Real, float>; }
#else
bool light_table_is_fp32(float x) { return true; }
#endif

// What a lookup needs of a table (PointLightTable::shape(), or unpacked from GpuLightTable).
MEDIA_LT_STRUCT(LightTableShape) {
  Real range;          // R: the radius the table spans
  Real range_user;     // R_u ≤ R: lookups are clipped to it
  Real h_min;          // h clamp
  Real kink_radius;    // r1 of a two-block table (the inverse polynomial's clamp radius), else 0
  Real cutoff;         // polynomial with B or C > 0: r0 (A = 0 beyond), else 0
  Real clamp_radius;   // inverse polynomial: where the clamp to 1 ends, if within (0, ∞), else 0
  Real att_a;
  Real att_b;
  Real att_c;
  Real att_d;
  int kind;                // MEDIA_ATTENUATION_*
  int clamped_everywhere;  // 1: the inverse polynomial is clamped to 1 on the whole table
  int columns;             // N (nodes per row)
  int blocks;              // 1, or 2 (rows h < r1 form the inner block)
  Real ds;                 // 2/(N − 1)
  Real beta;               // column warp β (0: none)
  Real tb;                 // tanh β (1 for β = 0)
  Real w_lo;               // inner block: w at the kink nodes
  Real w_hi;
  int i_lo;                // inner block: the kink nodes
  int i_hi;
  MEDIA_VEC3 sigma_t;      // per channel
  int alive[3];            // 1 where σ_s > 0
  int same[3];             // the first channel with the same σ_t (its prefactor is shared)
  int rows[2];             // per block
  Real coord_max[2];       // η_max (outer) or ρ_max (inner)
  Real nu[2];              // row warp
  int coef_offset[2];
  int kink_offset;
};

// A ray's row: h (clamped), η = acosh(R/h), ρ = acosh(r1/h) (inner block), the chord, the row
// stencil.
MEDIA_LT_STRUCT(LightTableRow) {
  Real h;
  Real eta;
  Real rho;
  Real p_exit;   // p at the exit, R + X
  Real x_end;    // X = √(R² − h²), the half chord of the table
  Real x_user;   // X_u, the half chord of the lookup range
  int inner;     // 1 in the inner block
  int block;
  Real y;        // fractional row index in the block
  int j0;        // first stencil row
  int nrows;     // 4 (cubic) or 2 (bilinear)
  Real w[4];     // stencil weights
};

// An endpoint x ∈ [−X, X] of the chord on a row.
MEDIA_LT_STRUCT(LightTablePoint) {
  Real r;        // distance to the light
  Real p;        // x + r = h e^q
  Real dp_exit;  // p_η − p = (X − x) + (R − r)
  Real q;
  Real s;        // column coordinate ∈ [−1, 1]
  int cell;
  Real a;        // position in the cell, [0, 1]
  int piece;     // column piece (inner block: 0, 1, 2 split at the kinks; else 0)
  Real dp;       // Δp to the end of the piece
  Real tr;       // t + r (the path length eye → point → light)
};

// acosh(big/h) for big ≥ h > 0, with log1p so that h → big keeps its digits.
MEDIA_KERNEL Real light_table_acosh_ratio(Real big, Real h) {
  Real d = big - h;
  return media_log1p((d + sqrt(d * (big + h))) / h);
}

// atanh(y) for |y| < 1 (GLSL's atanh has no stated precision): ½ log1p(2y/(1 − y)).
MEDIA_KERNEL Real light_table_atanh(Real y) { return Real(0.5) * media_log1p(Real(2) * y / (Real(1) - y)); }

// The column warp's inverse: s with tanh(βs)/tanh β = w.
MEDIA_KERNEL Real light_table_unwarp(MEDIA_LT_IN(MEDIA_LT(LightTableShape)) shape, Real w) {
  return shape.beta > Real(0) ? light_table_atanh(w * shape.tb) / shape.beta : w;
}

// dq/dw on piece `piece` of a row: one piece [−1, 1] → [−η, η] (outer block); [−1, w_lo] →
// [−η, −ρ], [w_lo, w_hi] → [−ρ, ρ], [w_hi, 1] → [ρ, η] (inner).
MEDIA_KERNEL Real light_table_slope(MEDIA_LT_IN(MEDIA_LT(LightTableShape)) shape, MEDIA_LT_IN(MEDIA_LT(LightTableRow)) row,
                                    int piece) {
  if (row.inner == 0) return row.eta;
  if (piece == 0) return (row.eta - row.rho) / (shape.w_lo + Real(1));
  if (piece == 1) return Real(2) * row.rho / (shape.w_hi - shape.w_lo);
  return (row.eta - row.rho) / (Real(1) - shape.w_hi);
}

MEDIA_KERNEL Real light_table_w_from_q(MEDIA_LT_IN(MEDIA_LT(LightTableShape)) shape, MEDIA_LT_IN(MEDIA_LT(LightTableRow)) row,
                                       Real q) {
  if (row.inner == 0) return q / row.eta;
  if (q <= -row.rho) return Real(-1) + (q + row.eta) / light_table_slope(shape, row, 0);
  if (q <= row.rho) return shape.w_lo + (q + row.rho) / light_table_slope(shape, row, 1);
  return shape.w_hi + (q - row.rho) / light_table_slope(shape, row, 2);
}

// p at the end of piece `piece`: the exit p_η, or the kink's h e^{∓ρ}.
MEDIA_KERNEL Real light_table_p_end(MEDIA_LT_IN(MEDIA_LT(LightTableRow)) row, int piece) {
  if (piece == 2 || row.inner == 0) return row.p_exit;
  return row.h * exp(piece == 0 ? -row.rho : row.rho);
}

MEDIA_KERNEL int light_table_piece_of_cell(MEDIA_LT_IN(MEDIA_LT(LightTableShape)) shape, int inner, int cell) {
  if (inner == 0) return 0;
  return cell < shape.i_lo ? 0 : (cell < shape.i_hi ? 1 : 2);
}

// Fractional row index of row coordinate `coord` in block b: rows uniform in v with
// coord = coord_max v (1 − ν + ν v), v = φ⁻¹(coord/coord_max), φ⁻¹(e) = 2e/(1 − ν + √((1 − ν)² + 4νe)).
MEDIA_KERNEL Real light_table_row_index(MEDIA_LT_IN(MEDIA_LT(LightTableShape)) shape, int b, Real coord) {
  Real e = coord / shape.coord_max[b];
  Real nu = shape.nu[b];
  return Real(2) * e / ((Real(1) - nu) + sqrt((Real(1) - nu) * (Real(1) - nu) + Real(4) * nu * e)) *
         Real(shape.rows[b] - 1);
}

// The stencil of row.y in a block of `rows` rows: 4-point Lagrange (cubic) or linear.
MEDIA_KERNEL void light_table_row_weights(MEDIA_INOUT(MEDIA_LT(LightTableRow)) row, int rows, bool cubic) {
  Real y = row.y;
  row.w[2] = Real(0);
  row.w[3] = Real(0);
  if (!cubic) {
    row.nrows = 2;
    row.j0 = clamp(int(floor(y)), 0, rows - 2);
    Real f = y - Real(row.j0);
    row.w[0] = Real(1) - f;
    row.w[1] = f;
    return;
  }
  row.nrows = 4;
  row.j0 = clamp(int(floor(y)) - 1, 0, rows - 4);
  Real t = y - Real(row.j0);
  row.w[0] = -(t - Real(1)) * (t - Real(2)) * (t - Real(3)) / Real(6);
  row.w[1] = t * (t - Real(2)) * (t - Real(3)) / Real(2);
  row.w[2] = -t * (t - Real(1)) * (t - Real(3)) / Real(2);
  row.w[3] = t * (t - Real(1)) * (t - Real(2)) / Real(6);
}

// The row of a ray at (clamped) distance h, h_min ≤ h < R_u.
MEDIA_KERNEL MEDIA_LT(LightTableRow) light_table_row(MEDIA_LT_IN(MEDIA_LT(LightTableShape)) shape, Real h, bool cubic) {
  MEDIA_LT(LightTableRow) row;
  row.h = h;
  row.inner = shape.blocks > 1 && h < shape.kink_radius ? 1 : 0;
  row.block = row.inner;
  row.eta = light_table_acosh_ratio(shape.range, h);
  row.x_end = sqrt((shape.range - h) * (shape.range + h));
  row.p_exit = shape.range + row.x_end;
  row.x_user = shape.range_user < shape.range ? sqrt((shape.range_user - h) * (shape.range_user + h)) : row.x_end;
  row.rho = row.inner != 0 ? light_table_acosh_ratio(shape.kink_radius, h) : Real(0);
  row.y = light_table_row_index(shape, row.block, row.inner != 0 ? row.rho : row.eta);
  row.j0 = 0;
  row.nrows = 0;
  row.w[0] = Real(0);
  row.w[1] = Real(0);
  light_table_row_weights(row, shape.rows[row.block], cubic);
  return row;
}

// The endpoint x ∈ [−X, X] on a row (t0: the ray's closest approach; t = t0 + x).
MEDIA_KERNEL MEDIA_LT(LightTablePoint) light_table_point(MEDIA_LT_IN(MEDIA_LT(LightTableShape)) shape,
                                                         MEDIA_LT_IN(MEDIA_LT(LightTableRow)) row, Real x, Real t0) {
  MEDIA_LT(LightTablePoint) pt;
  Real h = row.h;
  pt.r = sqrt(h * h + x * x);
  pt.p = x >= Real(0) ? x + pt.r : h * h / (pt.r - x);  // x + r = h e^q without cancellation
  Real X = row.x_end;
  pt.dp_exit = (X - x) * (Real(1) + (X + x) / (shape.range + pt.r));  // (X − x) + (R − r)
  pt.q = log(pt.p / h);
  Real w = clamp(light_table_w_from_q(shape, row, pt.q), Real(-1), Real(1));
  pt.s = clamp(light_table_unwarp(shape, w), Real(-1), Real(1));
  Real idx = (pt.s + Real(1)) / shape.ds;
  pt.cell = min(int(idx), shape.columns - 2);
  pt.a = idx - Real(pt.cell);
  pt.piece = light_table_piece_of_cell(shape, row.inner, pt.cell);
  // Before a kink: Δp ≥ 0 (a point the cell index puts before the kink while its p is rounded
  // past it is AT the kink: Π = 0 and the kink term is all).
  pt.dp = pt.piece == 2 || row.inner == 0 ? pt.dp_exit : max(light_table_p_end(row, pt.piece) - pt.p, Real(0));
  pt.tr = (t0 + x) + pt.r;
  return pt;
}

// m_k(z) = ∫_0^1 t^k e^{−zt} dt, k = 0 … 4, z ≥ 0 (header, item 1); returns e^{−z}.
MEDIA_KERNEL Real light_table_exp_moments(Real z, MEDIA_OUT(Real) m0, MEDIA_OUT(Real) m1, MEDIA_OUT(Real) m2,
                                          MEDIA_OUT(Real) m3, MEDIA_OUT(Real) m4) {
  Real e = exp(-z);
  if (z < Real(6)) {
    // The start K: the damping 4! z^{K−4}/K! at the last z of each range below 0.05ε (fp32)
    // or 1e-17 (double).
    bool f32 = light_table_is_fp32(z);
    int top = z < Real(0.25) ? (f32 ? 10 : 16) : (z < Real(1) ? (f32 ? 14 : 22) : (f32 ? 28 : 40));
    Real m = e / Real(top + 1);
    for (int k = top; k >= 5; --k) m = (z * m + e) / Real(k);
    m4 = m;
    m3 = (z * m4 + e) / Real(4);
    m2 = (z * m3 + e) / Real(3);
    m1 = (z * m2 + e) / Real(2);
    m0 = z * m1 + e;
  } else {
    Real iz = Real(1) / z;
    m0 = (Real(1) - e) * iz;
    m1 = (m0 - e) * iz;
    m2 = (Real(2) * m1 - e) * iz;
    m3 = (Real(3) * m2 - e) * iz;
    m4 = (Real(4) * m3 - e) * iz;
  }
  return e;
}

// 2-point Gauss rule for the weight e^{−z t} on [0, 1] (exact for cubics) from its moments:
// nodes t1 < t2 (the roots of t² − a t + b, a = (μ3 − μ1μ2)/(μ2 − μ1²), b = a μ1 − μ2,
// μ_k = m_k/m_0), weights w1 and 1 − w1.  z = 0: Gauss–Legendre; z → ∞: Gauss–Laguerre.
MEDIA_KERNEL void light_table_gauss2(Real m0, Real m1, Real m2, Real m3, MEDIA_OUT(Real) t1, MEDIA_OUT(Real) t2,
                                     MEDIA_OUT(Real) w1) {
  Real i0 = Real(1) / m0;
  Real mu1 = m1 * i0, mu2 = m2 * i0, mu3 = m3 * i0;
  Real V = mu2 - mu1 * mu1, N = mu3 - mu1 * mu2;
  Real a = N / V, b = a * mu1 - mu2;
  Real d = sqrt(max(a * a - Real(4) * b, Real(0)));
  t2 = Real(0.5) * (a + d);
  t1 = b / t2;  // the smaller root, without cancellation
  w1 = (t2 - mu1) / (t2 - t1);
}

// F(p') = A_s(r') r'/p' at the path coordinate p' of a row (r' = (p' + h²/p')/2,
// Δp'_exit = p_η − p'): A_s is A's smooth branch (1 on the inverse polynomial's clamped piece,
// else the unclamped formula; the polynomial through its factored form (r0 − r)(B + C(r + r0))
// with R − r = Δp'_exit (1 − h²/(p_η p'))/2, no cancellation at the cut-off, the windowed
// inverse square likewise through r0 − r); and d log F/dp'.
MEDIA_KERNEL Real light_table_smooth_factor(MEDIA_LT_IN(MEDIA_LT(LightTableShape)) shape, Real h, Real p_exit,
                                            bool clamped, Real pp, Real dpp_exit, MEDIA_OUT(Real) dlogf) {
  Real hp = h / pp;
  Real r = Real(0.5) * pp * (Real(1) + hp * hp);
  Real a = Real(1), dla = Real(0);  // A_s(r'), d log A_s/dr
  if (shape.kind == MEDIA_ATTENUATION_INVERSE_SQUARE) {
    a = Real(1) / (r * r);
    dla = Real(-2) / r;
  } else if (shape.kind == MEDIA_ATTENUATION_POLYNOMIAL) {
    if (shape.att_b == Real(0) && shape.att_c == Real(0)) {
      a = Real(1) - shape.att_a;
    } else {
      Real r_minus = Real(0.5) * dpp_exit * (Real(1) - h * h / (p_exit * pp));  // R − r'
      a = ((shape.cutoff - shape.range) + r_minus) * (shape.att_b + shape.att_c * (r + shape.cutoff));
      dla = -(shape.att_b + Real(2) * shape.att_c * r) / a;
    }
  } else if (shape.kind == MEDIA_ATTENUATION_WINDOWED_INVERSE_SQUARE) {
    // The window (1 − (r/a)⁴)/r², a = cutoff, through a − r' = (a − R) + (R − r') as the
    // polynomial's (no cancellation at the range); d log/dr = −4q³/(a (1 − q⁴)) − 2/r.
    Real r_minus = Real(0.5) * dpp_exit * (Real(1) - h * h / (p_exit * pp));  // R − r'
    Real q = r / shape.cutoff;
    Real win = attenuation_window_gap(r, shape.cutoff, (shape.cutoff - shape.range) + r_minus);
    a = win / (r * r);
    dla = (win > Real(0) ? Real(-4) * q * q * q / (shape.cutoff * win) : Real(0)) - Real(2) / r;
  } else if (shape.kind == MEDIA_ATTENUATION_INVERSE_POLYNOMIAL) {
    if (!clamped && shape.clamped_everywhere == 0) {
      Real poly = shape.att_a + r * (shape.att_b + shape.att_c * r);
      a = Real(1) / poly + shape.att_d;
      dla = -(shape.att_b + Real(2) * shape.att_c * r) / (poly * (Real(1) + shape.att_d * poly));
    }
  }
  // dr'/dp' = (1 − h²/p'²)/2, d log(r'/p')/dp' = −2h²/(p'(p'² + h²)).
  dlogf = dla * Real(0.5) * (Real(1) - hp * hp) - Real(2) * hp * hp / (pp * (Real(1) + hp * hp));
  return a * Real(0.5) * (Real(1) + hp * hp);
}

// Π on a piece at a point with p = h e^q, Δp = p_end − p, Δp_exit = p_η − p, for σ = σ_t,c:
//   Π = Δp (1 − e^{−σΔp})/(σΔp) Σ_k w_k F(p + Δp t_k),
// the 2-point rule of the weight e^{−σ y} on [0, Δp] for ∫ F e^{−σ y} dy over the rest of the
// piece (media/tables/point_light_table.h, "What is tabulated").
MEDIA_KERNEL Real light_table_prefactor(MEDIA_LT_IN(MEDIA_LT(LightTableShape)) shape, Real h, Real p_exit, bool clamped,
                                        Real p, Real dp, Real dp_exit, Real sigma) {
  Real m0, m1, m2, m3, m4;
  light_table_exp_moments(sigma * dp, m0, m1, m2, m3, m4);
  Real t1, t2, w1;
  light_table_gauss2(m0, m1, m2, m3, t1, t2, w1);
  Real y1 = dp * t1, y2 = dp * t2;
  Real dl;
  Real f1 = light_table_smooth_factor(shape, h, p_exit, clamped, p + y1, dp_exit - y1, dl);
  Real f2 = light_table_smooth_factor(shape, h, p_exit, clamped, p + y2, dp_exit - y2, dl);
  return (w1 * f1 + (Real(1) - w1) * f2) * (dp * m0);
}

// λ of channel c at the point (cell, a, piece) of a row, and (inner block, pieces 0 and 1) the
// interpolated log T at the piece's kink in `kink` (0 otherwise).
MEDIA_LT_DATA_KERNEL Real light_table_lambda(MEDIA_LT_DATA_PARAM MEDIA_LT_IN(MEDIA_LT(LightTableShape)) shape,
                                             MEDIA_LT_IN(MEDIA_LT(LightTableRow)) row, int cell, Real a, int piece,
                                             int c, bool cubic, MEDIA_OUT(Real) kink) {
  int cells = shape.columns - 1;
  int base = shape.coef_offset[row.block];
  bool has_kink = row.inner != 0 && piece < 2;
  Real lam = Real(0);
  kink = Real(0);
  for (int k = 0; k < row.nrows; ++k) {
    int j = row.j0 + k;
    int o = base + ((j * cells + cell) * 3 + c) * 4;
    Real c0 = MEDIA_LT_FETCH(o), c1 = MEDIA_LT_FETCH(o + 1), c2 = MEDIA_LT_FETCH(o + 2), c3 = MEDIA_LT_FETCH(o + 3);
    Real v = cubic ? c0 + a * (c1 + a * (c2 + a * c3)) : c0 + a * (c1 + c2 + c3);
    lam += row.w[k] * v;
    if (has_kink) kink += row.w[k] * MEDIA_LT_FETCH(shape.kink_offset + (j * 2 + piece) * 3 + c);
  }
  return lam;
}

// e^{−σ_t (t + r)} T(h, x) per channel at the endpoint x of the (clamped) chord, t = t0 + x:
// T = e^λ Π on the last piece; before a kink T = e^λ Π + e^{−σ_t Δp} T(kink).  Dead channels 0.
MEDIA_LT_DATA_KERNEL MEDIA_VEC3 light_table_endpoint(MEDIA_LT_DATA_PARAM MEDIA_LT_IN(MEDIA_LT(LightTableShape)) shape,
                                                     MEDIA_LT_IN(MEDIA_LT(LightTableRow)) row, Real x, Real t0,
                                                     bool cubic) {
  MEDIA_VEC3 out_v = MEDIA_VEC3(Real(0));
  MEDIA_LT(LightTablePoint) pt = light_table_point(shape, row, x, t0);
  if (!(pt.dp_exit > Real(0))) return out_v;
  bool clamped = row.inner != 0 && pt.piece == 1;
  bool has_kink = row.inner != 0 && pt.piece < 2;
  MEDIA_VEC3 pis = MEDIA_VEC3(Real(0));
  for (int c = 0; c < 3; ++c) {
    if (shape.alive[c] == 0) continue;
    Real kink;
    Real lam = light_table_lambda(MEDIA_LT_DATA_ARG shape, row, pt.cell, pt.a, pt.piece, c, cubic, kink);
    int sc = shape.same[c];
    pis[c] = sc != c && shape.alive[sc] != 0
                 ? pis[sc]
                 : light_table_prefactor(shape, row.h, row.p_exit, clamped, pt.p, pt.dp, pt.dp_exit, shape.sigma_t[c]);
    // The exponents combined (each ≤ 0 up to λ).
    Real v = exp(lam - shape.sigma_t[c] * pt.tr) * pis[c];
    if (has_kink) v += exp(kink - shape.sigma_t[c] * (pt.tr + pt.dp));
    out_v[c] = v;
  }
  return out_v;
}

// The in-scatter per unit intensity over t ∈ [t_begin, t_end] of a ray passing the light at
// distance h (unclamped; clamped here to h_min) at t = t0, within the lookup range:
// max(0, E(x_a) − E(x_b)) per channel, x clipped to the chord [−X_u, X_u].  t_end may be +∞ (C++).
MEDIA_LT_DATA_KERNEL MEDIA_VEC3 light_table_segment(MEDIA_LT_DATA_PARAM MEDIA_LT_IN(MEDIA_LT(LightTableShape)) shape,
                                                    Real h, Real t0, Real t_begin, Real t_end, bool cubic) {
  MEDIA_VEC3 out_v = MEDIA_VEC3(Real(0));
  if (!(t_end > t_begin) || !(h < shape.range_user) || !(h >= Real(0))) return out_v;
  Real he = max(h, shape.h_min);
  MEDIA_LT(LightTableRow) row = light_table_row(shape, he, cubic);
  Real xa = clamp(t_begin - t0, -row.x_user, row.x_user), xb = clamp(t_end - t0, -row.x_user, row.x_user);
  if (!(xb > xa)) return out_v;
  MEDIA_VEC3 va = light_table_endpoint(MEDIA_LT_DATA_ARG shape, row, xa, t0, cubic);
  MEDIA_VEC3 vb = light_table_endpoint(MEDIA_LT_DATA_ARG shape, row, xb, t0, cubic);
  for (int c = 0; c < 3; ++c) out_v[c] = shape.alive[c] != 0 ? max(Real(0), va[c] - vb[c]) : Real(0);
  return out_v;
}

// The shape from its GPU encoding, the members of media/gpu_structs.h GpuLightTable in order
// (this file includes no struct of its own, so that it stays a self-contained kernel):
//   light_table_shape_unpack(g.radii, g.att, g.att_radii, g.columns, g.kink_w, g.sigma_t, g.blocks,
//                            g.config, g.rows, g.offsets, g.alive, g.same)
MEDIA_KERNEL MEDIA_LT(LightTableShape) light_table_shape_unpack(MEDIA_LT_VEC4 radii, MEDIA_LT_VEC4 att,
                                                                MEDIA_LT_VEC4 att_radii, MEDIA_LT_VEC4 columns,
                                                                MEDIA_LT_VEC4 kink_w, MEDIA_LT_VEC4 sigma_t,
                                                                MEDIA_LT_VEC4 blocks, MEDIA_LT_IVEC4 config,
                                                                MEDIA_LT_IVEC4 rows, MEDIA_LT_IVEC4 offsets,
                                                                MEDIA_LT_IVEC4 alive, MEDIA_LT_IVEC4 same) {
  MEDIA_LT(LightTableShape) s;
  s.range = Real(radii.x);
  s.range_user = Real(radii.y);
  s.h_min = Real(radii.z);
  s.kink_radius = Real(radii.w);
  s.att_a = Real(att.x);
  s.att_b = Real(att.y);
  s.att_c = Real(att.z);
  s.att_d = Real(att.w);
  s.cutoff = Real(att_radii.x);
  s.clamp_radius = Real(att_radii.y);
  s.ds = Real(columns.x);
  s.beta = Real(columns.y);
  s.tb = Real(columns.z);
  s.w_lo = Real(kink_w.x);
  s.w_hi = Real(kink_w.y);
  s.sigma_t = MEDIA_VEC3(Real(sigma_t.x), Real(sigma_t.y), Real(sigma_t.z));
  s.coord_max[0] = Real(blocks.x);
  s.nu[0] = Real(blocks.y);
  s.coord_max[1] = Real(blocks.z);
  s.nu[1] = Real(blocks.w);
  s.kind = config.x;
  s.columns = config.y;
  s.blocks = config.z;
  s.clamped_everywhere = config.w;
  s.rows[0] = rows.x;
  s.rows[1] = rows.y;
  s.i_lo = rows.z;
  s.i_hi = rows.w;
  s.coef_offset[0] = offsets.x;
  s.coef_offset[1] = offsets.y;
  s.kink_offset = offsets.z;
  s.alive[0] = alive.x;
  s.alive[1] = alive.y;
  s.alive[2] = alive.z;
  s.same[0] = same.x;
  s.same[1] = same.y;
  s.same[2] = same.z;
  return s;
}

MEDIA_END_KERNELS

#endif  // MEDIA_KERNELS_LIGHT_TABLE_LOOKUP_H
