// SPDX-License-Identifier: Apache-2.0
#include "image.h"

#include "media/half.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>

#include "atomic_write.h"
#include "exr_memory_stream.h"
#include "png_write.h"

namespace media::render {

namespace {

double aces_fit(double x) {
  x = std::max(x, 0.0);
  return std::clamp(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

double srgb_oetf(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

}  // namespace

std::vector<unsigned char> tonemap_srgb8(const ImageRgb& img, double exposure) {
  std::vector<unsigned char> out(img.rgb.size());
  for (std::size_t i = 0; i < img.rgb.size(); ++i) {
    const double v = std::isfinite(img.rgb[i]) ? double(img.rgb[i]) : 0.0;
    out[i] = static_cast<unsigned char>(std::lround(255.0 * srgb_oetf(aces_fit(exposure * v))));
  }
  return out;
}

Result<void> write_png(const std::string& path, const ImageRgb& img, double exposure) {
  return io::write_png_rgb8(path, img.width, img.height, tonemap_srgb8(img, exposure));
}

Result<void> write_exr(const std::string& path, const ImageRgb& img) {
  if (img.width <= 0 || img.height <= 0 || img.rgb.size() != std::size_t(img.width) * std::size_t(img.height) * 3) {
    return Error{ErrorCode::invalid_data, "exr: image size does not match its data"};
  }
  exr::MemoryOStream stream;  // encoded in memory, written by write_file_atomic (atomic_write.h)
  try {
    Imf::Header header(img.width, img.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    Imf::FrameBuffer fb;
    const std::size_t xs = 3 * sizeof(float), ys = xs * std::size_t(img.width);
    char* base = reinterpret_cast<char*>(const_cast<float*>(img.rgb.data()));
    fb.insert("R", Imf::Slice(Imf::FLOAT, base, xs, ys));
    fb.insert("G", Imf::Slice(Imf::FLOAT, base + sizeof(float), xs, ys));
    fb.insert("B", Imf::Slice(Imf::FLOAT, base + 2 * sizeof(float), xs, ys));
    {
      Imf::OutputFile file(stream, header);
      file.setFrameBuffer(fb);
      file.writePixels(img.height);
    }
  } catch (const std::exception& e) {
    return Error{ErrorCode::io_write, "cannot write " + path + ": " + e.what()};
  }
  return io::write_file_atomic(path, stream.take());
}

Result<ImageRgb> read_exr(const std::string& path) {
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    ImageRgb img(dw.max.x - dw.min.x + 1, dw.max.y - dw.min.y + 1);
    Imf::FrameBuffer fb;
    const std::size_t xs = 3 * sizeof(float), ys = xs * std::size_t(img.width);
    char* base = reinterpret_cast<char*>(img.rgb.data()) -
                 (std::ptrdiff_t(dw.min.x) * std::ptrdiff_t(xs) + std::ptrdiff_t(dw.min.y) * std::ptrdiff_t(ys));
    fb.insert("R", Imf::Slice(Imf::FLOAT, base, xs, ys));
    fb.insert("G", Imf::Slice(Imf::FLOAT, base + sizeof(float), xs, ys));
    fb.insert("B", Imf::Slice(Imf::FLOAT, base + 2 * sizeof(float), xs, ys));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    return img;
  } catch (const std::exception& e) {
    return Error{ErrorCode::io_read, "cannot read " + path + ": " + e.what()};
  }
}

ImageRgb rgb_from_rgba16f(const std::vector<std::uint16_t>& h, int w, int ht) {
  ImageRgb img(w, ht);
  for (std::size_t p = 0; p < std::size_t(w) * std::size_t(ht); ++p) {
    for (std::size_t c = 0; c < 3; ++c) img.rgb[3 * p + c] = half_bits_to_float(h[4 * p + c]);
  }
  return img;
}

ImageRgb rgb_from_rgba32f(const std::vector<float>& f, int w, int ht) {
  ImageRgb img(w, ht);
  for (std::size_t p = 0; p < std::size_t(w) * std::size_t(ht); ++p) {
    for (std::size_t c = 0; c < 3; ++c) img.rgb[3 * p + c] = f[4 * p + c];
  }
  return img;
}

}  // namespace media::render
