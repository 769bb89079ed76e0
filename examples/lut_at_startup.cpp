// SPDX-License-Identifier: Apache-2.0
// Bake once, load at start-up.  The asset step (polyvol-bake, which CMakeLists.txt runs at build
// time) writes a medium's table with its measured error bound; the engine loads the file at
// start-up instead of baking (seconds at the default size) on every launch.
//   lut_at_startup TABLE.exr
// Prints what the file holds and one lamp's in-scatter through the table next to the reference
// integral; exits 1 when the file does not load or the two differ by more than the stored bound.
#include <media/lut/lut_file.h>  // polyvol::lut: load_lut, save_lut
#include <media/tables/medium_lut.h>
#include <algorithm>
#include <cmath>
#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: lut_at_startup TABLE.exr\n"), 2;
  const media::Result<media::LoadedLut> file = media::load_lut(argv[1]);
  if (!file) return std::fprintf(stderr, "lut_at_startup: %s\n", file.error().message.c_str()), 1;
  const media::MediumLut& lut = file.value().lut;
  const media::LutFileInfo& info = file.value().info;
  std::printf("%s: medium %s, %dx%d, %d layer(s), error bound %.3g over %d rays\n", argv[1],
              lut.medium().name().c_str(), lut.nx(), lut.nz(), lut.layers(), info.error_bound, info.error_samples);

  // The table serves every point light and spotlight in its medium: here a lamp seen along a
  // ray that passes 3 units from it and ends on a surface 25 units away.
  const media::PointLight lamp{{0.0, 3.0, -10.0}, media::Rgb(100.0)};
  const glm::dvec3 eye{0.0, 0.0, 0.0}, dir{0.0, 0.0, -1.0};
  const media::Rgb table = media::inscatter_point(lut, lamp, eye, dir, 0.0, 25.0);
  const media::Rgb reference = media::compute_point_inscatter_reference(lut.medium(), lamp, eye, dir, 0.0, 25.0);
  double worst = 0.0;
  for (int c = 0; c < 3; ++c) {
    worst = std::max(worst, std::abs(table[c] - reference[c]) / reference[c]);
    std::printf("channel %d: table %.6g, reference %.6g\n", c, table[c], reference[c]);
  }
  // A sanity check, not a precision test (tests/ has those): the stored bound is the worst relative
  // error the bake measured over its random rays, not a guarantee for every ray, hence the 2x.
  std::printf("relative difference %.3g (stored bound %.3g)\n", worst, info.error_bound);
  return worst <= 2.0 * info.error_bound ? 0 : 1;
}
