// SPDX-License-Identifier: Apache-2.0
// Point-light in-scatter with any attenuation model: the per-light table ("flexible path",
// docs/design.md §4.3) and its adaptive-quadrature reference.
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

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "attenuation.h"
#include "errors.h"
#include "gpu_structs.h"
#include "kernels/light_table_lookup.h"
#include "kernels/point_light.h"
#include "light_ray.h"
#include "medium.h"
#include "memory_limit.h"
#include "quadrature.h"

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
                  PointLightTableOptions options = {})
      : att_(attenuation), medium_(medium) {
    att_.validate();
    const double r0 = att_.cutoff_radius();
    if (!(range > 0.0)) fail("light_table.range", range, "must be > 0");
    if (!std::isfinite(range) && !std::isfinite(r0)) {
      fail("light_table.range", range, "must be finite (only a polynomial attenuation has its own cut-off)");
    }
    // A range just inside the polynomial's cut-off (1 − R/r0 < 1e-3) would leave A(R) > 0 but
    // tiny, a boundary layer thinner than any column: the table then runs to r0 and only the
    // lookups are clipped to the range.
    root_ = range >= r0 * (1.0 - 1e-3);
    R_ = root_ ? r0 : range;
    if (R_ > kMaxRange) root_ = false, R_ = kMaxRange;  // (see kMaxRange)
    R_user_ = std::min(range, R_);
    r0_ = r0;
    if (options.xi_samples < 8) fail("light_table.xi_samples", double(options.xi_samples), "must be >= 8");
    if (options.h_samples < 8) fail("light_table.h_samples", double(options.h_samples), "must be >= 8");
    // Before any allocation: 12 coefficients per cell and row, plus 6 doubles per column.
    const double n_xi = options.xi_samples, n_h = options.h_samples;
    require_table_memory("light_table.size", std::to_string(options.xi_samples) + "x" + std::to_string(options.h_samples),
                         8.0 * (12.0 * n_xi * n_h + 6.0 * n_xi), "12 doubles per column and row");
    if (!(options.column_warp >= 0.0 && options.column_warp <= 4.0)) {
      fail("light_table.column_warp", options.column_warp, "must lie in [0, 4]");
    }
    if (!(options.row_warp >= 0.0 && options.row_warp < 1.0)) {
      fail("light_table.row_warp", options.row_warp, "must lie in [0, 1)");
    }
    h_min_ = options.h_min == 0.0 ? 1e-3 * R_user_ : options.h_min;
    if (!(h_min_ > 0.0 && h_min_ < R_user_)) {
      fail("light_table.h_min", options.h_min, "must lie in (0, range) (0 selects 1e-3 range)");
    }
    N_ = options.xi_samples;
    ds_ = 2.0 / double(N_ - 1);
    beta_ = options.column_warp;
    tb_ = beta_ > 0.0 ? std::tanh(beta_) : 1.0;
    // The column warp at the nodes, shared by all rows (differences without cancellation).
    col_.resize(std::size_t(N_));
    for (int i = 0; i < N_; ++i) {
      Column& k = col_[std::size_t(i)];
      const double si = s_node(i);
      k.w = warp(si);
      k.dw = dwarp(si);
      k.step = i + 1 < N_ ? warp_diff(s_node(i + 1), si) : 0.0;
      k.to_end = warp_diff(1.0, si);
      k.del = warp_diff(si, si - kDelta);
      k.dw_del = dwarp(si - kDelta);
    }
    const Rgb st = medium.sigma_t();
    const Rgb ss = medium.sigma_s();
    for (int c = 0; c < 3; ++c) {
      sigma_t_[c] = st[c];
      alive_[c] = ss[c] > 0.0;
      same_[c] = c;  // the first channel with the same σ_t: its σ_t-only work is shared
      for (int d = 0; d < c; ++d) {
        if (st[d] == st[c]) {
          same_[c] = d;
          break;
        }
      }
    }
    if (att_.kind == AttenuationKind::inverse_polynomial) {
      r1_ = att_.clamp_radius();
      clamped_everywhere_ = r1_ >= R_;
    }
    const bool two_blocks = att_.kind == AttenuationKind::inverse_polynomial && r1_ > h_min_ && r1_ < R_;
    if (!two_blocks) r1_ = 0.0;
    Block& outer = blocks_[0];
    outer.inner = false;
    outer.nu = options.row_warp;
    outer.coord_max = eta_from_h(two_blocks ? r1_ : h_min_);
    if (two_blocks) {
      Block& inner = blocks_[1];
      inner.inner = true;
      inner.coord_max = acosh_ratio(r1_, h_min_);
      // Rows in proportion to the coordinate lengths, the outer one weighted by its row warp's
      // largest spacing (1 + ν times the mean, at h = r1).
      const double lo = outer.coord_max * (1.0 + outer.nu), li = inner.coord_max;
      outer.rows = std::clamp(int(std::lround(options.h_samples * lo / (lo + li))), 4, options.h_samples - 4);
      inner.rows = options.h_samples - outer.rows;
      // Kink nodes: balance the q-spacing of the side pieces and of the central piece at the
      // middle row (in w, before the column warp).
      const double em = eta_from_h(r1_ / std::cosh(0.5 * li)), rm = 0.5 * li;
      const double w_side = (em - rm) / em;  // fraction of [−1, 1] in w for the two side pieces
      const double s_lo = unwarp(-1.0 + w_side);
      const int side = std::clamp(int(std::lround((s_lo + 1.0) / ds_)), 2, (N_ - 1) / 2 - 2);
      inner.i_lo = side;
      inner.i_hi = N_ - 1 - side;
      n_blocks_ = 2;
    } else {
      outer.rows = options.h_samples;
      n_blocks_ = 1;
    }
    // One flat array (the layout of kernels/light_table_lookup.h): each block's coefficients,
    // then the inner block's kink values.
    std::size_t total = 0;
    for (int b = 0; b < n_blocks_; ++b) {
      blocks_[b].coef_offset = total;
      total += std::size_t(blocks_[b].rows) * std::size_t(N_ - 1) * 12;
    }
    kink_offset_ = total;
    if (n_blocks_ > 1) total += std::size_t(blocks_[1].rows) * 6;
    data_.assign(total, 0.0);
    std::fill(data_.begin() + std::ptrdiff_t(kink_offset_), data_.end(), -std::numeric_limits<double>::infinity());
    make_shape();
    for (int b = 0; b < n_blocks_; ++b) {
      for (int j = 0; j < blocks_[b].rows; ++j) build_row(medium, blocks_[b], j);
    }
    scratch_q_ = {}, scratch_e_ = {}, scratch_m_ = {};
    scratch_g_ = {};
    scratch_t_ = {}, scratch_l_ = {};
    scratch_d_ = {}, scratch_d2_ = {};
  }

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
  struct Row {
    double h = 0.0, eta = 0.0, rho = 0.0;
    double p_exit = 0.0;  // p_η = h e^η = R + X
    bool inner = false;
    double s_lo = -1.0, s_hi = 1.0, w_lo = -1.0, w_hi = 1.0;  // break points (inner)
    int piece_of_w(double w) const { return !inner ? 0 : (w < w_lo ? 0 : (w < w_hi ? 1 : 2)); }
    double slope(int p) const {  // dq/dw on piece p
      if (!inner) return eta;
      if (p == 0) return (eta - rho) / (w_lo + 1.0);
      if (p == 1) return 2.0 * rho / (w_hi - w_lo);
      return (eta - rho) / (1.0 - w_hi);
    }
    double q_from_w(double w) const {
      if (!inner) return w * eta;
      if (w <= w_lo) return -eta + (w + 1.0) * slope(0);
      if (w <= w_hi) return -rho + (w - w_lo) * slope(1);
      return eta - (1.0 - w) * slope(2);
    }
    double w_from_q(double q) const {
      if (!inner) return q / eta;
      if (q <= -rho) return -1.0 + (q + eta) / slope(0);
      if (q <= rho) return w_lo + (q + rho) / slope(1);
      return w_hi + (q - rho) / slope(2);
    }
    double q_end(int p) const { return !inner || p == 2 ? eta : (p == 0 ? -rho : rho); }
    double p_end(int p) const { return p == 2 || !inner ? p_exit : h * std::exp(q_end(p)); }
  };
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

  Row make_row(const Block& b, double h) const {
    Row g;
    g.inner = b.inner;
    g.h = h;
    g.eta = eta_from_h(h);
    g.p_exit = R_ + std::sqrt((R_ - h) * (R_ + h));
    if (b.inner) {
      g.rho = acosh_ratio(r1_, h);
      g.s_lo = s_node(b.i_lo);
      g.s_hi = s_node(b.i_hi);
      g.w_lo = warp(g.s_lo);
      g.w_hi = warp(g.s_hi);
    }
    return g;
  }
  double row_h(const Block& b, int j) const {
    const double c = b.coord_of(j);
    return b.inner ? r1_ / std::cosh(c) : h_from_eta(c);
  }

  // A at r on a row, given p = x + r and Δp_exit = p_η − p.  The polynomial model goes through the
  // factored form (r0 − r)(B + C(r + r0)) with R − r = Δp_exit (1 − h²/(p_η p))/2: no cancellation
  // where A → 0 at the cut-off.
  double atten(const Row& g, double r, double p, double dp_exit) const {
    switch (att_.kind) {
      case AttenuationKind::none: return 1.0;
      case AttenuationKind::inverse_square: return 1.0 / (r * r);
      case AttenuationKind::polynomial: {
        if (att_.B == 0.0 && att_.C == 0.0) return 1.0 - att_.A;
        const double R_minus_r = 0.5 * dp_exit * (1.0 - g.h * g.h / (g.p_exit * p));
        return std::clamp(((r0_ - R_) + R_minus_r) * (att_.B + att_.C * (r + r0_)), 0.0, 1.0);
      }
      case AttenuationKind::inverse_polynomial: return att_.evaluate(r);
      case AttenuationKind::windowed_inverse_square: {
        const double R_minus_r = 0.5 * dp_exit * (1.0 - g.h * g.h / (g.p_exit * p));  // as the polynomial's
        return kernels::attenuation_window_gap(r, r0_, (r0_ - R_) + R_minus_r) / (r * r);
      }
    }
    return 1.0;
  }

  // Integrand g(q) = σsp(−tanh q) A(h cosh q) h cosh q per channel (without e^{−u e^q}), given
  // eq = e^q and η − q: cosh and tanh follow without further exponentials (tanh's rounding is
  // absolute, ~1e-16 in μ, which is what the phase function sees).
  Rgb integrand(const Medium& m, const Row& g, double eq, double eta_minus_q) const {
    const double r = 0.5 * g.h * (eq + 1.0 / eq);
    const double e2 = eq * eq;
    const double mu = (1.0 - e2) / (1.0 + e2);
    const double p = g.h * eq;
    const bool cut = att_.kind == AttenuationKind::polynomial || att_.kind == AttenuationKind::windowed_inverse_square;
    const double dp_exit = cut ? p * std::expm1(eta_minus_q) : 0.0;
    return m.sigma_s_phase(mu) * (atten(g, r, p, dp_exit) * r);
  }

  // F(p') = A_s(r') r'/p' at the path coordinate p' (r' = (p' + h²/p')/2, Δp'_exit = p_η − p'):
  // A_s is A's smooth branch on the piece (1 on the inverse polynomial's clamped piece, else the
  // unclamped formula); and d log F/dp'.
  double smooth_factor(const Row& g, bool clamped, double pp, double dpp_exit, double* dlogf) const {
    double dl = 0.0;
    const double f = kernels::light_table_smooth_factor<double>(shape_, g.h, g.p_exit, clamped, pp, dpp_exit, dl);
    if (dlogf) *dlogf = dl;
    return f;
  }

  // m_k(z) = ∫_0^1 t^k e^{−zt} dt for k = 0 … 4, z ≥ 0: kernels/light_table_lookup.h (the
  // downward recurrence below z = 6, upward above; error analysis there).  Returns e^{−z}.
  static double exp_moments(double z, double m[5]) {
    return kernels::light_table_exp_moments<double>(z, m[0], m[1], m[2], m[3], m[4]);
  }

  // 2-point Gauss rule for the weight e^{−z t} on t ∈ [0, 1] (exact for cubics): nodes t1 < t2,
  // weights w1 + w2 = 1, from the normalised moments μ_k = m_k/m_0, m_k = ∫_0^1 t^k e^{−zt} dt:
  // the nodes are the roots of t² − a t + b, a = (μ3 − μ1μ2)/(μ2 − μ1²), b = a μ1 − μ2.  z = 0
  // gives Gauss–Legendre (½ ∓ 1/√12), z → ∞ Gauss–Laguerre ((2 ∓ √2)/z).  With `deriv`, also
  // d/dz of t_k and w_k, from dm_k/dz = −m_{k+1} (so dμ_k/dz = μ_k μ_1 − μ_{k+1}).
  struct Gauss2 {
    double t1, t2, w1, w2, exprel;  // exprel = m_0 = (1 − e^{−z})/z
    double emz;                     // e^{−z}
    double dt1 = 0.0, dt2 = 0.0, dw1 = 0.0;
  };
  static Gauss2 gauss2(double z, bool deriv) {
    double m[5];
    const double e = exp_moments(z, m);
    Gauss2 g;
    kernels::light_table_gauss2<double>(m[0], m[1], m[2], m[3], g.t1, g.t2, g.w1);  // the lookup's nodes
    g.w2 = 1.0 - g.w1;
    g.exprel = m[0];
    g.emz = e;
    if (deriv) {
      // d/dz of the nodes and weights (the build only).
      const double i0 = 1.0 / m[0];
      const double mu1 = m[1] * i0, mu2 = m[2] * i0, mu3 = m[3] * i0;
      const double V = mu2 - mu1 * mu1, Nn = mu3 - mu1 * mu2;
      const double a = Nn / V, b = a * mu1 - mu2;
      const double d = std::sqrt(std::max(a * a - 4.0 * b, 0.0));
      const double mu4 = m[4] * i0;
      const double d1 = mu1 * mu1 - mu2, d2 = mu2 * mu1 - mu3, d3 = mu3 * mu1 - mu4;
      const double dV = d2 - 2.0 * mu1 * d1, dN = d3 - d1 * mu2 - mu1 * d2;
      const double da = (dN * V - Nn * dV) / (V * V), db = da * mu1 + a * d1 - d2;
      const double dd = d > 0.0 ? (a * da - 2.0 * db) / d : 0.0;
      g.dt2 = 0.5 * (da + dd);
      g.dt1 = (db - g.t1 * g.dt2) / g.t2;
      const double gap = g.t2 - g.t1;
      g.dw1 = ((g.dt2 - d1) * gap - (g.t2 - mu1) * (g.dt2 - g.dt1)) / (gap * gap);
    }
    return g;
  }
  // Π_c on piece k at a point with p = h e^q, Δp = p_end(k) − p, Δp_exit = p_η − p:
  //   Π = Δp exprel(σΔp) Σ_k w_k F(p + Δp t_k)   (the 2-point rule for ∫ F e^{−σ y} dy over the
  // rest of the piece: the exact tail for any F cubic in p), and with dlog_dq ≠ null
  //   d log Π/dq = −σp/(e^{σΔp} − 1) + S'/S,  S' = Σ_k [w_k' F_k (−σp) + w_k F_k' p (1 − t_k − z t_k')]
  // (dΔp/dq = −p, dz/dq = −σp, d(Δp t_k)/dq = −p (t_k + z t_k')).
  double prefactor(const Row& g, bool clamped, double p, double dp, double dp_exit, int c,
                   double* dlog_dq = nullptr) const {
    const double sigma = sigma_t_[c], z = sigma * dp;
    const Gauss2 G = gauss2(z, dlog_dq != nullptr);
    const double y1 = dp * G.t1, y2 = dp * G.t2;
    double dl1 = 0.0, dl2 = 0.0;
    const double f1 = smooth_factor(g, clamped, p + y1, dp_exit - y1, dlog_dq ? &dl1 : nullptr);
    const double f2 = smooth_factor(g, clamped, p + y2, dp_exit - y2, dlog_dq ? &dl2 : nullptr);
    const double S = G.w1 * f1 + G.w2 * f2;
    if (dlog_dq) {
      const double dS = G.dw1 * (f1 - f2) * (-sigma * p) +
                        p * (G.w1 * f1 * dl1 * (1.0 - G.t1 - z * G.dt1) + G.w2 * f2 * dl2 * (1.0 - G.t2 - z * G.dt2));
      // σ/(e^z − 1) = e^{−z}/(Δp m_0).
      const double dtail = -p * G.emz / (dp * G.exprel);
      *dlog_dq = dtail + dS / S;
    }
    return S * (dp * G.exprel);
  }

  // Weights of the 5-point rule ∫_0^1 φ(ζ) e^{−Zζ} dζ ≈ Σ w_j φ(j/4), exact for quartic φ;
  // returns e^{−Z}.
  static double fitted_boole_weights(double Z, double w[5]) {
    // Lagrange basis l_j(ζ) = Σ_k L[j][k] ζ^k on ζ = 0, 1/4, 1/2, 3/4, 1.
    static constexpr double L[5][5] = {{1.0, -25.0 / 3.0, 70.0 / 3.0, -80.0 / 3.0, 32.0 / 3.0},
                                       {0.0, 16.0, -208.0 / 3.0, 96.0, -128.0 / 3.0},
                                       {0.0, -12.0, 76.0, -128.0, 64.0},
                                       {0.0, 16.0 / 3.0, -112.0 / 3.0, 224.0 / 3.0, -128.0 / 3.0},
                                       {0.0, -1.0, 22.0 / 3.0, -16.0, 32.0 / 3.0}};
    double m[5];  // m_k = ∫_0^1 ζ^k e^{−Zζ} dζ
    const double e = exp_moments(Z, m);
    for (int jj = 0; jj < 5; ++jj) {
      double sum = 0.0;
      for (int k = 0; k < 5; ++k) sum += L[jj][k] * m[k];
      w[jj] = sum;
    }
    return e;
  }

  // ∫_{q_a}^{q_a + Δq} g(q) e^{−u(e^q − e^{q_a})} dq per channel by the fitted Boole rule, given
  // g at both ends (ga, gb), eq_a = e^{q_a}, η − q_a; also returns the decay e^{−Z}.
  void cell_integral(const Medium& m, const Row& g, double dq, double eq_a, double emq_a, const Rgb& ga,
                     const Rgb& gb, const double u[3], double out[3], double decay[3]) const {
    static constexpr double zeta[3] = {0.25, 0.5, 0.75};
    const double E = std::expm1(dq);  // e^{Δq} − 1; D = e^{q_a} E
    Rgb phi[5];
    phi[0] = ga * E;
    phi[4] = gb * (E / (1.0 + E));
    for (int z = 0; z < 3; ++z) {
      const double t = 1.0 + zeta[z] * E;  // e^{q(ζ) − q_a}
      phi[z + 1] = integrand(m, g, eq_a * t, emq_a - std::log1p(zeta[z] * E)) * (E / t);
    }
    double w[3][5];
    for (int c = 0; c < 3; ++c) {
      const int sc = same_[c];
      if (sc == c) {
        decay[c] = fitted_boole_weights(u[c] * eq_a * E, w[c]);
      } else {
        decay[c] = decay[sc];
        for (int k = 0; k < 5; ++k) w[c][k] = w[sc][k];
      }
      double cell = 0.0;
      for (int k = 0; k < 5; ++k) cell += w[c][k] * phi[k][c];
      out[c] = cell;
    }
  }

  void build_row(const Medium& m, Block& b, int j) {
    const std::size_t cells = std::size_t(N_ - 1);
    double* coef = &data_[b.coef_offset + std::size_t(j) * cells * 12];
    const Row g = make_row(b, row_h(b, j));
    if (!b.inner && j == 0) {
      // η = 0 (h = R, a row of zero length): T → σsp(0) ∫ A dx over the vanishing chord, which Π
      // (exact for F quadratic over it) reproduces, so λ → log σsp(0) for every model.
      const Rgb sp0 = m.sigma_s_phase(0.0);
      for (std::size_t i = 0; i < cells; ++i) {
        for (int c = 0; c < 3; ++c) coef[(i * 3 + std::size_t(c)) * 4] = std::log(std::max(sp0[c], DBL_MIN));
      }
      return;
    }
    // Nodes: q_i = q(w(s_i)), exact ±ρ at the kink nodes and η at s = 1.
    const std::size_t n = std::size_t(N_);
    std::vector<double>& q = scratch_q_;
    std::vector<double>& eq = scratch_e_;
    std::vector<double>& emq = scratch_m_;  // η − q
    std::vector<Rgb>& gn = scratch_g_;
    q.resize(n);
    eq.resize(n);
    emq.resize(n);
    gn.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const int ii = int(i);
      if (g.inner && ii == b.i_lo) {
        q[i] = -g.rho;
        emq[i] = g.eta + g.rho;
      } else if (g.inner && ii == b.i_hi) {
        q[i] = g.rho;
        emq[i] = g.eta - g.rho;
      } else if (i + 1 == n) {
        q[i] = g.eta;
        emq[i] = 0.0;
      } else {
        q[i] = g.q_from_w(col_[i].w);
        const int p = g.piece_of_w(col_[i].w);
        emq[i] = (!g.inner || p == 2) ? col_[i].to_end * g.slope(p) : g.eta - q[i];
      }
      eq[i] = std::exp(q[i]);
      gn[i] = integrand(m, g, eq[i], emq[i]);
    }
    double u[3];
    for (int c = 0; c < 3; ++c) u[c] = sigma_t_[c] * g.h;
    // Tails, backward: full T_i = C_i + e^{−Z_i} T_{i+1} and the piece-local tail (zero at the end
    // of its piece: the kinks and s = 1).  All terms positive: no cancellation.
    std::vector<std::array<double, 3>>& Tf = scratch_t_;
    std::vector<std::array<double, 3>>& Tl = scratch_l_;
    Tf.resize(n);
    Tl.resize(n);
    Tf[n - 1] = {0.0, 0.0, 0.0};
    Tl[n - 1] = {0.0, 0.0, 0.0};
    for (std::size_t ip1 = n - 1; ip1 > 0; --ip1) {
      const std::size_t i = ip1 - 1;
      const int p = piece_of_cell(b, int(i));
      const double dq = col_[i].step * g.slope(p);
      double C[3], decay[3];
      cell_integral(m, g, dq, eq[i], emq[i], gn[i], gn[i + 1], u, C, decay);
      const bool end = g.inner && (int(i) + 1 == b.i_lo || int(i) + 1 == b.i_hi);
      for (std::size_t c = 0; c < 3; ++c) {
        Tf[i][c] = C[c] + decay[c] * Tf[i + 1][c];
        Tl[i][c] = C[c] + decay[c] * (end ? 0.0 : Tl[i + 1][c]);
      }
    }
    if (b.inner) {
      for (int k = 0; k < 2; ++k) {
        const std::size_t node = std::size_t(k == 0 ? b.i_lo : b.i_hi);
        for (std::size_t c = 0; c < 3; ++c) {
          data_[kink_offset_ + (std::size_t(j) * 2 + std::size_t(k)) * 3 + c] = std::log(std::max(Tf[node][c], DBL_MIN));
        }
      }
    }
    // λ = log T_local − log Π and ∂λ/∂s for the cell right of node i (piece p) at s: the value at
    // a piece end (T_local = 0, a 0/0 limit) is taken at s − δ and moved along the derivative
    // (error δ² |λ''|/2 ~ 1e-12).
    constexpr double delta = kDelta;
    auto node_data = [&](int p, double dw_ds, double eqv, double emqv, double emq_end, const Rgb& gv,
                         const std::array<double, 3>& tl, double* lam, double* der) {
      const double sl = g.slope(p) * dw_ds;
      const bool clamped = g.inner && p == 1;
      const double pv = g.h * eqv, dpv = pv * std::expm1(emq_end), dpe = pv * std::expm1(emqv);
      double lps[3] = {0.0, 0.0, 0.0}, dps[3] = {0.0, 0.0, 0.0};
      for (int c = 0; c < 3; ++c) {
        if (!alive_[c]) continue;
        if (same_[c] == c || !alive_[same_[c]]) {
          lps[c] = std::log(std::max(prefactor(g, clamped, pv, dpv, dpe, c, &dps[c]), DBL_MIN));
        } else {
          lps[c] = lps[same_[c]];
          dps[c] = dps[same_[c]];
        }
        const double lp = lps[c], dlogpi = dps[c];
        const double t = std::max(tl[std::size_t(c)], DBL_MIN);
        double d = sl * (u[c] * eqv - gv[c] / t - dlogpi);
        if (!std::isfinite(d)) d = 0.0;
        lam[c] = std::log(t) - lp;
        der[c] = d;
      }
    };
    std::vector<std::array<double, 6>>& L = scratch_d_;  // per node: λ right, λ left
    std::vector<std::array<double, 6>>& D = scratch_d2_;
    L.resize(n);
    D.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const int ii = int(i);
      if (i + 1 < n) {  // right side: the cell (i, i+1)
        const int p = piece_of_cell(b, ii);
        const double w_end = !g.inner || p == 2 ? 1.0 : (p == 0 ? g.w_lo : g.w_hi);
        const double to_end = !g.inner || p == 2 ? col_[i].to_end : w_end - col_[i].w;
        node_data(p, col_[i].dw, eq[i], emq[i], to_end * g.slope(p), gn[i], Tl[i], &L[i][0], &D[i][0]);
      }
      if (i > 0) {  // left side: the cell (i−1, i)
        const int p = piece_of_cell(b, ii - 1);
        const bool end = i + 1 == n || (g.inner && (ii == b.i_lo || ii == b.i_hi));
        if (!end) {
          for (int c = 0; c < 3; ++c) {
            L[i][3 + std::size_t(c)] = L[i][std::size_t(c)];
            D[i][3 + std::size_t(c)] = D[i][std::size_t(c)] * g.slope(p) / g.slope(piece_of_cell(b, ii));
          }
          continue;
        }
        // The point s − δ, the tiny cell to the piece end, then move to s.
        const double dqd = col_[i].del * g.slope(p);
        const double eqd = eq[i] * std::exp(-dqd), emqd = emq[i] + dqd;
        const Rgb gd = integrand(m, g, eqd, emqd);
        double C[3], decay[3];
        cell_integral(m, g, dqd, eqd, emqd, gd, gn[i], u, C, decay);
        std::array<double, 3> tl = {C[0], C[1], C[2]};
        double lam[3] = {0, 0, 0}, der[3] = {0, 0, 0};
        node_data(p, col_[i].dw_del, eqd, emqd, dqd, gd, tl, lam, der);
        for (int c = 0; c < 3; ++c) {
          L[i][3 + std::size_t(c)] = lam[c] + delta * der[c];
          D[i][3 + std::size_t(c)] = der[c];
        }
      }
    }
    for (std::size_t i = 0; i + 1 < n; ++i) {
      for (int c = 0; c < 3; ++c) {
        if (!alive_[c]) continue;
        const std::size_t cc = std::size_t(c);
        hermite(L[i][cc], L[i + 1][3 + cc], D[i][cc] * ds_, D[i + 1][3 + cc] * ds_, coef + (i * 3 + cc) * 4);
      }
    }
    if (g.inner && j == 0) {
      // ρ = 0 (h = r1): the middle piece has zero length and its cells' 0/0 limits were NaN,
      // which the row stencil of every ray with h within a few rows of r1 read.  Its λ has the
      // exact limit log σsp(0): T_local and Π both → σsp(0) r1 Δq and r1 Δq (μ → 0, A = 1, F → 1),
      // the argument of the outer block's η = 0 row.
      const Rgb sp0 = m.sigma_s_phase(0.0);
      for (std::size_t i = std::size_t(b.i_lo); i < std::size_t(b.i_hi); ++i) {
        for (std::size_t c = 0; c < 3; ++c) {
          double* k = coef + (i * 3 + c) * 4;
          k[0] = alive_[c] ? std::log(std::max(sp0[int(c)], DBL_MIN)) : 0.0;
          k[1] = k[2] = k[3] = 0.0;
        }
      }
    }
  }

  // Cubic on a ∈ [0, 1] with values y0, y1 and derivatives (per unit a) d0, d1.
  static void hermite(double y0, double y1, double d0, double d1, double* k) {
    k[0] = y0;
    k[1] = d0;
    k[2] = 3.0 * (y1 - y0) - 2.0 * d0 - d1;
    k[3] = 2.0 * (y0 - y1) + d0 + d1;
  }

  // The lookup's shape (kernels/light_table_lookup.h), filled before the rows are built (the
  // build's smooth factor reads it).
  void make_shape() {
    kernels::LightTableShape<double>& s = shape_;
    s.range = R_;
    s.range_user = R_user_;
    s.h_min = h_min_;
    s.kink_radius = r1_;
    s.cutoff = std::isfinite(r0_) ? r0_ : 0.0;
    const double rc = att_.clamp_radius();
    s.clamp_radius = att_.kind == AttenuationKind::inverse_polynomial && rc > 0.0 && std::isfinite(rc) ? rc : 0.0;
    s.att_a = att_.A;
    s.att_b = att_.B;
    s.att_c = att_.C;
    s.att_d = att_.D;
    s.kind = static_cast<int>(att_.kind);
    s.clamped_everywhere = clamped_everywhere_ ? 1 : 0;
    s.columns = N_;
    s.blocks = n_blocks_;
    s.ds = ds_;
    s.beta = beta_;
    s.tb = tb_;
    const Block& in = blocks_[1];
    s.i_lo = n_blocks_ > 1 ? in.i_lo : 0;
    s.i_hi = n_blocks_ > 1 ? in.i_hi : 0;
    s.w_lo = n_blocks_ > 1 ? warp(s_node(in.i_lo)) : -1.0;
    s.w_hi = n_blocks_ > 1 ? warp(s_node(in.i_hi)) : 1.0;
    for (int c = 0; c < 3; ++c) {
      s.sigma_t[c] = sigma_t_[c];
      s.alive[c] = alive_[c] ? 1 : 0;
      s.same[c] = same_[c];
    }
    for (int b = 0; b < 2; ++b) {
      const bool used = b < n_blocks_;
      s.rows[b] = used ? blocks_[b].rows : 0;
      s.coord_max[b] = used ? blocks_[b].coord_max : 0.0;
      s.nu[b] = used ? blocks_[b].nu : 0.0;
      s.coef_offset[b] = used ? int(blocks_[b].coef_offset) : 0;
    }
    s.kink_offset = int(kink_offset_);
  }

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

// ---- Reference ----------------------------------------------------------------------------------
// L_c = I_c ∫_0^{t_max} σsp_c(μ) A(r) e^{−σ_t,c (t + r)} dt by adaptive Gauss–Kronrod in double,
// per channel, in DESIGN's ξ = atan(x/h):  dt = h sec²ξ dξ, r = h sec ξ, μ = −sin ξ, restricted to
// r ≤ range (+∞: no restriction).  The ξ range is split where the integrand changes character so
// that every piece converges to rel_tol: at ξ = 0, at r = h 2^k (x = ±h √(4^k − 1); A = 1 grows like
// sec²ξ there), at the kinks of A (cut-off and clamp radii), and where the optical depth from the
// segment start reaches 1, 4, 16, … (t + r = c ⟺ x = (K² − h²)/(2K), K = c − t0).  h = 0 (the
// ray through the light) is integrated in t, split at the light; it diverges for 1/r² (+∞).
inline Rgb compute_point_inscatter_reference(const Medium& medium, const Attenuation& attenuation,
                                             const Rgb& intensity, const glm::dvec3& origin,
                                             const glm::dvec3& dir, const glm::dvec3& light_pos,
                                             double t_max,
                                             double range = std::numeric_limits<double>::infinity(),
                                             double rel_tol = 1e-12) {
  attenuation.validate();
  Rgb out(0.0);
  const glm::dvec3 w = light_pos - origin;
  const double t0 = glm::dot(w, dir);
  const double h = glm::length(glm::cross(w, dir));
  double xa = -t0, xb = t_max - t0;
  if (std::isfinite(range)) {
    if (!(h < range)) return out;
    const double X = std::sqrt((range - h) * (range + h));
    xa = std::clamp(xa, -X, X);
    xb = std::clamp(xb, -X, X);
  }
  if (!(xb > xa)) return out;
  const Rgb st = medium.sigma_t();
  const double kinks[2] = {attenuation.cutoff_radius(), attenuation.clamp_radius()};
  if (h == 0.0) {
    if (attenuation.kind == AttenuationKind::inverse_square) {
      return Rgb(std::numeric_limits<double>::infinity());
    }
    for (int c = 0; c < 3; ++c) {
      std::vector<double> cuts = {xa, xb};
      if (xa < 0.0 && xb > 0.0) cuts.push_back(0.0);
      for (double r : kinks) {
        if (r > 0.0 && std::isfinite(r)) cuts.push_back(r), cuts.push_back(-r);
      }
      std::sort(cuts.begin(), cuts.end());
      double sum = 0.0;
      for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
        const double lo = std::max(cuts[k], xa), hi = std::min(cuts[k + 1], xb);
        if (!(hi > lo)) continue;
        auto f = [&](double x) {
          const double r = std::abs(x);
          return medium.sigma_s_phase(x > 0.0 ? -1.0 : 1.0)[c] * attenuation.evaluate(r) *
                 std::exp(-st[c] * (t0 + x + r));
        };
        sum += quad::gauss_kronrod(f, lo, hi, rel_tol, 1e-300, 20000).value;
      }
      out[c] = intensity[c] * sum;
    }
    return out;
  }
  const double xi_a = std::atan(xa / h), xi_b = std::atan(xb / h);
  for (int c = 0; c < 3; ++c) {
    if (!(medium.sigma_s()[c] > 0.0)) continue;
    std::vector<double> cuts = {xi_a, xi_b, 0.0};
    const double xmax = std::max(std::abs(xa), std::abs(xb));
    for (double p = 2.0; h * std::sqrt(p * p - 1.0) < xmax; p *= 2.0) {
      const double xi = std::atan(std::sqrt(p * p - 1.0));
      cuts.push_back(xi);
      cuts.push_back(-xi);
    }
    for (double r : kinks) {
      if (r > h && std::isfinite(r)) {
        const double xi = std::acos(h / r);
        cuts.push_back(xi);
        cuts.push_back(-xi);
      }
    }
    if (st[c] > 0.0) {
      const double c0 = (t0 + xa) + std::hypot(h, xa);
      for (double tau = 1.0; tau < 1e4; tau *= 4.0) {
        const double K = c0 + tau / st[c] - t0;
        if (!(K > 0.0)) continue;
        const double x = (K - h) * (K + h) / (2.0 * K);
        if (x >= xb) break;
        if (x > xa) cuts.push_back(std::atan(x / h));
      }
    }
    std::sort(cuts.begin(), cuts.end());
    auto f = [&](double xi) {
      const double cx = std::cos(xi), sx = std::sin(xi);
      const double x = h * std::tan(xi), r = h / cx;
      return medium.sigma_s_phase(-sx)[c] * attenuation.evaluate(r) * (r / cx) *
             std::exp(-st[c] * ((t0 + x) + r));
    };
    double sum = 0.0;
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      const double lo = std::max(cuts[k], xi_a), hi = std::min(cuts[k + 1], xi_b);
      if (!(hi > lo)) continue;
      sum += quad::gauss_kronrod(f, lo, hi, rel_tol, 1e-300, 20000).value;
    }
    out[c] = intensity[c] * sum;
  }
  return out;
}

}  // namespace media

#endif  // MEDIA_LIGHT_TABLE_H
