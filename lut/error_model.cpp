// SPDX-License-Identifier: Apache-2.0
// The measured error model of a point-light table (sampling described in media/tables/error_model.h).
#include "media/tables/error_model.h"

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
  glm::dvec3 origin{0.0};
  glm::dvec3 dir;
  double t_b;
};

// Uniform in [0, 1) from the top 53 bits (std::uniform_real_distribution is not specified
// bit-for-bit across standard libraries; mt19937_64's output is).
double unit(std::mt19937_64& g) { return double(g() >> 11) * 0x1.0p-53; }

// A uniform sample: the scene-scale rays of media/tables/error_model.h.
Sample uniform_sample(std::mt19937_64& g, double st_max) {
  Sample s;
  const double tau = std::pow(10.0, -4.0 + 6.0 * unit(g));  // σ_t,max · L
  const double L = st_max > 0.0 ? tau / st_max : tau;
  s.light.position = L * glm::dvec3(2.0 * unit(g) - 1.0, 2.0 * unit(g) - 1.0, 2.0 * unit(g) - 1.0);
  s.light.intensity = Rgb(1.0);
  s.light.min_distance = 1e-3 * L;
  const double cz = 2.0 * unit(g) - 1.0, phi = 2.0 * MEDIA_PI * unit(g);
  const double sz = std::sqrt(std::max(0.0, 1.0 - cz * cz));
  s.dir = glm::dvec3(sz * std::cos(phi), sz * std::sin(phi), cz);
  s.t_b = 2.0 * L * unit(g);
  return s;
}

// A targeted sample: a ray whose first endpoint reads the table at a random cell (ix, iz) — half
// the time where the table's filter errs most in the cell, else anywhere in it —
// for the channel of largest σ_t, and whose second endpoint lies 1 to 64 columns further on.
// Built in the table's own coordinates: u = σ_t h and y_a from (x, z), then the geometry
// δ(y) = h (y − 1/y)/2 (the inverse of y = (δ + r)/h) with the light at the origin and the eye at
// the first endpoint.
Sample targeted_sample(std::mt19937_64& g, const MediumLut& lut, double st_max) {
  const int nx = lut.nx(), nz = lut.nz();
  const bool worst = unit(g) < 0.5;
  // Bilinear interpolation's error t(1 − t) f''/2 peaks at the cell's centre; Catmull–Rom's,
  // t(1 − t)(1 − 2t) f'''/6 for a cubic, vanishes there and peaks at t = 1/2 ± √3/6.
  const double off = lut.filter() == LutFilter::catmull_rom ? std::sqrt(3.0) / 6.0 : 0.0;
  auto at_worst = [&] { return 0.5 + (unit(g) < 0.5 ? -off : off); };
  const double fx = worst ? at_worst() : unit(g), fz = worst ? at_worst() : unit(g);
  const int ix = std::min(int(unit(g) * (nx - 1)), nx - 2), iz = std::min(int(unit(g) * (nz - 1)), nz - 2);
  const int span = 1 + int(unit(g) * 64.0);
  const double xa = (ix + fx) / (nx - 1), xb = std::min((ix + fx + span) / (nx - 1), 1.0 - 0.25 / (nx - 1));
  const double ya = lut.y_from_x(xa), yb = std::max(lut.y_from_x(xb), ya * (1.0 + 1e-9));
  const double u = st_max > 0.0 ? kernels::point_lut_u_from_zy((iz + fz) / (nz - 1), ya, lut.peak_width()) : 0.0;
  const double h = st_max > 0.0 && u > 0.0 ? u / st_max : 1.0;
  auto delta = [h](double y) { return 0.5 * h * (y - 1.0 / y); };
  Sample s;
  s.light.position = glm::dvec3(0.0);
  s.light.intensity = Rgb(1.0);
  s.light.min_distance = 1e-3 * h;
  s.origin = glm::dvec3(delta(ya), h, 0.0);
  s.dir = glm::dvec3(1.0, 0.0, 0.0);  // t0 = −δ_a: the eye sits at the first endpoint (t_a = 0)
  s.t_b = delta(yb) - delta(ya);
  return s;
}

// A close sample: the light at distance h from the line with σ_t,max h log-uniform in [1e-7, 1e-1]
// (h in the same range for σ_t = 0), a segment from the eye over up to 3L, L/h log-uniform in
// [1, 1e3] — long segments at small optical scale, where both tails can hold a backward lobe's
// mass (the direct path) and where κ approaches its limit 2 and doubles the table's error.
Sample close_sample(std::mt19937_64& g, double st_max) {
  Sample s;
  const double tau = std::pow(10.0, -7.0 + 6.0 * unit(g));
  const double h = st_max > 0.0 ? tau / st_max : tau;
  const double L = h * std::pow(10.0, 3.0 * unit(g));
  s.light.position = glm::dvec3(L * (2.0 * unit(g) - 1.0), h, 0.0);
  s.light.intensity = Rgb(1.0);
  s.light.min_distance = 1e-3 * h;
  s.dir = glm::dvec3(1.0, 0.0, 0.0);
  s.t_b = 3.0 * L * unit(g);
  return s;
}

// Samples 0, 2, … uniform, 1, 5, … targeted, 3, 7, … close (sample i is the same ray for every
// count).
std::vector<Sample> draw(const MediumLut& lut, int n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  const Rgb st = lut.medium().sigma_t();
  const double st_max = std::max({st.r, st.g, st.b});
  std::vector<Sample> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    out[std::size_t(i)] = i % 2 == 0   ? uniform_sample(g, st_max)
                          : i % 4 == 1 ? targeted_sample(g, lut, st_max)
                                       : close_sample(g, st_max);
  }
  return out;
}

double sample_error(const MediumLut& lut, const Sample& s) {
  const Rgb got = inscatter_point(lut, s.light, s.origin, s.dir, 0.0, s.t_b);
  const Rgb want = compute_point_inscatter_reference(lut.medium(), s.light, s.origin, s.dir, 0.0, s.t_b);
  double e = 0.0;
  // Channels whose reference is below 1e-250 are skipped: near the underflow threshold a relative
  // error measures the floating-point format, not the table (a targeted ray many mean free paths
  // from the light reaches it).
  for (int c = 0; c < 3; ++c) {
    if (want[c] > 1e-250) {
      const double r = std::abs(got[c] - want[c]) / want[c];
      e = std::max(e, std::isfinite(r) ? r : HUGE_VAL);  // a non-finite lookup is an unbounded error
    }
  }
  return e;
}

}  // namespace

double measure_point_lut_error(const MediumLut& lut, int samples, std::uint64_t seed, int threads) {
  if (samples <= 0 || lut.channels() == 0) return 0.0;
  const std::vector<Sample> s = draw(lut, samples, seed);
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
