// SPDX-License-Identifier: Apache-2.0
// polyvol::shadergen from an installed polyvol: GLSL for a preset medium.
#include <media/presets.h>
#include <media/shadergen/shadergen.h>

#include <cstdio>

int main() {
  media::shadergen::Options options;
  options.include_lut = false;
  const std::string glsl = media::shadergen::generate_glsl(media::presets::fog(250.0), options);
  std::printf("%zu bytes of GLSL\n", glsl.size());
  return glsl.find("medium_") != std::string::npos ? 0 : 1;
}
