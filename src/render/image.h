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

// The exposure adapted to an image (docs/lights.md): the one that maps its log-average luminance
// to the key a (Reinhard et al. 2002, "Photographic tone reproduction for digital images", eq. 1-2):
//   L̄ = exp((1/N) Σ_{p : Y_p ≥ floor} log Y_p),   exposure = a / L̄,
// Y = 0.2126 R + 0.7152 G + 0.0722 B (Rec. 709 luminance of linear RGB; NaN/Inf pixels are
// skipped), N the number of pixels with Y_p ≥ floor = 1e-4 · Y_99 (Y_99 the 99th-percentile
// luminance, nearest rank).  Pixels darker than 1/10 000 of the bright end (the span of real
// effects, source to surroundings) are unlit background and left out, so a black sky or the
// outside of a spot cone does not drive L̄ towards 0 (a washed-out image); a few very bright
// pixels (a light source, a low sun's disc) cannot set the scale either (the percentile ignores
// them, the log-average weighs them little).
// The key: `key` when > 0; else (the default) estimated from the image as in Reinhard, "Parameter
// estimation for photographic tone reproduction" (JGT 7(1), 2002, eq. 4):
//   a = 0.18 · 4^((2 log₂ L̄ − log₂ L_lo − log₂ L_hi)/(log₂ L_hi − log₂ L_lo)) ∈ [0.045, 0.72],
// the exponent clamped to [−1, 1] (L̄ outside [L_lo, L_hi], possible when more than 1 % of the
// pixels are far brighter than Y_99), L_lo = max(Y_1, floor), L_hi = Y_99 (1st and 99th
// percentiles): middle grey for an image whose
// log-average sits mid-range, less for a low-key image (a dark room with a bright shaft keeps its
// darkness instead of being lifted to grey), more for a high-key one.  a = 0.18 when L_hi = L_lo.
// exposure(k · img) = exposure(img)/k.  An image without light (Y_99 = 0) gets exposure 1.
inline constexpr double kExposureKey = 0.18;  // middle grey, the photographic default
double auto_exposure(const ImageRgb& img, double key = 0.0);
// The estimated key alone (the rule above), for reports; 0.18 for an image without light.
double auto_exposure_key(const ImageRgb& img);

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
