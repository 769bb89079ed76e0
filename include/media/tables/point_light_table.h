// SPDX-License-Identifier: Apache-2.0
// Point-light in-scatter with any attenuation model: the per-light table ("flexible path",
// docs/design.md §4.3) and its adaptive-quadrature reference.  The table's lookups (and its GPU
// packing) are inline here; its build and the reference are compiled in polyvol::lut
// (lut/light_table.cpp), which a program that constructs a PointLightTable links.
//
// ---- The integral -------------------------------------------------------------------------------
// Light of intensity I [power/sr] at P with attenuation A(r) (media/attenuation.h: none, 1/r²,
// the two clamped polynomials), medium with per-channel σ_t and σsp_c(μ) = Σ_i σ_s,i,c p_i(μ)
// = Medium::sigma_s_phase(μ)[c] [1/(length·sr)].  Eye ray o + t v (|v| = 1), closest approach
// t0 = (P − o)·v at distance h, x = t − t0, r = √(h² + x²), μ = −x/r (docs/design.md §3):
//   L_c = I_c ∫ σsp_c(−x/r) A(r) e^{−σ_t,c (t + r)} dt        [radiance].
// The light's range R bounds the lit region (the light volume is closed inside it): the table
// integrates the part of the ray with r ≤ R, |x| ≤ X = √(R² − h²).  Eyes may be outside it.
//
// ---- Variables ----------------------------------------------------------------------------------
// DESIGN's x = h tan ξ makes dt/r² = dξ/h bounded — but only for 1/r²: for A = 1 the ξ-integrand
// is h sec²ξ, which grows by (R/h)² across a row (10⁶ at h = 1e-3 R), beyond any 128 uniform ξ
// samples.  The ξ samples are therefore placed uniformly in the inverse Gudermannian
//   q = gd⁻¹(ξ) = asinh(x/h)   (ξ = atan(sinh q)):  x = h sinh q, r = h cosh q, dt = r dq,
//   p ≡ t + r − t0 = x + r = h e^q,  μ = −tanh q,
// where every model's integrand g(q) = σsp(−tanh q) A(h cosh q) h cosh q changes like e^{k|q|},
// |k| ≤ 3, and  L_c = I_c e^{−σ_t t0} ∫ g(q) e^{−u e^q} dq,  u = σ_t h.
//
// ---- What is tabulated: a scaled tail, the well-conditioned form of the prefix -----------------------
// The prefix P(ξ) = ∫_{−ξ_R}^{ξ} is P_total minus the tail; the tail, scaled as erfcx scales erfc,
//   T(h, q) = ∫_q^{q_R} g(q') e^{−u (e^{q'} − e^{q})} dq'     [1/sr],   q_R = η = acosh(R/h),
// is stored, and a segment is the difference of its two endpoint terms with the exponentials
// combined analytically (e^{−σ_t t0} e^{−u e^q} = e^{−σ_t (t + r)}), both exponents ≤ 0:
//   L_c = I_c [e^{−σ_t (t_a + r_a)} T(h, q_a) − e^{−σ_t (t_b + r_b)} T(h, q_b)].
// This avoids DESIGN §4.3's traps: e^{−σ_t t0} never appears alone (no overflow for t0 → −∞) and
// the light-behind-the-eye case is no difference of two huge prefixes.  Endpoints are clamped
// to the chord (T = 0 at the exit).
//
// T itself spans hundreds of orders of magnitude and has boundary layers where a segment turns
// optically thick, so the table stores λ = log(T/Π) with a closed-form prefactor: the exact tail of
// a smooth stand-in, F(p') e^{−σ_t (p' − p)} over the rest of the chord, by the 2-point Gauss rule
// of the weight e^{−σ_t y} on [0, Δp] (Δp = p_η − p; nodes and weights from its moments; exact for
// F cubic in p'):
//   Π(h, q) = Δp (1 − e^{−σ_tΔp})/(σ_tΔp) Σ_k w_k F(p + Δp t_k),   F(p') = A_s(r') r'/p',
// A_s = A's smooth branch.  Π carries T's zero at the exit, the thin/thick transition in σ_tΔp, the
// exponential h- and s-scalings and the polynomial's zero on the range sphere; λ keeps the phase
// function and F's non-cubic part, smooth in both coordinates.
//
// ---- Table coordinates (uv ↔ (h, ξ) maps in both directions) -----------------------------------------
// Columns: N = xi_samples nodes s_i = −1 + 2i/(N − 1) (both chord ends are nodes: an eye outside
// the sphere reads s = −1 exactly), q = η w(s), w = tanh(βs)/tanh β (β = column_warp = 1: 1.8×
// finer at the chord ends, where the polynomial's r³ term and the exit transitions live);
// s_from_x / x_from_s.
// Rows: η = acosh(R/h) ∈ [0, η_max], η_max = acosh(R/h_min) (eta_from_h / h_from_eta), rows uniform
// in v with η = η_max v (1 − ν + νv) (ν = row_warp = 0.5: 2× finer towards h = R, where grazing
// rays turn thick).  For small h, η ≈ log(2R/h) — log-spaced h; near R, η ≈ √(2(1 − h/R)), which
// removes the square-root singularity of the chord length.
// h clamp: h < h_min (default 1e-3 R) is looked up as the parallel ray at distance h_min (same
// t0, same x-extent) — finite even for 1/r², whose true value diverges like π/h.
// The η = 0 row (h = R, a chord of zero length) is the exact limit λ = log σsp(0); the s = 1
// column (T = 0, a 0/0 limit for λ) is evaluated at 1 − δ, δ = 1e-6, and moved to s = 1 along λ'.
//
// Lookup (one per endpoint): cubic Hermite in s from node values and exact derivatives — ∂_q log T
// = u e^q − g/T from the tail's ODE, ∂_q log Π analytic — and a 4-point Lagrange cubic in v;
// then T = e^λ Π.  The lookup is kernels/light_table_lookup.h, one source with the GPU's
// (lookup_segment runs it in double on data(); pack_gpu() hands the same layout to a shader in
// fp32, where its error analysis lives), and the build's prefactor, smooth factor and Gauss-2
// nodes are that kernel's functions too.  LightTableFilter::bilinear (a GPU texture unit's
// filter) is offered for comparison: linear interpolation errs by Δ²/8 |λ''| per axis, ≈ 3e-5 |∂²λ/∂s²| at Δs = 2/127,
// and ∂²λ/∂s² reaches 1e2 (measured: 1e-2 … 3e-1 max relative error at 128 × 160).
//
// ---- Kinks ----------------------------------------------------------------------------------------
// The inverse polynomial's clamp to 1 at r1 = clamp_radius() makes A only C⁰; a Hermite cell or row
// stencil across it errs by O(Δ²), and in thick media T has a boundary layer of width 1/σ_t before
// it.  When h_min < r1 < R the rows h < r1 form a second block, row coordinate ρ = acosh(r1/h), with
// a three-piece column map whose break nodes are the kinks q = ±ρ, and each piece stores its own
// local tail: T = T_k + e^{−σ_t Δp_k} T(kink), the prefactor of T_k ending at the kink.  The
// polynomial model's only kink is at its cut-off r0, which becomes the range; a range just inside
// it (1 − R/r0 < 1e-3, leaving a boundary layer thinner than a column) is built to r0 and only the
// lookups are clipped to R.
//
// ---- Build ----------------------------------------------------------------------------------------
// Backward recurrence T_i = C_i + e^{−Z_i} T_{i+1} (all terms positive, e^{−Z} ≤ 1), per cell
//   C_i = ∫_0^1 φ(ζ) e^{−Zζ} dζ,  e^{q} = e^{q_i} + ζ D,  φ = g(q(ζ)) D e^{−q(ζ)},  Z = u D,
// by the 5-point product rule exact for (quartic φ)·e^{−Zζ} (Boole's rule as Z → 0; the weight is
// exact, so optically thick cells lose nothing); error ≤ max|φ⁽⁵⁾|/5! · max|Π(ζ − ζ_k)| ≈
// 2.5e-5 Δq⁵ |g⁽⁵⁾|/|g| relative per cell, ~1e-10 at Δq ≈ 0.1.  Cost per row: 4 evaluations of
// σsp and A per cell, and per node and channel one Gauss-2 prefactor with its derivative; the
// σ_t-only work is shared by channels with equal σ_t (grey media).
//
// ---- Error bound ----------------------------------------------------------------------------------
// Per endpoint term e^{−σ_t(t + r)} T (the in-scatter from that point to the range boundary as seen
// from the eye), relative:
//   ε_e ≤ ε_build + (1/384) Δs⁴ max|∂⁴_s λ| + (9/384) Δv⁴ max|∂⁴_v λ| (16/384 in the end rows),
// and for the segment, a difference of two such terms,
//   |ΔL| ≤ ε_e (L_a + L_b) = ε_e κ L,   κ = (L_a + L_b)/(L_a − L_b),
// L_a, L_b = in-scatter from t_a, t_b to the range boundary.  κ = 1 for segments that reach the
// exit; a segment that collects little of what lies beyond its start (κ ≫ 1) is the difference
// of two nearly equal terms — inherent to any two-lookup scheme, and harmless for images, where
// the error stays ≤ ε_e of the in-scatter from the eye.
// Measured with the defaults, 128 columns × 160 rows (the generator of tests/light_table_test.cpp
// run over 960 lights/media × 40 rays × 3 channels: h ∈ [1e-3 R, R), σ_t R ∈ [1e-4, 1e2] per
// channel, eyes inside and outside the range, HG |g| ≤ 0.9, Rayleigh, Mie-Hazy, Draine, all four
// models, the inverse polynomial's kinks included): ε_e ≤ 5.2e-6; median plain error ~2e-8.
// σ_t R = 3e2 with the light 5R behind the eye also stays ≤ 1e-5.  Where it degrades: 128 rows
// (≤ 1e-5 for σ_t R ≤ 30, 1.9e-5 measured up to 1e2), 96 rows (1.2e-5), a smaller h_min (1/r²
// closed form: 6.6e-6 at h_min = 1e-5 R, 1.3e-5 at 1e-6 R), phase functions with kinks (a
// tabulated phase is piecewise linear: O(Δ²) near its nodes).
#ifndef MEDIA_LIGHT_TABLE_H
#define MEDIA_LIGHT_TABLE_H

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "media/attenuation.h"
#include "media/errors.h"
#include "media/gpu_structs.h"
#include "media/kernels/light_table_lookup.h"
#include "media/kernels/point_light.h"
#include "media/light_ray.h"
#include "media/medium.h"
#include "media/memory_limit.h"

namespace media {

struct PointLightTableOptions {
  int xi_samples = 128;      // columns per row (samples along ξ), >= 8
  int h_samples = 160;       // rows in all, >= 8 (split between the blocks when there are two)
  double h_min = 0.0;        // h clamp, 0 < h_min < range; 0 selects 1e-3 · range
  double column_warp = 1.0;  // β >= 0: columns uniform in s, w = tanh(β s)/tanh β (0: w = s)
  double row_warp = 0.5;     // ν ∈ [0, 1): rows uniform in v, η = η_max v (1 − ν + ν v)
};

enum class LightTableFilter {
  cubic,     // Hermite in s × Lagrange cubic in the row coordinate (the stated accuracy)
  bilinear,  // what a GPU's texture unit does; for comparison
};

class PointLightTable {
 public:
  // The lit region is cut at 1e100 world units (farther than anything of any scene): the build
  // squares distances, and a polynomial's cut-off 2k/(B + …) for a tiny B can be ~1e300.
  static constexpr double kMaxRange = 1e100;
  // range: the light's range R (> 0).  Must be finite, except for the polynomial model with
  // B or C > 0, whose range is at most its cut-off radius r0 (range >= r0, +∞ included, selects r0);
  // the radius the table spans is cut at kMaxRange (the lookups form R² and (R − h)(R + h), finite
  // there).  A table whose storage would exceed half the physical memory is refused before any
  // work (media/memory_limit.h).
  PointLightTable(const Medium& medium, const Attenuation& attenuation, double range,
                  PointLightTableOptions options = {});

  // In-scatter [radiance] of the light at light_pos along origin + t dir, t ∈ [0, t_max]
  // (t_max may be +∞), counting the part within the range.  dir must be a unit vector.
  Rgb lookup_inscatter(const Rgb& intensity, const glm::dvec3& origin, const glm::dvec3& dir,
                       const glm::dvec3& light_pos, double t_max,
                       LightTableFilter filter = LightTableFilter::cubic) const {
    validate_ray(origin, dir, 0.0, t_max);  // t_max = +∞ is fine: the range bounds it
    require_finite_vec3("light_pos", light_pos);
    double t0, h;
    kernels::point_light_geometry(origin, dir, light_pos, t0, h);
    return lookup_segment(intensity, h, t0, 0.0, t_max, filter);
  }

  // The same for the segment t ∈ [t_begin, t_end] of a ray whose closest approach to the light is
  // at t0, at distance h (world units; the weights e^{−σ_t t} count from t = 0).
  // Arguments checked by validate_table_segment (media/light_ray.h).
  Rgb lookup_segment(const Rgb& intensity, double h, double t0, double t_begin, double t_end,
                     LightTableFilter filter = LightTableFilter::cubic) const {
    validate_table_segment(intensity, h, t0, t_begin, t_end);
    // kernels/light_table_lookup.h: the same source as the GPU's lookup (in double here).
    const glm::dvec3 v = kernels::light_table_segment<double>(
        [this](int i) { return data_[std::size_t(i)]; }, shape_, h, t0, t_begin, t_end,
        filter == LightTableFilter::cubic);
    return times_intensity("intensity", intensity, v);
  }

  double range() const { return R_user_; }
  // The radius the table itself spans: range(), or the polynomial's cut-off r0 when the range is
  // within 1e-3 of it (lookups are still clipped to range()).
  double table_range() const { return R_; }
  double h_min() const { return h_min_; }
  int xi_samples() const { return N_; }
  int h_samples() const { return blocks_[0].rows + (n_blocks_ > 1 ? blocks_[1].rows : 0); }
  int blocks() const { return n_blocks_; }
  // The inverse polynomial's clamp radius r1 when it splits the table into two blocks, else 0.
  double kink_radius() const { return r1_; }
  std::size_t bytes() const { return data_.size() * sizeof(double); }

  // What the table was built for: lookups are valid only for lights of this attenuation in this
  // medium (the GPU layer checks both).
  const Attenuation& attenuation() const { return att_; }
  const Medium& medium() const { return medium_; }

  // The lookup's view of the table (kernels/light_table_lookup.h) and its flat data in double.
  const kernels::LightTableShape<double>& shape() const { return shape_; }
  const std::vector<double>& data() const { return data_; }

  // The table packed for a GPU storage buffer: the header (gpu_structs.h GpuLightTable) and the
  // data as fp32 (kink values of −∞, never produced by the build, would become −FLT_MAX).
  struct GpuPacked {
    gpu::GpuLightTable header{};
    std::vector<float> data;
    // The bytes of a storage buffer { GpuLightTable header; float data[]; }.
    std::size_t bytes() const { return sizeof(header) + data.size() * sizeof(float); }
  };
  GpuPacked pack_gpu() const {
    GpuPacked g;
    const kernels::LightTableShape<double>& s = shape_;
    g.header.radii = glm::vec4(float(s.range), float(s.range_user), float(s.h_min), float(s.kink_radius));
    g.header.att = glm::vec4(float(s.att_a), float(s.att_b), float(s.att_c), float(s.att_d));
    g.header.att_radii = glm::vec4(float(s.cutoff), float(s.clamp_radius), 0.0f, 0.0f);
    g.header.columns = glm::vec4(float(s.ds), float(s.beta), float(s.tb), 0.0f);
    g.header.kink_w = glm::vec4(float(s.w_lo), float(s.w_hi), 0.0f, 0.0f);
    g.header.sigma_t = glm::vec4(float(s.sigma_t[0]), float(s.sigma_t[1]), float(s.sigma_t[2]), 0.0f);
    g.header.blocks = glm::vec4(float(s.coord_max[0]), float(s.nu[0]), float(s.coord_max[1]), float(s.nu[1]));
    g.header.config = glm::ivec4(s.kind, s.columns, s.blocks, s.clamped_everywhere);
    g.header.rows = glm::ivec4(s.rows[0], s.rows[1], s.i_lo, s.i_hi);
    g.header.offsets = glm::ivec4(s.coef_offset[0], s.coef_offset[1], s.kink_offset, int(data_.size()));
    g.header.alive = glm::ivec4(s.alive[0], s.alive[1], s.alive[2], 0);
    g.header.same = glm::ivec4(s.same[0], s.same[1], s.same[2], 0);
    g.data.resize(data_.size());
    for (std::size_t i = 0; i < data_.size(); ++i) {
      g.data[i] = float(std::clamp(data_[i], -double(FLT_MAX), double(FLT_MAX)));
    }
    return g;
  }

  // Row coordinate: η = acosh(R/h) = log((R + √(R² − h²))/h), with log1p so that h → R keeps
  // its digits.
  double eta_from_h(double h) const { return acosh_ratio(R_, h); }
  double h_from_eta(double eta) const { return R_ / std::cosh(eta); }
  // Column coordinate of the outer block: s with w(s) = tanh(βs)/tanh β = asinh(x/h)/η.
  double s_from_x(double h, double x) const {
    return unwarp(std::clamp(std::asinh(x / h) / eta_from_h(h), -1.0, 1.0));
  }
  double x_from_s(double h, double s) const { return h * std::sinh(warp(s) * eta_from_h(h)); }

 private:
  struct Block {
    bool inner = false;
    int rows = 0;
    double coord_max = 0.0;  // row coordinate: η (outer) or ρ = acosh(r1/h) (inner), from 0
    double nu = 0.0;         // row warp: coord = coord_max φ(v), φ(v) = v (1 − ν + ν v), v = j/(rows − 1)
    int i_lo = 0, i_hi = 0;  // inner block: nodes of the kinks q = −ρ, +ρ
    // In data_: coefficients at coef_offset + [((row · (N−1) + cell) · 3 + channel) · 4 + k],
    // λ = Σ c_k a^k; the inner block's kink values at kink_offset_ + [(row · 2 + k) · 3 + c] =
    // log T at the kink nodes i_lo, i_hi.
    std::size_t coef_offset = 0;
    double coord_of(int j) const {
      const double v = double(j) / double(rows - 1);
      return coord_max * v * (1.0 - nu + nu * v);
    }
    // Fractional row index: φ⁻¹(c/c_max) (rows − 1), φ⁻¹(e) = 2e/(1 − ν + √((1 − ν)² + 4νe)).
    double row_of(double c) const {
      const double e = c / coord_max;
      return 2.0 * e / ((1.0 - nu) + std::sqrt((1.0 - nu) * (1.0 - nu) + 4.0 * nu * e)) * double(rows - 1);
    }
  };

  // Column warp w(s) = tanh(βs)/tanh β and its inverse, derivative, and differences without
  // cancellation: w(a) − w(b) = sinh(β(a − b))/(cosh βa cosh βb tanh β).
  double warp(double s) const { return beta_ > 0.0 ? std::tanh(beta_ * s) / tb_ : s; }
  double unwarp(double w) const { return beta_ > 0.0 ? std::atanh(w * tb_) / beta_ : w; }
  double dwarp(double s) const {
    if (!(beta_ > 0.0)) return 1.0;
    const double t = std::tanh(beta_ * s);
    return beta_ * (1.0 - t * t) / tb_;
  }
  double warp_diff(double a, double b) const {
    if (!(beta_ > 0.0)) return a - b;
    return std::sinh(beta_ * (a - b)) / (std::cosh(beta_ * a) * std::cosh(beta_ * b) * tb_);
  }

  // One row's geometry and its column map q(w), linear on each piece: one piece [−1, 1] → [−η, η]
  // (outer block); [−1, w_lo] → [−η, −ρ], [w_lo, w_hi] → [−ρ, ρ], [w_hi, 1] → [ρ, η] (inner).
  struct Row;
  // The warp at node i: w, dw/ds, w_{i+1} − w_i, 1 − w_i, w(s_i) − w(s_i − δ), dw/ds at s_i − δ.
  struct Column {
    double w, dw, step, to_end, del, dw_del;
  };
  static constexpr double kDelta = 1e-6;  // a piece end's node is evaluated at s − δ (see build_row)

  static double acosh_ratio(double big, double h) {  // acosh(big/h), big ≥ h > 0
    const double d = big - h;
    return std::log1p((d + std::sqrt(d * (big + h))) / h);
  }

  double s_node(int i) const { return i == N_ - 1 ? 1.0 : -1.0 + double(i) * ds_; }
  int piece_of_cell(const Block& b, int i) const { return !b.inner ? 0 : (i < b.i_lo ? 0 : (i < b.i_hi ? 1 : 2)); }

  Row make_row(const Block& b, double h) const;
  double row_h(const Block& b, int j) const;

  // A at r on a row, given p = x + r and Δp_exit = p_η − p.  The polynomial model goes through the
  // factored form (r0 − r)(B + C(r + r0)) with R − r = Δp_exit (1 − h²/(p_η p))/2: no cancellation
  // where A → 0 at the cut-off.
  double atten(const Row& g, double r, double p, double dp_exit) const;

  // Integrand g(q) = σsp(−tanh q) A(h cosh q) h cosh q per channel (without e^{−u e^q}), given
  // eq = e^q and η − q: cosh and tanh follow without further exponentials (tanh's rounding is
  // absolute, ~1e-16 in μ, which is what the phase function sees).
  Rgb integrand(const Medium& m, const Row& g, double eq, double eta_minus_q) const;

  // F(p') = A_s(r') r'/p' at the path coordinate p' (r' = (p' + h²/p')/2, Δp'_exit = p_η − p'):
  // A_s is A's smooth branch on the piece (1 on the inverse polynomial's clamped piece, else the
  // unclamped formula); and d log F/dp'.
  double smooth_factor(const Row& g, bool clamped, double pp, double dpp_exit, double* dlogf) const;

  // m_k(z) = ∫_0^1 t^k e^{−zt} dt for k = 0 … 4, z ≥ 0: kernels/light_table_lookup.h (the
  // downward recurrence below z = 6, upward above; error analysis there).  Returns e^{−z}.
  static double exp_moments(double z, double m[5]);

  // 2-point Gauss rule for the weight e^{−z t} on t ∈ [0, 1] (exact for cubics): nodes t1 < t2,
  // weights w1 + w2 = 1, from the normalised moments μ_k = m_k/m_0, m_k = ∫_0^1 t^k e^{−zt} dt:
  // the nodes are the roots of t² − a t + b, a = (μ3 − μ1μ2)/(μ2 − μ1²), b = a μ1 − μ2.  z = 0
  // gives Gauss–Legendre (½ ∓ 1/√12), z → ∞ Gauss–Laguerre ((2 ∓ √2)/z).  With `deriv`, also
  // d/dz of t_k and w_k, from dm_k/dz = −m_{k+1} (so dμ_k/dz = μ_k μ_1 − μ_{k+1}).
  struct Gauss2;
  static Gauss2 gauss2(double z, bool deriv);
  // Π_c on piece k at a point with p = h e^q, Δp = p_end(k) − p, Δp_exit = p_η − p:
  //   Π = Δp exprel(σΔp) Σ_k w_k F(p + Δp t_k)   (the 2-point rule for ∫ F e^{−σ y} dy over the
  // rest of the piece: the exact tail for any F cubic in p), and with dlog_dq ≠ null
  //   d log Π/dq = −σp/(e^{σΔp} − 1) + S'/S,  S' = Σ_k [w_k' F_k (−σp) + w_k F_k' p (1 − t_k − z t_k')]
  // (dΔp/dq = −p, dz/dq = −σp, d(Δp t_k)/dq = −p (t_k + z t_k')).
  double prefactor(const Row& g, bool clamped, double p, double dp, double dp_exit, int c,
                   double* dlog_dq = nullptr) const;

  // Weights of the 5-point rule ∫_0^1 φ(ζ) e^{−Zζ} dζ ≈ Σ w_j φ(j/4), exact for quartic φ;
  // returns e^{−Z}.
  static double fitted_boole_weights(double Z, double w[5]);

  // ∫_{q_a}^{q_a + Δq} g(q) e^{−u(e^q − e^{q_a})} dq per channel by the fitted Boole rule, given
  // g at both ends (ga, gb), eq_a = e^{q_a}, η − q_a; also returns the decay e^{−Z}.
  void cell_integral(const Medium& m, const Row& g, double dq, double eq_a, double emq_a, const Rgb& ga,
                     const Rgb& gb, const double u[3], double out[3], double decay[3]) const;

  void build_row(const Medium& m, Block& b, int j);

  // Cubic on a ∈ [0, 1] with values y0, y1 and derivatives (per unit a) d0, d1.
  static void hermite(double y0, double y1, double d0, double d1, double* k);

  // The lookup's shape (kernels/light_table_lookup.h), filled before the rows are built (the
  // build's smooth factor reads it).
  void make_shape();

  Attenuation att_;
  Medium medium_;
  std::vector<double> data_;  // coefficients of every block, then the inner block's kink values
  std::size_t kink_offset_ = 0;
  kernels::LightTableShape<double> shape_{};
  double R_ = 0.0, R_user_ = 0.0, r0_ = 0.0, r1_ = 0.0, h_min_ = 0.0, ds_ = 0.0, beta_ = 0.0, tb_ = 1.0;
  bool root_ = false, clamped_everywhere_ = false;
  int N_ = 0, n_blocks_ = 1;
  double sigma_t_[3] = {0.0, 0.0, 0.0};
  bool alive_[3] = {false, false, false};
  int same_[3] = {0, 1, 2};
  Block blocks_[2];
  // Build scratch (kept to avoid reallocating per row).
  std::vector<Column> col_;
  std::vector<double> scratch_q_, scratch_e_, scratch_m_;
  std::vector<Rgb> scratch_g_;
  std::vector<std::array<double, 3>> scratch_t_, scratch_l_;
  std::vector<std::array<double, 6>> scratch_d_, scratch_d2_;
};

// ---- Reference (compiled in polyvol::lut, lut/light_table.cpp) ------------------------------------
// L_c = I_c ∫_0^{t_max} σsp_c(μ) A(r) e^{−σ_t,c (t + r)} dt by adaptive Gauss–Kronrod in double,
// per channel, in DESIGN's ξ = atan(x/h):  dt = h sec²ξ dξ, r = h sec ξ, μ = −sin ξ, restricted to
// r ≤ range (+∞: no restriction).  The ξ range is split where the integrand changes character so
// that every piece converges to rel_tol: at ξ = 0, at r = h 2^k (x = ±h √(4^k − 1); A = 1 grows like
// sec²ξ there), at the kinks of A (cut-off and clamp radii), and where the optical depth from the
// segment start reaches 1, 4, 16, … (t + r = c ⟺ x = (K² − h²)/(2K), K = c − t0).  h = 0 (the
// ray through the light) is integrated in t, split at the light; it diverges for 1/r² (+∞).
Rgb compute_point_inscatter_reference(const Medium& medium, const Attenuation& attenuation, const Rgb& intensity,
                                      const glm::dvec3& origin, const glm::dvec3& dir, const glm::dvec3& light_pos,
                                      double t_max, double range = std::numeric_limits<double>::infinity(),
                                      double rel_tol = 1e-12);

}  // namespace media

#endif  // MEDIA_LIGHT_TABLE_H
