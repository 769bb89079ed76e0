// SPDX-License-Identifier: Apache-2.0
// The polyvol-bake CLI (src/tools/bake_main.cpp) as a process: --help, a tiny bake and its --check,
// a stored bound that is too small, unmeasured or too inaccurate tables refused, and bad input
// failing with one line on stderr and no output.  It runs the built polyvol-bake
// (POLYVOL_BAKE_PATH, polyvol_test_runs_clis in tests/CMakeLists.txt); without it the tests fail.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "lut_file_fixture.h"
#include "media/tables/error_model.h"
#include "media/lut/lut_file.h"
#include "media/io/medium_json.h"
#include "test_util.h"

namespace media {
namespace {

namespace fs = std::filesystem;

constexpr const char* bake_exe = POLYVOL_BAKE_PATH;  // nullptr where the tool is not built

using test::contains;
using test::entries;
using test::LutFile;
using test::read_bytes;
using test::shell_quote;
using test::small_lut;
using test::two_term_medium;
using test::write_bytes;

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

class BakeCli : public LutFile {
 protected:
  void SetUp() override {
    if (!bake_exe) FAIL() << "POLYVOL_BAKE_EXE is not defined (built without POLYVOL_TOOLS)";
    LutFile::SetUp();
    io_ = fs::temp_directory_path() / ("polyvol_lut_test_io_" + std::to_string(::getpid()));
    fs::create_directories(io_);
  }
  void TearDown() override {
    if (!bake_exe) return;
    LutFile::TearDown();
    std::error_code ec;
    fs::remove_all(io_, ec);
  }
  struct Run {
    int status = -1;
    std::string out, err;
  };
  Run run(const std::vector<std::string>& args) const {
    std::string cmd = shell_quote(bake_exe);
    for (const std::string& a : args) {
      cmd += ' ';
      cmd += shell_quote(a);
    }
    const std::string out = (io_ / "stdout").string(), err = (io_ / "stderr").string();
    cmd.append(" >").append(shell_quote(out)).append(" 2>").append(shell_quote(err)).append(" </dev/null");
    const int s = std::system(cmd.c_str());
    Run r;
    r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
    r.out = read_bytes(out);
    r.err = read_bytes(err);
    return r;
  }

  fs::path io_;
};

TEST_F(BakeCli, HelpExitsZero) {
  const Run r = run({"--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_TRUE(contains(r.out, "polyvol-bake")) << r.out;
  EXPECT_TRUE(contains(r.out, "--medium")) << r.out;
  EXPECT_TRUE(contains(r.out, "--check")) << r.out;
}

TEST_F(BakeCli, TinyBakeThenCheck) {
  const Run b = run({"--medium", "fog", "--out", path("fog.exr"), "--size", "16x12", "--tables", "point", "--samples",
                     "100", "--threads", "2"});
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_TRUE(contains(b.out, "error bound")) << b.out;
  const auto l = load_lut(path("fog.exr"));
  ASSERT_TRUE(l.ok()) << l.error().message;
  EXPECT_EQ(l.value().lut.nx(), 16);
  EXPECT_EQ(l.value().lut.nz(), 12);
  EXPECT_EQ(l.value().lut.layers(), 1);
  EXPECT_EQ(l.value().lut.precision(), LutPrecision::f32);
  EXPECT_EQ(l.value().lut.medium().name(), "fog");
  EXPECT_EQ(l.value().info.error_samples, 100);
  EXPECT_GT(l.value().info.error_bound, 0.0);
  // The stored bound is the error model's value for the stored table.
  EXPECT_EQ(l.value().info.error_bound, measure_point_lut_error(l.value().lut, 100, lut_error_seed));
  const Run c = run({"--check", path("fog.exr")});
  EXPECT_EQ(c.status, 0) << c.err;
  EXPECT_TRUE(contains(c.out, ": ok")) << c.out;
  EXPECT_EQ(entries(dir_), std::set<std::string>{"fog.exr"});

  // A JSON medium, f16, all layers.
  ASSERT_TRUE(save_medium(two_term_medium(), path("m.json")).ok());
  const Run b2 = run({"--medium", path("m.json"), "--out", path("m.exr"), "--size", "16x16", "--precision", "f16",
                      "--tables", "all", "--samples", "50", "-q"});
  ASSERT_EQ(b2.status, 0) << b2.err;
  const auto l2 = load_lut(path("m.exr"));
  ASSERT_TRUE(l2.ok()) << l2.error().message;
  EXPECT_EQ(l2.value().lut.layers(), 3);
  EXPECT_EQ(l2.value().lut.precision(), LutPrecision::f16);
  EXPECT_EQ(to_json(l2.value().lut.medium()), to_json(two_term_medium()));
  EXPECT_EQ(run({"--check", path("m.exr"), "--threads", "1"}).status, 0);
}

TEST_F(BakeCli, CheckFailsWhenTheStoredBoundIsTooSmall) {
  const MediumLut lut = small_lut(two_term_medium(), LutPrecision::f32, false);
  ASSERT_TRUE(save_lut(lut, path("lie.exr"), {1e-9, 100}).ok());
  const Run r = run({"--check", path("lie.exr")});
  EXPECT_NE(r.status, 0);
  ASSERT_EQ(lines(r.err).size(), 1u) << r.err;
  EXPECT_TRUE(contains(r.err, "polyvol-bake: ")) << r.err;
  EXPECT_TRUE(contains(r.err, "exceeds the stored bound")) << r.err;
}

// A bake stores the error it measured; with --samples 0 it measured nothing and would store a
// bound of 0 that its own --check then fails: refused (usage), nothing written.  And a bake whose
// measured error exceeds --max-error fails with the measured figure, writing nothing.  (A 16 × 12
// fog table measures ~0.8 relative error: far above 1e-3.)
TEST_F(BakeCli, RefusesUnmeasuredOrTooInaccurateTables) {
  const std::set<std::string> before = entries(dir_);
  const Run zero = run({"--medium", "fog", "--out", path("z.exr"), "--size", "16x12", "--samples", "0"});
  EXPECT_EQ(zero.status, 2) << zero.err;
  ASSERT_EQ(lines(zero.err).size(), 1u) << zero.err;
  EXPECT_TRUE(contains(zero.err, "--samples 0")) << zero.err;
  const Run coarse = run({"--medium", "fog", "--out", path("c.exr"), "--size", "16x12", "--tables", "point",
                          "--samples", "100", "--max-error", "1e-3"});
  EXPECT_EQ(coarse.status, 1) << coarse.err;
  ASSERT_EQ(lines(coarse.err).size(), 1u) << coarse.err;
  EXPECT_TRUE(contains(coarse.err, "measured error 0.")) << coarse.err;
  EXPECT_TRUE(contains(coarse.err, "--max-error 0.001")) << coarse.err;
  EXPECT_EQ(entries(dir_), before);
  // The same bake within its budget writes a file that passes its own --check.
  const Run ok = run({"--medium", "fog", "--out", path("c.exr"), "--size", "16x12", "--tables", "point", "--samples",
                      "100", "--max-error", "1"});
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_EQ(run({"--check", path("c.exr")}).status, 0);
}

TEST_F(BakeCli, BadInputFailsWithOneLineAndNoOutput) {
  write_bytes(path("broken.json"), "{ \"polyvol_medium\": 1, ");
  write_bytes(path("bad_g.json"),
              "{\"polyvol_medium\": 1, \"absorption\": [0, 0, 0], \"terms\": [{\"type\": \"henyey_greenstein\", "
              "\"sigma_s\": [0.1, 0.1, 0.1], \"g\": 1.5}]}");
  write_bytes(path("vacuum.json"), "{\"polyvol_medium\": 1, \"absorption\": [0.1, 0.1, 0.1], \"terms\": []}");
  write_bytes(path("garbage.exr"), "this is not an EXR file\n");
  fs::create_directories(path("adir"));
  const std::set<std::string> setup = entries(dir_);
  const std::string out = path("out.exr");
  const std::vector<std::vector<std::string>> cases = {
      {"--medium", "no-such-preset", "--out", out},
      {"--medium", path("broken.json"), "--out", out},
      {"--medium", path("bad_g.json"), "--out", out},
      {"--medium", path("vacuum.json"), "--out", out},
      {"--medium", "fog", "--out", out, "--size", "0x5"},
      {"--medium", "fog", "--out", out, "--size", "12"},
      {"--medium", "fog", "--out", out, "--size", "16x"},
      {"--medium", "fog", "--out", out, "--size", "16x16x16"},
      {"--medium", "fog", "--out", out, "--size", "-16x16"},
      {"--medium", "fog", "--out", out, "--size", "16x99999"},
      {"--medium", "fog", "--out", out, "--precision", "f64"},
      {"--medium", "fog", "--out", out, "--tables", "spot"},
      {"--medium", "fog", "--out", out, "--threads", "-2"},
      {"--medium", "fog", "--out", out, "--samples", "many"},
      {"--medium", "fog", "--out", path("missing/dir/out.exr"), "--size", "16x16"},
      {"--medium", "fog", "--out", path("adir"), "--size", "16x16"},
      {"--medium", "fog"},
      {"--out", out},
      {"--frobnicate"},
      {"--check", path("nothing.exr")},
      {"--check", path("garbage.exr")},
      {"--check", path("garbage.exr"), "--medium", "fog"},
  };
  for (const auto& args : cases) {
    std::string joined;
    for (const std::string& a : args) joined += a + " ";
    SCOPED_TRACE(joined);
    const Run r = run(args);
    EXPECT_NE(r.status, 0);
    const std::vector<std::string> l = lines(r.err);
    ASSERT_EQ(l.size(), 1u) << "stderr:\n" << r.err;
    EXPECT_EQ(l[0].rfind("polyvol-bake: ", 0), 0u) << l[0];
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(entries(dir_), setup) << "the run left files behind";
    EXPECT_TRUE(entries(path("adir")).empty());
  }
}

}  // namespace
}  // namespace media
