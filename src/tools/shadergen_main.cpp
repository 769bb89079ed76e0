// SPDX-License-Identifier: Apache-2.0
// polyvol-shadergen: write the self-contained GLSL header of a medium (media/shadergen/shadergen.h): the
// kernels, the medium's constants, its generated functions and the point/spot table binding.

#include <charconv>
#include <cstdio>
#include <limits>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>

#include "cli_app.h"
#include "media/io/medium_json.h"
#include "media/tables/medium_lut.h"
#include "media/presets.h"
#include "cli_common.h"
#include "media/shadergen/shadergen.h"
#include "atomic_write.h"

namespace {

using media::cli::Failure;
using media::cli::preset_list;
using media::cli::resolve_medium;
int report(const Failure& f) { return media::cli::report("polyvol-shadergen", f); }

std::pair<int, int> parse_size(const std::string& s) {
  auto size = media::cli::parse_size(s, 8, std::numeric_limits<int>::max());
  if (!size) throw Failure{"--lut-size " + size.error().message, 2};
  return size.value();
}

struct Args {
  std::string medium, out, prefix = "medium", lut_size, lut_tables = "all";
  int set = 0, binding = 0;
  bool no_lut = false, no_kernels = false, emit_version = false;
};

int run(const Args& a) {
  if (a.medium.empty()) throw Failure{"--medium is required (a preset: " + preset_list() + "; or a JSON file)", 2};
  if (a.out.empty()) throw Failure{"--out is required", 2};
  media::cli::refuse_output_over_medium("--out", a.out, a.medium);
  media::LutOptions lut_options;
  if (!a.lut_size.empty()) std::tie(lut_options.nx, lut_options.nz) = parse_size(a.lut_size);
  if (a.lut_tables == "point") {
    lut_options.spot_layers = false;
  } else if (a.lut_tables == "spot-fixed" || a.lut_tables == "all") {
    lut_options.spot_layers = true;
  } else {
    throw Failure{"--lut-tables '" + a.lut_tables + "': must be point, spot-fixed or all", 2};
  }
  const media::Medium medium = resolve_medium(a.medium);
  media::shadergen::Options o;
  o.prefix = a.prefix;
  o.set = a.set;
  o.binding = a.binding;
  o.include_lut = !a.no_lut;
  o.include_kernels = !a.no_kernels;
  o.emit_version = a.emit_version;
  if (o.include_lut) o.lut = media::shadergen::LutInfo::for_medium(medium, lut_options);
  const std::string glsl = media::shadergen::generate_glsl(medium, o);  // throws ValidationError
  auto written = media::io::write_file_atomic(a.out, glsl);
  if (!written) throw Failure{written.error().message};
  std::string table = "no table";
  if (o.lut) {
    table = "table " + std::to_string(o.lut->nx) + "x" + std::to_string(o.lut->nz) + " (" +
            std::to_string(o.lut->layers) + " layer" + (o.lut->layers == 1 ? "" : "s") + ") at set " +
            std::to_string(o.set) + ", binding " + std::to_string(o.binding);
  }
  std::printf("polyvol-shadergen: wrote %s: medium %s, prefix %s, %zu term%s, %s, %zu bytes\n", a.out.c_str(),
              medium.name().empty() ? a.medium.c_str() : medium.name().c_str(), o.prefix.c_str(),
              medium.terms().size(), medium.terms().size() == 1 ? "" : "s", table.c_str(), glsl.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  media::cli::App app{
      "polyvol-shadergen: write the self-contained GLSL header of a medium: polyvol's kernels (the same "
      "source the C++ tests check, include/media/kernels/, flattened), the medium's constants, generated "
      "medium functions (phase, transmittance, directional in-scatter) and the sampler2DArray binding of "
      "its point/spotlight table with the constants its lookups need."};
  app.footer(
      "Examples:\n"
      "  polyvol-shadergen --medium fog --out fog.glsl\n"
      "  polyvol-shadergen --medium my_medium.json --out m.glsl --prefix haze --set 1 --binding 3\n"
      "  polyvol-shadergen --medium clear-air --out air.glsl --no-lut\n"
      "The header needs no GL_GOOGLE_include_directive: #include it (with that extension) or paste it after\n"
      "'#version 450'.  Every name begins with PREFIX_, so several media can share one shader.  The table\n"
      "options must match the table the engine uploads (polyvol-bake --size/--tables; layout: docs/shadergen.md).\n"
      "Exit status: 0 success, 1 failure (I/O, invalid medium or options), 2 bad usage.");
  Args a;
  app.option("--medium", a.medium, "a preset (" + preset_list() + ") or a medium JSON file");
  app.option("--out", a.out, "the GLSL file to write, replaced atomically");
  app.option("--set", a.set, "descriptor set of the table's sampler2DArray").show_default();
  app.option("--binding", a.binding, "binding of the table's sampler2DArray").show_default();
  app.option("--prefix", a.prefix, "prefix of every generated name (a GLSL identifier)").show_default();
  app.flag("--no-lut", a.no_lut, "omit the table binding and its lookups (directional lights only)");
  app.option("--lut-size", a.lut_size, "size NXxNZ of the table the engine binds (default " +
                 std::to_string(media::lut_default_nx) + "x" + std::to_string(media::lut_default_nz) + ", as polyvol-bake)");
  app.option("--lut-tables", a.lut_tables, "point: 1 table layer; spot-fixed or all: 3 (as polyvol-bake --tables)")
      .show_default();
  app.flag("--no-kernels", a.no_kernels, "omit the kernels (the shader includes media/kernels/all.h itself)");
  app.flag("--emit-version", a.emit_version, "begin with '#version 450' (a complete shader prologue)");

  if (const media::cli::ParseOutcome p = app.parse(argc, argv); p.kind != media::cli::ParseOutcome::Kind::run) {
    if (p.kind == media::cli::ParseOutcome::Kind::help) return p.exit_code;
    return report(Failure{p.message, 2});
  }
  try {
    return run(a);
  } catch (const Failure& f) {
    return report(f);
  } catch (const std::exception& e) {  // ValidationError from the generator, bad_alloc, …
    return report(Failure{e.what()});
  }
}
