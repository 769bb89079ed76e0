// SPDX-License-Identifier: Apache-2.0
// 8-bit sRGB PNG output (libpng): encoded in memory, then written by write_file_atomic
// (atomic_write.h: whole or not at all, links followed, devices written through).  libpng prints
// nothing: its error text becomes the Error's message.
#ifndef POLYVOL_SRC_IO_PNG_WRITE_H
#define POLYVOL_SRC_IO_PNG_WRITE_H

#include <cstdint>
#include <string>
#include <vector>

#include "media/errors.h"

namespace media::io {

// rgb: width*height*3 bytes, rows top to bottom.
Result<void> write_png_rgb8(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb);

}  // namespace media::io

#endif
