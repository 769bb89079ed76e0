// SPDX-License-Identifier: Apache-2.0
// The LUT file format (media/lut/lut_file.h); the polyvol-bake CLI is tests/tools/bake_cli_test.cpp.
//
// Small tables (16×16, 1–3 terms) keep this fast.  Invariants tested: a save/load round trip is
// bit-exact in f32 and f16 (data, every attribute, the medium); the file is the documented
// OpenEXR layout (read back with OpenEXR itself); every validation failure — forged with OpenEXR
// from a valid file by changing one thing — returns the documented ErrorCode and a message naming
// the attribute, and neither throws nor crashes, nor does a truncated, garbage or bit-flipped
// file; saves are atomic.
#include <gtest/gtest.h>

#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfDoubleAttribute.h>
#include <ImfFloatAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "media/tables/error_model.h"
#include "media/lut/lut_file.h"
#include "media/half.h"
#include "media/io/medium_json.h"
#include "media/presets.h"
#include "lut_file_fixture.h"
#include "test_util.h"

namespace media {
namespace {

namespace fs = std::filesystem;

// ---- fixtures and helpers (two_term_medium, small_lut, entries, contains, LutFile:
// lut_file_fixture.h) --------------------------------------------------------------------------------

using test::contains;
using test::entries;
using test::LutFile;
using test::read_bytes;  // (test_util.h)
using test::small_lut;
using test::two_term_medium;
using test::write_bytes;

Medium three_term_medium() {
  return Medium({{PhaseFunction::draine(-0.37, 2.1), Rgb(0.3, 0.27, 0.31)},
                 {PhaseFunction::mie_murky(), Rgb(0.1)},
                 {PhaseFunction::isotropic(), Rgb(0.013, 0.0, 0.029)}},
                Rgb(0.2, 0.17, 0.0), PhaseMode::physical, "three-term");
}

void expect_same_lut(const MediumLut& a, const MediumLut& b) {
  EXPECT_EQ(a.nx(), b.nx());
  EXPECT_EQ(a.nz(), b.nz());
  EXPECT_EQ(a.layers(), b.layers());
  EXPECT_EQ(a.channels(), b.channels());
  EXPECT_EQ(a.precision(), b.precision());
  EXPECT_EQ(a.peak_width(), b.peak_width());
  EXPECT_EQ(to_json(a.medium()), to_json(b.medium()));  // 17 digits: equal strings ⇔ equal media
  EXPECT_EQ(a.medium().name(), b.medium().name());
  ASSERT_EQ(a.data().size(), b.data().size());
  EXPECT_EQ(0, std::memcmp(a.data().data(), b.data().data(), a.data().size() * sizeof(float)))
      << "table data differ bit-wise";
}

// ---- forging files with OpenEXR ------------------------------------------------------------------

// A LUT file written independently of save_lut, from the format's documentation, with hooks to
// change one thing.  data: [row][x][channel] with row = layer·nz + iz.
struct Forged {
  int width = 0, height = 0;
  std::vector<std::pair<std::string, Imf::PixelType>> channels;
  std::vector<float> data;
  std::set<std::string> omit;              // standard attributes left out
  std::function<void(Imf::Header&)> edit;  // applied after the standard attributes
};

Forged forged_from(const MediumLut& lut) {
  Forged f;
  f.width = lut.nx();
  f.height = lut.nz() * lut.layers();
  const Imf::PixelType t = lut.precision() == LutPrecision::f16 ? Imf::HALF : Imf::FLOAT;
  for (int c = 0; c < lut.channels(); ++c) f.channels.emplace_back("term" + std::to_string(c), t);
  f.data = lut.data();
  return f;
}

// (Attributes are left out rather than erased: OpenEXR 3.1's Header::erase leaks the attribute.)
void standard_attributes(Imf::Header& h, const MediumLut& lut, const LutFileInfo& info,
                         const std::set<std::string>& omit) {
  auto put = [&](const char* name, const Imf::Attribute& a) {
    if (!omit.count(name)) h.insert(name, a);
  };
  put("polyvol.format_version", Imf::IntAttribute(lut_format_version));
  put("polyvol.parameterisation", Imf::StringAttribute(std::string(lut_parameterisation)));
  put("polyvol.peak_width", Imf::DoubleAttribute(lut.peak_width()));
  put("polyvol.back_peak_width", Imf::DoubleAttribute(lut.back_peak_width()));
  put("polyvol.medium", Imf::StringAttribute(to_json(lut.medium())));
  put("polyvol.nx", Imf::IntAttribute(lut.nx()));
  put("polyvol.nz", Imf::IntAttribute(lut.nz()));
  put("polyvol.layers", Imf::IntAttribute(lut.layers()));
  put("polyvol.precision", Imf::StringAttribute(lut.precision() == LutPrecision::f16 ? "f16" : "f32"));
  put("polyvol.filter", Imf::StringAttribute(std::string(to_string(lut.filter()))));
  put("polyvol.error_bound", Imf::DoubleAttribute(info.error_bound));
  put("polyvol.error_samples", Imf::IntAttribute(info.error_samples));
}

void write_forged(const MediumLut& lut, const Forged& f, const std::string& path,
                  const LutFileInfo& info = {2.5e-4, 77}) {
  Imf::Header h(f.width, f.height);
  h.compression() = Imf::ZIP_COMPRESSION;
  for (const auto& [name, type] : f.channels) h.channels().insert(name, Imf::Channel(type));
  standard_attributes(h, lut, info, f.omit);
  if (f.edit) f.edit(h);
  const std::size_t nc = f.channels.size();
  std::vector<float> fl = f.data;
  fl.resize(std::size_t(f.width) * std::size_t(f.height) * nc, 0.25f);
  std::vector<std::uint16_t> hf(fl.size());
  for (std::size_t i = 0; i < fl.size(); ++i) hf[i] = float_to_half_bits(fl[i]);
  std::vector<std::uint32_t> ui(fl.size(), 7u);
  Imf::FrameBuffer fb;
  for (std::size_t c = 0; c < nc; ++c) {
    const Imf::PixelType t = f.channels[c].second;
    const std::size_t es = t == Imf::HALF ? 2 : 4;
    char* base = t == Imf::HALF    ? reinterpret_cast<char*>(hf.data() + c)
                 : t == Imf::FLOAT ? reinterpret_cast<char*>(fl.data() + c)
                                   : reinterpret_cast<char*>(ui.data() + c);
    fb.insert(f.channels[c].first, Imf::Slice(t, base, nc * es, std::size_t(f.width) * nc * es));
  }
  Imf::OutputFile out(path.c_str(), h);
  out.setFrameBuffer(fb);
  out.writePixels(f.height);
}

// Forges a file from `lut` with `change` applied and loads it.
Result<LoadedLut> forge_and_load(const MediumLut& lut, const std::string& path,
                                 const std::function<void(Forged&)>& change) {
  Forged f = forged_from(lut);
  if (change) change(f);
  write_forged(lut, f, path);
  Result<LoadedLut> r = Error{ErrorCode::unsupported, "not run"};
  EXPECT_NO_THROW(r = load_lut(path));
  return r;
}

template <class A>
std::function<void(Forged&)> set_attr(const std::string& name, A value) {
  return [name, value](Forged& f) {
    f.omit.insert(name);
    f.edit = [name, value](Imf::Header& h) { h.insert(name, value); };
  };
}

void expect_invalid(const Result<LoadedLut>& r, const std::string& mentions, ErrorCode code = ErrorCode::invalid_data) {
  ASSERT_FALSE(r.ok()) << "expected an error mentioning " << mentions;
  EXPECT_EQ(int(r.error().code), int(code)) << r.error().message;
  EXPECT_TRUE(contains(r.error().message, mentions)) << "message: " << r.error().message << "\nexpected: " << mentions;
}

const char* const all_attributes[] = {
    "polyvol.format_version", "polyvol.parameterisation", "polyvol.peak_width", "polyvol.back_peak_width",
    "polyvol.medium",         "polyvol.nx",               "polyvol.nz",         "polyvol.layers",
    "polyvol.precision",      "polyvol.error_bound",      "polyvol.error_samples",    "polyvol.filter"};

// ---- round trips ---------------------------------------------------------------------------------

TEST_F(LutFile, RoundTripF32IsBitExact) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, true);
  const LutFileInfo info{3.0517578125e-5 * 1.37, 1234};
  ASSERT_TRUE(save_lut(lut, path("a.exr"), info).ok());
  const auto r = load_lut(path("a.exr"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_same_lut(lut, r.value().lut);
  EXPECT_EQ(r.value().info.error_bound, info.error_bound);
  EXPECT_EQ(r.value().info.error_samples, info.error_samples);
  EXPECT_EQ(entries(dir_), std::set<std::string>{"a.exr"});  // no temporaries left
}

TEST_F(LutFile, RoundTripF16IsBitExact) {
  const MediumLut lut = small_lut(three_term_medium(), LutPrecision::f16, false, 16, 24);
  ASSERT_TRUE(save_lut(lut, path("h.exr"), {1.5e-3, 9}).ok());
  const auto r = load_lut(path("h.exr"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_same_lut(lut, r.value().lut);
  EXPECT_EQ(r.value().info.error_bound, 1.5e-3);
  EXPECT_EQ(r.value().info.error_samples, 9);
}

TEST_F(LutFile, RoundTripKeepsGameworksModeAndTabulatedPhase) {
  const Medium gw({{PhaseFunction::mie_hazy(), Rgb(0.02)}, {PhaseFunction::rayleigh(), Rgb(0.001, 0.002, 0.005)}},
                  Rgb(0.003), PhaseMode::gameworks, "gw");
  const MediumLut lut = small_lut(gw, LutPrecision::f32, false);
  ASSERT_TRUE(save_lut(lut, path("gw.exr"), {}).ok());
  const auto r = load_lut(path("gw.exr"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_same_lut(lut, r.value().lut);
  EXPECT_EQ(r.value().lut.medium().mode(), PhaseMode::gameworks);
}

// The file is the documented layout: read it with OpenEXR directly.
TEST_F(LutFile, FileIsTheDocumentedOpenExrLayout) {
  for (LutPrecision p : {LutPrecision::f32, LutPrecision::f16}) {
    const MediumLut lut = small_lut(two_term_medium(), p, true, 16, 12);
    ASSERT_TRUE(save_lut(lut, path("l.exr"), {4.25e-4, 55}).ok());
    Imf::InputFile in(path("l.exr").c_str());
    const Imf::Header& h = in.header();
    const Imath::Box2i dw = h.dataWindow();
    EXPECT_EQ(dw.min.x, 0);
    EXPECT_EQ(dw.min.y, 0);
    EXPECT_EQ(dw.max.x + 1, 16);
    EXPECT_EQ(dw.max.y + 1, 12 * 3);
    const Imf::PixelType want = p == LutPrecision::f16 ? Imf::HALF : Imf::FLOAT;
    int n = 0;
    for (auto it = h.channels().begin(); it != h.channels().end(); ++it, ++n) {
      EXPECT_EQ(it.channel().type, want) << it.name();
    }
    EXPECT_EQ(n, 2);
    ASSERT_NE(h.channels().findChannel("term0"), nullptr);
    ASSERT_NE(h.channels().findChannel("term1"), nullptr);
    EXPECT_EQ(h.typedAttribute<Imf::IntAttribute>("polyvol.format_version").value(), lut_format_version);
    EXPECT_EQ(h.typedAttribute<Imf::StringAttribute>("polyvol.filter").value(), std::string(to_string(lut.filter())));
    EXPECT_EQ(h.typedAttribute<Imf::StringAttribute>("polyvol.parameterisation").value(),
              std::string(lut_parameterisation));
    EXPECT_EQ(h.typedAttribute<Imf::DoubleAttribute>("polyvol.peak_width").value(),
              MediumLut::peak_width_for(lut.medium()));
    EXPECT_EQ(h.typedAttribute<Imf::DoubleAttribute>("polyvol.back_peak_width").value(),
              MediumLut::back_peak_width_for(lut.medium()));
    EXPECT_EQ(h.typedAttribute<Imf::StringAttribute>("polyvol.medium").value(), to_json(lut.medium()));
    EXPECT_EQ(h.typedAttribute<Imf::IntAttribute>("polyvol.nx").value(), 16);
    EXPECT_EQ(h.typedAttribute<Imf::IntAttribute>("polyvol.nz").value(), 12);
    EXPECT_EQ(h.typedAttribute<Imf::IntAttribute>("polyvol.layers").value(), 3);
    EXPECT_EQ(h.typedAttribute<Imf::StringAttribute>("polyvol.precision").value(),
              p == LutPrecision::f16 ? "f16" : "f32");
    EXPECT_EQ(h.typedAttribute<Imf::DoubleAttribute>("polyvol.error_bound").value(), 4.25e-4);
    EXPECT_EQ(h.typedAttribute<Imf::IntAttribute>("polyvol.error_samples").value(), 55);
    // Row layer·nz + iz, column ix holds texel(layer, ix, iz, c).
    std::vector<float> px(std::size_t(16) * 36 * 2);
    Imf::FrameBuffer fb;
    for (int c = 0; c < 2; ++c) {
      fb.insert("term" + std::to_string(c),
                Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(px.data() + c), 2 * sizeof(float), 16 * 2 * sizeof(float)));
    }
    in.setFrameBuffer(fb);
    in.readPixels(0, 35);
    for (int layer = 0; layer < 3; ++layer) {
      for (int iz = 0; iz < 12; ++iz) {
        for (int ix = 0; ix < 16; ++ix) {
          for (int c = 0; c < 2; ++c) {
            ASSERT_EQ(px[((std::size_t(layer) * 12 + iz) * 16 + ix) * 2 + std::size_t(c)], lut.texel(layer, ix, iz, c));
          }
        }
      }
    }
  }
}

TEST_F(LutFile, ForgedValidFileLoads) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, true);
  const auto r = forge_and_load(lut, path("ok.exr"), nullptr);
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_same_lut(lut, r.value().lut);
  EXPECT_EQ(r.value().info.error_samples, 77);
  // Foreign attributes are ignored.
  const auto r2 = forge_and_load(lut, path("ok2.exr"), set_attr("tool.comment", Imf::StringAttribute("hello")));
  EXPECT_TRUE(r2.ok());
}

// ---- validation failures -------------------------------------------------------------------------

TEST_F(LutFile, RejectsEachMissingAttribute) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, false);
  for (const char* name : all_attributes) {
    SCOPED_TRACE(name);
    const auto r = forge_and_load(lut, path("m.exr"), [name](Forged& f) { f.omit.insert(name); });
    expect_invalid(r, std::string(name) + ": missing attribute");
  }
}

TEST_F(LutFile, RejectsEachMistypedAttribute) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, false);
  for (const char* name : all_attributes) {
    SCOPED_TRACE(name);
    const std::string n = name;
    const bool is_string = n == "polyvol.parameterisation" || n == "polyvol.medium" || n == "polyvol.precision" ||
                           n == "polyvol.filter";
    const bool is_double = n == "polyvol.peak_width" || n == "polyvol.back_peak_width" || n == "polyvol.error_bound";
    std::function<void(Forged&)> change;
    if (is_string) {
      change = set_attr(n, Imf::IntAttribute(1));
    } else if (is_double) {
      change = set_attr(n, Imf::FloatAttribute(float(lut.peak_width())));  // float is not double
    } else {
      change = set_attr(n, Imf::DoubleAttribute(16.0));  // a double is not an int
    }
    expect_invalid(forge_and_load(lut, path("t.exr"), change), n + ": must be");
  }
}

TEST_F(LutFile, RejectsUnsupportedVersion) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, false);
  for (int v : {0, lut_format_version + 1, -1}) {
    expect_invalid(forge_and_load(lut, path("v.exr"), set_attr("polyvol.format_version", Imf::IntAttribute(v))),
                   "polyvol.format_version = " + std::to_string(v));
  }
}

TEST_F(LutFile, RefusesAnOlderVersionWithHowToRebake) {
  // A version-1 file (the bilinear-era map z = √k/(1 + √k), no polyvol.filter) holds texels at
  // other (u, y) than this build reads: it must be refused, and the message must say how to get
  // a table this build reads (re-bake from the medium the file carries).
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, false);
  const auto r = forge_and_load(lut, path("old.exr"), set_attr("polyvol.format_version", Imf::IntAttribute(1)));
  expect_invalid(r, "polyvol.format_version = 1");
  expect_invalid(r, "re-bake it from its medium: polyvol-bake --medium");
}

TEST_F(LutFile, RejectsUnknownFilter) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, false);
  expect_invalid(forge_and_load(lut, path("f.exr"), set_attr("polyvol.filter", Imf::StringAttribute("bicubic"))),
                 "polyvol.filter = \"bicubic\": must be");
}

TEST_F(LutFile, RejectsUnsupportedParameterisation) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, false);
  for (const std::string& s : {std::string("point-tail-v0: x = y"), std::string(""),
                              std::string(lut_parameterisation) + " "}) {
    expect_invalid(forge_and_load(lut, path("p.exr"), set_attr("polyvol.parameterisation", Imf::StringAttribute(s))),
                   "polyvol.parameterisation");
  }
}

TEST_F(LutFile, RejectsSizesInconsistentWithTheImage) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, false);  // 16 × 16, 1 layer
  expect_invalid(forge_and_load(lut, path("s.exr"), set_attr("polyvol.nx", Imf::IntAttribute(17))), "polyvol.nx = 17");
  expect_invalid(forge_and_load(lut, path("s.exr"), set_attr("polyvol.nz", Imf::IntAttribute(15))), "polyvol.nz");
  expect_invalid(forge_and_load(lut, path("s.exr"), set_attr("polyvol.layers", Imf::IntAttribute(3))),
                 "polyvol.layers");
  expect_invalid(forge_and_load(lut, path("s.exr"), set_attr("polyvol.layers", Imf::IntAttribute(2))),
                 "polyvol.layers = 2: must be 1 or 3");
  expect_invalid(forge_and_load(lut, path("s.exr"), set_attr("polyvol.nx", Imf::IntAttribute(4))),
                 "polyvol.nx = 4: must lie in [8,");
  // The image itself wider / taller than the attributes say.
  expect_invalid(forge_and_load(lut, path("s.exr"), [](Forged& f) { f.width = 20; }), "polyvol.nx = 16");
  expect_invalid(forge_and_load(lut, path("s.exr"), [](Forged& f) { f.height = 48; }), "polyvol.nz");
  // A data window that does not start at (0, 0).
  expect_invalid(forge_and_load(lut, path("s.exr"),
                                [](Forged& f) {
                                  f.edit = [](Imf::Header& h) {
                                    h.dataWindow() = Imath::Box2i(Imath::V2i(1, 0), Imath::V2i(16, 15));
                                  };
                                }),
                 "data window");
}

TEST_F(LutFile, RejectsImagesBeyondTheLimitsBeforeAllocating) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, false);
  // A header claiming a 2^30-row image: rejected from the header, not after allocating 2^30 rows.
  ASSERT_TRUE(save_lut(lut, path("big.exr"), {}).ok());
  std::string b = read_bytes(path("big.exr"));
  const std::size_t at = b.find(std::string("dataWindow\0box2i\0", 17));
  ASSERT_NE(at, std::string::npos);
  const std::size_t value = at + 17 + 4;
  const std::int32_t ymax = (1 << 30);
  std::memcpy(&b[value + 12], &ymax, 4);  // little-endian host, as the test machines are
  write_bytes(path("big.exr"), b);
  const auto r = load_lut(path("big.exr"));
  expect_invalid(r, "outside the LUT limits");
}

TEST_F(LutFile, RejectsTermCountMismatch) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, false);
  expect_invalid(forge_and_load(lut, path("c.exr"),
                                [](Forged& f) {
                                  f.channels.pop_back();
                                  f.data.assign(std::size_t(f.width) * std::size_t(f.height), 0.5f);
                                }),
                 "has 1 channels but polyvol.medium has 2 phase terms");
  expect_invalid(forge_and_load(lut, path("c.exr"), [](Forged& f) { f.channels.emplace_back("term2", Imf::FLOAT); }),
                 "has 3 channels");
  expect_invalid(forge_and_load(lut, path("c.exr"), [](Forged& f) { f.channels[1].first = "termX"; }),
                 "channel \"term1\" is missing");
  const std::string three = to_json(three_term_medium());
  expect_invalid(forge_and_load(lut, path("c.exr"), set_attr("polyvol.medium", Imf::StringAttribute(three))),
                 "polyvol.medium has 3 phase terms");
  const std::string vacuum = to_json(Medium({}, Rgb(0.1)));
  expect_invalid(forge_and_load(lut, path("c.exr"), set_attr("polyvol.medium", Imf::StringAttribute(vacuum))),
                 "has 0 phase terms");
}

TEST_F(LutFile, RejectsPrecisionPixelTypeMismatch) {
  const MediumLut lut32 = small_lut(two_term_medium(), LutPrecision::f32, false);
  expect_invalid(forge_and_load(lut32, path("q.exr"), set_attr("polyvol.precision", Imf::StringAttribute("f16"))),
                 "pixel type FLOAT but polyvol.precision = \"f16\"");
  expect_invalid(forge_and_load(lut32, path("q.exr"), set_attr("polyvol.precision", Imf::StringAttribute("f64"))),
                 "polyvol.precision = \"f64\"");
  expect_invalid(forge_and_load(lut32, path("q.exr"), [](Forged& f) { f.channels[0].second = Imf::HALF; }),
                 "channel \"term0\" has pixel type HALF");
  expect_invalid(forge_and_load(lut32, path("q.exr"), [](Forged& f) { f.channels[1].second = Imf::UINT; }),
                 "channel \"term1\" has pixel type UINT");
  const MediumLut lut16 = small_lut(two_term_medium(), LutPrecision::f16, false);
  expect_invalid(forge_and_load(lut16, path("q.exr"), set_attr("polyvol.precision", Imf::StringAttribute("f32"))),
                 "pixel type HALF but polyvol.precision = \"f32\"");
}

TEST_F(LutFile, RejectsPeakWidthMismatch) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, false);
  const double w = lut.peak_width();
  expect_invalid(forge_and_load(lut, path("w.exr"), set_attr("polyvol.peak_width", Imf::DoubleAttribute(w + 1e-9))),
                 "polyvol.peak_width");
  expect_invalid(forge_and_load(lut, path("w.exr"),
                                set_attr("polyvol.peak_width", Imf::DoubleAttribute(std::nan("")))),
                 "polyvol.peak_width");
  const double wb = lut.back_peak_width();
  expect_invalid(
      forge_and_load(lut, path("w.exr"), set_attr("polyvol.back_peak_width", Imf::DoubleAttribute(wb * 0.5))),
      "polyvol.back_peak_width");
  // Within the stated 1e-12 it is accepted.
  EXPECT_TRUE(
      forge_and_load(lut, path("w.exr"), set_attr("polyvol.peak_width", Imf::DoubleAttribute(w + 2e-13))).ok());
}

TEST_F(LutFile, RejectsBadMediumJson) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, false);
  expect_invalid(forge_and_load(lut, path("j.exr"), set_attr("polyvol.medium", Imf::StringAttribute("{ not json"))),
                 "polyvol.medium: json");
  std::string bad_g = to_json(lut.medium());
  const std::size_t at = bad_g.find("0.63");
  ASSERT_NE(at, std::string::npos);
  bad_g.replace(at, 4, "1.63");
  expect_invalid(forge_and_load(lut, path("j.exr"), set_attr("polyvol.medium", Imf::StringAttribute(bad_g))),
                 "polyvol.medium: terms[0].g");
}

TEST_F(LutFile, RejectsBadErrorInfo) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, false);
  for (double b : {-1e-6, std::nan(""), HUGE_VAL}) {
    expect_invalid(forge_and_load(lut, path("e.exr"), set_attr("polyvol.error_bound", Imf::DoubleAttribute(b))),
                   "polyvol.error_bound");
  }
  expect_invalid(forge_and_load(lut, path("e.exr"), set_attr("polyvol.error_samples", Imf::IntAttribute(-3))),
                 "polyvol.error_samples = -3");
}

TEST_F(LutFile, RejectsNonFiniteTexels) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, true);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  // Texel (layer 2, ix 3, iz 5, term1).
  const std::size_t i = ((std::size_t(2) * 16 + 5) * 16 + 3) * 2 + 1;
  expect_invalid(forge_and_load(lut, path("n.exr"), [&](Forged& f) { f.data[i] = nan; }),
                 "texel (layer 2, ix 3, iz 5, term1) = nan: must be finite");
  expect_invalid(forge_and_load(lut, path("n.exr"), [&](Forged& f) { f.data[0] = -inf; }),
                 "texel (layer 0, ix 0, iz 0, term0)");
  const MediumLut lut16 = small_lut(two_term_medium(), LutPrecision::f16, false);
  expect_invalid(forge_and_load(lut16, path("n.exr"), [&](Forged& f) { f.data[7] = inf; }), "must be finite");
}

TEST_F(LutFile, RejectsTruncatedFiles) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, true);
  ASSERT_TRUE(save_lut(lut, path("full.exr"), {1e-3, 10}).ok());
  const std::string full = read_bytes(path("full.exr"));
  const std::size_t header_end = full.find("polyvol.precision");
  ASSERT_NE(header_end, std::string::npos);
  for (std::size_t n : {std::size_t(0), std::size_t(3), std::size_t(4), std::size_t(8), std::size_t(40), header_end,
                        full.size() / 2, full.size() - 100, full.size() - 1}) {
    SCOPED_TRACE("truncated to " + std::to_string(n) + " of " + std::to_string(full.size()) + " bytes");
    write_bytes(path("t.exr"), full.substr(0, n));
    Result<LoadedLut> r = Error{ErrorCode::unsupported, "not run"};
    EXPECT_NO_THROW(r = load_lut(path("t.exr")));
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(int(r.error().code), int(ErrorCode::io_read)) << r.error().message;
    EXPECT_TRUE(contains(r.error().message, path("t.exr"))) << r.error().message;
  }
}

TEST_F(LutFile, RejectsGarbageFiles) {
  std::mt19937_64 g(20240611);
  std::string magic_and_version("\x76\x2f\x31\x01\x02\x00\x00\x00", 8);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = std::size_t(1 + g() % 4096);
    std::string b(n, '\0');
    for (char& c : b) c = char(g() & 0xff);
    if (trial % 2) b = magic_and_version + b;  // past the magic number, into the header parser
    write_bytes(path("g.exr"), b);
    Result<LoadedLut> r = Error{ErrorCode::unsupported, "not run"};
    EXPECT_NO_THROW(r = load_lut(path("g.exr")));
    ASSERT_FALSE(r.ok()) << "trial " << trial;
    EXPECT_TRUE(r.error().code == ErrorCode::io_read || r.error().code == ErrorCode::invalid_data)
        << r.error().message;
  }
  // A medium JSON file is not a LUT file.
  ASSERT_TRUE(save_medium(two_term_medium(), path("m.json")).ok());
  const auto r = load_lut(path("m.json"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(int(r.error().code), int(ErrorCode::io_read));
  EXPECT_TRUE(contains(r.error().message, "not an OpenEXR file")) << r.error().message;
}

// Flipped bytes anywhere in a valid file: an error or a valid table, never a throw or a crash.
TEST_F(LutFile, CorruptedBytesNeverCrash) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f16, true);
  ASSERT_TRUE(save_lut(lut, path("v.exr"), {1e-3, 10}).ok());
  const std::string full = read_bytes(path("v.exr"));
  std::mt19937_64 g(77);
  int rejected = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::string b = full;
    const int flips = 1 + int(g() % 4);
    for (int k = 0; k < flips; ++k) b[g() % b.size()] = char(g() & 0xff);
    write_bytes(path("c.exr"), b);
    Result<LoadedLut> r = Error{ErrorCode::unsupported, "not run"};
    EXPECT_NO_THROW(r = load_lut(path("c.exr")));
    if (r.ok()) {
      for (float v : r.value().lut.data()) ASSERT_TRUE(std::isfinite(v));
    } else {
      ++rejected;
      EXPECT_TRUE(r.error().code == ErrorCode::io_read || r.error().code == ErrorCode::invalid_data)
          << r.error().message;
    }
  }
  EXPECT_GT(rejected, 0);
}

TEST_F(LutFile, ReportsUnopenablePaths) {
  const auto r = load_lut(path("does-not-exist.exr"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(int(r.error().code), int(ErrorCode::io_open));
  EXPECT_TRUE(contains(r.error().message, "does-not-exist.exr")) << r.error().message;
  Result<LoadedLut> d = Error{ErrorCode::unsupported, "not run"};
  EXPECT_NO_THROW(d = load_lut(dir_.string()));  // a directory
  EXPECT_FALSE(d.ok());
}

// ---- atomic saves --------------------------------------------------------------------------------

TEST_F(LutFile, SaveIsAtomic) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, false);
  // Missing parent folder: io_open, nothing created.
  const auto r1 = save_lut(lut, path("missing/x.exr"), {});
  ASSERT_FALSE(r1.ok());
  EXPECT_EQ(int(r1.error().code), int(ErrorCode::io_open));
  EXPECT_FALSE(fs::exists(path("missing")));
  // The destination is a directory: the rename fails and the temporary is removed.
  fs::create_directories(path("adir"));
  const auto r2 = save_lut(lut, path("adir"), {});
  ASSERT_FALSE(r2.ok());
  EXPECT_EQ(int(r2.error().code), int(ErrorCode::io_write));
  EXPECT_EQ(entries(dir_), std::set<std::string>{"adir"});
  EXPECT_TRUE(entries(path("adir")).empty());
  // An existing file is replaced on success and untouched by a failed save.
  ASSERT_TRUE(save_lut(lut, path("x.exr"), {1e-3, 5}).ok());
  const MediumLut other = small_lut(three_term_medium(), LutPrecision::f32, false);
  ASSERT_TRUE(save_lut(other, path("x.exr"), {2e-3, 6}).ok());
  const std::string before = read_bytes(path("x.exr"));
  const auto r3 = save_lut(lut, path("x.exr"), {std::nan(""), 5});  // invalid info: nothing written
  ASSERT_FALSE(r3.ok());
  EXPECT_EQ(int(r3.error().code), int(ErrorCode::invalid_data));
  EXPECT_EQ(read_bytes(path("x.exr")), before);
  const auto back = load_lut(path("x.exr"));
  ASSERT_TRUE(back.ok());
  expect_same_lut(other, back.value().lut);
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"adir", "x.exr"}));
}

TEST_F(LutFile, SaveIntoUnwritablePlaceFails) {
  // A destination whose parent is a regular file cannot be created by anyone, root included (CI
  // runs as root, which ignores folder permissions, so a read-only folder would prove nothing).
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, false);
  { std::ofstream(path("plain")) << "x"; }
  const auto r = save_lut(lut, path("plain/x.exr"), {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(int(r.error().code), int(ErrorCode::io_open));
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"plain"}));
}

TEST_F(LutFile, SaveRejectsUnstorableTables) {
  const Medium m = two_term_medium();
  // f16 precision with data that binary16 cannot hold exactly: saving would not round-trip.
  std::vector<float> d(std::size_t(16) * 16 * 2, 0.1f);
  const MediumLut inexact(m, 16, 16, 1, LutPrecision::f16, d);
  const auto r1 = save_lut(inexact, path("i.exr"), {});
  ASSERT_FALSE(r1.ok());
  EXPECT_EQ(int(r1.error().code), int(ErrorCode::invalid_data));
  EXPECT_TRUE(contains(r1.error().message, "binary16")) << r1.error().message;
  const auto r2 = save_lut(MediumLut(), path("e.exr"), {});
  ASSERT_FALSE(r2.ok());
  EXPECT_EQ(int(r2.error().code), int(ErrorCode::invalid_data));
  const MediumLut ok = small_lut(m, LutPrecision::f32, false);
  const auto r3 = save_lut(ok, path("s.exr"), {0.0, -1});
  ASSERT_FALSE(r3.ok());
  EXPECT_TRUE(contains(r3.error().message, "error_samples")) << r3.error().message;
  EXPECT_TRUE(entries(dir_).empty());
}

// ---- the error model -----------------------------------------------------------------------------

TEST(LutErrorModel, IsDeterministicAndMonotoneInSamples) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, false, 64, 32);
  const double a = measure_point_lut_error(lut, 300, lut_error_seed, 1);
  const double b = measure_point_lut_error(lut, 300, lut_error_seed, 3);
  EXPECT_EQ(a, b);  // independent of the thread count
  EXPECT_GT(a, 0.0);
  EXPECT_TRUE(std::isfinite(a));
  EXPECT_GE(measure_point_lut_error(lut, 600, lut_error_seed, 2), a);  // the first 300 rays are the same
  EXPECT_EQ(measure_point_lut_error(lut, 0, lut_error_seed), 0.0);
  // A finer table is more accurate (bilinear error O(Δ²)).
  const MediumLut fine = small_lut(two_term_medium(), LutPrecision::f32, false, 256, 128);
  EXPECT_LT(measure_point_lut_error(fine, 300, lut_error_seed, 2), a);
}

}  // namespace
}  // namespace media
