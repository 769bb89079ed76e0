// SPDX-License-Identifier: Apache-2.0
// polyvol::fit from an installed polyvol: one HG lobe fitted to a sampled HG curve.
#include <media/fit/fit.h>

#include <cmath>
#include <cstdio>

int main() {
  media::PhaseCurve curve;
  const double g = 0.6;
  for (int i = 0; i <= 32; ++i) {
    const double mu = -1.0 + i / 16.0;
    curve.mu.push_back(mu);
    curve.value.push_back((1 - g * g) / std::pow(1 + g * g - 2 * g * mu, 1.5));
  }
  const media::FitResult fit = media::fit_phase(curve);
  std::printf("lobes %zu, rms log error %.3g\n", fit.lobes.size(), fit.rms_log_error);
  return (!fit.lobes.empty() && fit.rms_log_error < 0.05) ? 0 : 1;
}
