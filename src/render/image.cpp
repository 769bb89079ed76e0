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

namespace {

// What the exposure rule reads of an image (image.h auto_exposure); log_average = 0: no light.
struct LuminanceStats {
  double log_average = 0.0, low = 0.0, high = 0.0;
};

LuminanceStats luminance_stats(const ImageRgb& img) {
  std::vector<double> y;
  y.reserve(img.rgb.size() / 3);
  for (std::size_t i = 0; i + 2 < img.rgb.size(); i += 3) {
    const double l = 0.2126 * double(img.rgb[i]) + 0.7152 * double(img.rgb[i + 1]) + 0.0722 * double(img.rgb[i + 2]);
    if (std::isfinite(l)) y.push_back(std::max(l, 0.0));
  }
  LuminanceStats s;
  if (y.empty()) return s;
  std::vector<double> sorted = y;
  std::sort(sorted.begin(), sorted.end());
  auto rank = [&](double p) { return sorted[std::min(sorted.size() - 1, std::size_t(p * double(sorted.size() - 1) + 0.5))]; };
  s.high = rank(0.99);
  const double floor = 1e-4 * s.high;
  if (!(floor > 0.0)) return s;
  s.low = std::max(rank(0.01), floor);
  double sum = 0.0;
  std::size_t n = 0;
  for (double l : y) {
    if (l >= floor) sum += std::log(l), ++n;
  }
  s.log_average = std::exp(sum / double(n));  // n ≥ 1: the percentile pixel itself
  return s;
}

double estimated_key(const LuminanceStats& s) {
  if (!(s.high > s.low)) return kExposureKey;
  const double lo = std::log2(s.low), hi = std::log2(s.high);
  const double e = std::clamp((2.0 * std::log2(s.log_average) - lo - hi) / (hi - lo), -1.0, 1.0);
  return kExposureKey * std::pow(4.0, e);
}

}  // namespace

double auto_exposure_key(const ImageRgb& img) {
  const LuminanceStats s = luminance_stats(img);
  return s.log_average > 0.0 ? estimated_key(s) : kExposureKey;
}

double auto_exposure(const ImageRgb& img, double key) {
  const LuminanceStats s = luminance_stats(img);
  if (!(s.log_average > 0.0)) return 1.0;
  return (key > 0.0 ? key : estimated_key(s)) / s.log_average;
}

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
