// SPDX-License-Identifier: Apache-2.0
// Per-light point-light tables (media/tables/point_light_table.h) against a re-implementation of the original
// library's table, which lives only here:
//   RectTable — same layout (the same 160 rows in η and the same 128 columns in s), cumulative LEFT
//   Riemann sums of the unscaled integrand g(q) e^{−σ_t h e^q} from the chord entry, bilinear
//   lookups, L = I e^{−σ_t t0} [P(s_b) − P(s_a)] — the original's rectangle rule and prefix.
// Reported: build time of both tables at the same grid (128 × 160), lookup cost per ray, and as
// counters each table's max relative error on the same random rays (against the adaptive
// Gauss–Kronrod reference) — the goal is ≥ 100× lower error at comparable build time.  Our table
// stores 4 doubles per cell (a cubic), the rectangle table 1 per node, so a rectangle table with
// 4× the columns (the same bytes) is reported too.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench_ratio.h"
#include "media/tables/point_light_table.h"

namespace {

using media::Attenuation;
using media::PointLightTable;
using media::PointLightTableOptions;
using media::Rgb;

constexpr double kRange = 50.0;
constexpr int kRays = 1000;
constexpr int kRows = PointLightTableOptions{}.h_samples;  // the same rows as ours (160)

// The original's table: prefix of left sums over the same grid as PointLightTable's outer block.
class RectTable {
 public:
  RectTable(const media::Medium& m, const Attenuation& att, double range, int columns, int rows,
            double row_warp)
      : att_(att), R_(range), h_min_(1e-3 * range), N_(columns), rows_(rows), nu_(row_warp) {
    const Rgb st = m.sigma_t();
    for (int c = 0; c < 3; ++c) sigma_t_[c] = st[c];
    eta_max_ = eta_from_h(h_min_);
    P_.assign(std::size_t(rows_) * std::size_t(N_) * 3, 0.0);
    const double ds = 2.0 / double(N_ - 1);
    for (int j = 0; j < rows_; ++j) {
      const double v = double(j) / double(rows_ - 1);
      const double eta = eta_max_ * v * (1.0 - nu_ + nu_ * v);
      const double h = R_ / std::cosh(eta);
      double* P = &P_[std::size_t(j) * std::size_t(N_) * 3];
      for (int i = 0; i + 1 < N_; ++i) {
        const double s = -1.0 + double(i) * ds;
        const double q = warp(s) * eta, q1 = warp(s + ds) * eta;
        const double r = h * std::cosh(q);
        const Rgb sp = m.sigma_s_phase(-std::tanh(q));
        const double a = att_.kind == media::AttenuationKind::polynomial && r > R_ ? 0.0 : att_.evaluate(r);
        for (int c = 0; c < 3; ++c) {
          const double g = sp[c] * a * r * std::exp(-sigma_t_[c] * h * std::exp(q));
          P[std::size_t(i + 1) * 3 + std::size_t(c)] = P[std::size_t(i) * 3 + std::size_t(c)] + g * (q1 - q);
        }
      }
    }
  }
  Rgb lookup(const Rgb& I, double h, double t0, double t_end) const {
    Rgb out(0.0);
    if (!(h < R_)) return out;
    const double he = std::max(h, h_min_);
    const double eta = eta_from_h(he);
    const double X = std::sqrt((R_ - he) * (R_ + he));
    const double xa = std::clamp(-t0, -X, X), xb = std::clamp(t_end - t0, -X, X);
    if (!(xb > xa)) return out;
    const double e = eta / eta_max_;
    const double y = 2.0 * e / ((1.0 - nu_) + std::sqrt((1.0 - nu_) * (1.0 - nu_) + 4.0 * nu_ * e)) * double(rows_ - 1);
    const int j = std::clamp(int(y), 0, rows_ - 2);
    const double fy = y - double(j);
    double pa[3], pb[3];
    prefix(j, fy, unwarp(std::clamp(std::asinh(xa / he) / eta, -1.0, 1.0)), pa);
    prefix(j, fy, unwarp(std::clamp(std::asinh(xb / he) / eta, -1.0, 1.0)), pb);
    for (int c = 0; c < 3; ++c) out[c] = I[c] * std::exp(-sigma_t_[c] * t0) * (pb[c] - pa[c]);
    return out;
  }
  std::size_t bytes() const { return P_.size() * sizeof(double); }

 private:
  static double warp(double s) { return std::tanh(s) / std::tanh(1.0); }  // column_warp = 1
  static double unwarp(double w) { return std::atanh(w * std::tanh(1.0)); }
  double eta_from_h(double h) const {
    const double d = R_ - h;
    return std::log1p((d + std::sqrt(d * (R_ + h))) / h);
  }
  void prefix(int j, double fy, double s, double out[3]) const {
    const double x = (s + 1.0) / (2.0 / double(N_ - 1));
    const int i = std::clamp(int(x), 0, N_ - 2);
    const double fx = x - double(i);
    for (int c = 0; c < 3; ++c) {
      auto at = [&](int jj, int ii) { return P_[(std::size_t(jj) * std::size_t(N_) + std::size_t(ii)) * 3 + std::size_t(c)]; };
      out[c] = (1.0 - fy) * ((1.0 - fx) * at(j, i) + fx * at(j, i + 1)) + fy * ((1.0 - fx) * at(j + 1, i) + fx * at(j + 1, i + 1));
    }
  }
  Attenuation att_;
  double R_, h_min_, eta_max_ = 0.0;
  int N_, rows_;
  double nu_;
  double sigma_t_[3] = {0, 0, 0};
  std::vector<double> P_;
};

media::Medium bench_medium() {
  // Fog-like: three phase terms (as bench/directional_bench.cpp), σ_t R ≈ 0.9–1.4 for R = 50.
  return media::Medium({{media::PhaseFunction::henyey_greenstein(0.76), Rgb(0.011, 0.012, 0.014)},
                        {media::PhaseFunction::rayleigh(), Rgb(0.002, 0.005, 0.011)},
                        {media::PhaseFunction::henyey_greenstein(-0.31), Rgb(0.003, 0.003, 0.004)}},
                       Rgb(0.002, 0.002, 0.003));
}

Attenuation model(int k) {
  switch (k) {
    case 0: return Attenuation::none();
    case 1: return Attenuation::inverse_square();
    case 2: return Attenuation::polynomial(0.05, 0.4 / kRange, 0.5 / (kRange * kRange));
    default: return Attenuation::inverse_polynomial(0.6, 2.0 / kRange, 8.0 / (kRange * kRange), 0.05);
  }
}
const char* model_name(int k) {
  static const char* n[4] = {"None", "InverseSquare", "Polynomial", "InversePolynomial"};
  return n[k];
}

struct Ray {
  double h, t0, t_end;
  Rgb ref, full;  // reference on [0, t_end] and on [0, ∞)
};

// Random rays through the range sphere: h log-uniform in [h_min, R), the eye anywhere along the
// line with t0 ∈ [−2R, 2R] (inside or outside the sphere), t_end to beyond the exit (30 %) or
// uniform on the chord.
struct Case {
  media::Medium medium = bench_medium();
  Attenuation att;
  std::vector<Ray> rays;
  explicit Case(int k) : att(model(k)) {
    std::mt19937_64 g(1234 + std::uint64_t(k));
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const PointLightTable probe(medium, att, kRange, PointLightTableOptions{8, 8});
    const double R = probe.range(), h_min = 1e-3 * R;
    while (rays.size() < std::size_t(kRays)) {
      Ray r;
      r.h = h_min * std::pow(R / h_min, u(g));
      r.t0 = (4.0 * u(g) - 2.0) * R;
      const double X = std::sqrt(R * R - r.h * r.h);
      r.t_end = u(g) < 0.3 ? std::numeric_limits<double>::infinity() : std::max(0.0, r.t0 - X + 2.0 * X * u(g));
      const glm::dvec3 o(0.0), v(0.0, 0.0, 1.0), p(r.h, 0.0, r.t0);
      r.ref = media::compute_point_inscatter_reference(medium, att, Rgb(1.0), o, v, p, r.t_end, R);
      if (!(r.ref.g > 1e-300)) continue;  // misses the lit part
      r.full = media::compute_point_inscatter_reference(medium, att, Rgb(1.0), o, v, p,
                                                        std::numeric_limits<double>::infinity(), R);
      rays.push_back(r);
    }
  }
};

const Case& the_case(int k) {
  static std::map<int, std::unique_ptr<Case>> cases;
  auto& c = cases[k];
  if (!c) c = std::make_unique<Case>(k);
  return *c;
}

// Max errors over rays and channels: plain relative error over all rays and over rays with
// κ = (L_a + L_b)/(L_a − L_b) ≤ 100 (κ = 2 L_full/L − 1), and the bound's quantity
// ε_e = |ΔL|/(L_a + L_b) (media/tables/point_light_table.h), which is what a difference of two lookups controls.
struct Errors {
  double all = 0.0, kappa100 = 0.0, eps_e = 0.0;
};
template <class F>
Errors errors(const Case& cs, F&& lookup) {
  Errors e;
  for (const Ray& r : cs.rays) {
    const Rgb L = lookup(r);
    for (int c = 0; c < 3; ++c) {
      if (!(r.ref[c] > 0.0)) continue;
      const double d = std::abs(L[c] - r.ref[c]);
      e.all = std::max(e.all, d / r.ref[c]);
      if (2.0 * r.full[c] / r.ref[c] - 1.0 <= 100.0) e.kappa100 = std::max(e.kappa100, d / r.ref[c]);
      e.eps_e = std::max(e.eps_e, d / (2.0 * r.full[c] - r.ref[c]));
    }
  }
  return e;
}
void report(benchmark::State& state, const Errors& e, const char* prefix = "") {
  state.counters[std::string(prefix) + "max_rel_err"] = e.all;
  state.counters[std::string(prefix) + "max_rel_err_k100"] = e.kappa100;
  state.counters[std::string(prefix) + "max_eps_e"] = e.eps_e;
}

void BM_Build(benchmark::State& state, int k) {
  const Case& cs = the_case(k);
  for (auto _ : state) {
    PointLightTable t(cs.medium, cs.att, kRange);
    benchmark::DoNotOptimize(&t);
  }
  const PointLightTable t(cs.medium, cs.att, kRange);
  report(state, errors(cs, [&](const Ray& r) { return t.lookup_segment(Rgb(1.0), r.h, r.t0, 0.0, r.t_end); }));
  const Errors bl = errors(cs, [&](const Ray& r) {
    return t.lookup_segment(Rgb(1.0), r.h, r.t0, 0.0, r.t_end, media::LightTableFilter::bilinear);
  });
  state.counters["bilinear_max_rel_err"] = bl.all;
  state.counters["bytes"] = double(t.bytes());
  state.counters["blocks"] = t.blocks();
}

void BM_BuildRect(benchmark::State& state, int k, int columns) {
  const Case& cs = the_case(k);
  const PointLightTable probe(cs.medium, cs.att, kRange, PointLightTableOptions{8, 8});
  for (auto _ : state) {
    RectTable t(cs.medium, cs.att, probe.range(), columns, kRows, 0.5);
    benchmark::DoNotOptimize(&t);
  }
  const RectTable t(cs.medium, cs.att, probe.range(), columns, kRows, 0.5);
  report(state, errors(cs, [&](const Ray& r) { return t.lookup(Rgb(1.0), r.h, r.t0, r.t_end); }));
  state.counters["bytes"] = double(t.bytes());
}

void BM_Lookup(benchmark::State& state, int k) {
  const Case& cs = the_case(k);
  const PointLightTable t(cs.medium, cs.att, kRange);
  for (auto _ : state) {
    for (const Ray& r : cs.rays) benchmark::DoNotOptimize(t.lookup_segment(Rgb(1.0), r.h, r.t0, 0.0, r.t_end));
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(cs.rays.size()));
}

void BM_LookupRect(benchmark::State& state, int k) {
  const Case& cs = the_case(k);
  const PointLightTable probe(cs.medium, cs.att, kRange, PointLightTableOptions{8, 8});
  const RectTable t(cs.medium, cs.att, probe.range(), 128, kRows, 0.5);
  for (auto _ : state) {
    for (const Ray& r : cs.rays) benchmark::DoNotOptimize(t.lookup(Rgb(1.0), r.h, r.t0, r.t_end));
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(cs.rays.size()));
}

void register_all() {
  for (int k = 0; k < 4; ++k) {
    const std::string m = model_name(k);
    benchmark::RegisterBenchmark(("BM_Build/" + m).c_str(), BM_Build, k)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_BuildRect/" + m).c_str(), BM_BuildRect, k, 128)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_BuildRect512/" + m).c_str(), BM_BuildRect, k, 512)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_Lookup/" + m).c_str(), BM_Lookup, k);
    benchmark::RegisterBenchmark(("BM_LookupRect/" + m).c_str(), BM_LookupRect, k);
    polyvol_bench::add_ratio("BM_Build/" + m, "BM_BuildRect/" + m,
                             "rect build time / ours, same 128x160 grid (goal: comparable)");
    polyvol_bench::add_ratio("BM_Lookup/" + m, "BM_LookupRect/" + m, "rect lookup time / ours, per ray");
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  return polyvol_bench::run(argc, argv);
}
