// SPDX-License-Identifier: Apache-2.0
#include "png_write.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <string>

#include "atomic_write.h"

namespace media::io {

namespace {

// libpng reports through these instead of printing to stderr: its error text, and the warning
// that explains it if there was one ("Image width exceeds user limit in IHDR" before "Invalid
// IHDR data"), become part of the one-line Error.
struct PngSink {
  std::string bytes;
  std::string error, warning;
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* sink = static_cast<PngSink*>(png_get_error_ptr(png));
  sink->error = message ? message : "unknown libpng error";
  png_longjmp(png, 1);
}
void on_png_warning(png_structp png, png_const_charp message) {
  auto* sink = static_cast<PngSink*>(png_get_error_ptr(png));
  if (sink->warning.empty() && message) sink->warning = message;
}

void append_bytes(png_structp png, png_bytep data, png_size_t n) {
  bool appended = true;
  try {  // no exception may cross libpng's C frames
    static_cast<PngSink*>(png_get_io_ptr(png))->bytes.append(reinterpret_cast<const char*>(data), n);
  } catch (...) {
    appended = false;
  }
  if (!appended) png_error(png, "out of memory");
}
void flush_nothing(png_structp) {}

}  // namespace

Result<void> write_png_rgb8(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != std::size_t(width) * std::size_t(height) * 3) {
    return Error{ErrorCode::invalid_data, "png: image size does not match its data"};
  }
  // Encoded in memory, then written by write_file_atomic (links, devices, temporaries and the
  // system's reason for a failed write are handled there).
  PngSink sink;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  volatile bool ok = png && info;  // volatile: it lives across setjmp
  if (ok && setjmp(png_jmpbuf(png)) == 0) {
    png_set_write_fn(png, &sink, append_bytes, flush_nothing);
    png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(png, info);
    for (int y = 0; y < height; ++y) png_write_row(png, rgb.data() + std::size_t(y) * std::size_t(width) * 3);
    png_write_end(png, nullptr);
  } else {
    ok = false;
  }
  png_destroy_write_struct(png ? &png : nullptr, info ? &info : nullptr);
  if (!ok) {
    std::string why = sink.error.empty() ? "out of memory" : sink.error;
    if (!sink.warning.empty()) why += " (" + sink.warning + ")";
    return Error{ErrorCode::io_write, "cannot write " + path + ": libpng: " + why};
  }
  return write_file_atomic(path, sink.bytes);
}

}  // namespace media::io
