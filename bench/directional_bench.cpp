// SPDX-License-Identifier: Apache-2.0
// Directional in-scatter throughput: the closed form (RGB, 3 phase terms) against
//   (a) a bare loop of 3 exp calls on the same data (the floor any per-channel evaluation pays),
//   (b) a trapezoidal ray march of the same integral at 1e-4 relative accuracy.
// All benchmarks process the same N rays per iteration, so times compare directly.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "bench_ratio.h"
#include "media/inscatter.h"

namespace {

constexpr int kRays = 4096;

struct Data {
  media::Medium medium;
  std::vector<float> mu, depth;
  std::array<float, 3> sigma_t{};
  Data()
      : medium({{media::PhaseFunction::henyey_greenstein(0.76), media::Rgb(0.011, 0.012, 0.014)},
                {media::PhaseFunction::rayleigh(), media::Rgb(0.002, 0.005, 0.011)},
                {media::PhaseFunction::henyey_greenstein(-0.31), media::Rgb(0.003, 0.003, 0.004)}},
               media::Rgb(0.002, 0.002, 0.003)) {
    std::mt19937 g(5);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const media::Rgb st = medium.sigma_t();
    for (int c = 0; c < 3; ++c) sigma_t[std::size_t(c)] = float(st[c]);
    for (int i = 0; i < kRays; ++i) {
      mu.push_back(2.0f * u(g) - 1.0f);
      // Optical depths log-uniform in [0.1, 10] (thin haze to thick fog) in the green channel.
      const float tau = 0.1f * std::pow(100.0f, u(g));
      depth.push_back(tau / sigma_t[1]);
    }
  }
};

const Data& data() {
  static const Data d;
  return d;
}

void BM_BareExp3(benchmark::State& state) {
  const Data& d = data();
  std::vector<float> out(3 * kRays);
  for (auto _ : state) {
    for (int i = 0; i < kRays; ++i) {
      for (int c = 0; c < 3; ++c) out[3 * i + c] = std::exp(-d.sigma_t[std::size_t(c)] * d.depth[i]);
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kRays);
}
BENCHMARK(BM_BareExp3);

void BM_ClosedForm3Terms(benchmark::State& state) {
  const Data& d = data();
  const media::DirectionalInscatterF eval(d.medium);
  std::vector<float> out(3 * kRays);
  for (auto _ : state) {
    eval.evaluate_batch(kRays, d.mu.data(), d.depth.data(), out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kRays);
}
BENCHMARK(BM_ClosedForm3Terms);

void BM_ClosedForm3TermsScalar(benchmark::State& state) {
  // One ray at a time through evaluate() (no batching): what a per-pixel caller pays.
  const Data& d = data();
  const media::DirectionalInscatterF eval(d.medium);
  std::vector<float> out(3 * kRays);
  for (auto _ : state) {
    for (int i = 0; i < kRays; ++i) eval.evaluate(d.mu[std::size_t(i)], d.depth[std::size_t(i)], &out[3 * std::size_t(i)]);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kRays);
}
BENCHMARK(BM_ClosedForm3TermsScalar);

// Trapezoidal ray march of ∫₀^d σsp e^{−σ_t t} dt.  The trapezoid's relative error on an
// exponential is (σ_t h)²/12 to leading order, so h = √(12·0.95e-4)/σ_t,max gives 1e-4 (the
// next order and float rounding take up the 5 % margin; the achieved error is reported); the step
// count is chosen per ray from its optical depth (`fixed` = false: the most favourable choice for
// the baseline) or, as a renderer with one step count per frame must, the count that reaches
// 1e-4 on every ray (`fixed` = true).  `recurrence` = false evaluates e^{−σ_t t} at every step
// as a shadowed ray marcher does (its samples also fetch the shadow map); true uses
// T_{k+1} = T_k e^{−σ_t h} (the cheapest possible march).
template <bool recurrence, bool fixed>
void BM_RayMarch(benchmark::State& state) {
  const Data& d = data();
  const float h_tau = std::sqrt(12.0f * 0.95e-4f);
  std::vector<media::PhaseFunction> phases;
  std::vector<float> ss;
  for (const media::PhaseTerm& t : d.medium.terms()) {
    phases.push_back(t.phase);
    for (int c = 0; c < 3; ++c) ss.push_back(float(t.sigma_s[c]));
  }
  const float st_max = std::max({d.sigma_t[0], d.sigma_t[1], d.sigma_t[2]});
  int n_all = 1;
  for (float depth : d.depth) n_all = std::max(n_all, int(std::ceil(st_max * depth / h_tau)));
  auto march = [&](int i, float* out) {
    float sp[3] = {0, 0, 0};
    for (std::size_t k = 0; k < phases.size(); ++k) {
      const float p = phases[k].evaluate(d.mu[std::size_t(i)]);
      for (int c = 0; c < 3; ++c) sp[c] += ss[3 * k + std::size_t(c)] * p;
    }
    const float depth = d.depth[std::size_t(i)];
    const int n = fixed ? n_all : std::max(1, int(std::ceil(st_max * depth / h_tau)));
    const float h = depth / float(n);
    for (int c = 0; c < 3; ++c) {
      const float st = d.sigma_t[std::size_t(c)];
      float sum = 0.5f * (1.0f + std::exp(-st * depth));
      if constexpr (recurrence) {
        const float step = std::exp(-st * h);
        float tr = 1.0f;
        for (int j = 1; j < n; ++j) sum += (tr *= step);
      } else {
        for (int j = 1; j < n; ++j) sum += std::exp(-st * h * float(j));
      }
      out[c] = sp[c] * sum * h;
    }
  };
  std::vector<float> out(3 * kRays);
  // Accuracy check of the baseline against the closed form in double (reported as a counter).
  double worst = 0.0;
  for (int i = 0; i < kRays; ++i) {
    march(i, &out[3 * std::size_t(i)]);
    const media::Rgb ref = media::inscatter_directional(d.medium, d.mu[std::size_t(i)], d.depth[std::size_t(i)]);
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(out[3 * std::size_t(i) + std::size_t(c)] / ref[c] - 1.0));
  }
  for (auto _ : state) {
    for (int i = 0; i < kRays; ++i) march(i, &out[3 * std::size_t(i)]);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kRays);
  state.counters["max_rel_err"] = worst;
  state.counters["steps"] = fixed ? double(n_all) : -1.0;
}
BENCHMARK(BM_RayMarch<false, false>)->Name("BM_RayMarchTrapezoid_1e-4");
BENCHMARK(BM_RayMarch<false, true>)->Name("BM_RayMarchTrapezoidFixedSteps_1e-4");
BENCHMARK(BM_RayMarch<true, false>)->Name("BM_RayMarchTrapezoidRecurrence_1e-4");

void BM_ClosedFormAccuracy(benchmark::State& state) {
  // Not a speed benchmark: reports the float closed form's worst relative error on the same data.
  const Data& d = data();
  const media::DirectionalInscatterF eval(d.medium);
  double worst = 0.0;
  std::vector<float> all(3 * kRays);
  for (auto _ : state) {
    eval.evaluate_batch(kRays, d.mu.data(), d.depth.data(), all.data());
    for (int i = 0; i < kRays; ++i) {
      const float* out = &all[3 * std::size_t(i)];
      const media::Rgb ref = media::inscatter_directional(d.medium, d.mu[std::size_t(i)], d.depth[std::size_t(i)]);
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(out[c] / ref[c] - 1.0));
    }
  }
  state.counters["max_rel_err"] = worst;
}
BENCHMARK(BM_ClosedFormAccuracy)->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  polyvol_bench::add_ratio("BM_ClosedForm3Terms", "BM_BareExp3",
                           "closed form vs bare 3x exp loop (goal >= 0.5)");
  polyvol_bench::add_ratio("BM_ClosedForm3TermsScalar", "BM_BareExp3",
                           "closed form one ray at a time vs bare 3x exp loop");
  polyvol_bench::add_ratio("BM_ClosedForm3Terms", "BM_RayMarchTrapezoid_1e-4",
                           "speed-up over a trapezoid march, per-ray step count, 1e-4 (goal >= 100)");
  polyvol_bench::add_ratio("BM_ClosedForm3Terms", "BM_RayMarchTrapezoidFixedSteps_1e-4",
                           "speed-up over a trapezoid march, one step count for all rays, 1e-4");
  polyvol_bench::add_ratio("BM_ClosedForm3Terms", "BM_RayMarchTrapezoidRecurrence_1e-4",
                           "speed-up over the cheapest (recurrence) ray march at 1e-4");
  return polyvol_bench::run(argc, argv);
}
