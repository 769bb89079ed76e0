// SPDX-License-Identifier: Apache-2.0
// polyvol-bake: bake a medium's point/spotlight in-scatter table (docs/design.md §4.3, §4.6) to an
// OpenEXR LUT file (media/lut/lut_file.h) with its measured error bound (media/tables/error_model.h), or check a baked
// file against the adaptive-quadrature reference.
#include <unistd.h>


#include <cerrno>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <tuple>
#include <utility>

#include "cli_app.h"
#include "media/tables/error_model.h"
#include "media/lut/lut_file.h"
#include "media/io/medium_json.h"
#include "media/presets.h"
#include "atomic_write.h"
#include "cli_common.h"
#include "cli_progress.h"

namespace {

using media::cli::Failure;
using media::cli::preset_list;
using media::cli::resolve_medium;
int report(const Failure& f) { return media::cli::report("polyvol-bake", f); }

std::pair<int, int> parse_size(const std::string& s) {
  auto size = media::cli::parse_size(s, 8, media::lut_file_max_size);
  if (!size) throw Failure{"--size " + size.error().message, 2};
  return size.value();
}

// Fails early (before a long bake) if `path` cannot be written (media::io::check_writable: a
// directory, a missing or read-only folder).  Leaves nothing behind.
void preflight_output(const std::string& path) {
  if (auto w = media::io::check_writable(path); !w) throw Failure{w.error().message};
}

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct BakeArgs {
  std::string medium, out, size = std::to_string(media::LutOptions{}.nx) + "x" + std::to_string(media::LutOptions{}.nz), precision = "f32", tables = "all";
  int threads = 0, samples = 2000;
  double max_error = 1.0;  // relative: 1 refuses a table whose error is as large as the in-scatter
  bool quiet = false;
};

int bake(const BakeArgs& a) {
  if (a.medium.empty()) throw Failure{"--medium is required (a preset: " + preset_list() + "; or a JSON file)", 2};
  if (a.out.empty()) throw Failure{"--out is required", 2};
  media::cli::refuse_output_over_medium("--out", a.out, a.medium);
  // A bake stores the error it measures; with no rays that would be a bound of 0 that the file's
  // own --check then fails.
  if (a.samples < 1) throw Failure{"--samples " + std::to_string(a.samples) + ": a bake needs >= 1 ray to measure its bound", 2};
  if (!(a.max_error > 0.0) || !std::isfinite(a.max_error)) {
    throw Failure{"--max-error " + short_number(a.max_error) + ": must be finite and > 0", 2};
  }
  media::LutOptions o;
  std::tie(o.nx, o.nz) = parse_size(a.size);
  static constexpr std::string_view precisions[] = {"f32", "f16"};
  auto precision = media::cli::parse_choice(a.precision, precisions);
  if (!precision) throw Failure{"--precision " + precision.error().message, 2};
  o.precision = precision.value() == 0 ? media::LutPrecision::f32 : media::LutPrecision::f16;
  static constexpr std::string_view tables[] = {"point", "spot-fixed", "all"};
  auto table = media::cli::parse_choice(a.tables, tables);
  if (!table) throw Failure{"--tables " + table.error().message, 2};
  o.spot_layers = table.value() != 0;
  o.threads = a.threads;
  const media::Medium medium = resolve_medium(a.medium);
  if (medium.terms().empty()) throw Failure{"medium '" + a.medium + "' has no phase terms: nothing to tabulate"};
  preflight_output(a.out);

  media::cli::CliProgress progress("polyvol-bake", !a.quiet);
  progress.stage("baking");
  o.progress = [&](double f) { progress.fraction(f); };
  const auto t0 = std::chrono::steady_clock::now();
  const media::MediumLut lut = media::MediumLut::build(medium, o);
  progress.clear();
  const double t_bake = seconds_since(t0);
  if (progress.enabled()) std::fprintf(stderr, "polyvol-bake: measuring the error over %d rays\n", a.samples);
  const auto t1 = std::chrono::steady_clock::now();
  const double bound = media::measure_point_lut_error(lut, a.samples, media::lut_error_seed, a.threads);
  const double t_measure = seconds_since(t1);
  if (!(bound <= a.max_error)) {
    throw Failure{"the table's measured error " + short_number(bound) + " over " + std::to_string(a.samples) +
                  " rays exceeds --max-error " + short_number(a.max_error) + " (a larger --size lowers it); nothing written"};
  }
  auto saved = media::save_lut(lut, a.out, media::LutFileInfo{bound, a.samples});
  if (!saved) throw Failure{saved.error().message};
  std::printf("polyvol-bake: wrote %s: medium %s, %dx%d, %d layer%s, %d term%s, %s; error bound %.3g over %d rays "
              "(bake %.1f s, measure %.1f s)\n",
              a.out.c_str(), medium.name().empty() ? a.medium.c_str() : medium.name().c_str(), lut.nx(), lut.nz(),
              lut.layers(), lut.layers() == 1 ? "" : "s", lut.channels(), lut.channels() == 1 ? "" : "s",
              std::string(media::to_string(lut.precision())).c_str(), bound, a.samples, t_bake, t_measure);
  return 0;
}

int check(const std::string& path, int samples_arg, bool samples_given, int threads) {
  auto loaded = media::load_lut(path);
  if (!loaded) throw Failure{loaded.error().message};
  const media::MediumLut& lut = loaded.value().lut;
  const media::LutFileInfo& info = loaded.value().info;
  const int samples = samples_given ? samples_arg : (info.error_samples > 0 ? info.error_samples : samples_arg);
  const double measured = media::measure_point_lut_error(lut, samples, media::lut_error_seed, threads);
  const double limit = 1.1 * info.error_bound + 1e-7;
  const bool ok = measured <= limit;
  std::printf("polyvol-bake: %s: %dx%d, %d layer%s, %d term%s, %s; stored bound %.3g (%d rays), measured %.3g "
              "(%d rays): %s\n",
              path.c_str(), lut.nx(), lut.nz(), lut.layers(), lut.layers() == 1 ? "" : "s", lut.channels(),
              lut.channels() == 1 ? "" : "s", std::string(media::to_string(lut.precision())).c_str(),
              info.error_bound, info.error_samples, measured, samples, ok ? "ok" : "FAILED");
  if (!ok) {
    throw Failure{path + ": measured error " + short_number(measured) + " exceeds the stored bound " +
                  short_number(info.error_bound) + " by more than 10% + 1e-7"};
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  media::cli::App app{
      "polyvol-bake: bake a medium's point/spotlight in-scatter table (the medium-only tail R = T/F of "
      "media/kernels/point_light.h) to an OpenEXR LUT file with its measured error bound, or --check a "
      "baked file: re-measure the error of its two-lookup in-scatter against adaptive quadrature."};
  app.footer(
      "Examples:\n"
      "  polyvol-bake --medium fog --out fog.exr\n"
      "  polyvol-bake --medium my_medium.json --out m.exr --size 256x128 --precision f16 --tables point\n"
      "  polyvol-bake --check fog.exr\n"
      "File: width nx, height nz x layers (layers stacked vertically), channels term0.. (FLOAT for f32, HALF\n"
      "for f16), polyvol.* header attributes (media/lut/lut_file.h).  The error bound is the max relative error\n"
      "of the point-light in-scatter (layer 0) over random rays and lights with optical depths 1e-4..1e2 (media/tables/error_model.h); --check re-traces\n"
      "the same rays (more with --samples) and fails if the error exceeds the stored bound by more than\n"
      "10% + 1e-7.\n"
      "Exit status: 0 success, 1 failure (I/O, invalid medium or file, check failed), 2 bad usage.");
  BakeArgs a;
  std::string check_path;
  auto& medium_opt = app.option("--medium", a.medium, "a preset (" + preset_list() + ") or a medium JSON file");
  auto& out_opt = app.option("--out", a.out, "the LUT file to write (OpenEXR), replaced atomically");
  auto& size_opt = app.option("--size", a.size, "table size NXxNZ: texels along x (xi) by z (optical scale)")
                       .show_default();
  auto& prec_opt = app.option("--precision", a.precision, "storage precision: f32 or f16").show_default();
  auto& tables_opt =
      app.option("--tables", a.tables,
                     "point: layer 0 only (point lights, spotlights without falloff); spot-fixed: also the "
                     "sin/cos layers of the fixed spotlight falloff (3 layers); all: every table (today = spot-fixed)")
          .show_default();
  app.option("--threads", a.threads, "worker threads for baking and measuring (0: all cores)")
      .show_default();
  app.option("--samples", a.samples,
                                     "random rays for the error bound (with --check: default the file's count)")
                          .show_default();
  app.option("--max-error", a.max_error,
             "refuse (exit 1, nothing written) a table whose measured relative error bound exceeds this "
             "(the default refuses only tables no better than no answer; set your budget)")
      .show_default();
  app.flag("--quiet,-q", a.quiet, "no progress on stderr (progress is shown only when stderr is a terminal)");
  auto& check_opt = app.option("--check", check_path, "load a baked LUT file and re-measure its error");
  for (media::cli::Option* o : {&medium_opt, &out_opt, &size_opt, &prec_opt, &tables_opt}) check_opt.excludes(*o);

  if (const media::cli::ParseOutcome p = app.parse(argc, argv); p.kind != media::cli::ParseOutcome::Kind::run) {
    if (p.kind == media::cli::ParseOutcome::Kind::help) return p.exit_code;
    return report(Failure{p.message, 2});
  }
  try {
    if (a.threads < 0) throw Failure{"--threads " + std::to_string(a.threads) + ": must be >= 0 (0: all cores)", 2};
    if (a.samples < 0) throw Failure{"--samples " + std::to_string(a.samples) + ": must be >= 0", 2};
    if (app.count("--check") > 0) {
      if (check_path.empty()) throw Failure{"--check: the LUT file name is empty", 2};
      return check(check_path, a.samples, app.count("--samples") > 0, a.threads);
    }
    return bake(a);
  } catch (const Failure& f) {
    return report(f);
  } catch (const std::exception& e) {  // ValidationError from the builder, bad_alloc, …
    return report(Failure{e.what()});
  }
}
