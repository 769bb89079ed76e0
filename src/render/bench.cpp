// SPDX-License-Identifier: Apache-2.0
// polyvol-render --bench (see bench.h).
#include "bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "metrics.h"
#include "reference.h"
#include "scenes.h"

namespace media::render::bench {

namespace {

using nlohmann::json;

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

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

// The volume pass (begin_accumulation … end_accumulation) and the ray-march pass: the timestamp
// span when the device has timestamps, else the pass's submission wall time.
double volume_ms(const FrameResult& f) {
  return f.gpu_ms.empty() ? pass(f.wall_ms, "volume_accumulation+readback") : pass(f.gpu_ms, "volume_accumulation");
}
double volume_wall_ms(const FrameResult& f) { return pass(f.wall_ms, "volume_accumulation+readback"); }
double march_ms(const FrameResult& f) { return f.gpu_ms.empty() ? pass(f.wall_ms, "raymarch") : pass(f.gpu_ms, "raymarch"); }

FrameResult render_or_throw(SceneRenderer& r, const Scene& scene, const std::vector<LightSetup>& lights,
                            const RenderSettings& s) {
  auto f = r.render(scene, lights, s);
  if (!f) throw std::runtime_error(f.error().message);
  return std::move(f).value();
}

// `repeat` renders; the one with the smallest `key` time is kept.
template <class Key>
FrameResult render_min(SceneRenderer& r, const Scene& scene, const std::vector<LightSetup>& lights,
                       const RenderSettings& s, int repeat, Key key) {
  FrameResult best = render_or_throw(r, scene, lights, s);
  for (int i = 1; i < repeat; ++i) {
    FrameResult f = render_or_throw(r, scene, lights, s);
    if (key(f) < key(best)) best = std::move(f);
  }
  return best;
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
double jd(const json& j) { return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN(); }

}  // namespace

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
  auto log = [&](const std::string& s) {
    if (o.log) o.log(s);
  };
  const int repeat = std::max(1, o.repeat);
  json out;
  out["size"] = {o.width, o.height};
  out["light"] = std::string(to_string(o.light));
  out["device"] = o.device;
  out["device_type"] = o.cpu_device ? "cpu" : "gpu";
  out["timing"] = std::string("volume_ms / raymarch ms: ") +
                  "the timestamp span of the pass (gpu_ms) where the device has timestamps, else its submission "
                  "wall time; min over " + std::to_string(repeat) + " render(s)" +
                  (o.cpu_device ? "; CPU device: these are CPU-emulation times, not GPU times" : "");
  json presets = json::array();
  for (const QualityPreset& p : o.presets) presets.push_back(to_json(p));
  out["presets"] = presets;
  json errors = json::array();
  auto make = [&](const QualityPreset& p) -> std::unique_ptr<SceneRenderer> {
    auto r = make_renderer(p.quality);
    if (!r) {
      errors.push_back({{"preset", p.name}, {"error", r.error().message}});
      if (o.log) o.log("preset " + p.name + ": " + r.error().message);
      return nullptr;
    }
    return std::move(r).value();
  };
  const QualityPreset full{};
  std::unique_ptr<SceneRenderer> full_renderer = make(full);
  if (!full_renderer) throw std::runtime_error("cannot create the renderer: " + errors.back()["error"].get<std::string>());
  SceneRenderer& renderer = *full_renderer;

  RenderSettings base;
  base.width = o.width;
  base.height = o.height;
  base.light = o.light;

  // Warm-up (first-use costs of the driver: pipeline compiles, allocations), not recorded.
  if (!o.scenes.empty()) {
    auto sc = make_scene(o.scenes.front());
    if (!sc) throw std::runtime_error("unknown scene '" + o.scenes.front() + "'");
    (void)render_or_throw(renderer, *sc, {sc->light(o.light)}, base);
  }

  // ---- table + equal error ----------------------------------------------------------------------
  json table = json::array(), equal = json::array();
  if (o.table || o.equal_error) {
    for (const QualityPreset& p : o.presets) {
      std::unique_ptr<SceneRenderer> own;
      if (p.name != "full") {
        own = make(p);
        if (!own) continue;
      }
      SceneRenderer& pr = own ? *own : renderer;
      try {
      for (const std::string& name : o.scenes) {
        auto sc = make_scene(name);
        if (!sc) throw std::runtime_error("unknown scene '" + name + "'");
        RenderSettings rs = base;
        apply(p, rs);
        const std::vector<LightSetup> lights{sc->light(o.light)};
        log("table: " + p.name + " / " + name);
        const FrameResult f = render_min(pr, *sc, lights, rs, repeat, volume_ms);
        double ref_s = 0.0;
        const ImageRgb ref = reference_of(medium, f, o.threads, &ref_s);
        const ImageError err = compare_images(f.inscatter, ref);
        const double vol = volume_ms(f);
        json row = {{"preset", p.name},
                    {"scene", name},
                    {"gpu_ms", passes(f.gpu_ms)},
                    {"wall_ms", passes(f.wall_ms)},
                    {"volume_ms", num(vol)},
                    {"volume_wall_ms", num(volume_wall_ms(f))},
                    {"psnr_db", num(err.psnr_db)},
                    {"relative_rmse", num(err.relative_rmse)},
                    {"peak", num(err.peak)},
                    {"reference_s", num(ref_s)},
                    {"shadow_size", f.light.shadow_size},
                    {"triangles", sc->mesh.triangle_count()}};
        table.push_back(row);
        if (!o.equal_error) continue;
        log("equal error: " + p.name + " / " + name + " (target relative RMSE " + fmt("%.3e", err.relative_rmse) + ")");
        RenderSettings ms = rs;
        ms.volume = false;
        auto eval = [&](int n) {
          ms.raymarch_samples = n;
          const FrameResult m = render_min(pr, *sc, lights, ms, repeat, march_ms);
          MarchSample s;
          s.n = n;
          s.rmse = compare_images(m.raymarch, ref).relative_rmse;
          s.ms = march_ms(m);
          return s;
        };
        const EqualError e = equal_error_search(err.relative_rmse, eval, o.sweep_min, o.sweep_max, o.bisect_steps);
        json ej = to_json(e);
        ej["preset"] = p.name;
        ej["scene"] = name;
        ej["volume_ms"] = num(vol);
        ej["speedup"] = num(vol > 0.0 ? e.ms_star / vol : std::numeric_limits<double>::quiet_NaN());
        equal.push_back(ej);
      }
      } catch (const std::exception& ex) {
        errors.push_back({{"preset", p.name}, {"error", ex.what()}});
        log("preset " + p.name + ": " + ex.what());
      }
    }
  }
  if (o.table) out["table"] = table;
  if (o.equal_error) out["equal_error"] = equal;

  // ---- emitters ---------------------------------------------------------------------------------
  // Two views: the scene's camera (the narrow lights' volumes seen from the side: a view ray
  // crosses several of them, so their summed screen coverage exceeds the big light's), and a
  // camera just behind the big light looking along its axis (each ray stays in about one narrow
  // light's frustum: the lights split the big light's pixels, the case "k² lights covering the
  // same pixels as one" isolates the per-light cost).  screen_coverage_ratio = Σ over lights of
  // the pixels each one's reference lights (> 1e-6 of the brightest), over the big light's.
  if (o.emitters) {
    auto sc = make_scene(o.emitter_scene);
    if (!sc) throw std::runtime_error("unknown scene '" + o.emitter_scene + "'");
    const LightSetup big = sc->spot;
    RenderSettings rs = base;
    apply(o.presets.empty() ? QualityPreset{} : o.presets.front(), rs);
    json rows = json::array();
    struct Case {
      int count;
      bool split, tangent;
    };
    std::vector<Case> cases{{1, false, false}};
    for (int c : o.emitter_counts) {
      if (c == 1) continue;
      cases.push_back({c, false, false});
      cases.push_back({c, true, false});
      cases.push_back({c, true, true});
    }
    Scene axis_scene = *sc;
    {
      const glm::dvec3 a = glm::normalize(big.direction);
      const glm::dvec3 up = std::abs(a.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
      axis_scene.camera.eye = big.position - 1.0 * a;
      axis_scene.camera.target = big.position + 10.0 * a;
      axis_scene.camera.up = up;
      const double t = std::sqrt(std::max(0.0, 1.0 - big.cos_outer * big.cos_outer)) / big.cos_outer;
      axis_scene.camera.fov_y = 2.0 * std::atan(1.15 * t);
      axis_scene.camera.near_plane = 0.05;
    }
    const std::vector<std::pair<std::string, const Scene*>> views = {{"scene camera", &*sc},
                                                                     {"along the light axis", &axis_scene}};
    for (const auto& [view_name, scene] : views) {
      double single = std::numeric_limits<double>::quiet_NaN();
      double single_px = std::numeric_limits<double>::quiet_NaN();
      for (const Case& c : cases) {
        const std::vector<LightSetup> lights =
            c.count == 1 ? std::vector<LightSetup>{big} : spot_grid(big, c.count, c.split, c.tangent);
        if (lights.empty()) throw std::runtime_error("emitter count " + std::to_string(c.count) + " is not a perfect square");
        log("emitters (" + view_name + "): " + std::to_string(c.count) + (c.split ? " (split shadow maps)" : "") +
            (c.tangent ? " (tangent cones)" : ""));
        const FrameResult f = render_min(renderer, *scene, lights, rs, repeat, volume_ms);
        const double vol = volume_ms(f);
        if (c.count == 1) single = vol;
        long long texels = 0;
        for (const LightSetup& l : f.lights) texels += (long long)l.shadow_size * l.shadow_size;
        json row = {{"scene", o.emitter_scene},
                    {"view", view_name},
                    {"lights", c.count},
                    {"shadow_size", f.lights.front().shadow_size},
                    {"shadow_texels_total", texels},
                    {"split_shadow", c.split},
                    {"tangent_cones", c.tangent},
                    {"coverage_ratio", num(coverage_ratio(big, lights))},
                    {"volume_ms", num(vol)},
                    {"volume_wall_ms", num(volume_wall_ms(f))},
                    {"shadow_maps_ms", num(f.gpu_ms.empty() ? pass(f.wall_ms, "shadow_maps") : pass(f.gpu_ms, "shadow_maps"))},
                    {"ratio_to_single", num(vol / single)}};
        if (o.emitter_reference) {
          ImageRgb sum(f.view.width, f.view.height);
          double ref_s = 0.0, lit_px = 0.0;
          for (std::size_t i = 0; i < f.lights.size(); ++i) {
            ReferenceStats st;
            const ImageRgb one = render_reference(medium, f.lights[i], f.light_shadows[i], f.view, o.threads, &st);
            ref_s += st.seconds;
            double peak = 0.0;
            for (double v : one.rgb) peak = std::max(peak, v);
            for (std::size_t k = 0; k < one.rgb.size(); k += 3) {
              if (std::max({one.rgb[k], one.rgb[k + 1], one.rgb[k + 2]}) > 1e-6 * peak) lit_px += 1.0;
            }
            for (std::size_t k = 0; k < sum.rgb.size(); ++k) sum.rgb[k] += one.rgb[k];
          }
          if (c.count == 1) single_px = lit_px;
          const ImageError err = compare_images(f.inscatter, sum);
          row["screen_coverage_ratio"] = num(lit_px / single_px);
          row["ratio_per_coverage"] = num(vol / single / (lit_px / single_px));
          row["psnr_db"] = num(err.psnr_db);
          row["relative_rmse"] = num(err.relative_rmse);
          row["reference_s"] = num(ref_s);
        }
        rows.push_back(row);
      }
    }
    out["emitters"] = rows;
  }

  // ---- cascades ---------------------------------------------------------------------------------
  if (o.cascades) {
    json rows = json::array();
    RenderSettings rs = base;
    rs.light = LightKind::directional;
    rs.cascade_lambda = o.cascade_lambda;
    apply(o.presets.empty() ? QualityPreset{} : o.presets.front(), rs);
    for (const std::string& scene_name : o.cascade_scenes) {
      auto sc = make_scene(scene_name);
      if (!sc) throw std::runtime_error("unknown scene '" + scene_name + "'");
      const LightSetup sun = sc->directional;
      // The fine reference: one map of cascade_truth_size² texels, CPU reference only.
      RenderSettings ts = rs;
      ts.shadow_size = o.cascade_truth_size;
      ts.volume = false;
      log("cascades: " + scene_name + ": fine reference (one " + std::to_string(o.cascade_truth_size) + "² map)");
      const FrameResult tf = render_or_throw(renderer, *sc, {sun}, ts);
      double truth_s = 0.0;
      const ImageRgb truth = reference_of(medium, tf, o.threads, &truth_s);
      const ImageRgb truth_near =
          render_reference(medium, tf.light, tf.shadows, tf.view, o.threads, nullptr, o.cascade_near_depth);
      const glm::dmat4 one_map(shadow_projection(*sc, sun, false).faces[0]);
      auto texel_area = [](const glm::dmat4& m, int n) {
        const double sx = 1.0 / glm::length(glm::dvec3(m[0][0], m[1][0], m[2][0]));
        const double sy = 1.0 / glm::length(glm::dvec3(m[0][1], m[1][1], m[2][1]));
        return (2.0 * sx / n) * (2.0 * sy / n);
      };
      int most = 1;
      for (int n : o.cascade_counts) most = std::max(most, n);
      struct Case {
        int cascades, shadow_size;
      };
      std::vector<Case> cases;
      for (int n : o.cascade_counts) cases.push_back({n, sun.shadow_size});
      // One map with the texel count of the largest cascade set (n maps of N² = one (√n N)²).
      if (most > 1) cases.push_back({1, int(std::lround(std::sqrt(double(most)) * sun.shadow_size))});
      double single = std::numeric_limits<double>::quiet_NaN();
      for (const Case& c : cases) {
        RenderSettings cs = rs;
        cs.cascades = c.cascades;
        cs.shadow_size = c.shadow_size;
        log("cascades: " + std::to_string(c.cascades) + " x " + std::to_string(c.shadow_size) + "²");
        const FrameResult f = render_min(renderer, *sc, {sun}, cs, repeat, volume_ms);
        double ref_s = 0.0;
        const ImageRgb ref = reference_of(medium, f, o.threads, &ref_s);
        const ImageError own = compare_images(f.inscatter, ref);
        const ImageError fine = compare_images(f.inscatter, truth);
        const ImageError disc = compare_images(ref, truth);
        const ImageError near = compare_images(
            render_reference(medium, f.light, f.shadows, f.view, o.threads, nullptr, o.cascade_near_depth), truth_near);
        const double vol = volume_ms(f);
        if (c.cascades == 1 && c.shadow_size == sun.shadow_size) single = vol;
        json splits = json::array();
        for (double d : f.shadows.cascade_splits) splits.push_back(num(d));
        rows.push_back({{"scene", scene_name},
                        {"cascades", c.cascades},
                        {"shadow_size", c.shadow_size},
                        {"shadow_texels_total", (long long)c.cascades * c.shadow_size * c.shadow_size},
                        {"splits", splits},
                        {"near_texel_density", num(texel_area(one_map, sun.shadow_size) /
                                                   texel_area(glm::dmat4(f.shadows.faces[0].view_proj), c.shadow_size))},
                        {"volume_ms", num(vol)},
                        {"volume_wall_ms", num(volume_wall_ms(f))},
                        {"shadow_maps_ms", num(f.gpu_ms.empty() ? pass(f.wall_ms, "shadow_maps") : pass(f.gpu_ms, "shadow_maps"))},
                        {"ratio_to_one_map", num(vol / single)},
                        {"psnr_db", num(own.psnr_db)},
                        {"relative_rmse", num(own.relative_rmse)},
                        {"fine_psnr_db", num(fine.psnr_db)},
                        {"fine_relative_rmse", num(fine.relative_rmse)},
                        {"reference_fine_relative_rmse", num(disc.relative_rmse)},
                        {"near_fine_psnr_db", num(near.psnr_db)},
                        {"near_fine_relative_rmse", num(near.relative_rmse)},
                        {"reference_s", num(ref_s)},
                        {"truth_reference_s", num(truth_s)}});
      }
    }
    out["cascades"] = {{"rows", rows},
                       {"truth_shadow_size", o.cascade_truth_size},
                       {"near_view_depth", o.cascade_near_depth},
                       {"lambda", rs.cascade_lambda}};
  }

  // ---- mesh options on dense occluders ------------------------------------------------------------
  if (o.mesh) {
    json rows = json::array();
    struct Variant {
      std::string name;
      ShadowPrefilter prefilter;
      int mesh_divisor;
      float adaptive_pixels;  // RenderSettings::adaptive_mesh_pixels (0: the static mesh)
    };
    const std::vector<Variant> variants = {{"exact", {}, 1, 0.0f},
                                           {"prefilter max:1", {ShadowPrefilterKind::max, 1}, 1, 0.0f},
                                           {"prefilter max:2", {ShadowPrefilterKind::max, 2}, 1, 0.0f},
                                           {"prefilter min:1", {ShadowPrefilterKind::min, 1}, 1, 0.0f},
                                           {"mesh ÷ 2", {}, 2, 0.0f},
                                           {"adaptive 1 px", {}, 1, 1.0f},
                                           {"adaptive 2 px", {}, 1, 2.0f},
                                           {"adaptive 4 px", {}, 1, 4.0f}};
    // The adaptive mesh is a context setting: one renderer per target, created once.
    std::map<float, std::unique_ptr<SceneRenderer>> adaptive_renderers;
    for (const Variant& v : variants) {
      if (v.adaptive_pixels <= 0.0f || adaptive_renderers.count(v.adaptive_pixels)) continue;
      QualityPreset q;
      q.name = v.name;
      q.quality.adaptive_mesh_pixels = v.adaptive_pixels;
      adaptive_renderers[v.adaptive_pixels] = make(q);
    }
    for (const auto& [scene_name, kind] : o.mesh_cases) {
      auto sc = make_scene(scene_name);
      if (!sc) throw std::runtime_error("unknown scene '" + scene_name + "'");
      const LightSetup light = sc->light(kind);
      RenderSettings rs = base;
      rs.light = kind;
      apply(o.presets.empty() ? QualityPreset{} : o.presets.front(), rs);
      ImageRgb exact;
      double exact_ms = std::numeric_limits<double>::quiet_NaN();
      for (const Variant& v : variants) {
        RenderSettings vs = rs;
        vs.prefilter = v.prefilter;
        if (v.mesh_divisor > 1) vs.mesh_resolution = std::max(2, light.shadow_size / v.mesh_divisor);
        SceneRenderer* r = v.adaptive_pixels > 0.0f ? adaptive_renderers[v.adaptive_pixels].get() : &renderer;
        if (!r) continue;  // recorded in "errors"
        log("mesh: " + scene_name + " " + std::string(to_string(kind)) + ": " + v.name);
        const FrameResult f = render_min(*r, *sc, {light}, vs, repeat, volume_ms);
        ReferenceStats st;
        const ImageRgb ref = render_reference(medium, f.light, f.shadows, f.view, o.threads, &st);
        if (v.name == "exact") exact = ref;
        const ImageError own = compare_images(f.inscatter, ref);
        const ImageError bias = compare_images(f.inscatter, exact);
        const double vol = volume_ms(f);
        if (v.name == "exact") exact_ms = vol;
        rows.push_back({{"scene", scene_name},
                        {"light", std::string(to_string(kind))},
                        {"variant", v.name},
                        {"volume_ms", num(vol)},
                        {"ratio_to_exact", num(vol / exact_ms)},
                        {"mesh_triangles", f.mesh_triangles},
                        {"lit_intervals_per_pixel", num(double(st.lit_intervals) / (double(f.view.width) * f.view.height))},
                        {"psnr_db", num(own.psnr_db)},
                        {"relative_rmse", num(own.relative_rmse)},
                        {"bias_relative_rmse", num(bias.relative_rmse)},
                        {"bias_psnr_db", num(bias.psnr_db)}});
      }
    }
    out["mesh"] = rows;
  }

  // ---- temporal ---------------------------------------------------------------------------------
  if (o.temporal) {
    auto sc0 = make_scene(o.temporal_scene);
    if (!sc0) throw std::runtime_error("unknown scene '" + o.temporal_scene + "'");
    RenderSettings rs = base;
    apply(o.presets.empty() ? QualityPreset{} : o.presets.front(), rs);
    const int F = std::max(2, o.temporal_frames);
    const LightSetup light = sc0->light(o.light);
    // Moving camera: a 0.8 m truck to the camera's right with a 2° pan, over F frames.
    const glm::dvec3 fwd = glm::normalize(sc0->camera.target - sc0->camera.eye);
    const glm::dvec3 right = glm::normalize(glm::cross(fwd, sc0->camera.up));
    json moving = json::array();
    double sum_rmse = 0.0, sum_psnr = 0.0;
    for (int k = 0; k < F; ++k) {
      Scene sc = *sc0;
      const double u = double(k) / double(F - 1);
      sc.camera.eye += 0.8 * u * right;
      sc.camera.target += (0.8 * u + glm::length(sc0->camera.target - sc0->camera.eye) * std::tan(0.0349 * u)) * right;
      log("temporal: moving frame " + std::to_string(k));
      const FrameResult f = render_or_throw(renderer, sc, {light}, rs);
      const ImageRgb ref = reference_of(medium, f, o.threads, nullptr);
      const ImageError e = compare_images(f.inscatter, ref);
      moving.push_back({{"frame", k}, {"psnr_db", num(e.psnr_db)}, {"relative_rmse", num(e.relative_rmse)}});
      sum_rmse += e.relative_rmse;
      sum_psnr += e.psnr_db;
    }
    // Static camera, sub-pixel jitter (Halton 2, 3, centred).
    std::vector<ImageRgb> gpu_frames, ref_frames, err_frames;
    for (int k = 0; k < F; ++k) {
      RenderSettings js = rs;
      js.jitter_px = {halton(k + 1, 2) - 0.5, halton(k + 1, 3) - 0.5};
      log("temporal: jittered frame " + std::to_string(k));
      FrameResult f = render_or_throw(renderer, *sc0, {light}, js);
      ImageRgb ref = reference_of(medium, f, o.threads, nullptr);
      ImageRgb err(ref.width, ref.height);
      for (std::size_t i = 0; i < err.rgb.size(); ++i) err.rgb[i] = f.inscatter.rgb[i] - ref.rgb[i];
      gpu_frames.push_back(std::move(f.inscatter));
      ref_frames.push_back(std::move(ref));
      err_frames.push_back(std::move(err));
    }
    const double scale = mean_value(ref_frames.front());
    // Filter on: the library's "high" preset (temporal) and the same without the filter, both on
    // the jittered static sequence and the moving one (history reset at frame 0).
    json on = nullptr, off_same = nullptr;
    std::optional<QualityPreset> high;
    for (const QualityPreset& p : known_presets()) {
      if (p.quality.temporal) high = p;
    }
    if (high) {
      auto seq = [&](const QualityPreset& qp) -> json {
        std::unique_ptr<SceneRenderer> tr = make(qp);
        if (!tr) return nullptr;
        try {
          json mv = json::array();
          double sr = 0.0;
          for (int k = 0; k < F; ++k) {
            Scene sc = *sc0;
            const double u = double(k) / double(F - 1);
            sc.camera.eye += 0.8 * u * right;
            sc.camera.target += (0.8 * u + glm::length(sc0->camera.target - sc0->camera.eye) * std::tan(0.0349 * u)) * right;
            RenderSettings ts = rs;
            ts.reset_history = k == 0;
            const FrameResult f = render_or_throw(*tr, sc, {light}, ts);
            const ImageError e = compare_images(f.inscatter, reference_of(medium, f, o.threads, nullptr));
            mv.push_back({{"frame", k}, {"psnr_db", num(e.psnr_db)}, {"relative_rmse", num(e.relative_rmse)}});
            sr += e.relative_rmse;
          }
          std::vector<ImageRgb> g2, e2;
          for (int k = 0; k < F; ++k) {
            RenderSettings js = rs;
            js.jitter_px = {halton(k + 1, 2) - 0.5, halton(k + 1, 3) - 0.5};
            js.reset_history = k == 0;
            FrameResult f = render_or_throw(*tr, *sc0, {light}, js);
            ImageRgb err(ref_frames[std::size_t(k)].width, ref_frames[std::size_t(k)].height);
            for (std::size_t i = 0; i < err.rgb.size(); ++i) err.rgb[i] = f.inscatter.rgb[i] - ref_frames[std::size_t(k)].rgb[i];
            g2.push_back(std::move(f.inscatter));
            e2.push_back(std::move(err));
          }
          return {{"preset", to_json(qp)},
                  {"moving_camera", {{"frames", mv}, {"mean_relative_rmse", num(sr / F)}}},
                  {"flicker", {{"volume", num(flicker(g2, scale))}, {"reference", num(flicker(ref_frames, scale))},
                               {"error", num(flicker(e2, scale))}}}};
        } catch (const std::exception& ex) {
          errors.push_back({{"preset", qp.name + " (temporal)"}, {"error", ex.what()}});
          return nullptr;
        }
      };
      log("temporal: filter on (" + high->name + ")");
      on = seq(*high);
      QualityPreset no_filter = *high;
      no_filter.name = high->name + "-no-temporal";
      no_filter.quality.temporal = false;
      log("temporal: same preset, filter off");
      off_same = seq(no_filter);
    }
    json off = {{"moving_camera", {{"frames", moving},
                                   {"mean_relative_rmse", num(sum_rmse / F)},
                                   {"mean_psnr_db", num(sum_psnr / F)}}},
                {"flicker", {{"volume", num(flicker(gpu_frames, scale))},
                             {"reference", num(flicker(ref_frames, scale))},
                             {"error", num(flicker(err_frames, scale))}}}};
    out["temporal"] = {
        {"scene", o.temporal_scene},
        {"frames", F},
        {"camera_path", "truck 0.8 m to the camera's right with a 2 degree pan, linear over the frames"},
        {"jitter", "Halton(2,3) - 0.5 pixels, static camera"},
        {"flicker_definition", "mean over frames k>=1 of mean |I_k - I_(k-1)| over pixels and channels, divided by the "
                               "mean of the first jittered reference frame; 'reference' is the ground truth's own "
                               "change under the jitter, 'error' the same measure of (volume - reference)"},
        {"off", off},
        {"on", on},
        {"off_same_preset", off_same},
        {"note", "off: full resolution, no filter; on: the library's temporal preset (null when the library has "
                 "none or it failed, see errors); off_same_preset: that preset with the filter off"}};
  }
  out["errors"] = errors;
  return out;
}

std::string markdown(const json& r) {
  std::ostringstream m;
  const bool cpu = r.value("device_type", "") == "cpu";
  m << "Device: " << r.value("device", std::string("?")) << (cpu ? " (CPU device: times are CPU emulation)" : "")
    << "; size " << r["size"][0].get<int>() << "×" << r["size"][1].get<int>() << "; light "
    << r.value("light", std::string("?")) << ".\n\n";
  if (r.contains("table")) {
    m << "### Per preset and scene: pass times and error against the CPU reference\n\n"
      << "| preset | scene | shadow maps (ms) | scene (ms) | volume (ms) | volume wall (ms) | apply lighting (ms) | "
         "PSNR (dB) | rel. RMSE | reference (s) |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const json& t : r["table"]) {
      const json& g = t["gpu_ms"].empty() ? t["wall_ms"] : t["gpu_ms"];
      m << "| " << t["preset"].get<std::string>() << " | " << t["scene"].get<std::string>() << " | "
        << fmt("%.2f", jd(g.value("shadow_maps", json()))) << " | " << fmt("%.2f", jd(g.value("scene", json())))
        << " | " << fmt("%.1f", jd(t["volume_ms"])) << " | " << fmt("%.1f", jd(t["volume_wall_ms"])) << " | "
        << fmt("%.2f", jd(g.value("apply_lighting", json()))) << " | " << fmt("%.1f", jd(t["psnr_db"])) << " | "
        << fmt("%.2e", jd(t["relative_rmse"])) << " | " << fmt("%.1f", jd(t["reference_s"])) << " |\n";
    }
    m << "\n";
  }
  if (r.contains("equal_error")) {
    m << "### Polygonal volumes vs the ray-marching baseline at equal error\n\n"
      << "N* = the baseline's sample count whose relative RMSE equals the volume's (sweep ×2 from "
         "the smallest N, bisection in log N, log-log interpolation; *extrapolated* = beyond the largest N "
         "swept: error along the last log-log slope, time linear in N).\n\n"
      << "| preset | scene | volume rel. RMSE | N* | ray march at N* (ms) | volume (ms) | volume speed-up | how |\n"
         "|---|---|---|---|---|---|---|---|\n";
    for (const json& e : r["equal_error"]) {
      m << "| " << e["preset"].get<std::string>() << " | " << e["scene"].get<std::string>() << " | "
        << fmt("%.2e", jd(e["target_rmse"])) << " | " << fmt("%.0f", jd(e["n_star"])) << " | "
        << fmt("%.1f", jd(e["raymarch_ms_at_n_star"])) << " | " << fmt("%.1f", jd(e["volume_ms"])) << " | "
        << fmt("%.2f×", jd(e["speedup"])) << " | "
        << (e["extrapolated"].get<bool>() ? "extrapolated" : (e["bracketed"].get<bool>() ? "bracketed" : "?"))
        << " (N " << e["bracket"][0]["n"].get<int>() << "–" << e["bracket"][1]["n"].get<int>() << ") |\n";
    }
    m << "\n";
  }
  if (r.contains("emitters")) {
    m << "### Emitter scaling: one spotlight vs k² narrow ones tiling its cone\n\n"
      << "*solid angle*: Σ of the narrow cones' solid angles over the big one's (circles around the cells of a "
         "square grid around the big circle; *tangent cones*: circles inside the cells, which touch without "
         "overlapping); *screen coverage*: Σ of the pixels each light lights (its own "
         "reference) over the big light's — from the side a ray crosses several narrow volumes; along the axis "
         "each ray stays in about one.\n\n"
      << "| view | lights | shadow map per light | solid angle | screen coverage | volume (ms) | ratio to 1 light "
         "| ratio / screen coverage | shadow maps (ms) | PSNR (dB) | rel. RMSE |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const json& e : r["emitters"]) {
      m << "| " << e.value("view", std::string("scene camera")) << " | " << e["lights"].get<int>() << " | "
        << e["shadow_size"].get<int>() << "²" << (e["split_shadow"].get<bool>() ? " (split)" : "")
        << (e.value("tangent_cones", false) ? ", tangent cones" : "") << " | "
        << fmt("%.2f", jd(e["coverage_ratio"])) << " | " << fmt("%.2f", jd(e.value("screen_coverage_ratio", json())))
        << " | " << fmt("%.1f", jd(e["volume_ms"])) << " | " << fmt("%.2f×", jd(e["ratio_to_single"])) << " | "
        << fmt("%.2f×", jd(e.value("ratio_per_coverage", json()))) << " | " << fmt("%.1f", jd(e["shadow_maps_ms"]))
        << " | " << fmt("%.1f", jd(e.value("psnr_db", json()))) << " | "
        << fmt("%.2e", jd(e.value("relative_rmse", json()))) << " |\n";
    }
    m << "\n";
  }
  if (r.contains("cascades")) {
    const json& c = r["cascades"];
    m << "### Cascaded shadow maps (directional light, λ = " << fmt("%.2f", jd(c["lambda"]))
      << "): error against the own reference (same maps) and against a fine reference (one "
      << c["truth_shadow_size"].get<int>() << "² map); *near*: the in-scatter of view depths below "
      << fmt("%.0f", jd(c["near_view_depth"])) << " only, CPU reference of the maps vs the fine one\n\n"
      << "| scene | cascades × map | near texel density | volume (ms) | ratio to 1 map | PSNR own (dB) | rel. RMSE own "
         "| PSNR fine (dB) | rel. RMSE fine | rel. RMSE fine, near | splits (view depth) |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const json& e : c["rows"]) {
      std::string sp;
      for (const json& d : e["splits"]) sp += (sp.empty() ? "" : ", ") + (d.is_null() ? std::string("∞") : fmt("%.1f", jd(d)));
      m << "| " << e["scene"].get<std::string>() << " | " << e["cascades"].get<int>() << " × " << e["shadow_size"].get<int>()
        << "² | " << fmt("%.2f×", jd(e["near_texel_density"])) << " | " << fmt("%.1f", jd(e["volume_ms"])) << " | "
        << fmt("%.2f×", jd(e["ratio_to_one_map"])) << " | " << fmt("%.1f", jd(e["psnr_db"])) << " | "
        << fmt("%.2e", jd(e["relative_rmse"])) << " | " << fmt("%.1f", jd(e["fine_psnr_db"])) << " | "
        << fmt("%.2e", jd(e["fine_relative_rmse"])) << " | " << fmt("%.2e", jd(e["near_fine_relative_rmse"])) << " | "
        << (sp.empty() ? "–" : sp) << " |\n";
    }
    m << "\n";
  }
  if (r.contains("mesh")) {
    m << "### Mesh options on dense occluders: shadow-map pre-filters and coarser meshes vs the exact mesh\n\n"
      << "*own*: against the CPU reference of the same (filtered) map — the accounting; *bias*: against the exact "
         "mesh's reference — what the option costs in accuracy; *crossings*: the reference's lit intervals per "
         "pixel (the volume faces a ray meets).  The CPU reference does not model coarse meshes: for "
         "*mesh ÷ 2* and *adaptive* it is the exact map's, so their own error is their bias.\n\n"
      << "| scene | light | variant | volume (ms) | ratio to exact | triangles | crossings / px | PSNR own (dB) | "
         "bias rel. RMSE |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const json& e : r["mesh"]) {
      m << "| " << e["scene"].get<std::string>() << " | " << e["light"].get<std::string>() << " | "
        << e["variant"].get<std::string>() << " | " << fmt("%.1f", jd(e["volume_ms"])) << " | "
        << fmt("%.2f×", jd(e["ratio_to_exact"])) << " | " << e["mesh_triangles"].get<std::uint64_t>() << " | "
        << fmt("%.2f", jd(e["lit_intervals_per_pixel"])) << " | " << fmt("%.1f", jd(e["psnr_db"])) << " | "
        << fmt("%.2e", jd(e["bias_relative_rmse"])) << " |\n";
    }
    m << "\n";
  }
  if (r.contains("temporal")) {
    const json& t = r["temporal"];
    const json& off = t["off"];
    m << "### Temporal: moving camera and jittered static camera (" << t["scene"].get<std::string>() << ", "
      << t["frames"].get<int>() << " frames)\n\n"
      << "| temporal filter | mean rel. RMSE (moving) | mean PSNR (moving, dB) | flicker: volume | flicker: reference "
         "| flicker: error |\n|---|---|---|---|---|---|\n"
      << "| off | " << fmt("%.2e", jd(off["moving_camera"]["mean_relative_rmse"])) << " | "
      << fmt("%.1f", jd(off["moving_camera"]["mean_psnr_db"])) << " | " << fmt("%.3e", jd(off["flicker"]["volume"]))
      << " | " << fmt("%.3e", jd(off["flicker"]["reference"])) << " | " << fmt("%.3e", jd(off["flicker"]["error"]))
      << " |\n";
    for (const char* key : {"off_same_preset", "on"}) {
      const json& x = t[key];
      if (x.is_null()) {
        m << "| " << key << " | not measured (no temporal preset in the library, or it failed) | | | | |\n";
        continue;
      }
      m << "| " << key << " (" << x["preset"]["name"].get<std::string>() << ") | "
        << fmt("%.2e", jd(x["moving_camera"]["mean_relative_rmse"])) << " | – | "
        << fmt("%.3e", jd(x["flicker"]["volume"])) << " | " << fmt("%.3e", jd(x["flicker"]["reference"])) << " | "
        << fmt("%.3e", jd(x["flicker"]["error"])) << " |\n";
    }
    m << "\nPer-frame relative RMSE (moving, filter off):";
    for (const json& f : off["moving_camera"]["frames"]) m << " " << fmt("%.2e", jd(f["relative_rmse"]));
    m << ".\n\n";
  }
  if (r.contains("errors") && !r["errors"].empty()) {
    m << "### Not measured (errors)\n\n";
    for (const json& e : r["errors"]) m << "- " << e["preset"].get<std::string>() << ": " << e["error"].get<std::string>() << "\n";
    m << "\n";
  }
  return m.str();
}

}  // namespace media::render::bench
