// SPDX-License-Identifier: Apache-2.0
// polyvol-media: inspect media — the preset table, or one medium (preset or JSON file), with its
// coefficients and the closed-form directional in-scatter at a few phase angles.

#include <cstdio>
#include <string>
#include <vector>

#include "cli_app.h"
#include "cli_common.h"
#include "media/media.h"
#include "media/io/medium_json.h"

namespace {

void print_row(const media::Medium& m, double depth) {
  const media::Rgb st = m.sigma_t();
  const media::Rgb alb = m.albedo();
  const media::Rgb g = m.mean_cosine();
  const double vis = media::presets::koschmieder_constant / media::luminance(st);
  std::printf("%-16s %9.3e %9.3e %9.3e  %5.3f  %6.3f  %9.4g", m.name().empty() ? "(file)" : m.name().c_str(),
              st.r, st.g, st.b, alb.g, g.g, vis);
  for (double mu : {1.0, 0.5, 0.0, -1.0}) {
    const media::Rgb l = media::inscatter_directional(m, mu, depth);
    std::printf("  %9.3e", media::luminance(l));
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  media::cli::App app{
      "polyvol-media: print polyvol's media presets (or one medium) with their coefficients and the "
      "closed-form directional in-scatter L/E (luminance, 1/sr) over a view segment of --depth "
      "world units at phase angles mu = 1, 0.5, 0, -1."};
  std::string medium;
  double depth = 100.0;
  std::string json_out;
  app.option("--medium", medium, "a preset name or a medium JSON file (default: all presets)");
  app.option("--depth", depth, "view-segment length in world units (metres for presets)")
      .check(media::cli::positive_finite_error, "POSITIVE");
  app.option("--json", json_out, "also write the medium as JSON to this file (needs --medium)");
  if (const media::cli::ParseOutcome p = app.parse(argc, argv); p.kind != media::cli::ParseOutcome::Kind::run) {
    if (p.kind == media::cli::ParseOutcome::Kind::help) return p.exit_code;
    // One line on stderr, exit status 2 (CLI11_PARSE printed two lines and CLI11's own codes).
    std::fprintf(stderr, "polyvol-media: %s\n", media::cli::one_line(p.message).c_str());
    return 2;
  }
  try {
    std::vector<media::Medium> list;
    if (medium.empty()) {
      for (const std::string& n : media::presets::names()) list.push_back(*media::presets::by_name(n));
    } else {
      if (!json_out.empty()) media::cli::refuse_output_over_medium("--json", json_out, medium);
      list.push_back(media::cli::resolve_medium(medium));
    }
    std::printf("%-16s %9s %9s %9s  %5s  %6s  %9s  %9s  %9s  %9s  %9s\n", "medium", "sig_t.r", "sig_t.g",
                "sig_t.b", "alb.g", "g.g", "vis", "L(mu=1)", "L(.5)", "L(0)", "L(-1)");
    for (const media::Medium& m : list) print_row(m, depth);
    if (!json_out.empty()) {
      if (medium.empty()) throw std::runtime_error("--json needs --medium");
      auto r = media::save_medium(list.front(), json_out);
      if (!r) throw std::runtime_error(r.error().message);
      std::printf("wrote %s\n", json_out.c_str());
    }
  } catch (const media::cli::Failure& f) {
    return media::cli::report("polyvol-media", f);
  } catch (const std::exception& e) {
    return media::cli::report("polyvol-media", {e.what()});
  }
  return 0;
}
