// SPDX-License-Identifier: Apache-2.0
// polyvol-preview: a CPU preview of single scattering in a medium — a point light and a
// spotlight in front of a dark backdrop, every pixel's in-scatter from the medium-only table
// (two lookups per channel) plus the closed-form directional term of a dim sun — written as an
// sRGB PNG.  No shadows: the shadowed volumes are the Vulkan renderer's job; this shows the
// integrals themselves.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cli_app.h"
#include "cli_common.h"
#include "media/media.h"
#include "media/io/medium_json.h"
#include "media/tables/medium_lut.h"
#include "media/spot.h"
#include "png_write.h"

namespace {

double srgb(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

}  // namespace

int main(int argc, char** argv) {
  media::cli::App app{
      "polyvol-preview: render the single-scattering in-scatter of a point light, a spotlight and a dim sun in a "
      "medium (CPU, through polyvol's point/spot table and closed forms) to an sRGB PNG."};
  std::string medium_spec = "fog";
  std::string out = "preview.png";
  int width = 480, height = 270;
  int table_x = media::lut_default_nx, table_z = media::lut_default_nz;
  double exposure = 1.0;
  app.option("--medium", medium_spec, "a preset name or a medium JSON file").show_default();
  app.option("--out", out, "output PNG").show_default();
  app.option("--width", width, "image width").range(16, 4096).show_default();
  app.option("--height", height, "image height").range(16, 4096).show_default();
  app.option("--table-x", table_x, "table texels along x").range(8, 8192).show_default();
  app.option("--table-z", table_z, "table texels along z").range(8, 8192).show_default();
  app.option("--exposure", exposure, "exposure multiplier").check(media::cli::positive_finite_error, "POSITIVE")
      .show_default();
  if (const media::cli::ParseOutcome p = app.parse(argc, argv); p.kind != media::cli::ParseOutcome::Kind::run) {
    if (p.kind == media::cli::ParseOutcome::Kind::help) return p.exit_code;
    // One line on stderr, exit status 2 (CLI11_PARSE printed two lines and CLI11's own codes).
    std::fprintf(stderr, "polyvol-preview: %s\n", media::cli::one_line(p.message).c_str());
    return 2;
  }
  try {
    media::cli::refuse_output_over_medium("--out", out, medium_spec);
    const media::Medium m = media::cli::resolve_medium(medium_spec);
    const auto t_start = std::chrono::steady_clock::now();
    media::LutOptions o;
    o.nx = table_x;
    o.nz = table_z;
    const media::MediumLut lut = media::MediumLut::build(m, o);
    const double bake_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

    // Scene (metres): camera at the origin looking down −z; backdrop at 60 m.
    media::PointLight lamp;
    lamp.position = glm::dvec3(-6.0, 1.5, -22.0);
    lamp.intensity = media::Rgb(400.0, 300.0, 180.0);
    media::SpotLight spot;
    spot.position = glm::dvec3(9.0, 10.0, -40.0);
    spot.axis = glm::normalize(glm::dvec3(-0.45, -0.75, 0.5));
    spot.cos_outer = std::cos(0.35);
    spot.intensity = media::Rgb(3000.0, 3200.0, 3600.0);
    spot.falloff = media::SpotFalloff::custom;
    spot.power = 2.0;
    const glm::dvec3 sun_dir = glm::normalize(glm::dvec3(0.3, -0.4, 1.0));  // direction light travels
    const media::Rgb sun(0.25);
    const double backdrop = 60.0;
    const double fov = 60.0 * MEDIA_PI / 180.0, aspect = double(width) / height;

    std::vector<std::uint8_t> rgb(std::size_t(width) * height * 3);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const double px = (2.0 * (x + 0.5) / width - 1.0) * std::tan(0.5 * fov) * aspect;
        const double py = (1.0 - 2.0 * (y + 0.5) / height) * std::tan(0.5 * fov);
        const glm::dvec3 v = glm::normalize(glm::dvec3(px, py, -1.0));
        const double depth = backdrop / -v.z;
        media::Rgb l = media::inscatter_point(lut, lamp, glm::dvec3(0.0), v, 0.0, depth);
        l += media::inscatter_spot(lut, spot, glm::dvec3(0.0), v, 0.0, depth);
        l += sun * media::inscatter_directional(m, -glm::dot(v, sun_dir), depth);
        for (int c = 0; c < 3; ++c) {
          const double e = exposure * l[c];
          rgb[(std::size_t(y) * width + x) * 3 + c] = std::uint8_t(std::lround(255.0 * srgb(e / (1.0 + e))));
        }
      }
    }
    auto w = media::io::write_png_rgb8(out, width, height, rgb);
    if (!w) throw std::runtime_error(w.error().message);
    const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    std::printf("polyvol-preview: %s (%dx%d, medium %s, table %dx%d baked in %.2f s, total %.2f s)\n", out.c_str(), width,
                height, m.name().empty() ? medium_spec.c_str() : m.name().c_str(), table_x, table_z, bake_s, total_s);
  } catch (const media::cli::Failure& f) {
    return media::cli::report("polyvol-preview", f);
  } catch (const std::exception& e) {
    return media::cli::report("polyvol-preview", {e.what()});
  }
  return 0;
}
