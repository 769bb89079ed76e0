// SPDX-License-Identifier: Apache-2.0
// Linear RGB float images and their output: the tonemap for PNG previews, OpenEXR for the
// linear data (src/render/image.cpp).
#ifndef POLYVOL_SRC_RENDER_IMAGE_H
#define POLYVOL_SRC_RENDER_IMAGE_H

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "media/errors.h"

namespace media::render {

struct ImageRgb {
  int width = 0, height = 0;
  std::vector<float> rgb;  // 3 floats per pixel, rows top to bottom

  ImageRgb() = default;
  ImageRgb(int w, int h) : width(w), height(h), rgb(std::size_t(w) * std::size_t(h) * 3, 0.0f) {}
  float& at(int x, int y, int c) { return rgb[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3 + std::size_t(c)]; }
  float at(int x, int y, int c) const { return rgb[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3 + std::size_t(c)]; }
};

// The preview tonemap: x ↦ ACES filmic fit (Narkowicz 2015) of exposure·x,
//   f(x) = x(2.51x + 0.03)/(x(2.43x + 0.59) + 0.14), clamped to [0, 1],
// then the sRGB OETF (IEC 61966-2-1), quantised to 8 bits with rounding.
std::vector<unsigned char> tonemap_srgb8(const ImageRgb& img, double exposure);

// Atomic writes (temporary + rename; nothing partial on failure).
Result<void> write_png(const std::string& path, const ImageRgb& img, double exposure);
// OpenEXR, 32-bit float R, G, B channels, ZIP compression, scanline.
Result<void> write_exr(const std::string& path, const ImageRgb& img);
// Reads an EXR written by write_exr (for tests).
Result<ImageRgb> read_exr(const std::string& path);

// The RGB of w × ht RGBA texels (binary16 bits, or floats), row-major: a GPU read-back.
ImageRgb rgb_from_rgba16f(const std::vector<std::uint16_t>& h, int w, int ht);
ImageRgb rgb_from_rgba32f(const std::vector<float>& f, int w, int ht);

}  // namespace media::render

#endif  // POLYVOL_SRC_RENDER_IMAGE_H
