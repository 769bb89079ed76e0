// SPDX-License-Identifier: Apache-2.0
// Point-light in-scatter: table bake time, and per-ray cost of the two-lookup table evaluation
// against adaptive quadrature (the double reference) and a trapezoidal ray march at equal
// accuracy, all on the same rays in the same run.  Side by side (BM_Table*, BM_PerLight*): bytes,
// worst relative error on the rays, bake time on one core and on all, and lookup cost per ray of
// the old default (2048×512 bilinear), the default (lut_defaults.h, Catmull–Rom), and the
// original library's per-light rectangle-rule table at equal bytes (512 angles × 128 samples
// along the ray of cumulative left sums, rebuilt per light).  BM_TableBakeDevice: the same
// tables baked on the device (VolumetricContext::create_medium of the Medium; lavapipe without a
// GPU), where the Vulkan layer is built.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <thread>
#include <vector>

#include "bench_ratio.h"
#include "media/tables/medium_lut.h"
#ifdef POLYVOL_BENCH_VULKAN
#include "headless.h"
#include "media/vulkan/volumetric.h"
#endif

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

// The tables side by side: 0 the old default (2048×512, bilinear), 1 the default (Catmull–Rom),
// 2 the default size with bilinear filtering.
media::LutOptions table_options(int config) {
  media::LutOptions o;
  o.spot_layers = false;
  if (config == 0) {
    o.nx = 2048;
    o.nz = 512;
  }
  if (config != 1) o.filter = media::LutFilter::bilinear;
  return o;
}
// Each built at its first use (a benchmark of one configuration bakes only that one); the
// default configuration is table() itself.
const media::MediumLut& table_config(int config) {
  if (config == 1) return table();
  if (config == 0) {
    static const media::MediumLut old_default = media::MediumLut::build(medium(), table_options(0));
    return old_default;
  }
  static const media::MediumLut bilinear = media::MediumLut::build(medium(), table_options(2));
  return bilinear;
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

// The two-lookup in-scatter of every ray through `lut`, timed; max_rel_err on the rays.
void time_lookups(benchmark::State& state, const media::MediumLut& lut) {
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

void BM_PointLut(benchmark::State& state) { time_lookups(state, table()); }
BENCHMARK(BM_PointLut);

// Bake (Arg 1 = threads, 0 = all) and lookups of table config Arg 0 (table_options).
void BM_TableBake(benchmark::State& state) {
  media::LutOptions o = table_options(int(state.range(0)));
  o.threads = int(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(media::MediumLut::build(medium(), o).data().data());
  const double terms = double(medium().terms().size());
  state.counters["bytes_per_term_layer"] = 4.0 * o.nx * o.nz;
  // Time (CPU where the library measures CPU time) per phase term and layer, in seconds.
  state.counters["time_per_term_layer"] =
      benchmark::Counter(terms, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TableBake)->Args({0, 1})->Args({0, 0})->Args({1, 1})->Args({1, 0})->Unit(benchmark::kMillisecond)
    ->Iterations(1);

#ifdef POLYVOL_BENCH_VULKAN
// The device bake of table config Arg 0 (table_options): wall time of create_medium(medium, o),
// which submits the bake and waits for it (the pipeline is created before the timing).
void BM_TableBakeDevice(benchmark::State& state) {
  static auto dev = media::vk::HeadlessDevice::create(media::vk::HeadlessOptions{false, true, {}});
  if (!dev) {
    state.SkipWithError(dev.error().message.c_str());
    return;
  }
  media::vk::HeadlessDevice& d = *dev.value();
  media::vk::ContextCreateInfo ci;
  ci.physical_device = d.physical_device();
  ci.device = d.device();
  ci.queue_family = d.queue_family();
  ci.upload_queue = d.queue();
  ci.max_extent = {64, 64};
  ci.enabled_features = &d.enabled_features();
  auto ctx = media::vk::VolumetricContext::create(ci);
  if (!ctx) {
    state.SkipWithError(ctx.error().message.c_str());
    return;
  }
  media::LutOptions o = table_options(int(state.range(0)));
  media::LutOptions tiny = o;
  tiny.nx = tiny.nz = 8;
  (void)ctx.value()->create_medium(medium(), tiny);
  for (auto _ : state) {
    auto dm = ctx.value()->create_medium(medium(), o);
    if (!dm) state.SkipWithError(dm.error().message.c_str());
    benchmark::DoNotOptimize(dm);
  }
  state.counters["bytes_per_term_layer"] = 4.0 * o.nx * o.nz;
  state.counters["time_per_term_layer"] = benchmark::Counter(
      double(medium().terms().size()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(d.device_name());
}
BENCHMARK(BM_TableBakeDevice)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
#endif

// The per-texel adaptive rule the shared-node builder replaced (compute_point_tails, one texel at
// a time), timed on a 64 × 16 subgrid of the old 2048 × 512 table and extrapolated to it.
void BM_TableBakeOldRule(benchmark::State& state) {
  const media::MediumLut& shape = table_config(0);
  std::vector<std::pair<double, double>> uy;
  for (int iz = 0; iz + 1 < 512; iz += 32) {
    for (int ix = 0; ix + 1 < 2048; ix += 32) {
      const double y = shape.y_from_x(double(ix) / 2047.0);
      uy.emplace_back(media::kernels::point_lut_u_from_zy(double(iz) / 511.0, y, shape.depth_width()), y);
    }
  }
  double t[2];
  for (auto _ : state) {
    for (const auto& [u, y] : uy) {
      media::compute_point_tails(medium(), 1, u, y, t);
      benchmark::DoNotOptimize(t[0]);
    }
  }
  state.counters["est_2048x512_one_core_s"] = benchmark::Counter(
      double(uy.size()) / (2048.0 * 512.0), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TableBakeOldRule)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_TableLookup(benchmark::State& state) {
  const media::MediumLut& lut = table_config(int(state.range(0)));
  time_lookups(state, lut);
  state.counters["bytes_per_term_layer"] = 4.0 * lut.nx() * lut.nz();
}
BENCHMARK(BM_TableLookup)->Arg(0)->Arg(1)->Arg(2);

// The original library's per-light table: for one light, 512 angles γ ∈ [0, π] between the view
// ray and the eye→light direction × 128 distances t ∈ [0, t_max] (t_max = 2|P| + the longest ray
// of the set), each entry the cumulative left rectangle sum of σ_s p(μ) e^{−σ_t (t + r)}/r² in t;
// lookups are bilinear in (γ, t).  One float per entry and channel: 256 KB per channel, the
// default table's bytes per term and layer.  Built per light (the cost per frame and light).
struct PerLightTable {
  static constexpr int na = 512, nt = 128;
  double t_max = 0.0;
  std::vector<float> data;  // [channel][angle][t]
};

PerLightTable build_per_light(const media::PointLight& light, double t_max) {
  PerLightTable tab;
  tab.t_max = t_max;
  tab.data.assign(std::size_t(3) * PerLightTable::na * PerLightTable::nt, 0.0f);
  const media::Medium& m = medium();
  const media::Rgb st = m.sigma_t();
  const double d = glm::length(light.position), dt = t_max / (PerLightTable::nt - 1);
  for (int a = 0; a < PerLightTable::na; ++a) {
    const double g = MEDIA_PI * a / (PerLightTable::na - 1);
    const double t0 = d * std::cos(g), h = std::max(d * std::sin(g), light.min_distance);
    double sum[3] = {0, 0, 0};
    for (int j = 0; j < PerLightTable::nt; ++j) {
      for (int c = 0; c < 3; ++c) tab.data[(std::size_t(c) * PerLightTable::na + a) * PerLightTable::nt + j] = float(sum[c]);
      const double t = j * dt, dl = t - t0, r2 = h * h + dl * dl, rr = std::sqrt(r2);
      const media::Rgb sp = m.sigma_s_phase(-dl / rr);
      for (int c = 0; c < 3; ++c) sum[c] += dt * sp[c] * std::exp(-st[c] * (t + rr)) / r2;
    }
  }
  return tab;
}

media::Rgb per_light_lookup(const PerLightTable& tab, const media::PointLight& light, glm::dvec3 v, double t_b) {
  const double d = glm::length(light.position);
  const double g = std::acos(std::clamp(glm::dot(v, light.position) / d, -1.0, 1.0));
  const double fa = g / MEDIA_PI * (PerLightTable::na - 1), ft = std::min(t_b / tab.t_max, 1.0) * (PerLightTable::nt - 1);
  const int a0 = std::min(int(fa), PerLightTable::na - 2), j0 = std::min(int(ft), PerLightTable::nt - 2);
  const double wa = fa - a0, wt = ft - j0;
  media::Rgb out(0.0);
  for (int c = 0; c < 3; ++c) {
    auto at = [&](int a, int j) { return double(tab.data[(std::size_t(c) * PerLightTable::na + a) * PerLightTable::nt + j]); };
    out[c] = light.intensity[c] * ((1 - wa) * ((1 - wt) * at(a0, j0) + wt * at(a0, j0 + 1)) +
                                   wa * ((1 - wt) * at(a0 + 1, j0) + wt * at(a0 + 1, j0 + 1)));
  }
  return out;
}

double per_light_t_max(const Ray& r) { return 2.0 * glm::length(r.light.position) + r.tb; }

void BM_PerLightBake(benchmark::State& state) {
  const Ray& r = rays()[0];
  for (auto _ : state) benchmark::DoNotOptimize(build_per_light(r.light, per_light_t_max(r)).data.data());
  state.counters["bytes_per_channel"] = 4.0 * PerLightTable::na * PerLightTable::nt;
}
BENCHMARK(BM_PerLightBake)->Unit(benchmark::kMillisecond);

void BM_PerLightLookup(benchmark::State& state) {
  static const std::vector<PerLightTable> tabs = [] {
    std::vector<PerLightTable> t;
    for (const Ray& r : rays()) t.push_back(build_per_light(r.light, per_light_t_max(r)));
    return t;
  }();
  std::vector<media::Rgb> out(kRays);
  for (auto _ : state) {
    for (int i = 0; i < kRays; ++i) {
      const Ray& r = rays()[std::size_t(i)];
      out[std::size_t(i)] = per_light_lookup(tabs[std::size_t(i)], r.light, r.dir, r.tb);
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["max_rel_err"] = max_rel(out);
  state.SetItemsProcessed(state.iterations() * kRays);
}
BENCHMARK(BM_PerLightLookup);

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
  polyvol_bench::add_ratio("BM_TableBake/1/1/iterations:1", "BM_TableBake/0/1/iterations:1",
                           "bake speed-up, default vs old default 2048x512, one core");
#ifdef POLYVOL_BENCH_VULKAN
  polyvol_bench::add_ratio("BM_TableBakeDevice/1/iterations:1/real_time", "BM_TableBake/1/1/iterations:1",
                           "bake speed-up of the default table, device vs one core");
#endif
  polyvol_bench::add_ratio("BM_TableLookup/1", "BM_TableLookup/0",
                           "lookup cost per ray, default (Catmull-Rom) vs 2048x512 bilinear");
  polyvol_bench::add_ratio("BM_SpotTexelsJoint", "BM_SpotTexelsPerLayer",
                           "spot-table texels (3 layers x 2 terms): one shared subdivision vs per layer and term");
  return polyvol_bench::run(argc, argv);
}
