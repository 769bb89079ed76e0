// SPDX-License-Identifier: Apache-2.0
// Hostile input to every parser of outside data, and the regression tests for what the
// fuzzers (tests/fuzz/) and the reliability review found.  Each parser must reject bad input with
// its documented error — media::Result for files and CSV, media::ValidationError for medium JSON,
// a one-line message naming the input — and never crash, hang, throw something else or allocate
// what the input merely claims.  Run in the sanitizer tree (scripts/test-sanitizers.sh), these
// also check that nothing reads out of bounds on the way.
#include <gtest/gtest.h>

#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_parse.h"
#include "media/lut/lut_file.h"
#include "media/io/medium_json.h"
#include "media/io/phase_curve_csv.h"
#include "media/presets.h"
#include "test_util.h"

namespace media {
namespace {

namespace fs = std::filesystem;

bool one_line(const std::string& s) { return !s.empty() && s.find('\n') == std::string::npos; }

using test::read_bytes;  // (test_util.h)

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("polyvol_hostile_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// ---- phase-curve CSV ---------------------------------------------------------------------------

std::string csv_rows(int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += std::to_string(-1.0 + 2.0 * i / (n - 1)) + "," + std::to_string(1.0 + i) + "\n";
  return s;
}

TEST(HostileCsv, ValidCurvesParse) {
  const auto mu = parse_phase_curve_csv("mu,value\n" + csv_rows(9), "a.csv");
  ASSERT_TRUE(mu.ok()) << mu.error().message;
  EXPECT_EQ(mu.value().mu.size(), 9u);
  EXPECT_EQ(mu.value().mu.front(), -1.0);
  // CRLF, blanks, comments, a trailing comma (std::getline-on-',' semantics of the first reader).
  const auto crlf = parse_phase_curve_csv("# c\r\n\r\n mu , value \r\n" + std::string("-1,1,\r\n") +
                                              "-0.5,1\r\n0,1\r\n  # x\r\n0.25,1\r\n0.5,1\r\n0.6,1\r\n0.7,1\r\n1,2",
                                          "b.csv");
  ASSERT_TRUE(crlf.ok()) << crlf.error().message;
  EXPECT_EQ(crlf.value().mu.size(), 8u);
  // θ input is reversed into increasing μ with exact ends.
  const auto th = parse_phase_curve_csv("theta_deg,value\n0,5\n10,4\n20,3\n45,2\n90,1\n120,1\n150,1\n180,1\n", "t.csv");
  ASSERT_TRUE(th.ok()) << th.error().message;
  EXPECT_EQ(th.value().mu.front(), -1.0);
  EXPECT_EQ(th.value().mu.back(), 1.0);
  EXPECT_EQ(th.value().value.back(), 5.0);
}

TEST(HostileCsv, BadTextIsAParseErrorNamingTheLine) {
  const std::string rows = csv_rows(9);
  const struct {
    std::string text, message;
  } cases[] = {
      {"", "f.csv: empty file (no header)"},
      {"\n\n# only comments\n", "f.csv: empty file (no header)"},
      {"x,value\n" + rows, "f.csv:1: header must be 'theta_deg,value' or 'mu,value'"},
      {"mu,value,extra\n" + rows, "f.csv:1: header must be 'theta_deg,value' or 'mu,value'"},
      {"mu,value\n0.5\n", "f.csv:2: expected 2 columns, got 1"},
      {"mu,value\n0.5,1,2\n", "f.csv:2: expected 2 columns, got 3"},
      {"mu,value\nabc,1\n", "f.csv:2: not a number: 'abc'"},
      {"mu,value\n0.5,1x\n", "f.csv:2: not a number: '1x'"},
      {"mu,value\n0.5,\n", "f.csv:2: expected 2 columns, got 1"},  // a trailing comma ends the line
      {"mu,value\n0.5,,\n", "f.csv:2: not a number: ''"},
      {"mu,value\nnan,1\n", "f.csv:2: non-finite value 'nan'"},
      {"mu,value\n0.5,1e999\n", "f.csv:2: non-finite value '1e999'"},
      {"mu,value\n0.5,-1\n", "f.csv:2: negative value -1"},
      {"mu,value\n0.5,1\n0.5,1\n", "f.csv:3: mu not strictly increasing (0.5)"},
      {"theta_deg,value\n181,1\n", "f.csv:2: theta_deg 181 outside [0, 180]"},
      {"theta_deg,value\n-0.5,1\n", "f.csv:2: theta_deg -0.5 outside [0, 180]"},
      {"mu,value\n" + csv_rows(7), "f.csv: too few samples (7, need >= 8)"},
      // An embedded NUL: strtod stops there, so the field is not a number; the message stays one line.
      {std::string("mu,value\n0.5,1") + '\0' + "2\n", "f.csv:2: not a number: '1 2'"},
      {"mu,value\n0.5,1\r2\n", "f.csv:2: not a number: '1 2'"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    const auto r = parse_phase_curve_csv(c.text, "f.csv");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::parse);
    EXPECT_EQ(r.error().message, c.message);
    EXPECT_TRUE(one_line(r.error().message));
  }
}

TEST(HostileCsv, LargeAndBinaryInputNeverThrows) {
  std::string big = "mu,value\n";
  for (int i = 0; i < 200000; ++i) big += std::to_string(-1.0 + 2.0 * i / 199999) + ",0.5\n";
  const auto r = parse_phase_curve_csv(big);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().mu.size(), 200000u);
  std::string bin;
  for (int i = 0; i < 4096; ++i) bin.push_back(char((i * 131 + 7) & 0xff));
  EXPECT_FALSE(parse_phase_curve_csv(bin).ok());
  EXPECT_FALSE(parse_phase_curve_csv(std::string(100000, ',')).ok());
  EXPECT_FALSE(parse_phase_curve_csv(std::string(100000, '\n') + "mu,value\n" + std::string(1000, '9') + ",1").ok());
}

// ---- medium JSON -------------------------------------------------------------------------------

void expect_rejected(const std::string& text, const std::string& field_prefix) {
  SCOPED_TRACE(text.substr(0, 120));
  try {
    (void)medium_from_json(text);
    ADD_FAILURE() << "accepted";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field().rfind(field_prefix, 0), 0u) << e.what();
    EXPECT_TRUE(one_line(e.what())) << e.what();
  }
}

// Found by the review of the JSON reader: an unsupported "polyvol_medium" value was quoted with
// nlohmann's dump(), which recurses once per nesting level — a ~100 kB "[[[[…]]]]" overflowed the
// stack (SIGSEGV) instead of being rejected.  Now only scalars are quoted.
TEST(HostileJson, DeeplyNestedValuesAreRejectedNotCrashed) {
  const int depth = 200000;
  const std::string deep = std::string(depth, '[') + std::string(depth, ']');
  expect_rejected("{\"polyvol_medium\": " + deep + "}", "medium.polyvol_medium");
  expect_rejected(deep, "medium");
  expect_rejected("{\"polyvol_medium\": 1, \"name\": " + deep + "}", "medium.name");
  expect_rejected("{\"polyvol_medium\": 1, \"absorption\": " + deep + ", \"terms\": []}", "medium.absorption");
  expect_rejected("{\"polyvol_medium\": 1, \"absorption\": [0, 0, 0], \"terms\": [" + deep + "]}", "terms[0]");
  expect_rejected("{\"polyvol_medium\": {\"a\": " + deep + "}}", "medium.polyvol_medium");
  // Unterminated nesting: a parse error, not a crash.
  expect_rejected(std::string(depth, '['), "json");
  expect_rejected(std::string(depth, '{'), "json");
}

TEST(HostileJson, MalformedAndOutOfRangeValuesAreRejected) {
  const std::string head = "{\"polyvol_medium\": 1, \"absorption\": [0, 0, 0], \"terms\": ";
  expect_rejected("", "json");
  expect_rejected(std::string("{\"polyvol_medium\": 1\0}", 22), "json");
  expect_rejected("{\"polyvol_medium\": 1, \"name\": \"\xff\xfe\"}", "json");  // invalid UTF-8
  expect_rejected("{\"polyvol_medium\": 1.0, \"absorption\": [0, 0, 0], \"terms\": []}", "medium.polyvol_medium");
  expect_rejected("{\"polyvol_medium\": 18446744073709551617, \"absorption\": [0, 0, 0], \"terms\": []}",
                  "medium.polyvol_medium");
  expect_rejected("{\"polyvol_medium\": \"" + std::string(100000, 'x') + "\"}", "medium.polyvol_medium");
  // Found by this test: nlohmann reports 1e400 as out_of_range.406, not parse_error, and that
  // exception escaped medium_from_json (and load_medium's Result).  Now a ValidationError "json".
  expect_rejected("{\"polyvol_medium\": 1, \"absorption\": [1e400, 0, 0], \"terms\": []}", "json");
  expect_rejected("{\"polyvol_medium\": 1, \"absorption\": [-1e400, 0, 0], \"terms\": []}", "json");
  expect_rejected("{\"polyvol_medium\": 1, \"absorption\": [-1e-300, 0, 0], \"terms\": []}", "");
  expect_rejected(head + "[{\"type\": \"henyey_greenstein\", \"sigma_s\": [1, 1, 1], \"g\": 1}]}", "terms[0]");
  expect_rejected(head + "[{\"type\": \"henyey_greenstein\", \"sigma_s\": [1, 1, 1], \"g\": -1e-400, \"x\": 0}]}",
                  "terms[0].x");
  expect_rejected(head + "[{\"type\": \"jendersie_deon\", \"sigma_s\": [1, 1, 1], \"diameter_um\": 0}]}", "terms[0]");
  expect_rejected(head + "[{\"type\": \"tabulated\", \"sigma_s\": [1, 1, 1], \"mu\": [-1, 1], \"value\": [1]}]}",
                  "terms[0]");
  expect_rejected(head + "[{\"type\": \"tabulated\", \"sigma_s\": [1, 1, 1], \"mu\": [1, -1], \"value\": [1, 1]}]}",
                  "terms[0]");
  expect_rejected(head + "{}}", "medium.terms");
  expect_rejected(head + "[{\"type\": 7, \"sigma_s\": [1, 1, 1]}]}", "terms[0].type");
}

TEST(HostileJson, LargeValidInputRoundTrips) {
  std::string mu = "[", value = "[";
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    mu += (i ? "," : "") + std::to_string(-1.0 + 2.0 * i / (n - 1));
    value += std::string(i ? "," : "") + "0.25";
  }
  const Medium m = medium_from_json("{\"polyvol_medium\": 1, \"name\": \"" + std::string(10000, 'n') +
                                    "\", \"absorption\": [0, 0, 0], \"terms\": [{\"type\": \"tabulated\", "
                                    "\"sigma_s\": [1, 1, 1], \"mu\": " + mu + "], \"value\": " + value + "]}]}");
  EXPECT_EQ(to_json(medium_from_json(to_json(m))), to_json(m));
}

// ---- LUT files ---------------------------------------------------------------------------------

class HostileLut : public TempDir {
 protected:
  // A real 8 × 8 file (fog, 3 layers): what polyvol-bake --size 8x8 writes.
  std::string valid_file() {
    LutOptions o;
    o.nx = 8;
    o.nz = 8;
    o.threads = 1;
    const MediumLut lut = MediumLut::build(*presets::by_name("fog"), o);
    EXPECT_TRUE(save_lut(lut, path("v.exr"), {0.5, 10}).ok());
    return read_bytes(path("v.exr"));
  }
};

TEST_F(HostileLut, MemoryAndFileLoadersAgree) {
  const std::string b = valid_file();
  const auto a = load_lut(path("v.exr"));
  const auto m = load_lut_from_memory(b, path("v.exr"));
  ASSERT_TRUE(a.ok() && m.ok());
  EXPECT_EQ(a.value().lut.data(), m.value().lut.data());
  EXPECT_EQ(to_json(a.value().lut.medium()), to_json(m.value().lut.medium()));
  const auto bad = load_lut_from_memory(b.substr(0, 100), "mem.exr");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message.rfind("mem.exr: ", 0), 0u) << bad.error().message;
}

// Every truncation and every single-bit flip of a real file: an Error with a one-line message
// naming the input, or (a flip in a texel or an ignored attribute) a valid table.  Under ASan this
// also proves no read outside the buffer.
TEST_F(HostileLut, EveryTruncationAndBitFlipIsHandled) {
  const std::string b = valid_file();
  ASSERT_GT(b.size(), 500u);
  long accepted = 0;
  for (std::size_t n = 0; n < b.size(); ++n) {
    const auto r = load_lut_from_memory(std::string_view(b).substr(0, n), "t.exr");
    ASSERT_FALSE(r.ok()) << "truncated to " << n << " bytes but accepted";
    ASSERT_TRUE(one_line(r.error().message)) << r.error().message;
    ASSERT_EQ(r.error().message.rfind("t.exr: ", 0), 0u) << r.error().message;
  }
  for (std::size_t i = 0; i < b.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      std::string c = b;
      c[i] = char(c[i] ^ (1 << bit));
      const auto r = load_lut_from_memory(c, "f.exr");
      if (r.ok()) {
        ++accepted;
        for (float v : r.value().lut.data()) ASSERT_TRUE(std::isfinite(v));
      } else {
        ASSERT_TRUE(one_line(r.error().message)) << r.error().message;
        ASSERT_EQ(r.error().message.rfind("f.exr: ", 0), 0u) << r.error().message;
      }
    }
  }
  std::printf("[lut] %zu truncations rejected; %zu bit flips, %ld still valid tables\n", b.size(), b.size() * 8,
              accepted);
}

// Writes an EXR header that claims a 16384 × 49152 table (3.2 GB of floats) with `channels`
// channels and consistent polyvol attributes, but (lines_written = 0) no pixel data: a 25 kB file.
void write_claiming_header(const std::string& file, int channels,
                           const std::string& parameterisation = std::string(lut_parameterisation)) {
  const Medium fog = *presets::by_name("fog");
  Imf::Header h(16384, 3 * 16384);
  h.compression() = Imf::ZIP_COMPRESSION;
  for (int c = 0; c < channels; ++c) h.channels().insert("term" + std::to_string(c), Imf::Channel(Imf::FLOAT));
  h.insert("polyvol.format_version", Imf::IntAttribute(lut_format_version));
  h.insert("polyvol.parameterisation", Imf::StringAttribute(parameterisation));
  h.insert("polyvol.peak_width", Imf::DoubleAttribute(MediumLut::peak_width_for(fog)));
  h.insert("polyvol.back_peak_width", Imf::DoubleAttribute(MediumLut::back_peak_width_for(fog)));
  h.insert("polyvol.medium", Imf::StringAttribute(to_json(fog)));
  h.insert("polyvol.nx", Imf::IntAttribute(16384));
  h.insert("polyvol.nz", Imf::IntAttribute(16384));
  h.insert("polyvol.layers", Imf::IntAttribute(3));
  h.insert("polyvol.precision", Imf::StringAttribute("f32"));
  h.insert("polyvol.filter", Imf::StringAttribute("catmull_rom"));
  h.insert("polyvol.error_bound", Imf::DoubleAttribute(0.1));
  h.insert("polyvol.error_samples", Imf::IntAttribute(10));
  Imf::OutputFile out(file.c_str(), h);  // destroyed without writePixels: offsets stay 0
}

// Found by the review of the loader: it allocated and zero-filled width × height × terms floats
// (here 3.2 GB) before asking OpenEXR whether the pixel data were present at all, so a 25 kB file
// could exhaust memory.  Now completeness, the channel count and the file size are checked first.
TEST_F(HostileLut, HeadersClaimingHugeTablesAreRejectedBeforeAllocating) {
  write_claiming_header(path("claims.exr"), 1);
  ASSERT_LT(fs::file_size(path("claims.exr")), 100000u);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = load_lut(path("claims.exr"));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::io_read) << r.error().message;
  EXPECT_NE(r.error().message.find("truncated"), std::string::npos) << r.error().message;
  EXPECT_LT(s, 5.0) << "the loader took " << s << " s: it must not touch a table the file cannot hold";

  write_claiming_header(path("channels.exr"), 300);
  const auto c = load_lut(path("channels.exr"));
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, ErrorCode::invalid_data) << c.error().message;
  EXPECT_NE(c.error().message.find("300 channels"), std::string::npos) << c.error().message;
}

// Found by fuzz_lut_file: the loader quotes the file's strings, and a parameterisation attribute
// with a newline split the message over two lines (the CLIs print it as is).  Likewise a JSON key
// or type string with a control character.
TEST_F(HostileLut, MessagesQuotingFileStringsStayOneLine) {
  write_claiming_header(path("param.exr"), 1, "point-tail-v2\nrm -rf /\r\n");
  const auto r = load_lut(path("param.exr"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::invalid_data) << r.error().message;
  EXPECT_TRUE(one_line(r.error().message)) << r.error().message;
  expect_rejected("{\"polyvol_medium\": 1, \"bad\\nkey\": 0}", "medium.bad\\nkey");
  expect_rejected("{\"polyvol_medium\": 1, \"absorption\": [0, 0, 0], \"terms\": [{\"type\": \"hg\\u0000\\r\", "
                  "\"sigma_s\": [1, 1, 1]}]}",
                  "terms[0].type");
}

// Found by fuzz_lut_file (a 10 s timeout): OpenEXR reads a "float" attribute as 4 bytes whatever
// its declared size, so a header declaring 260 made OpenEXR's walk of the attributes and the
// pre-check's part ways, and OpenEXR then zero-filled a string of garbage length.  The pre-check
// now rejects sizes that disagree with a fixed-size type (and malformed chlist/preview values).
TEST_F(HostileLut, AttributeSizesThatOpenExrIgnoresAreRejected) {
  std::string b = valid_file();
  const std::string key("pixelAspectRatio\0float\0", 23);
  const std::size_t at = b.find(key);
  ASSERT_NE(at, std::string::npos);
  b[at + key.size()] = 0;  // size 4 → 256 (little-endian 00 01 00 00)
  b[at + key.size() + 1] = 1;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = load_lut_from_memory(b, "size.exr");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("pixelAspectRatio"), std::string::npos) << r.error().message;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}

// ---- CLI value parsers -------------------------------------------------------------------------

TEST(HostileCliValues, SizeParser) {
  const auto ok = cli::parse_size("512x256", 8, 16384);
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(ok.value(), (std::pair<int, int>{512, 256}));
  EXPECT_EQ(cli::parse_size("0008x16384", 8, 16384).value(), (std::pair<int, int>{8, 16384}));
  for (const char* bad : {"", "x", "8", "8x", "x8", "8x8x8", "+8x8", "-8x8", " 8x8", "8x8 ", "8X8", "0x8x8", "8x0x10",
                          "99999999999x8", "8x1e3", "8.0x8"}) {
    SCOPED_TRACE(bad);
    const auto r = cli::parse_size(bad, 8, 16384);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message, "'" + std::string(bad) + "': must be NXxNZ with two integers, e.g. 512x256");
  }
  for (const char* range : {"7x8", "8x7", "16385x8", "0x0"}) {
    const auto r = cli::parse_size(range, 8, 16384);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message, "'" + std::string(range) + "': each side must lie in [8, 16384]");
  }
  const auto nl = cli::parse_size("8\nx8", 8, 16384);
  ASSERT_FALSE(nl.ok());
  EXPECT_TRUE(one_line(nl.error().message));
}

TEST(HostileCliValues, ChoiceParser) {
  static constexpr std::string_view choices[] = {"point", "spot-fixed", "all"};
  EXPECT_EQ(cli::parse_choice("spot-fixed", choices).value(), 1);
  const auto r = cli::parse_choice(std::string_view("all\0", 4), choices);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "'all ': must be point, spot-fixed or all");
  static constexpr std::string_view two[] = {"f32", "f16"};
  EXPECT_EQ(cli::parse_choice("F32", two).error().message, "'F32': must be f32 or f16");
}

}  // namespace
}  // namespace media
