// SPDX-License-Identifier: Apache-2.0
// polyvol::io from an installed polyvol: a medium to JSON and back.
#include <media/media.h>
#include <media/io/medium_json.h>

#include <cstdio>

int main() {
  const media::Medium fog = media::presets::fog(250.0);
  const media::Rgb l = media::inscatter_directional(fog, 0.5, 100.0);
  const std::string json = media::to_json(fog);
  const media::Medium back = media::medium_from_json(json);
  std::printf("%.6g %.6g %.6g %zu\n", l.r, l.g, l.b, back.terms().size());
  return (l.g > 0.0 && back.terms().size() == fog.terms().size()) ? 0 : 1;
}
