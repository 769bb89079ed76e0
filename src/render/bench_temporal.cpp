// SPDX-License-Identifier: Apache-2.0
// polyvol-render --bench, temporal part (bench.h): a moving-camera sequence (per-frame error
// against a per-frame reference) and a static jittered sequence (flicker), with the temporal
// filter off, and with the library's temporal preset and the same preset without its filter.
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "bench_parts.h"
#include "metrics.h"
#include "reference.h"
#include "scenes.h"

namespace media::render::bench::detail {

namespace {

// Frame k of F of the moving camera: a 0.8 m truck to the camera's right with a 2° pan.
Scene moving_frame(const Scene& sc0, glm::dvec3 right, int k, int F) {
  Scene sc = sc0;
  const double u = double(k) / double(F - 1);
  sc.camera.eye += 0.8 * u * right;
  sc.camera.target += (0.8 * u + glm::length(sc0.camera.target - sc0.camera.eye) * std::tan(0.0349 * u)) * right;
  return sc;
}

// Frame k's sub-pixel jitter (Halton 2, 3, centred).
RenderSettings jittered(const RenderSettings& rs, int k) {
  RenderSettings js = rs;
  js.jitter_px = {halton(k + 1, 2) - 0.5, halton(k + 1, 3) - 0.5};
  return js;
}

// The sequence of one temporal preset (history reset at frame 0): the moving camera's error and
// the jittered static camera's flicker against the filter-off run's references.  Null when its
// renderer or a frame fails (recorded in run.errors).
json filter_sequence(Run& run, const QualityPreset& qp, const Scene& sc0, const LightSetup& light,
                     const RenderSettings& rs, int F, glm::dvec3 right, const std::vector<ImageRgb>& ref_frames,
                     double scale) {
  std::unique_ptr<SceneRenderer> tr = run.make(qp);
  if (!tr) return nullptr;
  try {
    json mv = json::array();
    double sr = 0.0;
    for (int k = 0; k < F; ++k) {
      RenderSettings ts = rs;
      ts.reset_history = k == 0;
      const FrameResult f = render_or_throw(*tr, moving_frame(sc0, right, k, F), {light}, ts);
      const ImageError e = compare_images(f.inscatter, reference_of(run.medium, f, run.o.threads, nullptr));
      mv.push_back({{"frame", k}, {"psnr_db", num(e.psnr_db)}, {"relative_rmse", num(e.relative_rmse)}});
      sr += e.relative_rmse;
    }
    std::vector<ImageRgb> g2, e2;
    for (int k = 0; k < F; ++k) {
      RenderSettings js = jittered(rs, k);
      js.reset_history = k == 0;
      FrameResult f = render_or_throw(*tr, sc0, {light}, js);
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
    run.errors.push_back({{"preset", qp.name + " (temporal)"}, {"error", ex.what()}});
    return nullptr;
  }
}

}  // namespace

json temporal(Run& run) {
  const BenchOptions& o = run.o;
  SceneRenderer& renderer = *run.renderer;
  const Scene sc0 = scene_or_throw(o.temporal_scene);
  RenderSettings rs = run.base;
  apply(o.presets.empty() ? QualityPreset{} : o.presets.front(), rs);
  const int F = std::max(2, o.temporal_frames);
  const LightSetup light = sc0.light(o.light);
  const glm::dvec3 fwd = glm::normalize(sc0.camera.target - sc0.camera.eye);
  const glm::dvec3 right = glm::normalize(glm::cross(fwd, sc0.camera.up));
  json moving = json::array();
  double sum_rmse = 0.0, sum_psnr = 0.0;
  for (int k = 0; k < F; ++k) {
    run.log("temporal: moving frame " + std::to_string(k));
    const FrameResult f = render_or_throw(renderer, moving_frame(sc0, right, k, F), {light}, rs);
    const ImageRgb ref = reference_of(run.medium, f, o.threads, nullptr);
    const ImageError e = compare_images(f.inscatter, ref);
    moving.push_back({{"frame", k}, {"psnr_db", num(e.psnr_db)}, {"relative_rmse", num(e.relative_rmse)}});
    sum_rmse += e.relative_rmse;
    sum_psnr += e.psnr_db;
  }
  std::vector<ImageRgb> gpu_frames, ref_frames, err_frames;
  for (int k = 0; k < F; ++k) {
    run.log("temporal: jittered frame " + std::to_string(k));
    FrameResult f = render_or_throw(renderer, sc0, {light}, jittered(rs, k));
    ImageRgb ref = reference_of(run.medium, f, o.threads, nullptr);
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
    run.log("temporal: filter on (" + high->name + ")");
    on = filter_sequence(run, *high, sc0, light, rs, F, right, ref_frames, scale);
    QualityPreset no_filter = *high;
    no_filter.name = high->name + "-no-temporal";
    no_filter.quality.temporal = false;
    run.log("temporal: same preset, filter off");
    off_same = filter_sequence(run, no_filter, sc0, light, rs, F, right, ref_frames, scale);
  }
  json off = {{"moving_camera", {{"frames", moving},
                                 {"mean_relative_rmse", num(sum_rmse / F)},
                                 {"mean_psnr_db", num(sum_psnr / F)}}},
              {"flicker", {{"volume", num(flicker(gpu_frames, scale))},
                           {"reference", num(flicker(ref_frames, scale))},
                           {"error", num(flicker(err_frames, scale))}}}};
  return {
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

}  // namespace media::render::bench::detail
