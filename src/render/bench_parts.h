// SPDX-License-Identifier: Apache-2.0
// The parts of polyvol-render --bench (bench.h) as functions of one run, and the helpers they
// share: frame timing, the summed CPU reference, number formatting.  Private to src/render.
#ifndef POLYVOL_SRC_RENDER_BENCH_PARTS_H
#define POLYVOL_SRC_RENDER_BENCH_PARTS_H

#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench.h"

namespace media::render::bench::detail {

using nlohmann::json;

// A finite number, else null (JSON has no NaN or infinity).
inline json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
// The time of the named pass, NaN when the frame has none.
double pass(const std::vector<PassTime>& v, const std::string& name);
// {pass: ms}.
json passes(const std::vector<PassTime>& v);
// The volume pass (begin_accumulation … end_accumulation) and the ray-march pass: the timestamp
// span when the device has timestamps, else the pass's submission wall time.
// A stage's time: its timestamp span `stamp`, or the wall time of its submission `wall` where the
// frame has no timestamps or `wall_clock` asks for it (a CPU device runs work past its stamps).
double stage_ms(const FrameResult& f, const char* stamp, const char* wall, bool wall_clock = false);
double volume_ms(const FrameResult& f);
double volume_wall_ms(const FrameResult& f);
double march_ms(const FrameResult& f);
double shadow_maps_ms(const FrameResult& f);

FrameResult render_or_throw(SceneRenderer& r, const Scene& scene, const std::vector<LightSetup>& lights,
                            const RenderSettings& s);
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
// The CPU reference of a frame: the sum over its lights (seconds: their total time, if not null).
ImageRgb reference_of(const Medium& m, const FrameResult& f, int threads, double* seconds);
// The scene by name; throws for an unknown one.
Scene scene_or_throw(const std::string& name);
// The radical inverse of i in base b (Halton sequence).
double halton(int i, int b);
// printf of a finite value, "–" otherwise.
std::string fmt(const char* f, double v);
// A JSON number, NaN for anything else.
inline double jd(const json& j) { return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN(); }

// One run_bench call: its options, the medium, the full-quality renderer and the settings every
// part starts from; `errors` collects the presets that could not be measured.
struct Run {
  Run(const BenchOptions& options, const Medium& m, const RendererFactory& factory)
      : o(options), medium(m), make_renderer(factory) {}

  const BenchOptions& o;
  const Medium& medium;
  const RendererFactory& make_renderer;
  SceneRenderer* renderer = nullptr;  // the "full" preset's
  RenderSettings base;
  int repeat = 1;
  json errors = json::array();

  void log(const std::string& s) const {
    if (o.log) o.log(s);
  }
  // A renderer of the preset, or null with the failure recorded in `errors`.
  std::unique_ptr<SceneRenderer> make(const QualityPreset& p);
};

// The parts; each returns its JSON (table_and_equal_error fills both arrays).
void table_and_equal_error(Run& run, json& table, json& equal);
json emitters(Run& run);
json cascades(Run& run);
json mesh(Run& run);
json temporal(Run& run);
json baselines(Run& run);  // bench_baselines.cpp
// The Markdown of baselines()'s result.
std::string baselines_markdown(const json& b);

}  // namespace media::render::bench::detail

#endif  // POLYVOL_SRC_RENDER_BENCH_PARTS_H
