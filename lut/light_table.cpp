// SPDX-License-Identifier: Apache-2.0
// The build of the per-light point-light table (media/tables/point_light_table.h: the method, its error bound
// and the lookups, which stay inline there): the rows' geometry, the fitted-Boole cell integrals,
// the Gauss-2 prefactors and the Hermite coefficients the lookups read; and the adaptive-quadrature
// reference it is measured against.
#include "media/tables/point_light_table.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "media/quadrature.h"

namespace media {

struct PointLightTable::Row {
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

struct PointLightTable::Gauss2 {
  double t1, t2, w1, w2, exprel;  // exprel = m_0 = (1 − e^{−z})/z
  double emz;                     // e^{−z}
  double dt1 = 0.0, dt2 = 0.0, dw1 = 0.0;
};

PointLightTable::PointLightTable(const Medium& medium, const Attenuation& attenuation, double range,
                                 PointLightTableOptions options)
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

PointLightTable::Row PointLightTable::make_row(const Block& b, double h) const {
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

double PointLightTable::row_h(const Block& b, int j) const {
  const double c = b.coord_of(j);
  return b.inner ? r1_ / std::cosh(c) : h_from_eta(c);
}

double PointLightTable::atten(const Row& g, double r, double p, double dp_exit) const {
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

Rgb PointLightTable::integrand(const Medium& m, const Row& g, double eq, double eta_minus_q) const {
  const double r = 0.5 * g.h * (eq + 1.0 / eq);
  const double e2 = eq * eq;
  const double mu = (1.0 - e2) / (1.0 + e2);
  const double p = g.h * eq;
  const bool cut = att_.kind == AttenuationKind::polynomial || att_.kind == AttenuationKind::windowed_inverse_square;
  const double dp_exit = cut ? p * std::expm1(eta_minus_q) : 0.0;
  return m.sigma_s_phase(mu) * (atten(g, r, p, dp_exit) * r);
}

double PointLightTable::smooth_factor(const Row& g, bool clamped, double pp, double dpp_exit, double* dlogf) const {
  double dl = 0.0;
  const double f = kernels::light_table_smooth_factor<double>(shape_, g.h, g.p_exit, clamped, pp, dpp_exit, dl);
  if (dlogf) *dlogf = dl;
  return f;
}

double PointLightTable::exp_moments(double z, double m[5]) {
  return kernels::light_table_exp_moments<double>(z, m[0], m[1], m[2], m[3], m[4]);
}

PointLightTable::Gauss2 PointLightTable::gauss2(double z, bool deriv) {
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

double PointLightTable::prefactor(const Row& g, bool clamped, double p, double dp, double dp_exit, int c,
                                  double* dlog_dq) const {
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

double PointLightTable::fitted_boole_weights(double Z, double w[5]) {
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

void PointLightTable::cell_integral(const Medium& m, const Row& g, double dq, double eq_a, double emq_a,
                                    const Rgb& ga, const Rgb& gb, const double u[3], double out[3],
                                    double decay[3]) const {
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

void PointLightTable::build_row(const Medium& m, Block& b, int j) {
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

void PointLightTable::hermite(double y0, double y1, double d0, double d1, double* k) {
  k[0] = y0;
  k[1] = d0;
  k[2] = 3.0 * (y1 - y0) - 2.0 * d0 - d1;
  k[3] = 2.0 * (y0 - y1) + d0 + d1;
}

void PointLightTable::make_shape() {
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

// The reference of media/tables/point_light_table.h (its comment has the method).
Rgb compute_point_inscatter_reference(const Medium& medium, const Attenuation& attenuation,
                                             const Rgb& intensity, const glm::dvec3& origin,
                                             const glm::dvec3& dir, const glm::dvec3& light_pos,
                                             double t_max, double range, double rel_tol) {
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
