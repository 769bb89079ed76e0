// SPDX-License-Identifier: Apache-2.0
// polyvol-render --bench --parts baselines (bench_baselines.h): the methods, the measurements of
// one case, the derived figures at polygonal's time and error, the side-by-side images.
#include "bench_baselines.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "bench_parts.h"
#include "metrics.h"
#include "reference.h"
#include "scenes.h"
#include "shadow_edges.h"

namespace media::render::bench {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string grid_label(int x, int y, int n) {
  return std::to_string(x) + "x" + std::to_string(y) + "x" + std::to_string(n);
}

// Froxels with the shipped knobs (exponential slices, temporal on) on an x × y × n grid.
BaselineSetting froxel_setting(const BaselineOptions& o, int x, int y, int n) {
  const FroxelSettings f{.enabled = true, .x = x, .y = y, .slices = n, .exponential = true,
                         .taps = o.froxel_taps, .temporal = o.froxel_frames > 1};
  return {grid_label(x, y, n), [f](RenderSettings& s) { s.froxels = f; }, std::max(0, o.froxel_frames - 1)};
}

}  // namespace

std::vector<BaselineCase> builtin_baseline_cases(const Medium& medium, const std::string& medium_name,
                                                 const std::string& scene) {
  struct Pick {
    const char* scene;
    LightKind kind;
    const char* light;
    glm::dvec4 crop;
  };
  // The crops: where each scene's shafts meet their shadows (the side-by-side images).
  const Pick picks[] = {{"dusty-room", LightKind::directional, "sun", {0.3, 0.15, 0.7, 0.8}},
                        {"dusty-room", LightKind::spot, "spot", {0.3, 0.15, 0.75, 0.8}},
                        {"street", LightKind::directional, "moon", {0.25, 0.1, 0.65, 0.9}},
                        {"street", LightKind::omni, "omni", {0.2, 0.1, 0.8, 0.9}},
                        {"forest", LightKind::directional, "sun", {0.3, 0.2, 0.7, 1.0}}};
  std::vector<BaselineCase> out;
  for (const Pick& p : picks) {
    if (!scene.empty() && scene != p.scene) continue;
    auto sc = make_scene(p.scene);
    if (!sc) throw std::runtime_error(std::string("unknown scene '") + p.scene + "'");
    BaselineCase c;
    c.scene = p.scene;
    c.light = p.light;
    c.light_setup = sc->light(p.kind);
    c.scene_data = std::move(*sc);
    c.medium = medium;
    c.medium_name = medium_name;
    c.crop = p.crop;
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<BaselineMethod> baseline_methods(const BaselineOptions& o, int width) {
  std::vector<BaselineMethod> m;
  m.push_back({"polygonal", BaselineOutput::volume, {{"default table", [](RenderSettings&) {}, 0}}, false});
  // The original library's per-light 128 × 512 rectangle-rule table, rebuilt per frame and read by
  // the same volumes (VolumeDesc::inscatter_table); lights it cannot carry are refused by name.
  m.push_back({"original table", BaselineOutput::volume,
               {{"128x512 per light", [](RenderSettings& s) { s.original_table = true; }, 0}}, false});
  BaselineMethod march{"ray march", BaselineOutput::raymarch, {}, true};
  for (int n = std::max(1, o.sweep_min); n <= std::max(o.sweep_min, o.sweep_max); n *= 2) {
    march.settings.push_back({"N = " + std::to_string(n), [n](RenderSettings& s) { s.raymarch_samples = n; }, 0});
  }
  m.push_back(std::move(march));
  m.push_back({"froxels as shipped", BaselineOutput::froxels, {froxel_setting(o, 160, 90, 64)}, false});
  BaselineMethod sweep{"froxels, grid sweep", BaselineOutput::froxels, {}, true};
  // 160×90×64 · 2^(k − 2): every axis doubled per step (y rounded up: 40×23×16 first).
  for (int k = 0; k < o.froxel_steps; ++k) {
    const double scale = std::ldexp(1.0, k - 2);
    const int x = int(std::lround(160 * scale)), y = int(std::ceil(90 * scale)), n = int(std::lround(64 * scale));
    const FroxelSettings f{.x = x, .y = y, .slices = n};
    const bool fits = froxel_grid_bytes(f) <= kFroxelMemoryCapMiB * 1024.0 * 1024.0 && n <= 1024;
    if (!fits || (x > 160 && x > width)) break;
    sweep.settings.push_back(froxel_setting(o, x, y, n));
  }
  m.push_back(std::move(sweep));
  return m;
}

bool interpolate_loglog(const std::vector<double>& xs, const std::vector<double>& ys, double x0, double& y) {
  for (std::size_t i = 0; i + 1 < xs.size() && i + 1 < ys.size(); ++i) {
    const double a = xs[i], b = xs[i + 1];
    if (!(std::min(a, b) <= x0 && x0 <= std::max(a, b)) || !(a > 0.0 && b > 0.0 && ys[i] > 0.0 && ys[i + 1] > 0.0)) {
      continue;
    }
    const double u = a == b ? 0.0 : std::log(x0 / a) / std::log(b / a);
    y = std::exp(std::log(ys[i]) + u * std::log(ys[i + 1] / ys[i]));
    return true;
  }
  return false;
}

namespace detail {

namespace {

struct Sample {
  std::string label;
  std::string refused;  // non-empty: the method cannot render this light (the renderer's message)
  double ms = kNaN, rmse = kNaN, edge = kNaN;
  ImageRgb image;
};

const ImageRgb& output_of(const FrameResult& f, BaselineOutput o) {
  return o == BaselineOutput::volume ? f.inscatter : (o == BaselineOutput::raymarch ? f.raymarch : f.froxels);
}

// The method's pass time: the timestamp span on a GPU; on a CPU device (lavapipe, which runs
// work past the timestamps written around it) or without timestamps, the submission wall time of
// its own stage (scene_renderer.cpp run_stages).
double time_of(const FrameResult& f, BaselineOutput o, bool cpu_device) {
  static const char* const wall[] = {"volume_accumulation+readback", "raymarch", "froxels"};
  static const char* const stamp[] = {"volume_accumulation", "raymarch", "froxels"};
  return stage_ms(f, stamp[int(o)], wall[int(o)], cpu_device);
}

// One case's frames: the settings, the reference and its edge mask (from the first frame: every
// frame of the case has the same view and shadow maps).
struct CaseRun {
  Run& run;
  SceneRenderer& renderer;
  const BaselineCase& c;
  RenderSettings base;
  ImageRgb reference;
  std::vector<char> mask;
  double reference_s = 0.0;
  int edge_pixels = 0;

  // A render; a method that cannot serve this light (ErrorCode::unsupported) is a Refused, not a
  // failure of the bench.
  struct Refused {
    std::string message;
  };
  FrameResult frame(const RenderSettings& s) {
    auto f = renderer.render(c.scene_data, {c.light_setup}, s);
    if (!f && f.error().code == ErrorCode::unsupported) throw Refused{f.error().message};
    if (!f) throw std::runtime_error(f.error().message);
    return std::move(f).value();
  }

  Sample measure(const BaselineMethod& m, const BaselineSetting& st) {
    try {
      return measured(m, st);
    } catch (const Refused& r) {
      Sample out;
      out.label = st.label;
      out.refused = r.message;
      return out;
    }
  }

  Sample measured(const BaselineMethod& m, const BaselineSetting& st) {
    RenderSettings s = base;
    s.volume = m.output == BaselineOutput::volume;
    st.apply(s);
    for (int k = 0; k < st.history_frames; ++k) {
      RenderSettings h = s;
      h.reset_history = k == 0;
      (void)frame(h);
    }
    s.reset_history = st.history_frames == 0;
    const FrameResult f = frame(s);
    Sample out;
    out.label = st.label;
    out.ms = time_of(f, m.output, run.o.cpu_device);
    // Further renders for the time only (a temporal history keeps accumulating in them).
    for (int r = 1; r < run.repeat; ++r) {
      RenderSettings again = s;
      again.reset_history = false;
      out.ms = std::min(out.ms, time_of(frame(again), m.output, run.o.cpu_device));
    }
    if (reference.rgb.empty()) {
      reference = reference_of(c.medium, f, run.o.threads, &reference_s);
      mask = shadow_edge_mask(f.light, f.shadows, f.view, 2);
      edge_pixels = int(std::count(mask.begin(), mask.end(), char(1)));
    }
    const ImageRgb& image = output_of(f, m.output);
    out.rmse = compare_images(image, reference).relative_rmse;
    out.edge = compare_on_mask(image, reference, mask).error.relative_rmse;
    if (!run.o.baseline.image_dir.empty()) out.image = image;  // only the side-by-side images read it
    return out;
  }
};

json sample_json(const Sample& s) {
  json j = {{"setting", s.label}, {"ms", num(s.ms)}, {"relative_rmse", num(s.rmse)}, {"edge_relative_rmse", num(s.edge)}};
  if (!s.refused.empty()) j["refused"] = s.refused;
  return j;
}

// The derived figures of one method against polygonal (time t0, errors e0 / edge e0).
json derived(const std::string& name, const std::vector<Sample>& v, double t0, double e0, double edge0) {
  std::vector<double> ms, err, edge;
  for (const Sample& s : v) {
    if (!s.refused.empty()) return {{"method", name}, {"settings", v.size()}, {"refused", s.refused}};
    ms.push_back(s.ms);
    err.push_back(s.rmse);
    edge.push_back(s.edge);
  }
  json d = {{"method", name}, {"settings", v.size()}};
  auto at = [&](const std::vector<double>& xs, const std::vector<double>& ys, double x0, const char* key) {
    double y = kNaN;
    d[key] = num(interpolate_loglog(xs, ys, x0, y) ? y : kNaN);
  };
  at(ms, err, t0, "rmse_at_time");
  at(ms, edge, t0, "edge_rmse_at_time");
  at(err, ms, e0, "ms_at_rmse");
  at(edge, ms, edge0, "ms_at_edge_rmse");
  if (v.empty()) return d;
  const auto fastest = std::min_element(v.begin(), v.end(), [](const Sample& a, const Sample& b) { return a.ms < b.ms; });
  const auto best = std::min_element(v.begin(), v.end(), [](const Sample& a, const Sample& b) { return a.rmse < b.rmse; });
  const auto best_edge = std::min_element(v.begin(), v.end(), [](const Sample& a, const Sample& b) { return a.edge < b.edge; });
  d["fastest"] = sample_json(*fastest);
  d["slowest"] = sample_json(*std::max_element(v.begin(), v.end(), [](const Sample& a, const Sample& b) { return a.ms < b.ms; }));
  d["best"] = sample_json(*best);
  d["best_edge"] = sample_json(*best_edge);
  d["last"] = sample_json(v.back());
  return d;
}

// The exposure that maps the reference's 99.5th-percentile channel maximum to 1 (the tonemap's
// 0.8): the shafts' gradations visible, a few brighter pixels (near a source) clipped.
double panel_exposure(const ImageRgb& ref) {
  std::vector<float> peak;
  for (std::size_t i = 0; i + 2 < ref.rgb.size(); i += 3) peak.push_back(std::max({ref.rgb[i], ref.rgb[i + 1], ref.rgb[i + 2]}));
  if (peak.empty()) return 1.0;
  const auto k = peak.begin() + std::ptrdiff_t(0.995 * double(peak.size() - 1));
  std::nth_element(peak.begin(), k, peak.end());
  return *k > 0.0f ? 1.0 / double(*k) : 1.0;
}

// The panels (reference | polygonal | [original table] | froxels as shipped | ray march at polygonal's time)
// cropped to c.crop, side by side with 2-pixel black gaps, at the reference's exposure.
void write_side_by_side(const std::string& dir, const BaselineCase& c, const std::vector<const ImageRgb*>& panels,
                        Run& run) {
  const ImageRgb& ref = *panels.front();
  const int x0 = std::clamp(int(std::lround(c.crop.x * ref.width)), 0, ref.width - 1);
  const int y0 = std::clamp(int(std::lround(c.crop.y * ref.height)), 0, ref.height - 1);
  const int x1 = std::clamp(int(std::lround(c.crop.z * ref.width)), x0 + 1, ref.width);
  const int y1 = std::clamp(int(std::lround(c.crop.w * ref.height)), y0 + 1, ref.height);
  const int w = x1 - x0, h = y1 - y0, gap = 2;
  ImageRgb out(int(panels.size()) * (w + gap) - gap, h);
  for (std::size_t p = 0; p < panels.size(); ++p) {
    if (panels[p]->width != ref.width || panels[p]->height != ref.height) continue;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        for (int ch = 0; ch < 3; ++ch) out.at(int(p) * (w + gap) + x, y, ch) = panels[p]->at(x0 + x, y0 + y, ch);
      }
    }
  }
  std::string name = c.scene + "-" + c.light;
  std::replace(name.begin(), name.end(), ' ', '-');
  std::filesystem::create_directories(dir);
  const std::string path = (std::filesystem::path(dir) / (name + ".png")).string();
  if (auto r = write_png(path, out, panel_exposure(ref)); !r) throw std::runtime_error(r.error().message);
  run.log("baselines: wrote " + path);
}

// The ray march at polygonal's time and the side-by-side image of the case (image_dir set):
// reference | polygonal | froxels as shipped | that ray march.
void images(CaseRun& cr, const std::vector<BaselineMethod>& methods, const std::vector<std::vector<Sample>>& per,
            double t0, json& out) {
  Run& run = cr.run;
  const BaselineCase& c = cr.c;
  const BaselineOptions& bo = run.o.baseline;
  const auto find = [&](auto pred) {
    for (std::size_t i = 0; i < methods.size(); ++i) {
      if (pred(methods[i]) && !per[i].empty()) return int(i);
    }
    return -1;
  };
  const int march = find([](const BaselineMethod& m) { return m.output == BaselineOutput::raymarch; });
  const int shipped = find([](const BaselineMethod& m) { return m.output == BaselineOutput::froxels; });
  if (!bo.image_dir.empty() && !per[0].empty() && march > 0 && shipped > 0) {
    // The ray march at polygonal's time: N interpolated log-log in the sweep's (time, N).
    std::vector<double> ms, ns;
    for (const Sample& s : per[std::size_t(march)]) {
      ms.push_back(s.ms);
      ns.push_back(std::stod(s.label.substr(4)));
    }
    // Outside the sweep: the time taken linear in N from the nearest setting.
    double n_eq = kNaN;
    if (!interpolate_loglog(ms, ns, t0, n_eq)) {
      const std::size_t near = t0 < ms.front() ? 0 : ms.size() - 1;
      n_eq = ms[near] > 0.0 ? ns[near] * t0 / ms[near] : ns[near];
    }
    const int n = std::clamp(int(std::lround(n_eq)), 1, 1 << 16);
    BaselineSetting eq{"N = " + std::to_string(n), [n](RenderSettings& s) { s.raymarch_samples = n; }, 0};
    run.log("baselines: " + c.scene + " / " + c.light + ": ray march at polygonal's time, " + eq.label);
    const Sample m = cr.measure(methods[std::size_t(march)], eq);
    out["raymarch_at_time"] = sample_json(m);
    std::vector<const ImageRgb*> panels{&cr.reference, &per[0].front().image};
    // The original per-light table beside polygonal where it differs from it (a point or spot
    // light it can carry; a directional light takes the same closed form in both).
    const int original = find([](const BaselineMethod& x) { return x.name == "original table"; });
    if (original > 0 && c.light_setup.kind != LightKind::directional && per[std::size_t(original)].front().refused.empty()) {
      panels.push_back(&per[std::size_t(original)].front().image);
    }
    panels.push_back(&per[std::size_t(shipped)].front().image);
    panels.push_back(&m.image);
    write_side_by_side(bo.image_dir, c, panels, run);
  }
}

// One case: every method's settings, then the derived figures.
json baseline_case(Run& run, SceneRenderer& r, const BaselineCase& c, const std::vector<BaselineMethod>& methods) {
  CaseRun cr{run, r, c, run.base, {}, {}, 0.0, 0};
  cr.base.light = c.light_setup.kind;
  // Warm-up: every pipeline and this scene's buffers once (lavapipe compiles at first use).
  {
    RenderSettings w = cr.base;
    w.raymarch_samples = 1;
    w.froxels = FroxelSettings{.enabled = true, .x = 8, .y = 8, .slices = 8};
    w.reset_history = true;
    (void)render_or_throw(r, c.scene_data, {c.light_setup}, w);
    for (std::size_t i = 1; i < methods.size(); ++i) {  // other volume-layer paths' first use
      if (methods[i].output != BaselineOutput::volume || methods[i].settings.empty()) continue;
      RenderSettings v = cr.base;
      methods[i].settings.front().apply(v);
      (void)r.render(c.scene_data, {c.light_setup}, v);  // a refusal is measured (and reported) below
    }
  }
  std::map<std::string, Sample> measured;  // by output and label: a setting two methods share
  std::vector<std::vector<Sample>> per(methods.size());
  json rows = json::array();
  double t0 = kNaN, e0 = kNaN, edge0 = kNaN;
  for (std::size_t i = 0; i < methods.size(); ++i) {
    const BaselineMethod& m = methods[i];
    for (const BaselineSetting& st : m.settings) {
      const std::string key = std::to_string(int(m.output)) + "/" + st.label;
      if (!measured.count(key)) {
        run.log("baselines: " + c.scene + " / " + c.light + ": " + m.name + " " + st.label);
        measured[key] = cr.measure(m, st);
      }
      const Sample& s = measured[key];
      per[i].push_back(s);
      json row = sample_json(s);
      row["method"] = m.name;
      rows.push_back(row);
      if (i == 0 && std::isnan(t0)) {
        t0 = s.ms;
        e0 = s.rmse;
        edge0 = s.edge;
      }
      if (!s.refused.empty() || (m.stop_at_target && s.rmse <= e0)) break;
    }
  }
  json der = json::array();
  for (std::size_t i = 1; i < methods.size(); ++i) der.push_back(derived(methods[i].name, per[i], t0, e0, edge0));
  json out = {{"scene", c.scene},         {"light", c.light},       {"medium", c.medium_name},
              {"edge_pixels", cr.edge_pixels}, {"reference_s", num(cr.reference_s)}, {"rows", rows},
              {"derived", der},           {"polygonal", {{"ms", num(t0)}, {"relative_rmse", num(e0)}, {"edge_relative_rmse", num(edge0)}}}};
  images(cr, methods, per, t0, out);
  return out;
}

}  // namespace

json baselines(Run& run) {
  const BaselineOptions& bo = run.o.baseline;
  const std::vector<BaselineCase> cases =
      bo.cases.empty() ? builtin_baseline_cases(run.medium, run.medium.name()) : bo.cases;
  const std::vector<BaselineMethod> methods = baseline_methods(bo, run.o.width);
  std::map<std::string, std::unique_ptr<SceneRenderer>> renderers;  // by medium name
  json out = json::array();
  for (const BaselineCase& c : cases) {
    SceneRenderer* r = run.renderer;
    if (bo.make_renderer) {
      auto& slot = renderers[c.medium_name];
      if (!slot) {
        auto made = bo.make_renderer(c.medium);
        if (!made) throw std::runtime_error("baselines: renderer for medium " + c.medium_name + ": " + made.error().message);
        slot = std::move(made).value();
      }
      r = slot.get();
    }
    out.push_back(baseline_case(run, *r, c, methods));
  }
  json names = json::array();
  for (const BaselineMethod& m : methods) names.push_back(m.name);
  return {{"cases", out},           {"methods", names},           {"froxel_frames", bo.froxel_frames},
          {"froxel_taps", bo.froxel_taps}, {"cpu_device", run.o.cpu_device}, {"repeat", run.repeat}};
}


namespace {

std::string ms_err(const json& s) {
  return s.is_object() ? s["setting"].get<std::string>() + ": " + fmt("%.1f ms", jd(s["ms"])) + ", " +
                             fmt("%.2e", jd(s["relative_rmse"])) + " / edge " + fmt("%.2e", jd(s["edge_relative_rmse"]))
                       : std::string("–");
}

// The cell "error at polygonal's time": the interpolated value, else why there is none.
std::string at_time(const json& d, const char* key, double t0) {
  if (d.contains("refused")) return "refused";
  if (d[key].is_number()) return fmt("%.2e", jd(d[key]));
  if (d["settings"].get<int>() == 1) return "one setting";
  if (jd(d["fastest"]["ms"]) > t0) return "slower than polygonal at every setting";
  return "faster than polygonal at every setting swept";
}

// The cell "time at polygonal's error": the interpolated time (and its ratio to polygonal's), else why none.
std::string at_error(const json& d, const char* key, const char* best, const char* err_key, double e0, double t0) {
  if (d.contains("refused")) return "refused";
  if (d[key].is_number()) return fmt("%.1f", jd(d[key])) + " (" + fmt("%.2f×", jd(d[key]) / t0) + ")";
  if (!d.contains(best)) return "–";
  if (jd(d[best][err_key]) > e0) return "not reached up to " + d["last"]["setting"].get<std::string>();
  return "reached at " + d["fastest"]["setting"].get<std::string>() + " (" + fmt("%.1f", jd(d["fastest"]["ms"])) + ")";
}

}  // namespace

std::string baselines_markdown(const json& b) {
  std::ostringstream m;
  m << "### Against the baselines: polygonal volumes, the original per-light table, ray marching, froxels (each against the CPU reference)\n\n"
    << "Time: the method's pass (polygonal: the volume accumulation; ray march: its compute pass; froxels: inject "
       "+ integrate + apply): "
    << (b.value("cpu_device", false) ? "the submission wall time of the pass (a CPU device: lavapipe runs work past "
                                       "the timestamps around it)"
                                     : "the timestamp span")
    << ", min over " << b.value("repeat", 1) << " render(s). Froxels: exponential slices, temporal on, "
    << b["froxel_frames"].get<int>() << " jittered frames blended (the last measured), " << b["froxel_taps"].get<int>()
    << " tap(s) per cell. *Edge*: the pixels within 2 of a lit/unlit transition of the visible surfaces. Derived: "
       "error at polygonal's time = log error linear in log time between the two consecutive settings of the sweep "
       "that bracket polygonal's time; time at polygonal's error = log time linear in log error between the two "
       "that bracket its error (× = the ratio to polygonal's time).\n\n"
    << "| scene / light | polygonal (ms) | polygonal rel. RMSE / edge | ray march: time at polygonal's error | "
       "froxels 160x90x64: rel. RMSE / edge (× polygonal's) | froxel sweep: rel. RMSE at polygonal's time | "
       "original table: rel. RMSE / edge (× polygonal's) |\n"
       "|---|---|---|---|---|---|---|\n";
  for (const json& c : b["cases"]) {
    const json& p = c["polygonal"];
    const double t0 = jd(p["ms"]), e0 = jd(p["relative_rmse"]), g0 = jd(p["edge_relative_rmse"]);
    auto der = [&](const std::string& name) {
      for (const json& d : c["derived"]) {
        if (d["method"] == name) return d;
      }
      return json();
    };
    const json rm = der("ray march"), fs = der("froxels as shipped"), sw = der("froxels, grid sweep"),
               og = der("original table");
    // One setting's error and its ratio to polygonal's, or why there is none.
    auto one = [&](const json& d) -> std::string {
      if (d.is_object() && d.contains("refused")) return "refused (" + d["refused"].get<std::string>() + ")";
      if (!d.is_object() || !d.contains("last")) return "–";
      const json& l = d["last"];
      return fmt("%.2e", jd(l["relative_rmse"])) + " / " + fmt("%.2e", jd(l["edge_relative_rmse"])) + " (" +
             fmt("%.0f×", jd(l["relative_rmse"]) / e0) + " / " + fmt("%.0f×", jd(l["edge_relative_rmse"]) / g0) + ")";
    };
    m << "| " << c["scene"].get<std::string>() << " / " << c["light"].get<std::string>() << " | " << fmt("%.1f", t0)
      << " | " << fmt("%.2e", e0) << " / " << fmt("%.2e", g0) << " | "
      << (rm.is_null() ? "–" : at_error(rm, "ms_at_rmse", "best", "relative_rmse", e0, t0)) << " | " << one(fs)
      << " | " << (sw.is_null() ? "–" : at_time(sw, "rmse_at_time", t0)) << " | " << one(og) << " |\n";
  }
  m << "\n";
  for (const json& c : b["cases"]) {
    const json& p = c["polygonal"];
    const double t0 = jd(p["ms"]), e0 = jd(p["relative_rmse"]), g0 = jd(p["edge_relative_rmse"]);
    m << "#### " << c["scene"].get<std::string>() << " / " << c["light"].get<std::string>() << " (medium "
      << c["medium"].get<std::string>() << "; " << c["edge_pixels"].get<int>() << " edge pixels; reference "
      << fmt("%.1f s", jd(c["reference_s"])) << ")\n\n"
      << "| method | setting | time (ms) | rel. RMSE | edge rel. RMSE |\n|---|---|---|---|---|\n";
    for (const json& r : c["rows"]) {
      if (r.contains("refused")) {
        m << "| " << r["method"].get<std::string>() << " | " << r["setting"].get<std::string>() << " | refused: "
          << r["refused"].get<std::string>() << " | | |\n";
        continue;
      }
      m << "| " << r["method"].get<std::string>() << " | " << r["setting"].get<std::string>() << " | "
        << fmt("%.1f", jd(r["ms"])) << " | " << fmt("%.2e", jd(r["relative_rmse"])) << " | "
        << fmt("%.2e", jd(r["edge_relative_rmse"])) << " |\n";
    }
    if (c.contains("raymarch_at_time")) m << "| ray march at polygonal's time (images) | " << ms_err(c["raymarch_at_time"]) << " | | | |\n";
    m << "\n| method | rel. RMSE at polygonal's time | edge rel. RMSE at polygonal's time | time at polygonal's "
         "rel. RMSE (ms) | time at polygonal's edge rel. RMSE (ms) |\n|---|---|---|---|---|\n";
    for (const json& d : c["derived"]) {
      m << "| " << d["method"].get<std::string>() << " | " << at_time(d, "rmse_at_time", t0) << " | "
        << at_time(d, "edge_rmse_at_time", t0) << " | " << at_error(d, "ms_at_rmse", "best", "relative_rmse", e0, t0)
        << " | " << at_error(d, "ms_at_edge_rmse", "best_edge", "edge_relative_rmse", g0, t0) << " |\n";
    }
    m << "\n";
  }
  return m.str();
}

}  // namespace detail

}  // namespace media::render::bench
