// SPDX-License-Identifier: Apache-2.0
// polyvol-render: renders a demo scene with the Vulkan volume layer on a headless device and
// writes the no-scatter, in-scatter and composite images (tonemapped PNG + linear OpenEXR) and a
// JSON report with per-pass GPU times; optionally the CPU reference (PSNR / relative RMSE) and
// the ray-marching baseline.  Every input is validated before anything is rendered; on bad input
// it prints one line to stderr, writes nothing and exits non-zero.  While it works, stderr on a
// terminal shows the stage and its percent (cli_progress.h); a finished render prints one summary
// line on stderr.

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <tuple>
#include <utility>

#include "cli_app.h"
#include "cli_common.h"
#include "cli_parse.h"
#include "atomic_write.h"
#include "output_set.h"
#include "bench.h"
#include "cli_progress.h"
#include "gltf_cli.h"
#include "shadow_edges.h"
#include "headless.h"
#include "image.h"
#include "media/lut_defaults.h"
#include "metrics.h"
#include "reference.h"
#include "scene_renderer.h"
#include "scenes.h"

namespace {

using media::render::ImageRgb;
using Clock = std::chrono::steady_clock;
using media::cli::Failure;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// --size WxH (each in 1..8192) and --lut-size NXxNZ (each in 8..8192) through the shared parser
// (cli_parse.h); a bad value names the option, the text and the form expected.
std::pair<int, int> size_from(const std::string& option, const std::string& text, const char* form, int lo, int hi) {
  const auto size = media::cli::parse_size(text, lo, hi);
  if (!size) {
    throw Failure{"bad " + option + " " + media::cli::quote(text) + " (expected " + form + ", each in " +
                      std::to_string(lo) + ".." + std::to_string(hi) + ")",
                  2};
  }
  return size.value();
}
std::pair<int, int> image_size(const std::string& text) { return size_from("--size", text, "WxH", 1, 8192); }
std::pair<int, int> table_size(const std::string& text) { return size_from("--lut-size", text, "NXxNZ", 8, 8192); }

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json error_json(const media::render::ImageError& e) {
  return {{"psnr_db", number_or_null(e.psnr_db)},
          {"relative_rmse", number_or_null(e.relative_rmse)},
          {"peak", e.peak},
          {"max_abs_error", e.max_abs},
          {"max_abs_error_pixel", {e.max_x, e.max_y}}};
}

struct Options {
  std::string scene = "dusty-room", light = "spot", medium = "fog", size = "640x360", out;
  std::string lut_size = std::to_string(media::lut_default_nx) + "x" + std::to_string(media::lut_default_nz);
  std::string attenuation = "inverse_square";
  std::string prefilter = "none";
  bool reference = false, json = false, reversed_z = false, validation = false;
  bool original_table = false;  // --original-table: VolumeDesc::inscatter_table = original_per_light
  int raymarch = 0, shadow_size = 0, threads = 0, cascades = 1;
  std::string froxels;     // --froxels XxYxN: the froxel fog baseline (src/render/froxels.h)
  int froxel_temporal = 0;  // --froxel-temporal N: N jittered frames blended, the last reported
  double exposure = 0.0, bias = 0.0, cascade_lambda = 0.5;
  double adaptive_mesh = 0.0;  // RenderSettings::adaptive_mesh_pixels (0: off)
  // --bench
  bool bench = false;
  std::string preset, bench_json, parts = "table,equal-error,emitters,temporal", emitters = "16,64";
  bool scene_given = false, size_given = false;
  int sweep_max = 4096, frames = 8, repeat = 1;
  media::render::gltf::SceneOptions scene_options;  // --camera, --sun; a glTF --scene (gltf_scene.h)
};

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s + ",") {
    if (c == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return out;
}

// --attenuation none | inverse_square | polynomial:A,B,C | inverse_polynomial:A,B,C,D | windowed_inverse_square:RANGE
// (media/attenuation.h; validated there).
media::Attenuation attenuation_from(const std::string& text) {
  const std::string usage = " (none, inverse_square, polynomial:A,B,C, inverse_polynomial:A,B,C,D or windowed_inverse_square:RANGE)";
  const std::size_t colon = text.find(':');
  const std::string model = text.substr(0, colon);
  std::vector<double> k;
  if (colon != std::string::npos) {
    for (const std::string& c : split_list(text.substr(colon + 1))) {
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(c, &used);
      } catch (...) {
        used = 0;
      }
      if (used != c.size() || !std::isfinite(v)) throw Failure{"bad --attenuation coefficient '" + c + "'" + usage, 2};
      k.push_back(v);
    }
  }
  try {
    if (model == "none" && colon == std::string::npos) return media::Attenuation::none();
    if (model == "inverse_square" && colon == std::string::npos) return media::Attenuation::inverse_square();
    if (model == "polynomial" && k.size() == 3) return media::Attenuation::polynomial(k[0], k[1], k[2]);
    if (model == "inverse_polynomial" && k.size() == 4) return media::Attenuation::inverse_polynomial(k[0], k[1], k[2], k[3]);
    if (model == "windowed_inverse_square" && k.size() == 1) return media::Attenuation::windowed_inverse_square(k[0]);
  } catch (const media::ValidationError& e) {
    throw Failure{std::string("bad --attenuation '") + text + "': " + e.what(), 2};
  }
  throw Failure{"bad --attenuation '" + text + "'" + usage, 2};
}

// A FILE the run will write at its end, checked before any work: its folder exists and is
// writable, and the path is not a folder nor an existing file that cannot be written.
void check_writable_file(const std::string& flag, const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p(path);
  const fs::path parent = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  if (fs::is_directory(p, ec)) throw Failure{flag + " '" + path + "' is a directory (expected a file to write)", 2};
  if (!fs::is_directory(parent, ec) || ::access(parent.c_str(), W_OK | X_OK) != 0) {
    throw Failure{flag + " '" + path + "': its directory is not writable", 2};
  }
  if (fs::exists(p, ec) && ::access(p.c_str(), W_OK) != 0) throw Failure{flag + " '" + path + "' is not writable", 2};
}

// Options that mean something only with another: the --bench knobs without --bench, and the
// render's own options with --bench (which ignores them); --cascade-lambda needs cascades.
void refuse_meaningless_options(const media::cli::App& app, const Options& o) {
  auto given = [&](const char* name) { return app.count(name) > 0; };
  if (!o.bench) {
    for (const char* name : {"--parts", "--emitters", "--sweep-max", "--frames", "--repeat"}) {
      if (given(name)) throw Failure{std::string(name) + " needs --bench", 2};
    }
    if (!o.bench_json.empty()) {
      throw Failure{"--json '" + o.bench_json + "': --json FILE needs --bench (a render's --json takes no value: "
                       "it prints report.json)", 2};
    }
    if (given("--cascade-lambda") && o.cascades <= 1) throw Failure{"--cascade-lambda needs --cascades N > 1", 2};
    return;
  }
  for (const char* name : {"--out", "--reference", "--raymarch", "--froxels", "--froxel-temporal", "--reversed-z",
                           "--shadow-size", "--cascades", "--attenuation", "--exposure", "--prefilter", "--adaptive-mesh",
                           "--bias", "--camera", "--sun", "--original-table"}) {
    if (given(name) && !(std::string(name) == "--out" && o.parts.find("baselines") != std::string::npos)) {
      throw Failure{std::string(name) + " means nothing with --bench (it renders its own settings)", 2};
    }
  }
  if (given("--json") && o.bench_json.empty()) throw Failure{"--json needs a FILE with --bench", 2};
}

// A render's --preset: the library's defaults ("full", also when not given) or one of
// media::vk::quality_preset's names; anything else is refused.
media::render::bench::QualityPreset render_preset(const std::string& name) {
  namespace bench = media::render::bench;
  if (auto p = bench::preset_by_name(name.empty() ? "full" : name)) return *p;
  std::string names;
  for (const auto& k : bench::known_presets()) names += (names.empty() ? "" : ", ") + k.name;
  throw Failure{"unknown --preset '" + name + "' (one of: " + names + ")", 2};
}

// The medium's table, or none for a medium without phase terms (a vacuum, a pure absorber: it
// scatters nothing, the renderer needs only its extinction).
std::optional<media::MediumLut> bake_table(const media::Medium& medium, int nx, int nz, int threads,
                                           media::cli::CliProgress& progress) {
  if (medium.terms().empty()) return std::nullopt;
  media::LutOptions lo;
  lo.nx = nx;
  lo.nz = nz;
  lo.threads = threads;
  lo.progress = [&](double f) { progress.fraction(f); };
  progress.stage("baking the medium table " + std::to_string(nx) + "x" + std::to_string(nz));
  return media::MediumLut::build(medium, lo);
}

// The one line a finished render prints on stderr (as polyvol-preview does).
std::string summary_line(const Options& o, const nlohmann::json& report, double total_s) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%s (%dx%d, %s / %s, medium %s, preset %s; table baked in %.2f s, frame %.2f s",
                o.out.c_str(), report["size"][0].get<int>(), report["size"][1].get<int>(), o.scene.c_str(),
                report["light"].get<std::string>().c_str(), report["medium"].get<std::string>().c_str(),
                report["settings"]["quality_preset"]["name"].get<std::string>().c_str(),
                report["cpu_s"]["lut_bake"].get<double>(), report["cpu_s"]["gpu_frame_wall"].get<double>());
  std::string line = buf;
  if (report.contains("reference")) {
    const nlohmann::json& r = report["reference"];
    if (r["psnr_db"].is_number() && r["relative_rmse"].is_number()) {
      std::snprintf(buf, sizeof buf, ", reference %.2f s: PSNR %.1f dB, relative RMSE %.2e", r["seconds"].get<double>(),
                    r["psnr_db"].get<double>(), r["relative_rmse"].get<double>());
    } else {  // a reference of zeros (a medium that scatters nothing)
      std::snprintf(buf, sizeof buf, ", reference %.2f s: max |error| %.3g", r["seconds"].get<double>(),
                    r["max_abs_error"].get<double>());
    }
    line += buf;
  }
  std::snprintf(buf, sizeof buf, "; total %.2f s)", total_s);
  return line + buf;
}

// polyvol-render --bench's options as bench::BenchOptions (src/render/bench.h), all validated.
media::render::bench::BenchOptions bench_options(const Options& o, const std::string& preset) {
  namespace bench = media::render::bench;
  bench::BenchOptions bo;
  if (preset != "all") {
    auto p = bench::preset_by_name(preset);
    if (!p) {
      std::string names;
      for (const auto& k : bench::known_presets()) names += (names.empty() ? "" : ", ") + k.name;
      throw Failure{"unknown --preset '" + preset + "' (available now: " + names + ", or all)", 2};
    }
    bo.presets = {*p};
  }
  if (o.scene_given) {
    if (!media::render::make_scene(o.scene)) throw Failure{"unknown scene '" + o.scene + "' (one of: dusty-room, street, forest)", 2};
    bo.scenes = {o.scene};
    bo.emitter_scene = o.scene;
    bo.temporal_scene = o.scene;
    bo.cascade_scenes = {o.scene};
  }
  bo.cascade_lambda = o.cascade_lambda;
  auto kind = media::render::light_kind_from_string(o.light);
  if (!kind) throw Failure{"unknown light '" + o.light + "' (one of: directional, spot, omni)", 2};
  bo.light = *kind;
  std::tie(bo.width, bo.height) = image_size(o.size_given ? o.size : "960x540");
  bo.table = bo.equal_error = bo.emitters = bo.temporal = bo.cascades = bo.mesh = false;
  for (const std::string& p : split_list(o.parts)) {
    if (p == "table") bo.table = true;
    else if (p == "equal-error") bo.equal_error = true;
    else if (p == "emitters") bo.emitters = true;
    else if (p == "temporal") bo.temporal = true;
    else if (p == "cascades") bo.cascades = true;
    else if (p == "mesh") bo.mesh = true;
    else if (p == "baselines") bo.baselines = true;
    else throw Failure{"bad --parts entry '" + p + "' (table, equal-error, emitters, temporal, cascades, mesh, baselines)", 2};
  }
  bo.emitter_counts.clear();
  for (const std::string& c : split_list(o.emitters)) {
    int n = 0;
    try {
      n = std::stoi(c);
    } catch (...) {
      n = 0;
    }
    int k = 1;
    while (k * k < n) ++k;
    if (n < 1 || n > 256 || k * k != n) throw Failure{"bad --emitters entry '" + c + "' (perfect squares 1..256)", 2};
    bo.emitter_counts.push_back(n);
  }
  bo.sweep_max = o.sweep_max;
  bo.temporal_frames = o.frames;
  bo.repeat = o.repeat;
  bo.threads = o.threads;
  return bo;
}

// The headless device of a run (validation layers on request).
std::unique_ptr<media::vk::HeadlessDevice> make_device(bool validation) {
  media::vk::HeadlessOptions ho;
  ho.validation = validation;
  auto dev_r = media::vk::HeadlessDevice::create(ho);
  if (!dev_r) throw Failure{dev_r.error().message, 1};
  return std::move(dev_r).value();
}

// polyvol-render --bench: see src/render/bench.h.  Prints the Markdown tables; --json FILE writes
// the full result.
int run_bench(const Options& o) {
  namespace bench = media::render::bench;
  const std::string preset = o.preset.empty() ? "all" : o.preset;
  bench::BenchOptions bo = bench_options(o, preset);
  const auto [lut_nx, lut_nz] = table_size(o.lut_size);
  if (!o.bench_json.empty()) check_writable_file("--json", o.bench_json);
  const media::Medium medium = media::cli::resolve_medium(o.medium);

  const auto t_bake = Clock::now();
  media::LutOptions lo;
  lo.nx = lut_nx;
  lo.nz = lut_nz;
  lo.threads = o.threads;
  const media::MediumLut lut = media::MediumLut::build(medium, lo);
  const double bake_s = seconds_since(t_bake);
  auto dev = make_device(o.validation);
  uint32_t max_lights = 1;
  for (int n : bo.emitter_counts) max_lights = std::max(max_lights, uint32_t(n));
  const VkExtent2D extent{uint32_t(bo.width), uint32_t(bo.height)};
  auto factory = [&](const media::vk::RenderSettings& q) {
    return media::render::SceneRenderer::create(*dev, lut, extent, max_lights, q);
  };
  bo.device = dev->device_name();
  bo.cpu_device = dev->properties().deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU;
  bo.log = [](const std::string& s) { std::cerr << "polyvol-render --bench: " << s << "\n"; };
  std::deque<media::MediumLut> baseline_luts;  // the baselines part's tables (one per medium)
  if (bo.baselines) {
    bo.baseline.cases = bench::default_baseline_cases(medium, medium.name().empty() ? o.medium : medium.name(),
                                                      o.scene_given ? o.scene : "", "scenes/sponza/sponza.glb", bo.log);
    const std::string bench_medium = media::to_json(medium);
    bo.baseline.make_renderer = [&, bench_medium](const media::Medium& m) {
      // The bench's own table serves the cases in its medium; another medium gets its own.
      const media::MediumLut& table =
          media::to_json(m) == bench_medium ? lut : baseline_luts.emplace_back(media::MediumLut::build(m, lo));
      return media::render::SceneRenderer::create(*dev, table, extent);
    };
    bo.baseline.sweep_max = o.sweep_max;
    bo.baseline.froxel_frames = o.frames;
    bo.baseline.image_dir = o.out;
  }
  const auto t0 = Clock::now();
  nlohmann::json r = bench::run_bench(factory, medium, bo);
  r["medium"] = medium.name().empty() ? o.medium : medium.name();
  r["lut_size"] = {lut_nx, lut_nz};
  r["lut_bake_s"] = bake_s;
  r["bench_s"] = seconds_since(t0);
  if (o.validation) r["validation_messages"] = dev->validation_messages();
  const std::string size = o.size_given ? o.size : "960x540";
  r["command"] = "polyvol-render --bench --preset " + preset + " --size " + size +
                 (o.scene_given ? " --scene " + o.scene : std::string()) + " --light " + o.light + " --medium " +
                 o.medium + " --lut-size " + o.lut_size + " --parts " + o.parts + " --emitters " + o.emitters +
                 " --sweep-max " + std::to_string(o.sweep_max) + " --frames " + std::to_string(o.frames) +
                 " --repeat " + std::to_string(o.repeat) +
                 (bo.cascades ? " --cascade-lambda " + std::to_string(o.cascade_lambda) : std::string()) +
                 (o.out.empty() ? std::string() : " --out " + o.out);
  std::cout << bench::markdown(r);
  if (!o.bench_json.empty()) {
    if (auto w = media::io::write_file_atomic(o.bench_json, r.dump(2) + "\n"); !w) throw Failure{w.error().message, 1};
  }
  return 0;
}

// A render's inputs, every one validated before any work (render_job).
struct RenderJob {
  media::render::Scene scene;
  media::render::LightKind light{};
  std::string light_name, medium_name;  // as chosen (a glTF light's kind; the scene's extras' medium)
  media::ShadowPrefilter prefilter{};
  media::Medium medium;
  media::render::bench::QualityPreset preset;
  int width = 0, height = 0, lut_nx = 0, lut_nz = 0;
};

RenderJob render_job(const Options& o) {
  RenderJob job;
  media::render::gltf::SceneChoice choice;  // a built-in scene or a glTF file, with --camera/--light/--sun
  try {
    choice = media::render::gltf::choose_scene(o.scene, o.light, o.medium, o.scene_options);
  } catch (const media::render::gltf::SceneError& e) {
    throw Failure{e.what(), 2};
  }
  job.scene = std::move(choice.scene);
  job.light_name = choice.light;
  job.medium_name = choice.medium;
  for (const std::string& note : choice.notes) std::cerr << "polyvol-render: " << note << "\n";
  auto kind = media::render::light_kind_from_string(choice.light);
  if (!kind) throw Failure{"unknown light '" + o.light + "' (one of: directional, spot, omni)", 2};
  job.light = *kind;
  if (o.cascades > 1 && job.light != media::render::LightKind::directional) {
    throw Failure{"--cascades " + std::to_string(o.cascades) + " needs --light directional (cascaded shadow maps "
                  "are for directional lights)", 2};
  }
  const media::Attenuation attenuation = attenuation_from(o.attenuation);
  if (attenuation.kind != media::AttenuationKind::inverse_square && job.light == media::render::LightKind::directional) {
    throw Failure{"--attenuation " + o.attenuation + " needs --light spot or omni", 2};
  }
  job.scene.light(job.light).attenuation = attenuation;
  const media::Result<media::ShadowPrefilter> prefilter = media::parse_shadow_prefilter(o.prefilter);
  if (!prefilter) throw Failure{"bad --prefilter '" + o.prefilter + "': " + prefilter.error().message, 2};
  job.prefilter = prefilter.value();
  job.medium = media::cli::resolve_medium(job.medium_name);
  job.preset = render_preset(o.preset);
  std::tie(job.width, job.height) = image_size(o.size);
  std::tie(job.lut_nx, job.lut_nz) = table_size(o.lut_size);
  return job;
}

// The --out folder's staged set (src/io/output_set.h): the files appear in --out as one set,
// report.json last.
media::io::OutputSet output_set(const std::string& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (out.empty()) throw Failure{"--out DIR is required", 2};
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) throw Failure{"--out '" + out + "' is not a directory", 2};
  auto set_r = media::io::OutputSet::create(out, "report.json");
  if (!set_r) throw Failure{"--out: " + set_r.error().message, 2};
  return std::move(set_r).value();
}

// What a render produced, for its report and files.
struct Rendered {
  media::render::FrameResult frame;
  media::render::RenderSettings settings;
  std::optional<ImageRgb> reference;
  media::render::ReferenceStats ref_stats;
  double bake_s = 0.0, render_s = 0.0, exposure = 0.0;
  bool has_table = false;
};

Rendered render(const Options& o, const RenderJob& job, media::vk::HeadlessDevice& dev,
                media::cli::CliProgress& progress) {
  Rendered out;
  const auto t_bake = Clock::now();
  const std::optional<media::MediumLut> lut = bake_table(job.medium, job.lut_nx, job.lut_nz, o.threads, progress);
  out.bake_s = seconds_since(t_bake);
  out.has_table = lut.has_value();

  media::vk::RenderSettings quality = job.preset.quality;
  quality.adaptive_mesh_pixels = float(o.adaptive_mesh);
  progress.stage("rendering on " + dev.device_name());
  const VkExtent2D extent{uint32_t(job.width), uint32_t(job.height)};
  auto renderer_r = lut ? media::render::SceneRenderer::create(dev, *lut, extent, 64, quality)
                        : media::render::SceneRenderer::create(dev, job.medium, extent, 64, quality);
  if (!renderer_r) throw Failure{renderer_r.error().message, 1};
  auto renderer = std::move(renderer_r).value();
  media::render::RenderSettings& rs = out.settings;
  rs.width = job.width;
  rs.height = job.height;
  rs.light = job.light;
  rs.reversed_z = o.reversed_z;
  rs.raymarch_samples = o.raymarch;
  rs.shadow_size = o.shadow_size;
  rs.volume_bias = o.bias;
  rs.prefilter = job.prefilter;
  rs.original_table = o.original_table;
  rs.cascades = o.cascades;
  rs.cascade_lambda = o.cascade_lambda;
  media::render::bench::apply(job.preset, rs);
  if (!o.froxels.empty()) {
    auto fg = media::render::parse_froxel_grid(o.froxels);
    if (!fg) throw Failure{fg.error().message, 2};
    rs.froxels = fg.value();
    rs.froxels.temporal = o.froxel_temporal > 0;
    for (int i = 1; i < o.froxel_temporal; ++i) {  // the history of the reported frame
      if (auto w = renderer->render(job.scene, rs); !w) throw Failure{w.error().message, 1};
    }
  }
  const auto t_render = Clock::now();
  auto frame_r = renderer->render(job.scene, rs);
  if (!frame_r) throw Failure{frame_r.error().message, 1};
  out.frame = std::move(frame_r).value();
  out.render_s = seconds_since(t_render);
  // PNG exposure: --exposure, else adapted to the final composite (image.h auto_exposure), the same
  // for every PNG of the set so that they compare.
  out.exposure = o.exposure > 0.0 ? o.exposure : media::render::auto_exposure(out.frame.final_image);

  if (o.reference) {
    progress.stage("CPU reference");
    out.reference = media::render::render_reference(job.medium, out.frame.light, out.frame.shadows, out.frame.view,
                                                    o.threads, &out.ref_stats, HUGE_VAL,
                                                    [&](double f) { progress.fraction(f); });
  }
  return out;
}

// Per-pass times as {pass: ms}.
nlohmann::json pass_times(const std::vector<media::render::PassTime>& passes) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& p : passes) j[p.pass] = p.ms;
  return j;
}

nlohmann::json settings_json(const Options& o, const RenderJob& job, const Rendered& r) {
  const media::render::FrameResult& frame = r.frame;
  nlohmann::json splits = nlohmann::json::array();
  for (double d : frame.shadows.cascade_splits) splits.push_back(number_or_null(d));
  return {{"quality_preset", media::render::bench::to_json(job.preset)},
          {"reversed_z", o.reversed_z},
          {"shadow_size", frame.light.shadow_size},
          {"shadow_faces", frame.shadows.faces.size()},
          {"cascades", o.cascades},
          {"cascade_lambda", o.cascade_lambda},
          {"cascade_splits", splits},
          {"volume_bias", o.bias},
          {"prefilter", media::to_string(job.prefilter)},
          {"inscatter_table", o.original_table ? "original_per_light" : "medium"},
          {"attenuation", o.attenuation},
          {"light_range", number_or_null(frame.light.range)},
          {"mesh_resolution", r.settings.mesh_resolution},
          {"adaptive_mesh_pixels", o.adaptive_mesh},
          {"volume_mesh_triangles", frame.mesh_triangles},
          {"lut_size", r.has_table ? nlohmann::json{job.lut_nx, job.lut_nz} : nlohmann::json(nullptr)},
          {"triangles", job.scene.mesh.triangle_count()},
          {"exposure", r.exposure},
          {"exposure_source", o.exposure > 0.0 ? nlohmann::json("--exposure")
                                               : nlohmann::json({{"adapted_to", "final"},
                                                                 {"key", media::render::auto_exposure_key(frame.final_image)}})},
          {"tonemap", "PNG: ACES filmic fit (Narkowicz 2015) of exposure * linear, then the sRGB OETF; "
                      "EXR: linear float RGB"},
          {"validation", o.validation}};
}

nlohmann::json report_json(const Options& o, const RenderJob& job, const Rendered& r,
                           const media::vk::HeadlessDevice& dev) {
  const media::render::FrameResult& frame = r.frame;
  nlohmann::json report;
  report["scene"] = job.scene.name;
  report["light"] = job.light_name;
  report["medium"] = job.medium.name().empty() ? o.medium : job.medium.name();
  report["size"] = {job.width, job.height};
  report["device"] = dev.device_name();
  report["settings"] = settings_json(o, job, r);
  const nlohmann::json gpu = pass_times(frame.gpu_ms);
  report["gpu_ms"] = gpu.empty() ? nlohmann::json(nullptr) : gpu;
  nlohmann::json wall = pass_times(frame.wall_ms);
  double wall_total = 0.0;
  for (const auto& p : frame.wall_ms) wall_total += p.ms;
  wall["total"] = wall_total;
  report["wall_ms"] = wall;
  report["timing_note"] = "gpu_ms: timestamp queries per pass; wall_ms: submit-to-fence wall time of each pass's own "
                          "submission (on a CPU device such as lavapipe, which defers rasterisation past the "
                          "timestamps, only wall_ms is meaningful per pass)";
  report["cpu_s"] = {{"lut_bake", r.bake_s}, {"gpu_frame_wall", r.render_s}};
  if (r.reference) {
    nlohmann::json e = error_json(media::render::compare_images(frame.inscatter, *r.reference));
    e["seconds"] = r.ref_stats.seconds;
    e["threads"] = r.ref_stats.threads;
    e["lit_intervals"] = r.ref_stats.lit_intervals;
    e["shadow_edges"] = media::render::shadow_edge_report(frame.light, frame.shadows, frame.view, frame.inscatter, *r.reference);
    e["metric"] = "inscatter vs CPU reference; PSNR peak = the reference's max channel value; "
                  "relative RMSE = |a - r|_2 / |r|_2 over all pixels and channels";
    report["reference"] = e;
  }
  // A baseline's pass times and error against the reference (or the volume layer without one).
  auto baseline = [&](nlohmann::json b, const std::string& pass, const ImageRgb& img) {
    for (const auto& p : frame.gpu_ms) {
      if (p.pass == pass) b["gpu_ms"] = p.ms;
    }
    for (const auto& p : frame.wall_ms) {
      if (p.pass == pass) b["wall_ms"] = p.ms;
    }
    b["against"] = r.reference ? "reference" : "volume";
    b["error"] = error_json(media::render::compare_images(img, r.reference ? *r.reference : frame.inscatter));
    report[pass] = b;
  };
  if (o.raymarch > 0) baseline({{"samples", o.raymarch}}, "raymarch", frame.raymarch);
  if (r.settings.froxels.enabled) {
    baseline({{"grid", o.froxels}, {"temporal_frames", o.froxel_temporal}}, "froxels", frame.froxels);
  }
  if (o.validation) report["validation_messages"] = dev.validation_messages();
  return report;
}

// The images (PNG + EXR each) and report.json, staged and then moved into --out as one set
// (report.json last).  Returns report.json's text.
std::string write_outputs(const Options& o, const Rendered& r, nlohmann::json& report, media::io::OutputSet& out_set) {
  std::vector<std::string> files;
  auto check = [&](const media::Result<void>& w) {
    if (!w) throw Failure{w.error().message, 1};
  };
  auto image = [&](const std::string& stem, const ImageRgb& img) {
    check(media::render::write_png(out_set.path(stem + ".png"), img, r.exposure));
    check(media::render::write_exr(out_set.path(stem + ".exr"), img));
    files.push_back(stem + ".png");
    files.push_back(stem + ".exr");
  };
  image("noscatter", r.frame.noscatter);
  image("inscatter", r.frame.inscatter);
  image("final", r.frame.final_image);
  if (r.reference) image("reference", *r.reference);
  if (o.raymarch > 0) image("raymarch", r.frame.raymarch);
  if (r.settings.froxels.enabled) image("froxels", r.frame.froxels);
  files.push_back("report.json");
  report["files"] = files;
  const std::string text = report.dump(2) + "\n";
  check(media::io::write_file_atomic(out_set.path("report.json"), text));
  check(out_set.commit());
  return text;
}

int run(const Options& o) {
  const RenderJob job = render_job(o);  // everything validated before any work
  media::io::OutputSet out_set = output_set(o.out);
  media::cli::CliProgress progress("polyvol-render");
  const auto t_start = Clock::now();
  auto dev = make_device(o.validation);
  const Rendered r = render(o, job, *dev, progress);
  nlohmann::json report = report_json(o, job, r, *dev);
  progress.stage("writing " + o.out);
  const std::string text = write_outputs(o, r, report, out_set);
  progress.clear();
  if (o.json) std::cout << text;
  std::cerr << "polyvol-render: " << summary_line(o, report, seconds_since(t_start)) << "\n";
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  media::cli::App app{"polyvol-render: render a demo scene's light shafts with polygonal light volumes (Vulkan, headless) "
               "and write PNG/EXR images and a JSON report."};
  Options o;
  app.option("--scene", o.scene, "dusty-room | street | forest | FILE.gltf | FILE.glb (--bench: only this built-in scene; default all)")
      .show_default();
  app.option("--light", o.light, "directional | spot | omni").show_default();
  app.option("--medium", o.medium, "a preset name (polyvol-media lists them) or a medium JSON file")
      .show_default();
  app.option("--size", o.size, "image size WxH (--bench: default 960x540)").show_default();
  app.option("--out", o.out, "output directory (created if missing; required unless --bench; --bench --parts baselines: its side-by-side images)");
  app.flag("--reference", o.reference, "also render the CPU reference and report PSNR / relative RMSE");
  app.option("--raymarch", o.raymarch, "also run the ray-marching baseline with N samples per pixel")
      .range(1, 65536);
  app.option("--froxels", o.froxels, "also run the froxel fog baseline on an XxYxN grid (e.g. 160x90x64; :uniform for linear slices)");
  app.option("--froxel-temporal", o.froxel_temporal, "froxels: N jittered frames blended (temporal on)")
      .range(0, 4096);
  app.flag("--bench", o.bench,
               "renderer measurements: per preset x scene times and error, ray march at equal error, emitter "
               "scaling, temporal sequences; prints Markdown tables (src/render/bench.h)");
  app.option("--preset", o.preset,
             "quality preset: full (the library's defaults; a render's default), low, medium, high or ultra "
             "(media::vk::quality_preset); --bench: NAME or all (its default)");
  app.option("--parts", o.parts, "--bench: comma list of table, equal-error, emitters, temporal, cascades, mesh, baselines")
      .show_default();
  app.option("--emitters", o.emitters, "--bench: narrow-spotlight counts (perfect squares)").show_default();
  app.option("--sweep-max", o.sweep_max, "--bench: largest ray-march N of the equal-error and baselines sweeps")
      .range(8, 65536)
      .show_default();
  app.option("--frames", o.frames, "--bench: frames of the temporal sequences (baselines: temporal froxels' frames)").range(2, 256).show_default();
  app.option("--repeat", o.repeat, "--bench: timed renders per measurement (min)").range(1, 100).show_default();
  // --json: a flag for a render (print report.json), a FILE with --bench (written there).
  app.option("--json", o.bench_json, "print report.json to stdout; with --bench: write the JSON result to FILE")
      .expected(0, 1);
  app.flag("--reversed-z", o.reversed_z, "reversed-Z camera depth");
  app.option("--shadow-size", o.shadow_size, "shadow-map texels per side (default: the scene's)")
      .range(2, 4096);
  app.option("--cascades", o.cascades,
                 "directional lights: cascaded shadow maps, N cascades of --shadow-size texels each (1 = one map)")
      .range(1, int(media::vk::max_cascades))
      .show_default();
  app.option("--cascade-lambda", o.cascade_lambda,
                 "cascade splits: blend of logarithmic (1) and uniform (0) spacing (practical split scheme)")
      .range(0.0, 1.0)
      .show_default();
  app.option("--lut-size", o.lut_size, "medium table size NXxNZ").show_default();
  app.option("--attenuation", o.attenuation,
                 "spot/omni attenuation: none | inverse_square | polynomial:A,B,C | inverse_polynomial:A,B,C,D | windowed_inverse_square:RANGE "
                 "(media/attenuation.h; others than inverse_square render through the light's point-light table)")
      .show_default();
  app.option("--exposure", o.exposure, "PNG exposure (default: adapted to the final image, src/render/image.h)").positive();
  app.option("--prefilter", o.prefilter,
                 "shadow-map pre-filter for dense occluders: none | max:R (farthest occluder of each (2R+1)^2 "
                 "window: lit volume contains the exact one) | min:R (nearest: contained in it); R in 1..8")
      .show_default();
  app.option("--adaptive-mesh", o.adaptive_mesh,
                 "view-adaptive light-volume mesh: target cell size in pixels (tiles of 8x8 texel cells meshed "
                 "every 1, 2, 4 or 8 texels, coarse where small on screen; lit volume contains the exact one); "
                 "0 = the per-texel mesh")
      .range(0.0, 1024.0)
      .show_default();
  app.flag("--original-table", o.original_table,
           "baseline: the original library's per-light 128x512 fp16 in-scatter table, rebuilt each frame "
           "(rectangle rule), read by the same volumes (spot falloff none or fixed; omni)");
  app.option("--bias", o.bias, "light-volume depth bias (forward light-depth units)").range(0.0, 1.0);
  app.option("--threads", o.threads, "CPU threads for the table bake and the reference (0: all)")
      .range(0, 1024);
  app.flag("--validation", o.validation, "enable the Vulkan validation layers and report their messages");
  media::render::gltf::add_scene_options(app, o.scene_options);
  if (const media::cli::ParseOutcome p = app.parse(argc, argv); p.kind != media::cli::ParseOutcome::Kind::run) {
    if (p.kind == media::cli::ParseOutcome::Kind::help) return p.exit_code;
    std::cerr << "polyvol-render: " << media::cli::one_line(p.message) << "\n";
    return 2;
  }
  o.json = app.count("--json") > 0;
  media::render::gltf::note_given(app, o.scene_options);
  o.scene_given = app.count("--scene") > 0;
  o.size_given = app.count("--size") > 0;
  try {
    refuse_meaningless_options(app, o);
    if (!o.bench && o.out.empty()) throw Failure{"--out is required", 2};  // CLI11's RequiredError wording
    return o.bench ? run_bench(o) : run(o);
  } catch (const Failure& f) {
    return media::cli::report("polyvol-render", f);
  } catch (const std::exception& e) {
    return media::cli::report("polyvol-render", Failure{e.what(), 1});
  }
}
