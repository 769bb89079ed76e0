// SPDX-License-Identifier: Apache-2.0
// polyvol-render --bench (see bench.h): the presets, the equal-error search, the flicker measure,
// the helpers of the parts (bench_parts.h) and run_bench, which runs the parts in order
// (bench_parts.cpp, bench_temporal.cpp).
#include "bench.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "bench_parts.h"
#include "metrics.h"
#include "reference.h"
#include "scenes.h"

namespace media::render::bench {

namespace detail {

double pass(const std::vector<PassTime>& v, const std::string& name) {
  for (const PassTime& p : v) {
    if (p.pass == name) return p.ms;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

json passes(const std::vector<PassTime>& v) {
  json j = json::object();
  for (const PassTime& p : v) j[p.pass] = p.ms;
  return j;
}

double stage_ms(const FrameResult& f, const char* stamp, const char* wall, bool wall_clock) {
  return wall_clock || f.gpu_ms.empty() ? pass(f.wall_ms, wall) : pass(f.gpu_ms, stamp);
}
double volume_ms(const FrameResult& f) { return stage_ms(f, "volume_accumulation", "volume_accumulation+readback"); }
double volume_wall_ms(const FrameResult& f) { return pass(f.wall_ms, "volume_accumulation+readback"); }
double march_ms(const FrameResult& f) { return stage_ms(f, "raymarch", "raymarch"); }
double shadow_maps_ms(const FrameResult& f) { return stage_ms(f, "shadow_maps", "shadow_maps"); }

FrameResult render_or_throw(SceneRenderer& r, const Scene& scene, const std::vector<LightSetup>& lights,
                            const RenderSettings& s) {
  auto f = r.render(scene, lights, s);
  if (!f) throw std::runtime_error(f.error().message);
  return std::move(f).value();
}

ImageRgb reference_of(const Medium& m, const FrameResult& f, int threads, double* seconds) {
  ImageRgb sum(f.view.width, f.view.height);
  double sec = 0.0;
  for (std::size_t i = 0; i < f.lights.size(); ++i) {
    ReferenceStats st;
    const ImageRgb one = render_reference(m, f.lights[i], f.light_shadows[i], f.view, threads, &st);
    for (std::size_t k = 0; k < sum.rgb.size(); ++k) sum.rgb[k] += one.rgb[k];
    sec += st.seconds;
  }
  if (seconds) *seconds = sec;
  return sum;
}

Scene scene_or_throw(const std::string& name) {
  auto sc = make_scene(name);
  if (!sc) throw std::runtime_error("unknown scene '" + name + "'");
  return std::move(*sc);
}

double halton(int i, int b) {
  double f = 1.0, r = 0.0;
  for (; i > 0; i /= b) {
    f /= b;
    r += f * (i % b);
  }
  return r;
}

std::string fmt(const char* f, double v) {
  if (!std::isfinite(v)) return "–";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::unique_ptr<SceneRenderer> Run::make(const QualityPreset& p) {
  auto r = make_renderer(p.quality);
  if (!r) {
    errors.push_back({{"preset", p.name}, {"error", r.error().message}});
    log("preset " + p.name + ": " + r.error().message);
    return nullptr;
  }
  return std::move(r).value();
}

}  // namespace detail

using detail::num;
using nlohmann::json;

std::vector<QualityPreset> known_presets() {
  std::vector<QualityPreset> out{QualityPreset{}};
  for (const char* n : {"low", "medium", "high", "ultra"}) {
    if (auto q = vk::quality_preset(n); q) out.push_back(QualityPreset{n, q.value(), 0});
  }
  return out;
}

std::optional<QualityPreset> preset_by_name(const std::string& name) {
  for (const QualityPreset& p : known_presets()) {
    if (p.name == name) return p;
  }
  return std::nullopt;
}

void apply(const QualityPreset& p, RenderSettings& s) { s.mesh_resolution = p.mesh_resolution; }

json to_json(const QualityPreset& p) {
  const vk::RenderSettings& q = p.quality;
  static const char* const ds[] = {"nearest", "closest", "farthest", "checkerboard"};
  static const char* const up[] = {"point", "bilinear", "bilateral"};
  return {{"name", p.name},
          {"internal_scale", q.internal_scale},
          {"depth_downsample", ds[int(q.depth_downsample) & 3]},
          {"upsample", up[std::min(2, int(q.upsample))]},
          {"msaa_samples", q.msaa_samples},
          {"temporal", q.temporal},
          {"mesh_divisor", q.mesh_divisor},
          {"adaptive_mesh_pixels", q.adaptive_mesh_pixels},
          {"mesh_resolution", p.mesh_resolution}};
}

EqualError equal_error_search(double target, const std::function<MarchSample(int)>& eval, int n_min, int n_max,
                              int bisect_steps) {
  EqualError e;
  e.target = target;
  n_min = std::max(1, n_min);
  n_max = std::max(n_min, n_max);
  auto run = [&](int n) {
    MarchSample s = eval(n);
    s.n = n;
    e.samples.push_back(s);
    return s;
  };
  MarchSample prev = run(n_min), cur = prev;
  while (cur.rmse > target && cur.n < n_max) {
    prev = cur;
    cur = run(std::min(n_max, cur.n * 2));
  }
  auto loglog = [](const MarchSample& a, const MarchSample& b, double target_err, double& n, double& ms) {
    // log n linear in log rmse between (or beyond) a and b; ms log-log in n.
    const double la = std::log(a.rmse), lb = std::log(b.rmse);
    const double u = (std::abs(lb - la) > 1e-300) ? (std::log(target_err) - la) / (lb - la) : 0.5;
    n = std::exp(std::log(double(a.n)) + u * (std::log(double(b.n)) - std::log(double(a.n))));
    if (a.ms > 0.0 && b.ms > 0.0) {
      const double v = (std::log(n) - std::log(double(a.n))) / (std::log(double(b.n)) - std::log(double(a.n)));
      ms = std::exp(std::log(a.ms) + v * (std::log(b.ms) - std::log(a.ms)));
    } else {
      ms = a.ms + (b.ms - a.ms) * (n - a.n) / double(b.n - a.n);
    }
  };
  const bool below_at_min = e.samples.size() == 1 && cur.rmse <= target;
  if (cur.rmse > target || below_at_min) {
    // The target is not bracketed: N_max is not enough, or N_min is already better.  Extrapolate
    // from the two nearest samples: the error along their log-log slope, the time linear in N.
    e.extrapolated = true;
    if (below_at_min) {
      e.lo = cur;
      e.hi = run(cur.n * 2);
    } else {
      e.lo = prev;
      e.hi = cur;
    }
    const MarchSample& base = below_at_min ? e.lo : e.hi;
    e.n_star = double(base.n);
    e.ms_star = base.ms;
    if (e.lo.n < e.hi.n && e.lo.rmse > 0.0 && e.hi.rmse > 0.0) {
      const double slope = std::log(e.hi.rmse / e.lo.rmse) / std::log(double(e.hi.n) / double(e.lo.n));
      if (slope < 0.0) e.n_star = double(base.n) * std::pow(target / base.rmse, 1.0 / slope);
      const double per_n = (e.hi.ms - e.lo.ms) / double(e.hi.n - e.lo.n);
      e.ms_star = std::max(0.0, base.ms + per_n * (e.n_star - double(base.n)));
    }
    return e;
  }
  MarchSample lo = prev, hi = cur;  // lo.rmse > target >= hi.rmse
  for (int step = 0; step < bisect_steps && hi.n - lo.n > 1; ++step) {
    int m = int(std::lround(std::sqrt(double(lo.n) * double(hi.n))));
    m = std::clamp(m, lo.n + 1, hi.n - 1);
    const MarchSample s = run(m);
    if (s.rmse > target) {
      lo = s;
    } else {
      hi = s;
    }
  }
  e.lo = lo;
  e.hi = hi;
  e.bracketed = lo.rmse >= target && target >= hi.rmse;
  loglog(lo, hi, target, e.n_star, e.ms_star);
  return e;
}

json to_json(const EqualError& e) {
  json s = json::array();
  for (const MarchSample& m : e.samples) s.push_back({{"n", m.n}, {"relative_rmse", num(m.rmse)}, {"ms", num(m.ms)}});
  return {{"target_rmse", num(e.target)},
          {"n_star", num(e.n_star)},
          {"raymarch_ms_at_n_star", num(e.ms_star)},
          {"bracketed", e.bracketed},
          {"extrapolated", e.extrapolated},
          {"bracket", {{{"n", e.lo.n}, {"relative_rmse", num(e.lo.rmse)}, {"ms", num(e.lo.ms)}},
                       {{"n", e.hi.n}, {"relative_rmse", num(e.hi.rmse)}, {"ms", num(e.hi.ms)}}}},
          {"samples", s}};
}

double mean_value(const ImageRgb& img) {
  double s = 0.0;
  for (float v : img.rgb) s += std::abs(double(v));
  return img.rgb.empty() ? 0.0 : s / double(img.rgb.size());
}

double flicker(const std::vector<ImageRgb>& frames, double scale) {
  if (frames.size() < 2 || !(scale > 0.0)) return 0.0;
  double sum = 0.0;
  for (std::size_t k = 1; k < frames.size(); ++k) {
    const ImageRgb &a = frames[k - 1], &b = frames[k];
    if (a.rgb.size() != b.rgb.size()) throw std::runtime_error("flicker: frames differ in size");
    double d = 0.0;
    for (std::size_t i = 0; i < a.rgb.size(); ++i) d += std::abs(double(b.rgb[i]) - double(a.rgb[i]));
    sum += d / double(a.rgb.size());
  }
  return sum / double(frames.size() - 1) / scale;
}

json run_bench(const RendererFactory& make_renderer, const Medium& medium, const BenchOptions& o) {
  detail::Run run(o, medium, make_renderer);
  run.repeat = std::max(1, o.repeat);
  json out;
  out["size"] = {o.width, o.height};
  out["light"] = std::string(to_string(o.light));
  out["device"] = o.device;
  out["device_type"] = o.cpu_device ? "cpu" : "gpu";
  out["timing"] = std::string("volume_ms / raymarch ms: ") +
                  "the timestamp span of the pass (gpu_ms) where the device has timestamps, else its submission "
                  "wall time; min over " + std::to_string(run.repeat) + " render(s)" +
                  (o.cpu_device ? "; CPU device: these are CPU-emulation times, not GPU times" : "");
  json presets = json::array();
  for (const QualityPreset& p : o.presets) presets.push_back(to_json(p));
  out["presets"] = presets;
  const QualityPreset full{};
  std::unique_ptr<SceneRenderer> full_renderer = run.make(full);
  if (!full_renderer) {
    throw std::runtime_error("cannot create the renderer: " + run.errors.back()["error"].get<std::string>());
  }
  run.renderer = full_renderer.get();
  run.base.width = o.width;
  run.base.height = o.height;
  run.base.light = o.light;

  // Warm-up (first-use costs of the driver: pipeline compiles, allocations), not recorded.
  if (!o.scenes.empty()) {
    const Scene sc = detail::scene_or_throw(o.scenes.front());
    (void)detail::render_or_throw(*run.renderer, sc, {sc.light(o.light)}, run.base);
  }
  json table = json::array(), equal = json::array();
  detail::table_and_equal_error(run, table, equal);
  if (o.table) out["table"] = table;
  if (o.equal_error) out["equal_error"] = equal;
  if (o.emitters) out["emitters"] = detail::emitters(run);
  if (o.cascades) out["cascades"] = detail::cascades(run);
  if (o.mesh) out["mesh"] = detail::mesh(run);
  if (o.temporal) out["temporal"] = detail::temporal(run);
  if (o.baselines) out["baselines"] = detail::baselines(run);
  out["errors"] = run.errors;
  return out;
}

}  // namespace media::render::bench
