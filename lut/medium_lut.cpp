// SPDX-License-Identifier: Apache-2.0
// The build of the medium-only point/spot table (media/tables/medium_lut.h: the parameterisation, the
// error model and the lookups, which stay inline there): the per-texel and per-column quadrature
// of the tails T_w(u, y) in double, the table's edges from their limits, and the threaded build.
#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "media/parallel.h"
#include "media/kernels/point_tail.h"
#include "media/tables/medium_lut.h"

namespace media {

double detail::psi(double k) {
  return quad::gauss_kronrod([k](double q) { return std::exp(-k * q) / ((1.0 + q) * (1.0 + q)); }, 0.0,
                             HUGE_VAL, 1e-13, 1e-300, 4000)
      .value;
}

namespace {

double tail_weight(int layer, double xi) {
  return layer == lut_layer_one ? 1.0 : (layer == lut_layer_sin ? std::sin(xi) : std::cos(xi));
}

// Breakpoints of a texel's tail integral over [ξ, π/2], ξ = 2 atan y − π/2: the exponential's
// decay scale 1/(u dy/dξ) (dy/dξ = (1 + y²)/2) and the forward phase peak at ξ = −π/2 (μ = 1), so
// the adaptive rule never has to find them by luck.  Sorted; at most 6 (a fixed array: this runs
// once per texel).  Returns the count.
int point_tail_cuts(double u, double y, double xi, double (&cuts)[6]) {
  int n = 0;
  cuts[n++] = xi;
  const double scale = u > 0.0 ? 2.0 / (u * (1.0 + y * y)) : HUGE_VAL;
  for (double c : {1.0, 8.0}) {
    if (xi + c * scale < 0.5 * MEDIA_PI) cuts[n++] = xi + c * scale;
  }
  for (double c : {0.01, 0.1}) {
    if (-0.5 * MEDIA_PI + c > xi) cuts[n++] = -0.5 * MEDIA_PI + c;
  }
  cuts[n++] = 0.5 * MEDIA_PI;
  for (int i = 1; i < n; ++i) {  // insertion sort (n ≤ 6)
    for (int j = i; j > 0 && cuts[j] < cuts[j - 1]; --j) std::swap(cuts[j], cuts[j - 1]);
  }
  return n;
}

// The tail integrand's exponential e^{−u (y(x) − y(ξ))} at x, y(x) − y(ξ) as sin(Δ/2)/(cos A′ cos A)
// (y = tan A, A = π/4 + ξ/2: no cancellation), with the ξ factor cos_a0 = cos(π/4 + ξ/2) hoisted out (the same operations, so the
// same bits).  Shared by compute_point_tail and compute_point_tails.
double point_tail_decay(double u, double xi, double cos_a0, double x) {
  if (!(u > 0.0)) return 1.0;
  const double c = std::cos(0.25 * MEDIA_PI + 0.5 * x) * cos_a0;
  return c > 0.0 ? std::exp(-u * (std::sin(0.5 * (x - xi)) / c)) : 0.0;
}

}  // namespace

double compute_point_tail(const PhaseFunction& p, PhaseMode mode, int layer, double u, double y) {
  const double xi = 2.0 * std::atan(y) - 0.5 * MEDIA_PI;
  const double cos_a0 = std::cos(0.25 * MEDIA_PI + 0.5 * xi);
  auto f = [&](double x) {
    return p.evaluate(-std::sin(x), mode) * tail_weight(layer, x) * point_tail_decay(u, xi, cos_a0, x);
  };
  double cuts[6];
  const int n = point_tail_cuts(u, y, xi, cuts);
  double sum = 0.0;
  for (int i = 0; i + 1 < n; ++i) {
    if (cuts[i + 1] <= cuts[i]) continue;
    sum += quad::gauss_kronrod(f, cuts[i], cuts[i + 1], 1e-9, 1e-300, 2000).value;
  }
  return sum;
}

void compute_point_tails(const Medium& m, int layers, double u, double y, double* out) {
  if (layers != 1 && layers != 3) fail("compute_point_tails.layers", double(layers), "must be 1 or 3");
  const std::vector<PhaseTerm>& terms = m.terms();
  const std::size_t nt = terms.size();
  if (nt == 0) return;  // no phase terms: nothing to write
  const PhaseMode mode = m.mode();
  if (layers == 1 && nt == 1) {  // nothing to share: the scalar rule (same bits)
    out[0] = compute_point_tail(terms[0].phase, mode, lut_layer_one, u, y);
    return;
  }
  const double xi = 2.0 * std::atan(y) - 0.5 * MEDIA_PI;
  const double cos_a0 = std::cos(0.25 * MEDIA_PI + 0.5 * xi);
  auto f = [&](double x, double* o) {
    const double e = point_tail_decay(u, xi, cos_a0, x);
    const double sx = std::sin(x), cx = layers == 3 ? std::cos(x) : 0.0;
    for (std::size_t c = 0; c < nt; ++c) {
      const double pe = terms[c].phase.evaluate(-sx, mode) * e;
      o[c] = pe;
      if (layers == 3) {
        o[nt + c] = pe * sx;
        o[2 * nt + c] = pe * cx;
      }
    }
  };
  double cuts[6];
  const int n = point_tail_cuts(u, y, xi, cuts);
  // compute_point_tail's rule per breakpoint interval: each interval converges relative to its
  // own value (the tail beyond the decay scales holds e^-8 of the total and must still be found
  // by bisection: against the whole integral's tolerance one K15 that misses the decay would do).
  const std::size_t k = std::size_t(layers) * nt;
  std::vector<double> part(k);
  for (std::size_t i = 0; i < k; ++i) out[i] = 0.0;
  for (int i = 0; i + 1 < n; ++i) {
    if (cuts[i + 1] <= cuts[i]) continue;
    quad::gauss_kronrod_n(f, int(k), std::span<const double>(cuts + i, 2), 1e-9, 1e-300, 2000, part.data());
    for (std::size_t j = 0; j < k; ++j) out[j] += part[j];
  }
}

namespace {

// One column's shared quadrature of T(u, y) = ∫_0^Θ p(−sin ξ') w(ξ') e^{−u D(φ)} dφ over the offset
// φ = ξ' − ξ(y) ∈ [0, Θ], Θ = π/2 − ξ(y) = 2 atan(1/y), with the exponent's factor
//   D(φ) = y(ξ') − y = sin(φ/2)/(sin(θ/2) sin(Θ/2)),   θ = Θ − φ   (no cancellation at either end).
// The integrand's features all sit at the two ends of [0, Θ]: the exponential's decay scale
// 2/(u (1 + y²)) and the forward lobe (half-width ≈ 2w in ξ around ξ = −π/2) at φ = 0, the
// backward lobe (≈ 2 w_b around ξ = π/2) and the e^{−2u/θ} onset at θ = 0.  So the panels are
// geometric (ratio 3) from each end to the middle Θ/2, 8-point Gauss–Legendre each, down to the
// finest scale any row needs: φ_0 = min(2/(u_max (1 + y²)), α_y + 2w)/2 at the start (α_y =
// ξ(y) + π/2) and θ_0 = min(w_b, u_min/10) at the end (u_min the smallest positive u: below θ_0
// the exponential is ≤ e^{−20}, or the backward lobe is flat).  The 8-point rule (exact to degree
// 15) on a ratio-3 panel of e^{−c φ} or of a lobe of width ≥ the panel's start errs by ≲ 1e-10 of
// the panel's value (ratio 2 costs 1.5× the nodes for no change visible in fp32 texels;
// tests/point_lut_test.cpp bounds the texels by 1e-8 against an independent quadrature).  Nodes are stored in increasing D, so a row stops at the first node with u D > 60
// (e^{−60} ≈ 1e-26: below 1e-12 of T even where a backward lobe's peak p(−1) exceeds the
// start's phase value 1e13-fold, |g| ≤ 0.9999).
struct ColumnRule {
  std::vector<double> d;       // D at each node, increasing
  std::vector<double> values;  // per node, per layer and term: GL weight · p · w(ξ')
};

ColumnRule column_rule(const Medium& m, int layers, double y, double w, double wb, double u_min,
                              double u_max) {
  static const quad::GaussLegendreRule gl = quad::gauss_legendre(8);
  const std::vector<PhaseTerm>& terms = m.terms();
  const std::size_t nt = terms.size(), per = std::size_t(layers) * nt;
  double big_theta, alpha_y, s_half;
  kernels::point_tail_column(y, big_theta, alpha_y, s_half);
  const double half = 0.5 * big_theta;
  double phi0, theta0;
  kernels::point_tail_starts(y, w, wb, u_min < HUGE_VAL ? u_min : 0.0, u_max, alpha_y, half, phi0, theta0);
  theta0 = std::min(std::max(theta0, 1e-300), half);
  // Panels as (lo, hi) in φ from the start and in θ from the end; each end's list ascends.
  std::vector<double> ends_phi = {0.0}, ends_theta = {0.0};
  for (double a = phi0; a < half; a *= 3.0) ends_phi.push_back(a);
  ends_phi.push_back(half);
  for (double a = theta0; a < half; a *= 3.0) ends_theta.push_back(a);
  ends_theta.push_back(half);
  ColumnRule r;
  r.d.reserve(8 * (ends_phi.size() + ends_theta.size()));
  r.values.reserve(r.d.capacity() * per);
  const PhaseMode mode = m.mode();
  auto node = [&](double phi, double theta, double weight) {
    // ξ' = π/2 − θ: μ = −sin ξ' = −cos θ; sin ξ' = cos θ, cos ξ' = sin θ.  Near the start the
    // forward pole is at α = α_y + φ: μ = cos α there (the same value, formed from the small side).
    double mu, d, ct;
    kernels::point_tail_node(phi, theta, alpha_y, half, s_half, mu, d, ct);
    r.d.push_back(d);
    const double st = -mu;
    for (std::size_t c = 0; c < nt; ++c) {
      const double pv = weight * terms[c].phase.evaluate(mu, mode);
      r.values.push_back(pv);
      if (layers == 3) {
        r.values.push_back(pv * st);
        r.values.push_back(pv * ct);
      }
    }
  };
  for (std::size_t i = 0; i + 1 < ends_phi.size(); ++i) {
    const double mid = 0.5 * (ends_phi[i] + ends_phi[i + 1]), hw = 0.5 * (ends_phi[i + 1] - ends_phi[i]);
    for (int k = 0; k < 8; ++k) {
      const double phi = mid + hw * gl.x[std::size_t(k)];
      node(phi, big_theta - phi, hw * gl.w[std::size_t(k)]);
    }
  }
  for (std::size_t i = ends_theta.size() - 1; i > 0; --i) {
    const double mid = 0.5 * (ends_theta[i] + ends_theta[i - 1]), hw = 0.5 * (ends_theta[i] - ends_theta[i - 1]);
    for (int k = 7; k >= 0; --k) {
      const double theta = mid + hw * gl.x[std::size_t(k)];
      node(big_theta - theta, theta, hw * gl.w[std::size_t(k)]);
    }
  }
  return r;
}

}  // namespace

void compute_point_column_tails(const Medium& m, int layers, double y, double w, double wb,
                                std::span<const double> us, double* out) {
  if (layers != 1 && layers != 3) fail("compute_point_column_tails.layers", double(layers), "must be 1 or 3");
  const std::size_t nt = m.terms().size(), per = std::size_t(layers) * nt;
  if (nt == 0 || us.empty()) return;
  double u_min = HUGE_VAL, u_max = 0.0;
  for (double u : us) {
    if (u > 0.0) u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
  }
  const ColumnRule rule = column_rule(m, layers, y, w, wb, u_min, u_max);
  // values are stored per node as [term][layer]; out wants [layer][term].
  std::vector<double> acc(per);
  for (std::size_t r = 0; r < us.size(); ++r) {
    std::fill(acc.begin(), acc.end(), 0.0);
    const double u = us[r];
    for (std::size_t k = 0; k < rule.d.size(); ++k) {
      const double a = u * rule.d[k];
      if (a > MEDIA_POINT_TAIL_EXP_CUT) break;  // the device bake's cut too
      const double e = u > 0.0 ? std::exp(-a) : 1.0;
      const double* v = rule.values.data() + k * per;
      for (std::size_t j = 0; j < per; ++j) acc[j] += e * v[j];
    }
    double* o = out + r * per;
    for (std::size_t c = 0; c < nt; ++c) {
      for (int l = 0; l < layers; ++l) o[std::size_t(l) * nt + c] = acc[c * std::size_t(layers) + std::size_t(l)];
    }
  }
}


void MediumLut::check_build(const Medium& medium, const LutOptions& o) {
  detail::check_lut_shape(o.nx, o.nz, medium.terms().size());
  const int layers = o.spot_layers ? 3 : 1;
  const std::size_t nt = medium.terms().size();
  const double texels = double(o.nx) * double(o.nz);
  const std::string size = std::to_string(o.nx) + "x" + std::to_string(o.nz);
  const std::string what = std::to_string(layers) + (layers == 1 ? " layer x " : " layers x ") + std::to_string(nt) +
                           (nt == 1 ? " term" : " terms") + " x " + size + " texels x 4 bytes";
  // The table itself dominates: the column map (8 bytes per column) and the per-worker scratch are
  // below 1 % of it.
  const double bytes = 4.0 * layers * double(nt) * texels + 8.0 * o.nx;
  if (texels > double(lut_max_texels)) {
    fail("lut.size", size,
         std::to_string(static_cast<long long>(texels)) + " texels exceed the limit of " +
             std::to_string(lut_max_texels) + " (e.g. 8192x2048); the table would need " + format_bytes(bytes) +
             " (" + what + ")");
  }
  require_table_memory("lut.size", size, bytes, what);
}

std::vector<double> MediumLut::column_ys(const Medium& medium, int nx) {
  const double w = peak_width_for(medium), wb = back_peak_width_for(medium);
  std::vector<double> ys(std::size_t(std::max(nx, 0)), HUGE_VAL);
  for (int ix = 0; ix + 1 < nx; ++ix) ys[std::size_t(ix)] = y_from_x(double(ix) / (nx - 1), w, wb);
  return ys;
}

MediumLut MediumLut::build(const Medium& medium, const LutOptions& o) {
  check_build(medium, o);
  const int layers = o.spot_layers ? 3 : 1;
  const int nt = int(medium.terms().size());
  const double w = peak_width_for(medium), wb = back_peak_width_for(medium);
  const double wz = kernels::point_lut_depth_width(w, wb);  // the z map's and the envelope's scale
  std::vector<float> data(std::size_t(layers) * o.nz * o.nx * nt);
  // The column map x → y is the same for every row: solved once per column (an 80-step
  // bisection, ~15 % of the build when it was repeated per texel).
  const std::vector<double> ys = column_ys(medium, o.nx);
  // One work item per column of x: compute_point_column_tails gives every row's layers and terms
  // from one set of quadrature nodes (the phase values shared by the column's rows), the table's
  // edges come from their limits.
  const PhaseMode mode = medium.mode();
  auto store = [&](int layer, int iz, int ix, int c, double r) {
    float v = float(r);
    if (o.precision == LutPrecision::f16) v = round_to_half(v);
    data[((std::size_t(layer) * o.nz + iz) * o.nx + ix) * nt + c] = v;
  };
  auto phase = [&](int c, double mu) { return medium.terms()[std::size_t(c)].phase.evaluate(mu, mode); };
  auto column = [&](int ix, const Cancel& stop) {
    stop.check();
    if (ix == o.nx - 1) {  // y = ∞: R = p(−1) w(∞) (1 + k) ψ(k)
      for (int iz = 0; iz < o.nz; ++iz) {
        const double z = double(iz) / (o.nz - 1);
        const double k_factor = iz == o.nz - 1 ? 1.0 : [&] {
          const double k = kernels::point_lut_k_from_z(z);  // at y = ∞, k is the coordinate
          return (1.0 + k) * detail::psi(k);
        }();
        for (int layer = 0; layer < layers; ++layer) {
          const double w_inf = layer == lut_layer_cos ? 0.0 : 1.0;
          for (int c = 0; c < nt; ++c) store(layer, iz, ix, c, phase(c, -1.0) * w_inf * k_factor);
        }
      }
      return;
    }
    const double y = ys[std::size_t(ix)];
    const double xi = 2.0 * std::atan(y) - 0.5 * MEDIA_PI;
    for (int layer = 0; layer < layers; ++layer) {  // u = ∞: Watson's lemma
      for (int c = 0; c < nt; ++c) {
        store(layer, o.nz - 1, ix, c, kernels::point_tail_edge_watson(phase(c, -std::sin(xi)), tail_weight(layer, xi), y, wz));
      }
    }
    std::vector<double> us(std::size_t(o.nz - 1));
    for (int iz = 0; iz + 1 < o.nz; ++iz) us[std::size_t(iz)] = kernels::point_lut_u_from_zy(double(iz) / (o.nz - 1), y, wz);
    std::vector<double> tails(us.size() * std::size_t(layers) * nt);
    compute_point_column_tails(medium, layers, y, w, wb, us, tails.data());
    for (int iz = 0; iz + 1 < o.nz; ++iz) {
      const double env = kernels::point_lut_envelope(us[std::size_t(iz)], y, wz);
      const double* t = tails.data() + std::size_t(iz) * layers * nt;
      for (int layer = 0; layer < layers; ++layer) {
        for (int c = 0; c < nt; ++c) store(layer, iz, ix, c, t[std::size_t(layer * nt + c)] / env);
      }
    }
  };
  parallel_for(o.nx, o.threads, column, o.cancel, o.progress);
  if (o.progress) o.progress(1.0);
  return MediumLut(medium, o.nx, o.nz, layers, o.precision, std::move(data), o.filter);
}


}  // namespace media
