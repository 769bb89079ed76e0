// SPDX-License-Identifier: Apache-2.0
// polyvol::lut from an installed polyvol: the LUT file loader refuses bytes that are not a LUT.
#include <media/lut/lut_file.h>

#include <cstdio>

int main() {
  const media::Result<media::LoadedLut> r = media::load_lut_from_memory("not an EXR file");
  std::printf("format %d, refused: %s\n", media::lut_format_version, r ? "no" : r.error().message.c_str());
  return r ? 1 : 0;
}
