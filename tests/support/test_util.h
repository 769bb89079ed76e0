// SPDX-License-Identifier: Apache-2.0
// Shared helpers for the GoogleTest suites: reference integrals over the sphere, seeded RNG,
// THE relative error of every test (rel_err), the sweeps' repetition scale, whole-file reads and
// writes, and shell quoting for the tests that run the CLIs.
#ifndef POLYVOL_TESTS_TEST_UTIL_H
#define POLYVOL_TESTS_TEST_UTIL_H

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "media/errors.h"
#include "media/kernels/prelude.h"
#include "media/quadrature.h"

namespace media::test {

// The field a ValidationError from f() names, or "(no error)" when f() does not throw one.
template <class F>
std::string thrown_field(F&& f) {
  try {
    f();
  } catch (const ValidationError& e) {
    return e.field();
  }
  return "(no error)";
}

// 2π ∫_{-1}^{1} f(μ) dμ by adaptive Gauss–Kronrod in double, with breakpoints at μ = 0.9, 0.99,
// 0.999 so forward peaks of width (1 − g)² are found without relying on luck.
template <class F>
double sphere_integral(F&& f, double rel_tol = 1e-12) {
  const double edges[] = {-1.0, 0.0, 0.9, 0.99, 0.999, 0.9999, 1.0};
  double s = 0.0;
  for (int i = 0; i + 1 < 7; ++i) {
    const quad::Result r = quad::gauss_kronrod(f, edges[i], edges[i + 1], rel_tol, 1e-300, 20000);
    EXPECT_TRUE(r.converged) << "GK did not converge on [" << edges[i] << ", " << edges[i + 1] << "]";
    s += r.value;
  }
  return 2.0 * MEDIA_PI * s;
}

// |got − want| / |want|, or |got| where want = 0.
inline double rel_err(double got, double want) {
  if (want == 0.0) return std::abs(got);
  return std::abs(got - want) / std::abs(want);
}

inline std::mt19937_64 rng(std::uint64_t seed) { return std::mt19937_64(seed); }

// Repetition scale of the statistical sweeps: POLYVOL_TEST_SCALE in (0, 1], default 1.  The
// plain tree runs every sweep at its stated size (e.g. the domain sweep's 1e7 inputs per kernel).
// The sanitizer tree (scripts/test-sanitizers.sh) runs the very same tests — same inputs
// generator, same assertions, same bounds — on the first `scale` fraction of the inputs: ASan and
// UBSan look for memory and undefined-behaviour defects on the code paths a test executes, and a
// max-error or zero-NaN assertion over a subset can only be easier to meet than over the whole
// set, so nothing asserted is weakened; what the subset gives up is statistical reach (rare
// inputs), which the plain tree keeps.  Values outside (0, 1] or unparsable ones mean 1.
inline double sample_scale() {
  const char* s = std::getenv("POLYVOL_TEST_SCALE");
  if (!s || !*s) return 1.0;
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  return (end && *end == '\0' && v > 0.0 && v <= 1.0) ? v : 1.0;
}
// n scaled by sample_scale(), at least 1.
inline long scaled(long n) { return std::max(1L, long(std::llround(double(n) * sample_scale()))); }

inline double log_uniform(std::mt19937_64& g, double lo, double hi) {
  std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
  return std::exp(u(g));
}

// A whole file's bytes ("" if it cannot be read), and a file written with exactly `bytes`.
inline std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
inline void write_bytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

// `s` as one sh word: in single quotes, each ' written '\''.
inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q.append("'\\''");
    } else {
      q.push_back(c);
    }
  }
  return q + "'";
}

}  // namespace media::test

#endif
