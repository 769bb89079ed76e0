// SPDX-License-Identifier: Apache-2.0
// The medium LUT file format on OpenEXR (layout, attributes and error policy in media/lut/lut_file.h).
//
// Files are encoded and decoded through in-memory streams: the write side then goes through
// media::io::write_file_atomic (temporary + fsync + rename), so OpenEXR's own file handling —
// whose destructors swallow late write errors — never touches the destination; the read side
// pre-checks the header's structure and image size before OpenEXR allocates anything sized by
// it, so a corrupt header cannot make the loader allocate gigabytes.
#include "media/lut/lut_file.h"

#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "atomic_write.h"
#include "exr_memory_stream.h"
#include "media/half.h"
#include "media/io/medium_json.h"

namespace media {
namespace {

constexpr const char* attr_version = "polyvol.format_version";
constexpr const char* attr_param = "polyvol.parameterisation";
constexpr const char* attr_peak = "polyvol.peak_width";
constexpr const char* attr_back_peak = "polyvol.back_peak_width";
constexpr const char* attr_medium = "polyvol.medium";
constexpr const char* attr_nx = "polyvol.nx";
constexpr const char* attr_nz = "polyvol.nz";
constexpr const char* attr_layers = "polyvol.layers";
constexpr const char* attr_precision = "polyvol.precision";
constexpr const char* attr_filter = "polyvol.filter";
constexpr const char* attr_error_bound = "polyvol.error_bound";
constexpr const char* attr_error_samples = "polyvol.error_samples";

std::string channel_name(int term) { return "term" + std::to_string(term); }

using exr::MemoryIStream;
using exr::MemoryOStream;

// ---- header pre-check ----------------------------------------------------------------------

struct ImageBox {
  std::int64_t x0, y0, x1, y1;
};

std::int32_t le_i32(std::string_view b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | std::uint8_t(b[at + std::size_t(i)]);
  std::int32_t s;
  std::memcpy(&s, &v, 4);
  return s;
}

// The value size OpenEXR 3 reads for a fixed-size attribute type, or −1 (variable or unknown:
// unknown types are read as opaque blobs of the declared size).
int fixed_attribute_size(std::string_view type) {
  static constexpr std::pair<std::string_view, int> sizes[] = {
      {"box2i", 16},       {"box2f", 16},     {"compression", 1}, {"lineOrder", 1}, {"envmap", 1},
      {"deepImageState", 1}, {"chromaticities", 32}, {"double", 8}, {"float", 4},   {"int", 4},
      {"keycode", 28},     {"m33f", 36},      {"m33d", 72},       {"m44f", 64},     {"m44d", 128},
      {"rational", 8},     {"tiledesc", 9},   {"timecode", 8},    {"v2i", 8},       {"v2f", 8},
      {"v2d", 16},         {"v3i", 12},       {"v3f", 12},        {"v3d", 24}};
  for (const auto& [t, n] : sizes) {
    if (t == type) return n;
  }
  return -1;
}

// A chlist value exactly: entries (name\0 + 16 bytes), then one \0 as its last byte.
bool chlist_fills(std::string_view v) {
  std::size_t q = 0;
  while (q < v.size() && v[q] != '\0') {
    const std::size_t nul = v.find('\0', q);
    if (nul == std::string_view::npos) return false;
    q = nul + 1 + 16;
  }
  return q + 1 == v.size();
}

// A preview value exactly: width, height (uint32), then 4 bytes per pixel.
bool preview_fills(std::string_view v) {
  if (v.size() < 8) return false;
  std::uint64_t w = 0, h = 0;
  for (int i = 3; i >= 0; --i) {
    w = (w << 8) | std::uint8_t(v[std::size_t(i)]);
    h = (h << 8) | std::uint8_t(v[4 + std::size_t(i)]);
  }
  return (v.size() - 8) % 4 == 0 && w * h == (v.size() - 8) / 4;  // w, h < 2^32: w·h is exact
}

std::string printable_name(std::string_view s) {
  std::string out;
  for (char c : s) out += (std::uint8_t(c) < 0x20 || c == 0x7f) ? '?' : c;
  return out;
}

// Walks the single-part header's attribute list (name\0 type\0 int32 size, value), bounds-checked,
// and returns the data window, or an Error for anything that is not a single-part scanline EXR.
Result<ImageBox> precheck_header(std::string_view b, const std::string& where) {
  if (b.size() < 8 || le_i32(b, 0) != 20000630) {
    return Error{ErrorCode::io_read, where + "not an OpenEXR file (bad magic number)"};
  }
  const std::int32_t flags = le_i32(b, 4);
  if ((flags & 0xff) != 2) {
    return Error{ErrorCode::io_read, where + "unsupported OpenEXR file version " + std::to_string(flags & 0xff)};
  }
  if (flags & (0x200 | 0x800 | 0x1000)) {
    return Error{ErrorCode::invalid_data,
                 where + "not a single-part scanline image (tiled, deep or multi-part files are not LUT files)"};
  }
  std::size_t p = 8;
  auto read_cstr = [&](std::string& out) {
    const std::size_t end = b.find('\0', p);
    if (end == std::string_view::npos || end - p > 255) return false;
    out.assign(b.substr(p, end - p));
    p = end + 1;
    return true;
  };
  const std::string truncated = where + "truncated or corrupt OpenEXR header";
  std::optional<ImageBox> box;
  for (;;) {
    std::string name, type;
    if (!read_cstr(name)) return Error{ErrorCode::io_read, truncated};
    if (name.empty()) break;
    if (!read_cstr(type) || b.size() - p < 4) return Error{ErrorCode::io_read, truncated};
    const std::int32_t size = le_i32(b, p);
    p += 4;
    if (size < 0 || std::size_t(size) > b.size() - p) return Error{ErrorCode::io_read, truncated};
    // OpenEXR reads the value of a fixed-size type by its type, not by the declared size, and a
    // chlist up to its terminator: a size that disagrees would make OpenEXR's walk and this one
    // part ways (fuzz_lut_file: a 260-byte "float" sent OpenEXR into a string of garbage length,
    // 10 s of memset).  So such a size is an error here.
    const int fixed = fixed_attribute_size(type);
    if ((fixed >= 0 && size != fixed) || (type == "chlist" && !chlist_fills(b.substr(p, std::size_t(size)))) ||
        (type == "preview" && !preview_fills(b.substr(p, std::size_t(size))))) {
      return Error{ErrorCode::io_read, where + "malformed OpenEXR header: attribute '" + printable_name(name) +
                                           "' of type " + printable_name(type) + " has size " + std::to_string(size)};
    }
    if (name == "dataWindow") {
      if (type != "box2i" || size != 16) return Error{ErrorCode::io_read, where + "malformed dataWindow attribute"};
      box = ImageBox{le_i32(b, p), le_i32(b, p + 4), le_i32(b, p + 8), le_i32(b, p + 12)};
    } else if (name == "channels" && type == "chlist") {
      // Entries: name\0, then 16 bytes (pixel type, pLinear, reserved, x/y sampling); a final \0.
      // OpenEXR sizes its line buffers by the channel list, so count it before OpenEXR reads it.
      int count = 0;
      for (std::size_t q = p, end = p + std::size_t(size); q < end && b[q] != '\0'; ++count) {
        const std::size_t nul = b.find('\0', q);
        if (nul == std::string_view::npos || nul >= end) break;
        q = nul + 1 + 16;
      }
      if (count > lut_file_max_terms) {
        return Error{ErrorCode::invalid_data, where + "the image has " + std::to_string(count) +
                                                  " channels (a LUT file has at most " +
                                                  std::to_string(lut_file_max_terms) + ", one per phase term)"};
      }
    }
    p += std::size_t(size);
  }
  if (!box) return Error{ErrorCode::io_read, where + "OpenEXR header has no dataWindow"};
  const std::int64_t w = box->x1 - box->x0 + 1, h = box->y1 - box->y0 + 1;
  if (w < 8 || w > lut_file_max_size || h < 8 || h > 3 * std::int64_t(lut_file_max_size)) {
    return Error{ErrorCode::invalid_data, where + "image size " + std::to_string(w) + "x" + std::to_string(h) +
                                              " is outside the LUT limits (width 8.." +
                                              std::to_string(lut_file_max_size) + ", height 8.." +
                                              std::to_string(3 * lut_file_max_size) + ")"};
  }
  return *box;
}

// ---- typed attribute access ----------------------------------------------------------------

template <class T>
Result<T> get_attr(const Imf::Header& h, const char* name, const char* want,
                                          const std::string& where) {
  const auto it = h.find(name);
  if (it == h.end()) return Error{ErrorCode::invalid_data, where + name + ": missing attribute"};
  const auto* a = dynamic_cast<const Imf::TypedAttribute<T>*>(&it.attribute());
  if (!a) {
    return Error{ErrorCode::invalid_data,
                 where + name + ": must be " + want + " attribute (found type " + it.attribute().typeName() + ")"};
  }
  return a->value();
}

Error invalid(const std::string& where, const std::string& what) { return Error{ErrorCode::invalid_data, where + what}; }

Result<LoadedLut> decode(std::string_view bytes, const std::string& path) {
  const std::string where = path + ": ";
  auto box = precheck_header(bytes, where);
  if (!box) return box.error();

  MemoryIStream stream(path, bytes);
  std::optional<Imf::InputFile> file;
  try {
    file.emplace(stream);
  } catch (const std::exception& e) {
    return Error{ErrorCode::io_read, where + "cannot read OpenEXR header: " + e.what()};
  }
  const Imf::Header& h = file->header();

  // Version and parameterisation first: a newer file's other attributes may mean something else.
  auto version = get_attr<int>(h, attr_version, "an int", where);
  if (!version) return version.error();
  if (version.value() != lut_format_version) {
    // An older table was baked for another parameterisation or filter: its texels cannot be
    // reinterpreted, only re-baked from the medium it carries.
    const std::string how = version.value() < lut_format_version
                                ? "; re-bake it from its medium: polyvol-bake --medium MEDIUM.json --out FILE (this build's "
                                  "default size and filter)"
                                : "";
    return invalid(where, std::string(attr_version) + " = " + std::to_string(version.value()) +
                              ": unsupported (this build reads version " + std::to_string(lut_format_version) + ")" +
                              how);
  }
  auto param = get_attr<std::string>(h, attr_param, "a string", where);
  if (!param) return param.error();
  if (param.value() != lut_parameterisation) {
    return invalid(where, std::string(attr_param) + " = \"" + param.value() +
                              "\": unsupported (this build reads \"" + std::string(lut_parameterisation) + "\")");
  }

  // Sizes against the image.
  auto nx = get_attr<int>(h, attr_nx, "an int", where);
  if (!nx) return nx.error();
  auto nz = get_attr<int>(h, attr_nz, "an int", where);
  if (!nz) return nz.error();
  auto layers = get_attr<int>(h, attr_layers, "an int", where);
  if (!layers) return layers.error();
  if (nx.value() < 8 || nx.value() > lut_file_max_size) {
    return invalid(where, std::string(attr_nx) + " = " + std::to_string(nx.value()) + ": must lie in [8, " +
                              std::to_string(lut_file_max_size) + "]");
  }
  if (nz.value() < 8 || nz.value() > lut_file_max_size) {
    return invalid(where, std::string(attr_nz) + " = " + std::to_string(nz.value()) + ": must lie in [8, " +
                              std::to_string(lut_file_max_size) + "]");
  }
  if (layers.value() != 1 && layers.value() != 3) {
    return invalid(where, std::string(attr_layers) + " = " + std::to_string(layers.value()) + ": must be 1 or 3");
  }
  const Imath::Box2i dw = h.dataWindow();
  if (dw.min.x != 0 || dw.min.y != 0) {
    return invalid(where, "data window starts at (" + std::to_string(dw.min.x) + ", " + std::to_string(dw.min.y) +
                              "): must start at (0, 0)");
  }
  const int width = dw.max.x + 1, height = dw.max.y + 1;
  if (width != nx.value()) {
    return invalid(where, std::string(attr_nx) + " = " + std::to_string(nx.value()) + " but the image is " +
                              std::to_string(width) + " texels wide");
  }
  if (std::int64_t(height) != std::int64_t(nz.value()) * layers.value()) {
    return invalid(where, std::string(attr_nz) + " x " + attr_layers + " = " + std::to_string(nz.value()) + " x " +
                              std::to_string(layers.value()) + " but the image is " + std::to_string(height) +
                              " texels high");
  }

  // Precision.
  auto precision_s = get_attr<std::string>(h, attr_precision, "a string", where);
  if (!precision_s) return precision_s.error();
  LutPrecision precision;
  if (precision_s.value() == "f32") {
    precision = LutPrecision::f32;
  } else if (precision_s.value() == "f16") {
    precision = LutPrecision::f16;
  } else {
    return invalid(where, std::string(attr_precision) + " = \"" + precision_s.value() + "\": must be \"f32\" or \"f16\"");
  }
  const Imf::PixelType pixel = precision == LutPrecision::f16 ? Imf::HALF : Imf::FLOAT;
  auto filter_s = get_attr<std::string>(h, attr_filter, "a string", where);
  if (!filter_s) return filter_s.error();
  LutFilter filter;
  if (filter_s.value() == to_string(LutFilter::catmull_rom)) {
    filter = LutFilter::catmull_rom;
  } else if (filter_s.value() == to_string(LutFilter::bilinear)) {
    filter = LutFilter::bilinear;
  } else {
    return invalid(where, std::string(attr_filter) + " = \"" + filter_s.value() +
                              "\": must be \"catmull_rom\" or \"bilinear\"");
  }

  // Medium, and its terms against the channels.
  auto medium_s = get_attr<std::string>(h, attr_medium, "a string", where);
  if (!medium_s) return medium_s.error();
  Medium medium;
  try {
    medium = medium_from_json(medium_s.value());
  } catch (const std::exception& e) {
    return invalid(where, std::string(attr_medium) + ": " + e.what());
  }
  const int terms = int(medium.terms().size());
  if (terms < 1 || terms > lut_file_max_terms) {
    return invalid(where, std::string(attr_medium) + ": has " + std::to_string(terms) +
                              " phase terms (a table needs 1.." + std::to_string(lut_file_max_terms) + ")");
  }
  int channel_count = 0;
  for (auto it = h.channels().begin(); it != h.channels().end(); ++it) ++channel_count;
  if (channel_count != terms) {
    return invalid(where, "the image has " + std::to_string(channel_count) + " channels but " + attr_medium +
                              " has " + std::to_string(terms) + " phase terms (one channel \"termN\" per term)");
  }
  for (int c = 0; c < terms; ++c) {
    const Imf::Channel* ch = h.channels().findChannel(channel_name(c));
    if (!ch) return invalid(where, "channel \"" + channel_name(c) + "\" is missing");
    if (ch->type != pixel) {
      return invalid(where, "channel \"" + channel_name(c) + "\" has pixel type " +
                                (ch->type == Imf::HALF ? "HALF" : ch->type == Imf::FLOAT ? "FLOAT" : "UINT") +
                                " but " + attr_precision + " = \"" + precision_s.value() + "\" needs " +
                                (pixel == Imf::HALF ? "HALF" : "FLOAT"));
    }
    if (ch->xSampling != 1 || ch->ySampling != 1) {
      return invalid(where, "channel \"" + channel_name(c) + "\" is subsampled");
    }
  }

  // The map's widths are functions of the medium; a mismatch means the table was built for
  // another medium or by another builder.
  const std::pair<const char*, double> widths[] = {{attr_peak, MediumLut::peak_width_for(medium)},
                                                   {attr_back_peak, MediumLut::back_peak_width_for(medium)}};
  for (const auto& [name, expected] : widths) {
    auto w = get_attr<double>(h, name, "a double", where);
    if (!w) return w.error();
    if (!(std::abs(w.value() - expected) <= 1e-12)) {
      return invalid(where, std::string(name) + " = " + format_value(w.value()) + ": differs from the medium's " +
                                format_value(expected));
    }
  }

  LutFileInfo info;
  auto bound = get_attr<double>(h, attr_error_bound, "a double", where);
  if (!bound) return bound.error();
  if (!(bound.value() >= 0.0) || !std::isfinite(bound.value())) {
    return invalid(where, std::string(attr_error_bound) + " = " + format_value(bound.value()) +
                              ": must be finite and >= 0");
  }
  info.error_bound = bound.value();
  auto samples = get_attr<int>(h, attr_error_samples, "an int", where);
  if (!samples) return samples.error();
  if (samples.value() < 0) {
    return invalid(where, std::string(attr_error_samples) + " = " + std::to_string(samples.value()) + ": must be >= 0");
  }
  info.error_samples = samples.value();

  // Pixels: [row][ix][term] with row = layer·nz + iz is data()'s layout.  HALF channels are read
  // through FLOAT slices (OpenEXR's half → float conversion is exact).
  // Before allocating the table: the file must hold every chunk, and its size must be able to
  // encode the table at all — no lossless EXR compression expands more than deflate's 1032:1, so
  // a table over lut_file_max_expansion × the file size (a few-kB header claiming gigabytes) is
  // rejected instead of zero-filling that much memory.
  const std::size_t nt = std::size_t(terms);
  const std::uint64_t texels = std::uint64_t(width) * std::uint64_t(height) * nt;
  try {
    if (!file->isComplete()) return Error{ErrorCode::io_read, where + "truncated: the pixel data are incomplete"};
  } catch (const std::exception& e) {
    return Error{ErrorCode::io_read, where + "cannot read pixel data: " + e.what()};
  }
  const std::uint64_t stored = texels * (pixel == Imf::HALF ? 2u : 4u);
  if (stored > std::uint64_t(lut_file_max_expansion) * bytes.size() + (std::uint64_t(1) << 20)) {
    return invalid(where, "the header declares " + std::to_string(width) + "x" + std::to_string(height) + " texels x " +
                              std::to_string(terms) + " channels (" + std::to_string(stored) +
                              " bytes of pixel data) but the file has only " + std::to_string(bytes.size()) +
                              " bytes (more than " + std::to_string(lut_file_max_expansion) +
                              ":1 cannot be lossless EXR compression)");
  }
  std::vector<float> data(texels);
  try {
    Imf::FrameBuffer fb;
    for (int c = 0; c < terms; ++c) {
      fb.insert(channel_name(c), Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(data.data() + c), nt * sizeof(float),
                                            std::size_t(width) * nt * sizeof(float)));
    }
    file->setFrameBuffer(fb);
    file->readPixels(0, height - 1);
  } catch (const std::exception& e) {
    return Error{ErrorCode::io_read, where + "cannot read pixel data: " + e.what()};
  }
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (!std::isfinite(data[i])) {
      const std::size_t term = i % nt, ix = (i / nt) % std::size_t(width), row = i / (nt * std::size_t(width));
      const std::size_t layer = row / std::size_t(nz.value()), iz = row % std::size_t(nz.value());
      return invalid(where, "texel (layer " + std::to_string(layer) + ", ix " + std::to_string(ix) + ", iz " +
                                std::to_string(iz) + ", " + channel_name(int(term)) + ") = " +
                                format_value(double(data[i])) + ": must be finite");
    }
  }
  try {
    return LoadedLut{MediumLut(std::move(medium), nx.value(), nz.value(), layers.value(), precision, std::move(data), filter),
                     info};
  } catch (const std::exception& e) {
    return invalid(where, e.what());
  }
}

Result<std::string> encode(const MediumLut& lut, const LutFileInfo& info, const std::string& path) {
  const std::string where = path + ": ";
  if (lut.nx() < 8 || lut.nz() < 8 || lut.channels() < 1) return invalid(where, "cannot save an empty table");
  if (lut.nx() > lut_file_max_size || lut.nz() > lut_file_max_size || lut.channels() > lut_file_max_terms) {
    return invalid(where, "table " + std::to_string(lut.nx()) + "x" + std::to_string(lut.nz()) + " with " +
                              std::to_string(lut.channels()) + " terms exceeds the file limits");
  }
  if (!(info.error_bound >= 0.0) || !std::isfinite(info.error_bound)) {
    return invalid(where, "error_bound = " + format_value(info.error_bound) + ": must be finite and >= 0");
  }
  if (info.error_samples < 0) {
    return invalid(where, "error_samples = " + std::to_string(info.error_samples) + ": must be >= 0");
  }
  const bool f16 = lut.precision() == LutPrecision::f16;
  const std::vector<float>& d = lut.data();
  std::vector<std::uint16_t> halves;
  if (f16) {
    halves.resize(d.size());
    for (std::size_t i = 0; i < d.size(); ++i) {
      halves[i] = float_to_half_bits(d[i]);
      if (half_bits_to_float(halves[i]) != d[i]) {
        return invalid(where, "lut.data[" + std::to_string(i) + "] = " + format_value(double(d[i])) +
                                  ": not exactly representable in binary16 (precision f16)");
      }
    }
  }
  const int nt = lut.channels(), width = lut.nx(), height = lut.nz() * lut.layers();
  try {
    Imf::Header h(width, height);
    h.compression() = Imf::ZIP_COMPRESSION;
    const Imf::PixelType pixel = f16 ? Imf::HALF : Imf::FLOAT;
    for (int c = 0; c < nt; ++c) h.channels().insert(channel_name(c), Imf::Channel(pixel));
    h.insert(attr_version, Imf::IntAttribute(lut_format_version));
    h.insert(attr_param, Imf::StringAttribute(std::string(lut_parameterisation)));
    h.insert(attr_peak, Imf::DoubleAttribute(lut.peak_width()));
    h.insert(attr_back_peak, Imf::DoubleAttribute(lut.back_peak_width()));
    h.insert(attr_medium, Imf::StringAttribute(to_json(lut.medium())));
    h.insert(attr_nx, Imf::IntAttribute(lut.nx()));
    h.insert(attr_nz, Imf::IntAttribute(lut.nz()));
    h.insert(attr_layers, Imf::IntAttribute(lut.layers()));
    h.insert(attr_precision, Imf::StringAttribute(std::string(to_string(lut.precision()))));
    h.insert(attr_filter, Imf::StringAttribute(std::string(to_string(lut.filter()))));
    h.insert(attr_error_bound, Imf::DoubleAttribute(info.error_bound));
    h.insert(attr_error_samples, Imf::IntAttribute(info.error_samples));

    // OpenEXR only reads through the slice pointers when writing.
    const std::size_t es = f16 ? sizeof(std::uint16_t) : sizeof(float);
    char* base = f16 ? reinterpret_cast<char*>(halves.data()) : reinterpret_cast<char*>(const_cast<float*>(d.data()));
    Imf::FrameBuffer fb;
    for (int c = 0; c < nt; ++c) {
      fb.insert(channel_name(c), Imf::Slice(pixel, base + std::size_t(c) * es, std::size_t(nt) * es,
                                            std::size_t(width) * std::size_t(nt) * es));
    }
    MemoryOStream stream;
    {
      Imf::OutputFile out(stream, h);
      out.setFrameBuffer(fb);
      out.writePixels(height);
    }  // the destructor writes the line-offset table
    return stream.take();
  } catch (const std::exception& e) {
    return Error{ErrorCode::io_write, where + "cannot encode OpenEXR data: " + e.what()};
  }
}

}  // namespace

Result<void> save_lut(const MediumLut& lut, const std::string& path, const LutFileInfo& info) {
  try {
    auto bytes = encode(lut, info, path);
    if (!bytes) return bytes.error();
    return io::write_file_atomic(path, bytes.value());
  } catch (const std::exception& e) {  // e.g. std::bad_alloc
    return Error{ErrorCode::io_write, path + ": " + e.what()};
  }
}

namespace {

// Messages quote the file's own strings (attributes, OpenEXR's exception texts): keep them on one
// line (fuzz_lut_file found a parameterisation attribute with a newline split the message).
Result<LoadedLut> one_line(Result<LoadedLut> r) {
  if (r.ok()) return r;
  Error e = r.error();
  for (char& c : e.message) {
    if (c == '\n' || c == '\r' || c == '\0') c = ' ';
  }
  return e;
}

}  // namespace

Result<LoadedLut> load_lut(const std::string& path) {
  try {
    auto bytes = io::read_file(path, lut_file_max_bytes, "a LUT file");
    if (!bytes) return bytes.error();
    return one_line(decode(bytes.value(), path));
  } catch (const std::exception& e) {  // e.g. std::bad_alloc
    return one_line(Error{ErrorCode::io_read, path + ": " + e.what()});
  }
}

Result<LoadedLut> load_lut_from_memory(std::string_view bytes, const std::string& name) {
  try {
    return one_line(decode(bytes, name));
  } catch (const std::exception& e) {  // e.g. std::bad_alloc
    return one_line(Error{ErrorCode::io_read, name + ": " + e.what()});
  }
}

}  // namespace media
