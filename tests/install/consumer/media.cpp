// SPDX-License-Identifier: Apache-2.0
// polyvol::media (header-only core) from an installed polyvol: a closed-form in-scatter integral.
#include <media/media.h>
#include <media/version.h>

#include <cstdio>

int main() {
  const media::Medium fog = media::presets::fog(250.0);
  const media::Rgb l = media::inscatter_directional(fog, 0.5, 100.0);
  std::printf("polyvol %s: %.6g %.6g %.6g\n", POLYVOL_VERSION_STRING, l.r, l.g, l.b);
  return (l.g > 0.0 && l.g < 1.0) ? 0 : 1;
}
