// The measured error model of a point-light table (sampling described in error_model.h).
#include "media/error_model.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>
#include <thread>
#include <vector>

namespace media {
namespace {

struct Sample {
  PointLight light;
  glm::dvec3 dir;
  double t_b;
};

// Uniform in [0, 1) from the top 53 bits (std::uniform_real_distribution is not specified
// bit-for-bit across standard libraries; mt19937_64's output is).
double unit(std::mt19937_64& g) { return double(g() >> 11) * 0x1.0p-53; }

std::vector<Sample> draw(const Medium& m, int n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  const Rgb st = m.sigma_t();
  const double st_max = std::max({st.r, st.g, st.b});
  std::vector<Sample> out(static_cast<std::size_t>(n));
  for (Sample& s : out) {
    const double tau = std::pow(10.0, -4.0 + 6.0 * unit(g));  // σ_t,max · L
    const double L = st_max > 0.0 ? tau / st_max : tau;
    s.light.position = L * glm::dvec3(2.0 * unit(g) - 1.0, 2.0 * unit(g) - 1.0, 2.0 * unit(g) - 1.0);
    s.light.intensity = Rgb(1.0);
    s.light.min_distance = 1e-3 * L;
    const double cz = 2.0 * unit(g) - 1.0, phi = 2.0 * MEDIA_PI * unit(g);
    const double sz = std::sqrt(std::max(0.0, 1.0 - cz * cz));
    s.dir = glm::dvec3(sz * std::cos(phi), sz * std::sin(phi), cz);
    s.t_b = 2.0 * L * unit(g);
  }
  return out;
}

double sample_error(const MediumLut& lut, const Sample& s) {
  const glm::dvec3 eye(0.0);
  const Rgb got = inscatter_point(lut, s.light, eye, s.dir, 0.0, s.t_b);
  const Rgb want = compute_point_inscatter_reference(lut.medium(), s.light, eye, s.dir, 0.0, s.t_b);
  double e = 0.0;
  for (int c = 0; c < 3; ++c) {
    if (want[c] > 0.0) {
      const double r = std::abs(got[c] - want[c]) / want[c];
      e = std::max(e, std::isfinite(r) ? r : HUGE_VAL);  // a non-finite lookup is an unbounded error
    }
  }
  return e;
}

}  // namespace

double measure_point_lut_error(const MediumLut& lut, int samples, std::uint64_t seed, int threads) {
  if (samples <= 0 || lut.channels() == 0) return 0.0;
  const std::vector<Sample> s = draw(lut.medium(), samples, seed);
  int nthreads = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
  nthreads = std::min(nthreads, samples);
  std::vector<double> worst(static_cast<std::size_t>(nthreads), 0.0);
  std::atomic<int> next{0};
  auto worker = [&](int id) {
    for (int i = next++; i < samples; i = next++) {
      worst[std::size_t(id)] = std::max(worst[std::size_t(id)], sample_error(lut, s[std::size_t(i)]));
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < nthreads; ++i) pool.emplace_back(worker, i);
  worker(0);
  for (std::thread& t : pool) t.join();
  return *std::max_element(worst.begin(), worst.end());
}

}  // namespace media
