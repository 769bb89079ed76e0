// SPDX-License-Identifier: Apache-2.0
// Phase fitting time per curve (the goal: under a second for K ≤ 3 on 1000 samples), next to
// the cost of one evaluation pass of the data term (the floor any fit pays per iteration).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "bench_ratio.h"
#include "media/fit/fit.h"
#include "media/kernels/phase.h"

namespace {

media::PhaseCurve curve() {
  media::PhaseCurve c;
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    const double mu = i == 0 ? -1.0 : i == n - 1 ? 1.0 : std::cos(MEDIA_PI * double(n - 1 - i) / (n - 1));
    c.mu.push_back(mu);
    c.value.push_back(0.55 * media::kernels::phase_hg(mu, 0.83) + 0.3 * media::kernels::phase_hg(mu, 0.21) +
                      0.15 * media::kernels::phase_hg(mu, -0.43));
  }
  return c;
}

void BM_Fit(benchmark::State& state) {
  const media::PhaseCurve c = curve();
  media::FitOptions o;
  o.lobes = int(state.range(0));
  o.hg_draine = state.range(1) != 0;
  for (auto _ : state) {
    const media::FitResult r = media::fit_phase(c, o);
    benchmark::DoNotOptimize(r.rms_log_error);
  }
}
BENCHMARK(BM_Fit)->Args({1, 0})->Args({2, 0})->Args({3, 0})->Args({2, 1})->Unit(benchmark::kMillisecond);

void BM_DataTermPass(benchmark::State& state) {
  // One pass of log p_fit over the 1000 samples for K = 3 (no derivatives).
  const media::PhaseCurve c = curve();
  double s = 0.0;
  for (auto _ : state) {
    for (double mu : c.mu) {
      s += std::log(0.5 * media::kernels::phase_hg(mu, 0.8) + 0.3 * media::kernels::phase_hg(mu, 0.2) +
                    0.2 * media::kernels::phase_hg(mu, -0.4));
    }
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_DataTermPass)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  polyvol_bench::add_ratio("BM_DataTermPass", "BM_Fit/3/0", "K = 3 fit (8 starts) cost in data-term passes");
  return polyvol_bench::run(argc, argv);
}
