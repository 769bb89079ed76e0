// SPDX-License-Identifier: Apache-2.0
// Point-light in-scatter: table bake time, and per-ray cost of the two-lookup table evaluation
// against adaptive quadrature (the double reference) and a trapezoidal ray march at equal
// accuracy, all on the same rays in the same run.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <utility>
#include <thread>
#include <vector>

#include "bench_ratio.h"
#include "media/point_lut.h"

namespace {

const media::Medium& medium() {
  static const media::Medium m({{media::PhaseFunction::henyey_greenstein(0.76), media::Rgb(0.011, 0.013, 0.017)},
                                {media::PhaseFunction::rayleigh(), media::Rgb(0.002, 0.004, 0.009)}},
                               media::Rgb(0.001, 0.0, 0.004));
  return m;
}

// Bake time: Arg(0) = nx (nz = nx/4), Arg(1) = threads (0 = all).
void BM_Bake(benchmark::State& state) {
  media::LutOptions o;
  o.nx = int(state.range(0));
  o.nz = o.nx / 4;
  o.threads = int(state.range(1));
  o.spot_layers = false;
  for (auto _ : state) benchmark::DoNotOptimize(media::MediumLut::build(medium(), o).data().data());
  state.counters["texels"] = double(o.nx) * o.nz;
  state.counters["threads"] = o.threads ? o.threads : double(std::thread::hardware_concurrency());
}
BENCHMARK(BM_Bake)->Args({256, 1})->Args({256, 0})->Args({512, 1})->Args({512, 0})->Args({1024, 0})
    ->Unit(benchmark::kMillisecond)->Iterations(1);

// The spotlight table's texels (3 layers × the medium's 2 terms): MediumLut::build's joint rule
// (compute_point_tails, one shared subdivision) against the per-layer, per-term scalar rule it
// replaced, on the same 512 (u, y) texels of a 128 × 32 grid over the table's range.
std::vector<std::pair<double, double>> texel_uy() {
  std::vector<std::pair<double, double>> out;
  media::MediumLut shape = media::MediumLut::build(medium(), [] {
    media::LutOptions o;
    o.nx = 8;
    o.nz = 8;
    o.spot_layers = false;
    return o;
  }());
  const double wz = shape.depth_width();
  for (int iz = 0; iz < 31; iz += 2) {
    for (int ix = 0; ix < 127; ix += 4) {
      const double y = shape.y_from_x(double(ix) / 127.0);
      out.emplace_back(media::kernels::point_lut_u_from_zy(double(iz) / 31.0, y, wz), y);
    }
  }
  return out;
}

void BM_SpotTexelsJoint(benchmark::State& state) {
  static const auto uy = texel_uy();
  double t[6];
  for (auto _ : state) {
    for (const auto& [u, y] : uy) {
      media::compute_point_tails(medium(), 3, u, y, t);
      benchmark::DoNotOptimize(t[0]);
    }
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(uy.size()));
}
BENCHMARK(BM_SpotTexelsJoint)->Unit(benchmark::kMillisecond);

void BM_SpotTexelsPerLayer(benchmark::State& state) {
  static const auto uy = texel_uy();
  for (auto _ : state) {
    for (const auto& [u, y] : uy) {
      for (int layer = 0; layer < 3; ++layer) {
        for (const media::PhaseTerm& term : medium().terms()) {
          benchmark::DoNotOptimize(media::compute_point_tail(term.phase, medium().mode(), layer, u, y));
        }
      }
    }
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(uy.size()));
}
BENCHMARK(BM_SpotTexelsPerLayer)->Unit(benchmark::kMillisecond);

struct Ray {
  media::PointLight light;
  glm::dvec3 dir;
  double tb;
};

constexpr int kRays = 256;

const std::vector<Ray>& rays() {
  static const std::vector<Ray> r = [] {
    std::mt19937_64 g(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Ray> out;
    const double st = medium().sigma_t().g;
    for (int i = 0; i < kRays; ++i) {
      const double L = std::pow(10.0, -2.0 + 3.0 * u(g)) / st;  // optical depths 1e-2 … 10
      Ray ray;
      ray.light.position = L * glm::dvec3(2 * u(g) - 1, 2 * u(g) - 1, 2 * u(g) - 1);
      ray.light.min_distance = 1e-3 * L;
      glm::dvec3 v(0.0);
      while (glm::length(v) < 0.1 || glm::length(v) > 1.0) v = glm::dvec3(2 * u(g) - 1, 2 * u(g) - 1, 2 * u(g) - 1);
      ray.dir = glm::normalize(v);
      ray.tb = 2.0 * L * u(g);
      out.push_back(ray);
    }
    return out;
  }();
  return r;
}

const std::vector<media::Rgb>& reference() {
  static const std::vector<media::Rgb> ref = [] {
    std::vector<media::Rgb> out;
    for (const Ray& r : rays()) {
      out.push_back(media::compute_point_inscatter_reference(medium(), r.light, glm::dvec3(0.0), r.dir, 0.0, r.tb));
    }
    return out;
  }();
  return ref;
}

const media::MediumLut& table() {
  static const media::MediumLut lut = [] {
    media::LutOptions o;  // the default size
    o.spot_layers = false;
    return media::MediumLut::build(medium(), o);
  }();
  return lut;
}

double max_rel(const std::vector<media::Rgb>& got) {
  double w = 0.0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      if (reference()[i][c] > 0.0) w = std::max(w, std::abs(got[i][c] / reference()[i][c] - 1.0));
    }
  }
  return w;
}

void BM_PointLut(benchmark::State& state) {
  const media::MediumLut& lut = table();
  std::vector<media::Rgb> out(kRays);
  for (auto _ : state) {
    for (int i = 0; i < kRays; ++i) {
      const Ray& r = rays()[std::size_t(i)];
      out[std::size_t(i)] = media::inscatter_point(lut, r.light, glm::dvec3(0.0), r.dir, 0.0, r.tb);
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["max_rel_err"] = max_rel(out);
  state.SetItemsProcessed(state.iterations() * kRays);
}
BENCHMARK(BM_PointLut);

void BM_PointQuadrature(benchmark::State& state) {
  std::vector<media::Rgb> out(kRays);
  for (auto _ : state) {
    for (int i = 0; i < kRays; ++i) {
      const Ray& r = rays()[std::size_t(i)];
      out[std::size_t(i)] = media::compute_point_inscatter_reference(medium(), r.light, glm::dvec3(0.0), r.dir, 0.0, r.tb);
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * kRays);
}
BENCHMARK(BM_PointQuadrature)->Unit(benchmark::kMillisecond);

// Trapezoidal ray march in t with n uniform steps of σ_s p(μ) e^{−σ_t (t + r)}/r²; n is the
// smallest power of two for which the march's worst error on the ray set is ≤ the table's.
media::Rgb march(const Ray& r, int n) {
  const media::Medium& m = medium();
  const glm::dvec3 P = r.light.position;
  const double t0 = glm::dot(P, r.dir);
  const double h = std::max(glm::length(glm::cross(P, r.dir)), r.light.min_distance);
  const media::Rgb st = m.sigma_t();
  media::Rgb sum(0.0);
  const double dt = r.tb / n;
  for (int j = 0; j <= n; ++j) {
    const double t = j * dt, dl = t - t0, r2 = h * h + dl * dl, rr = std::sqrt(r2);
    const media::Rgb sp = m.sigma_s_phase(-dl / rr);
    const double w = (j == 0 || j == n) ? 0.5 : 1.0;
    for (int c = 0; c < 3; ++c) sum[c] += w * sp[c] * std::exp(-st[c] * (t + rr)) / r2;
  }
  return sum * dt;
}

int march_steps() {
  static const int n = [] {
    const double target = [] {
      std::vector<media::Rgb> out;
      for (const Ray& r : rays()) out.push_back(media::inscatter_point(table(), r.light, glm::dvec3(0.0), r.dir, 0.0, r.tb));
      return max_rel(out);
    }();
    for (int steps = 16;; steps *= 2) {
      std::vector<media::Rgb> out;
      for (const Ray& r : rays()) out.push_back(march(r, steps));
      if (max_rel(out) <= target || steps >= (1 << 22)) return steps;
    }
  }();
  return n;
}

void BM_PointRayMarchEqualAccuracy(benchmark::State& state) {
  const int n = march_steps();
  std::vector<media::Rgb> out(kRays);
  for (auto _ : state) {
    for (int i = 0; i < kRays; ++i) out[std::size_t(i)] = march(rays()[std::size_t(i)], n);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["steps"] = n;
  state.counters["max_rel_err"] = max_rel(out);
  state.SetItemsProcessed(state.iterations() * kRays);
}
BENCHMARK(BM_PointRayMarchEqualAccuracy)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  polyvol_bench::add_ratio("BM_PointLut", "BM_PointQuadrature", "table lookups vs adaptive quadrature (double)");
  polyvol_bench::add_ratio("BM_PointLut", "BM_PointRayMarchEqualAccuracy",
                           "table lookups vs trapezoid ray march at the table's accuracy");
  polyvol_bench::add_ratio("BM_Bake/256/0/iterations:1", "BM_Bake/256/1/iterations:1",
                           "bake speed-up, all threads vs one (256x64)");
  polyvol_bench::add_ratio("BM_Bake/512/0/iterations:1", "BM_Bake/512/1/iterations:1",
                           "bake speed-up, all threads vs one (512x128)");
  polyvol_bench::add_ratio("BM_SpotTexelsJoint", "BM_SpotTexelsPerLayer",
                           "spot-table texels (3 layers x 2 terms): one shared subdivision vs per layer and term");
  return polyvol_bench::run(argc, argv);
}
