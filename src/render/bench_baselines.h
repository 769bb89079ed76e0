// SPDX-License-Identifier: Apache-2.0
// polyvol-render --bench --parts baselines: polygonal light volumes against what users would
// pick instead, on the same lights, shadow maps, media and phase functions, each against the CPU
// reference of the same frame:
//   polygonal  the volume layer (the default medium table), one setting;
//   ray march  the ray-marching baseline at N = sweep_min, 2 sweep_min, … ≤ sweep_max samples,
//              stopping at the first N whose relative RMSE reaches polygonal's;
//   froxels    the froxel fog baseline (froxels.h) as engines ship it (160×90×64, exponential
//              slices, temporal on over froxel_frames jittered frames, one tap per cell), and a
//              sweep of grids 160×90×64 · 2^(k − 2) (40×23×16, 80×45×32, …: every axis doubled) with the same knobs: always up
//              to 160×90×64, finer while the grid's x ≤ the image width and the grid fits
//              kFroxelMemoryCapMiB, stopping when it reaches polygonal's error.
// Per setting: the method's pass time (the timestamp span on a GPU; on a CPU device such as
// lavapipe, which runs work past the timestamps around it, or without timestamps, the submission
// wall time of the method's own stage; min over `repeat` renders), the relative RMSE of its in-scatter, and
// the relative RMSE over the shadow-edge pixels (shadow_edges.h, radius 2).  Then per case and
// method, the derived figures against polygonal:
//   error at polygonal's time  log error linear in log time between the two consecutive settings
//                              of the sweep whose times bracket polygonal's (none: the sweep's
//                              cheapest is slower, or its dearest faster, and that setting is named);
//   time at polygonal's error  log time linear in log error between the consecutive settings whose
//                              errors bracket polygonal's ("not reached up to <setting>" if none),
// for the relative RMSE and the edge relative RMSE separately.
// The methods are a list (baseline_methods): another way of rendering the volume layer is one more
// entry whose setting edits RenderSettings.
#ifndef POLYVOL_SRC_RENDER_BENCH_BASELINES_H
#define POLYVOL_SRC_RENDER_BENCH_BASELINES_H

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "media/medium.h"
#include "scene_renderer.h"

namespace media::render::bench {

// One scene and light of the tables, in its medium.
struct BaselineCase {
  std::string scene;  // the label ("sponza", "dusty-room", …)
  std::string light;  // the label ("sun", "gallery spot", "spot", …)
  Scene scene_data;
  LightSetup light_setup;
  Medium medium;
  std::string medium_name;
  glm::dvec4 crop{0.0, 0.0, 1.0, 1.0};  // the side-by-side image's panel: x0, y0, x1, y1 (fractions)
};

// Makes the renderer of a medium (its table baked as the CLI's --lut-size says), for at least
// the bench's size.
using MediumRendererFactory = std::function<Result<std::unique_ptr<SceneRenderer>>(const Medium&)>;

// Which of the frame's images a method renders, and which pass time is its.
enum class BaselineOutput { volume, raymarch, froxels };

// One setting of a method: its label, the RenderSettings it needs (from the case's base settings),
// and the frames rendered before the measured one (froxels' temporal history).
struct BaselineSetting {
  std::string label;
  std::function<void(RenderSettings&)> apply;
  int history_frames = 0;
};

struct BaselineMethod {
  std::string name;
  BaselineOutput output = BaselineOutput::volume;
  std::vector<BaselineSetting> settings;  // in increasing cost
  bool stop_at_target = false;            // stop the sweep once polygonal's error is reached
};

struct BaselineOptions {
  std::vector<BaselineCase> cases;  // empty: the built-in scenes (builtin_baseline_cases)
  MediumRendererFactory make_renderer;  // empty: the bench's renderer for every case
  int sweep_min = 8, sweep_max = 2048;  // ray-march N
  int froxel_frames = 8;                // temporal froxels: frames blended (the last is measured)
  int froxel_taps = 1;                  // integrand samples per cell and frame (engines: 1)
  int froxel_steps = 8;                 // the most grids of the froxel sweep
  std::string image_dir;                // non-empty: per case, PNGs of the reference, polygonal,
                                        // froxels as shipped and the ray march at polygonal's time
};

// The built-in scenes' cases: dusty-room sun and spot, street moon, forest sun (only `scene`'s
// when non-empty), in `medium`.
std::vector<BaselineCase> builtin_baseline_cases(const Medium& medium, const std::string& medium_name,
                                                 const std::string& scene = "");

// Sponza's cases (the Makefile's sun view, the gallery spot of docs/render.md) from the .glb, in
// the dust.json beside it.  In polyvol_gltf (bench_baselines_cases.cpp); throws on a file that
// does not load.
std::vector<BaselineCase> sponza_baseline_cases(const std::string& glb);
// polyvol-render's cases (polyvol_gltf): `scene`'s built-in cases when non-empty, else Sponza's
// (when `sponza_glb` is a file; else a log line says it was skipped) then every built-in one.
std::vector<BaselineCase> default_baseline_cases(const Medium& medium, const std::string& medium_name,
                                                 const std::string& scene, const std::string& sponza_glb,
                                                 const std::function<void(const std::string&)>& log);

// The methods at the bench's size: polygonal first (what the others are measured against), then
// the ray-march sweep, froxels as shipped, the froxel grid sweep.
std::vector<BaselineMethod> baseline_methods(const BaselineOptions& o, int width);

// Log-log interpolation on a sweep of (x, y) pairs in sweep order: y at x = x0 between the first
// consecutive pair whose x bracket x0.  Returns false (y untouched) when none does.
bool interpolate_loglog(const std::vector<double>& xs, const std::vector<double>& ys, double x0, double& y);

}  // namespace media::render::bench

#endif  // POLYVOL_SRC_RENDER_BENCH_BASELINES_H
