// SPDX-License-Identifier: Apache-2.0
// polyvol-render --bench, the table / equal-error, emitters, cascades and mesh parts (bench.h).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <utility>

#include "bench_parts.h"
#include "metrics.h"
#include "reference.h"
#include "scenes.h"

namespace media::render::bench::detail {

namespace {

// One preset's rows of the table and of the equal-error search, scene by scene.
void preset_rows(Run& run, const QualityPreset& p, SceneRenderer& pr, json& table, json& equal) {
  const BenchOptions& o = run.o;
  for (const std::string& name : o.scenes) {
    const Scene sc = scene_or_throw(name);
    RenderSettings rs = run.base;
    apply(p, rs);
    const std::vector<LightSetup> lights{sc.light(o.light)};
    run.log("table: " + p.name + " / " + name);
    const FrameResult f = render_min(pr, sc, lights, rs, run.repeat, volume_ms);
    double ref_s = 0.0;
    const ImageRgb ref = reference_of(run.medium, f, o.threads, &ref_s);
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
                {"triangles", sc.mesh.triangle_count()}};
    table.push_back(row);
    if (!o.equal_error) continue;
    run.log("equal error: " + p.name + " / " + name + " (target relative RMSE " + fmt("%.3e", err.relative_rmse) + ")");
    RenderSettings ms = rs;
    ms.volume = false;
    auto eval = [&](int n) {
      ms.raymarch_samples = n;
      const FrameResult m = render_min(pr, sc, lights, ms, run.repeat, march_ms);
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
}

}  // namespace

// Per preset × scene: pass times and the error against the CPU reference (table), and the
// ray-marching baseline's sample count of equal error (equal).  A preset whose renderer or frame
// fails is recorded in run.errors and skipped.
void table_and_equal_error(Run& run, json& table, json& equal) {
  if (!(run.o.table || run.o.equal_error)) return;
  for (const QualityPreset& p : run.o.presets) {
    std::unique_ptr<SceneRenderer> own;
    if (p.name != "full") {
      own = run.make(p);
      if (!own) continue;
    }
    try {
      preset_rows(run, p, own ? *own : *run.renderer, table, equal);
    } catch (const std::exception& ex) {
      run.errors.push_back({{"preset", p.name}, {"error", ex.what()}});
      run.log("preset " + p.name + ": " + ex.what());
    }
  }
}

// Two views: the scene's camera (the narrow lights' volumes seen from the side: a view ray
// crosses several of them, so their summed screen coverage exceeds the big light's), and a
// camera just behind the big light looking along its axis (each ray stays in about one narrow
// light's frustum: the lights split the big light's pixels, the case "k² lights covering the
// same pixels as one" isolates the per-light cost).  screen_coverage_ratio = Σ over lights of
// the pixels each one's reference lights (> 1e-6 of the brightest), over the big light's.
json emitters(Run& run) {
  auto sc = make_scene(run.o.emitter_scene);
  if (!sc) throw std::runtime_error("unknown scene '" + run.o.emitter_scene + "'");
  const LightSetup big = sc->spot;
  RenderSettings rs = run.base;
  apply(run.o.presets.empty() ? QualityPreset{} : run.o.presets.front(), rs);
  json rows = json::array();
  struct Case {
    int count;
    bool split, tangent;
  };
  std::vector<Case> cases{{1, false, false}};
  for (int c : run.o.emitter_counts) {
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
      run.log("emitters (" + view_name + "): " + std::to_string(c.count) + (c.split ? " (split shadow maps)" : "") +
          (c.tangent ? " (tangent cones)" : ""));
      const FrameResult f = render_min(*run.renderer, *scene, lights, rs, run.repeat, volume_ms);
      const double vol = volume_ms(f);
      if (c.count == 1) single = vol;
      long long texels = 0;
      for (const LightSetup& l : f.lights) texels += (long long)l.shadow_size * l.shadow_size;
      json row = {{"scene", run.o.emitter_scene},
                  {"view", view_name},
                  {"lights", c.count},
                  {"shadow_size", f.lights.front().shadow_size},
                  {"shadow_texels_total", texels},
                  {"split_shadow", c.split},
                  {"tangent_cones", c.tangent},
                  {"coverage_ratio", num(coverage_ratio(big, lights))},
                  {"volume_ms", num(vol)},
                  {"volume_wall_ms", num(volume_wall_ms(f))},
                  {"shadow_maps_ms", num(shadow_maps_ms(f))},
                  {"ratio_to_single", num(vol / single)}};
      if (run.o.emitter_reference) {
        ImageRgb sum(f.view.width, f.view.height);
        double ref_s = 0.0, lit_px = 0.0;
        for (std::size_t i = 0; i < f.lights.size(); ++i) {
          ReferenceStats st;
          const ImageRgb one = render_reference(run.medium, f.lights[i], f.light_shadows[i], f.view, run.o.threads, &st);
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
  return rows;
}

// The scene's sun with 1, 2, 4 … cascades and one map of the largest set's texels (bench.h).
json cascades(Run& run) {
  json rows = json::array();
  RenderSettings rs = run.base;
  rs.light = LightKind::directional;
  rs.cascade_lambda = run.o.cascade_lambda;
  apply(run.o.presets.empty() ? QualityPreset{} : run.o.presets.front(), rs);
  for (const std::string& scene_name : run.o.cascade_scenes) {
    auto sc = make_scene(scene_name);
    if (!sc) throw std::runtime_error("unknown scene '" + scene_name + "'");
    const LightSetup sun = sc->directional;
    // The fine reference: one map of cascade_truth_size² texels, CPU reference only.
    RenderSettings ts = rs;
    ts.shadow_size = run.o.cascade_truth_size;
    ts.volume = false;
    run.log("cascades: " + scene_name + ": fine reference (one " + std::to_string(run.o.cascade_truth_size) + "² map)");
    const FrameResult tf = render_or_throw(*run.renderer, *sc, {sun}, ts);
    double truth_s = 0.0;
    const ImageRgb truth = reference_of(run.medium, tf, run.o.threads, &truth_s);
    const ImageRgb truth_near =
        render_reference(run.medium, tf.light, tf.shadows, tf.view, run.o.threads, nullptr, run.o.cascade_near_depth);
    const glm::dmat4 one_map(shadow_projection(*sc, sun, false).faces[0]);
    auto texel_area = [](const glm::dmat4& m, int n) {
      const double sx = 1.0 / glm::length(glm::dvec3(m[0][0], m[1][0], m[2][0]));
      const double sy = 1.0 / glm::length(glm::dvec3(m[0][1], m[1][1], m[2][1]));
      return (2.0 * sx / n) * (2.0 * sy / n);
    };
    int most = 1;
    for (int n : run.o.cascade_counts) most = std::max(most, n);
    struct Case {
      int cascades, shadow_size;
    };
    std::vector<Case> cases;
    for (int n : run.o.cascade_counts) cases.push_back({n, sun.shadow_size});
    // One map with the texel count of the largest cascade set (n maps of N² = one (√n N)²).
    if (most > 1) cases.push_back({1, int(std::lround(std::sqrt(double(most)) * sun.shadow_size))});
    double single = std::numeric_limits<double>::quiet_NaN();
    for (const Case& c : cases) {
      RenderSettings cs = rs;
      cs.cascades = c.cascades;
      cs.shadow_size = c.shadow_size;
      run.log("cascades: " + std::to_string(c.cascades) + " x " + std::to_string(c.shadow_size) + "²");
      const FrameResult f = render_min(*run.renderer, *sc, {sun}, cs, run.repeat, volume_ms);
      double ref_s = 0.0;
      const ImageRgb ref = reference_of(run.medium, f, run.o.threads, &ref_s);
      const ImageError own = compare_images(f.inscatter, ref);
      const ImageError fine = compare_images(f.inscatter, truth);
      const ImageError disc = compare_images(ref, truth);
      const ImageError near = compare_images(
          render_reference(run.medium, f.light, f.shadows, f.view, run.o.threads, nullptr, run.o.cascade_near_depth), truth_near);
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
                      {"shadow_maps_ms", num(shadow_maps_ms(f))},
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
  return {{"rows", rows},
                     {"truth_shadow_size", run.o.cascade_truth_size},
                     {"near_view_depth", run.o.cascade_near_depth},
                     {"lambda", rs.cascade_lambda}};
}

// The light-volume mesh options on dense occluders (BenchOptions::mesh).
json mesh(Run& run) {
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
    adaptive_renderers[v.adaptive_pixels] = run.make(q);
  }
  for (const auto& [scene_name, kind] : run.o.mesh_cases) {
    auto sc = make_scene(scene_name);
    if (!sc) throw std::runtime_error("unknown scene '" + scene_name + "'");
    const LightSetup light = sc->light(kind);
    RenderSettings rs = run.base;
    rs.light = kind;
    apply(run.o.presets.empty() ? QualityPreset{} : run.o.presets.front(), rs);
    ImageRgb exact;
    double exact_ms = std::numeric_limits<double>::quiet_NaN();
    for (const Variant& v : variants) {
      RenderSettings vs = rs;
      vs.prefilter = v.prefilter;
      if (v.mesh_divisor > 1) vs.mesh_resolution = std::max(2, light.shadow_size / v.mesh_divisor);
      SceneRenderer* r = v.adaptive_pixels > 0.0f ? adaptive_renderers[v.adaptive_pixels].get() : run.renderer;
      if (!r) continue;  // recorded in "errors"
      run.log("mesh: " + scene_name + " " + std::string(to_string(kind)) + ": " + v.name);
      const FrameResult f = render_min(*r, *sc, {light}, vs, run.repeat, volume_ms);
      ReferenceStats st;
      const ImageRgb ref = render_reference(run.medium, f.light, f.shadows, f.view, run.o.threads, &st);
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
  return rows;
}

}  // namespace media::render::bench::detail
