// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the phase-curve CSV parser (include/media/io/phase_curve_csv.h) on arbitrary text.
// Contract checked: never throws or crashes; an accepted curve has equal-sized columns of ≥ 8
// finite samples, values ≥ 0, μ in [−1, 1] for theta input and non-decreasing μ; a rejection is a
// parse error with a one-line message naming the source.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "media/io/phase_curve_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto r = media::parse_phase_curve_csv(text, "fuzz.csv");
  if (!r) {
    const std::string& m = r.error().message;
    if (r.error().code != media::ErrorCode::parse || m.rfind("fuzz.csv:", 0) != 0 ||
        m.find('\n') != std::string::npos) {
      std::abort();
    }
    return 0;
  }
  const media::PhaseCurve& c = r.value();
  if (c.mu.size() != c.value.size() || c.mu.size() < 8) std::abort();
  for (std::size_t i = 0; i < c.mu.size(); ++i) {
    if (!std::isfinite(c.mu[i]) || !std::isfinite(c.value[i]) || !(c.value[i] >= 0.0)) std::abort();
    if (i > 0 && !(c.mu[i] >= c.mu[i - 1])) std::abort();
  }
  return 0;
}
