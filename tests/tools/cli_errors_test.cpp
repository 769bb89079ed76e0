// SPDX-License-Identifier: Apache-2.0
// Every polyvol CLI on hostile input: missing or unreadable files, corrupt or truncated
// EXR / JSON / CSV, bad flag values and unwritable outputs must give a non-zero exit status,
// exactly one line on stderr that starts with the tool's name and names the problem, and no
// output or temporary file left behind.  One TEST per family of cases; each case runs in a fresh
// working directory (polyvol-preview's default output goes to the current directory), whose
// contents are compared before and after.  The executables come from polyvol_test_runs_clis
// (tests/CMakeLists.txt: POLYVOL_<TOOL>_PATH); a tool that this build does not make is skipped.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "media/lut/lut_file.h"
#include "media/io/medium_json.h"
#include "media/presets.h"
#include "test_util.h"

namespace media {
namespace {

namespace fs = std::filesystem;

// Each tool's path, or nullptr where this build does not make it (polyvol_test_runs_clis).
constexpr const char* bake = POLYVOL_BAKE_PATH;
constexpr const char* fit = POLYVOL_FIT_PATH;
constexpr const char* media_exe = POLYVOL_MEDIA_PATH;
constexpr const char* preview = POLYVOL_PREVIEW_PATH;
constexpr const char* shadergen = POLYVOL_SHADERGEN_PATH;
constexpr const char* render = POLYVOL_RENDER_PATH;

using test::read_bytes;
using test::shell_quote;
using test::write_bytes;

// Every path under `dir`, recursively (so temporaries inside sub-folders count too).
std::set<std::string> tree(const fs::path& dir) {
  std::set<std::string> s;
  for (const auto& e : fs::recursive_directory_iterator(dir)) s.insert(fs::relative(e.path(), dir).string());
  return s;
}

struct Case {
  const char* exe;  // may be null: the tool is not built
  std::string tool;
  std::vector<std::string> args;
  std::string expect;  // a substring the stderr line must contain (the problem named)
};

class CliErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("polyvol_cli_errors_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(work());
    make_inputs();
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(work() / "ro", fs::perms::owner_all, ec);
    fs::remove_all(root_, ec);
  }
  fs::path work() const { return root_ / "work"; }
  std::string w(const std::string& name) const { return (work() / name).string(); }

  // The inputs every family draws on, all inside work/.
  void make_inputs() {
    write_bytes(work() / "fog.json", to_json(*presets::by_name("fog")));
    const std::string fog = read_bytes(work() / "fog.json");
    write_bytes(work() / "truncated.json", fog.substr(0, fog.size() / 2));
    write_bytes(work() / "garbage.bin", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\xff\xfe", 18));
    write_bytes(work() / "empty", "");
    write_bytes(work() / "deep.json", "{\"polyvol_medium\": " + std::string(200000, '[') + std::string(200000, ']') + "}");
    write_bytes(work() / "bad_g.json", "{\"polyvol_medium\": 1, \"absorption\": [0, 0, 0], \"terms\": [{\"type\": "
                                       "\"henyey_greenstein\", \"sigma_s\": [0.1, 0.1, 0.1], \"g\": 1.5}]}");
    LutOptions o;
    o.nx = 8;
    o.nz = 8;
    o.threads = 1;
    ASSERT_TRUE(save_lut(MediumLut::build(*presets::by_name("fog"), o), w("good.exr"), {0.5, 10}).ok());
    const std::string exr = read_bytes(work() / "good.exr");
    write_bytes(work() / "truncated.exr", exr.substr(0, exr.size() * 3 / 4));
    write_bytes(work() / "header_only.exr", exr.substr(0, 300));
    std::string flipped = exr;
    for (std::size_t i = 40; i < 200; i += 7) flipped[i] = char(flipped[i] ^ 0x5a);
    write_bytes(work() / "corrupt.exr", flipped);
    std::string rows = "theta_deg,value\n";
    for (int i = 0; i <= 8; ++i) rows += std::to_string(i * 22.5) + "," + std::to_string(1.0 / (1 + i)) + "\n";
    write_bytes(work() / "good.csv", rows);
    write_bytes(work() / "truncated.csv", rows.substr(0, rows.size() / 2));
    write_bytes(work() / "nul.csv", std::string("mu,value\n-1,1\n-0.5,1") + '\0' + "2\n");
    write_bytes(work() / "bad_header.csv", "angle,value\n" + rows.substr(16));
    write_bytes(work() / "nan.csv", "mu,value\n-1,nan\n");
    fs::create_directories(work() / "adir");
    write_bytes(work() / "afile", "x");
    fs::create_directories(work() / "ro");
  }

  struct Run {
    int status = -1;
    std::string out, err;
  };
  Run run(const Case& c) const {
    std::string cmd = "cd " + shell_quote(work().string()) + " && " + shell_quote(c.exe);
    for (const std::string& a : c.args) cmd += " " + shell_quote(a);
    const fs::path out = root_ / "stdout", err = root_ / "stderr";
    cmd += " >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string()) + " </dev/null";
    const int s = std::system(cmd.c_str());
    Run r;
    r.status = WIFEXITED(s) ? WEXITSTATUS(s) : 128 + (WIFSIGNALED(s) ? WTERMSIG(s) : 0);
    r.out = read_bytes(out);
    r.err = read_bytes(err);
    return r;
  }

  // Runs every case and checks the contract; returns how many ran (tools not built are skipped).
  int check_all(const std::vector<Case>& cases) {
    int ran = 0;
    for (const Case& c : cases) {
      if (!c.exe) continue;
      ++ran;
      std::string joined = c.tool;
      for (const std::string& a : c.args) joined += " " + (a.size() > 60 ? a.substr(0, 60) + "..." : a);
      SCOPED_TRACE(joined);
      const std::set<std::string> before = tree(work());
      const Run r = run(c);
      EXPECT_NE(r.status, 0);
      EXPECT_LT(r.status, 128) << "killed by a signal (crash)";
      std::vector<std::string> lines;
      std::istringstream in(r.err);
      for (std::string l; std::getline(in, l);) lines.push_back(l);
      if (lines.size() != 1) {
        ADD_FAILURE() << "stderr must be exactly one line:\n" << r.err;
        continue;
      }
      EXPECT_EQ(lines[0].rfind(c.tool + ": ", 0), 0u) << lines[0];
      EXPECT_NE(lines[0].find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << lines[0];
      EXPECT_EQ(tree(work()), before) << "the run created or removed files";
    }
    return ran;
  }

  fs::path root_;
};

TEST_F(CliErrors, MissingAndUnreadableInputs) {
  std::vector<Case> cases = {
      {bake, "polyvol-bake", {"--medium", w("missing.json"), "--out", w("o.exr")}, "missing.json"},
      {bake, "polyvol-bake", {"--medium", w("adir"), "--out", w("o.exr")}, "Is a directory"},
      {bake, "polyvol-bake", {"--check", w("missing.exr")}, "missing.exr"},
      {bake, "polyvol-bake", {"--check", w("adir")}, "Is a directory"},
      {fit, "polyvol-fit", {"--csv", w("missing.csv")}, "missing.csv"},
      {fit, "polyvol-fit", {"--csv", w("adir")}, "Is a directory"},
      {media_exe, "polyvol-media", {"--medium", w("missing.json")}, "missing.json"},
      {media_exe, "polyvol-media", {"--medium", w("adir")}, "Is a directory"},
      {preview, "polyvol-preview", {"--medium", w("missing.json")}, "missing.json"},
      {preview, "polyvol-preview", {"--medium", w("adir")}, "Is a directory"},
      {shadergen, "polyvol-shadergen", {"--medium", w("missing.json"), "--out", w("o.glsl")}, "missing.json"},
      // polyvol-render resolves --medium with the shared front end too (cli_common.h): a folder
      // is reported as the file system's error, not as an unknown preset name.
      {render, "polyvol-render", {"--medium", w("missing.json"), "--out", w("r")}, "missing.json"},
      {render, "polyvol-render", {"--medium", w("adir"), "--out", w("r")}, "Is a directory"},
  };
  if (::geteuid() != 0) {  // root reads mode-000 files
    write_bytes(work() / "locked.json", read_bytes(work() / "fog.json"));
    fs::permissions(work() / "locked.json", fs::perms::none);
    cases.push_back({media_exe, "polyvol-media", {"--medium", w("locked.json")}, "locked.json"});
    cases.push_back({bake, "polyvol-bake", {"--medium", w("locked.json"), "--out", w("o.exr")}, "locked.json"});
  }
  EXPECT_GT(check_all(cases), 0) << "no CLI of these cases was built";
}

TEST_F(CliErrors, CorruptOrTruncatedFiles) {
  const std::vector<Case> cases = {
      {bake, "polyvol-bake", {"--check", w("truncated.exr")}, "truncated.exr"},
      {bake, "polyvol-bake", {"--check", w("header_only.exr")}, "header_only.exr"},
      {bake, "polyvol-bake", {"--check", w("corrupt.exr")}, "corrupt.exr"},
      {bake, "polyvol-bake", {"--check", w("garbage.bin")}, "not an OpenEXR file"},
      {bake, "polyvol-bake", {"--check", w("empty")}, "not an OpenEXR file"},
      {bake, "polyvol-bake", {"--check", w("fog.json")}, "not an OpenEXR file"},
      {bake, "polyvol-bake", {"--medium", w("truncated.json"), "--out", w("o.exr")}, "parse error"},
      {bake, "polyvol-bake", {"--medium", w("deep.json"), "--out", w("o.exr")}, "polyvol_medium"},
      {bake, "polyvol-bake", {"--medium", w("bad_g.json"), "--out", w("o.exr")}, "terms[0]"},
      {fit, "polyvol-fit", {"--csv", w("truncated.csv")}, "truncated.csv:"},  // cut mid-line
      {fit, "polyvol-fit", {"--csv", w("nul.csv")}, "not a number"},
      {fit, "polyvol-fit", {"--csv", w("bad_header.csv")}, "header must be"},
      {fit, "polyvol-fit", {"--csv", w("nan.csv")}, "non-finite"},
      {fit, "polyvol-fit", {"--csv", w("garbage.bin")}, "garbage.bin"},
      {fit, "polyvol-fit", {"--csv", w("empty")}, "empty file"},
      {media_exe, "polyvol-media", {"--medium", w("truncated.json")}, "parse error"},
      {media_exe, "polyvol-media", {"--medium", w("deep.json")}, "polyvol_medium"},
      {media_exe, "polyvol-media", {"--medium", w("garbage.bin")}, "parse error"},
      {media_exe, "polyvol-media", {"--medium", w("empty")}, "parse error"},
      {preview, "polyvol-preview", {"--medium", w("bad_g.json")}, "terms[0]"},
      {preview, "polyvol-preview", {"--medium", w("deep.json")}, "polyvol_medium"},
      {shadergen, "polyvol-shadergen", {"--medium", w("truncated.json"), "--out", w("o.glsl")}, "parse error"},
      {shadergen, "polyvol-shadergen", {"--medium", w("deep.json"), "--out", w("o.glsl")}, "polyvol_medium"},
      {render, "polyvol-render", {"--medium", w("truncated.json"), "--out", w("r")}, "parse error"},
      {render, "polyvol-render", {"--medium", w("garbage.bin"), "--out", w("r")}, "parse error"},
  };
  EXPECT_GT(check_all(cases), 0) << "no CLI of these cases was built";
}

TEST_F(CliErrors, BadFlagValues) {
  const std::string out = w("o.exr");
  const std::vector<Case> cases = {
      {bake, "polyvol-bake", {"--medium", "fog", "--out", out, "--size", "8x8x8"}, "--size"},
      {bake, "polyvol-bake", {"--medium", "fog", "--out", out, "--size", "4x4"}, "--size"},
      {bake, "polyvol-bake", {"--medium", "fog", "--out", out, "--precision", "f64"}, "--precision"},
      {bake, "polyvol-bake", {"--medium", "fog", "--out", out, "--tables", "spots"}, "--tables"},
      {bake, "polyvol-bake", {"--medium", "fog", "--out", out, "--threads", "many"}, "--threads"},
      {bake, "polyvol-bake", {"--medium", "fog", "--out", out, "--samples", "-1"}, "--samples"},
      {bake, "polyvol-bake", {"--medium", "no-such-preset", "--out", out}, "no-such-preset"},
      {bake, "polyvol-bake", {"--bogus"}, "--bogus"},
      {fit, "polyvol-fit", {"--csv", w("good.csv"), "--lobes", "9"}, "--lobes"},
      {fit, "polyvol-fit", {"--csv", w("good.csv"), "--starts", "0"}, "--starts"},
      {fit, "polyvol-fit", {"--csv", w("good.csv"), "--model", "spline"}, "--model"},
      {fit, "polyvol-fit", {"--mie-diameter", "nan"}, "--mie-diameter"},
      {fit, "polyvol-fit", {"--mie-diameter", "-1"}, "--mie-diameter"},
      {fit, "polyvol-fit", {"--mie-diameter", "10", "--mie-distribution", "weibull"}, "--mie-distribution"},
      {fit, "polyvol-fit", {"--csv", w("good.csv"), "--mie-diameter", "10"}, "--csv"},
      {fit, "polyvol-fit", {}, "need --csv"},
      {media_exe, "polyvol-media", {"--depth", "nan"}, "--depth"},
      {media_exe, "polyvol-media", {"--depth", "-1"}, "--depth"},
      {media_exe, "polyvol-media", {"--depth", "1e999"}, "--depth"},
      {media_exe, "polyvol-media", {"--depth", "abc"}, "--depth"},
      {media_exe, "polyvol-media", {"--medium", "no-such-preset"}, "no-such-preset"},
      {media_exe, "polyvol-media", {"--json", w("x.json")}, "--json needs --medium"},
      {media_exe, "polyvol-media", {"--bogus"}, "--bogus"},
      {preview, "polyvol-preview", {"--exposure", "nan"}, "--exposure"},
      {preview, "polyvol-preview", {"--exposure", "inf"}, "--exposure"},
      {preview, "polyvol-preview", {"--width", "5"}, "--width"},
      {preview, "polyvol-preview", {"--height", "tall"}, "--height"},
      {preview, "polyvol-preview", {"--table-x", "99999"}, "--table-x"},
      {shadergen, "polyvol-shadergen", {"--medium", "fog", "--out", w("o.glsl"), "--lut-size", "3x3"}, "--lut-size"},
      {shadergen, "polyvol-shadergen", {"--medium", "fog", "--out", w("o.glsl"), "--prefix", "1bad"}, "prefix"},
  };
  EXPECT_GT(check_all(cases), 0) << "no CLI of these cases was built";
}

TEST_F(CliErrors, UnwritableOutputs) {
  const std::string fast_preview[] = {"--width", "16", "--height", "16", "--table-x", "8", "--table-z", "8"};
  auto pv = [&](const std::string& out) {
    std::vector<std::string> a(std::begin(fast_preview), std::end(fast_preview));
    a.push_back("--out");
    a.push_back(out);
    return a;
  };
  const std::string mie[] = {"--mie-diameter", "10", "--mie-angles", "16", "--starts", "1"};
  auto ft = [&](const std::string& opt, const std::string& out) {
    std::vector<std::string> a(std::begin(mie), std::end(mie));
    a.push_back(opt);
    a.push_back(out);
    return a;
  };
  std::vector<std::string> dests = {w("missing/dir/o"), w("adir"), w("afile/o")};
  if (::geteuid() != 0) {  // root writes into read-only folders
    fs::permissions(work() / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    dests.push_back(w("ro/o"));
  }
  std::vector<Case> cases;
  for (const std::string& d : dests) {
    const std::string why = d == w("adir") ? "directory" : d;  // the message names the path
    cases.push_back({bake, "polyvol-bake", {"--medium", "fog", "--out", d, "--size", "8x8", "--samples", "10"}, why});
    cases.push_back({fit, "polyvol-fit", ft("--out", d), why});
    cases.push_back({fit, "polyvol-fit", ft("--curve-out", d), why});
    cases.push_back({media_exe, "polyvol-media", {"--medium", "fog", "--json", d}, why});
    cases.push_back({preview, "polyvol-preview", pv(d), why});
    cases.push_back({shadergen, "polyvol-shadergen", {"--medium", "fog", "--out", d}, why});
  }
  EXPECT_GT(check_all(cases), 0) << "no CLI of these cases was built";
}

// An output that names an input (through any spelling or link) is refused before any work, and
// the input is left as it was.
TEST_F(CliErrors, AnOutputOverAnInputIsRefused) {
  fs::create_symlink("fog.json", work() / "fog_link.json");
  const std::string fog = read_bytes(work() / "fog.json"), csv = read_bytes(work() / "good.csv");
  const std::string fast_preview[] = {"--width", "16", "--height", "16", "--table-x", "8", "--table-z", "8"};
  std::vector<std::string> pv(std::begin(fast_preview), std::end(fast_preview));
  pv.insert(pv.end(), {"--medium", w("fog.json"), "--out", "fog_link.json"});
  const std::vector<Case> cases = {
      {bake, "polyvol-bake", {"--medium", w("fog.json"), "--out", w("fog.json"), "--size", "8x8", "--samples", "10"},
       "same file"},
      {bake, "polyvol-bake", {"--medium", w("fog.json"), "--out", "./fog_link.json", "--size", "8x8"}, "same file"},
      {shadergen, "polyvol-shadergen", {"--medium", "fog.json", "--out", w("adir/../fog.json")}, "same file"},
      {preview, "polyvol-preview", pv, "same file"},
      {fit, "polyvol-fit", {"--csv", w("good.csv"), "--starts", "1", "--out", "good.csv"}, "same file"},
      {fit, "polyvol-fit", {"--csv", "good.csv", "--starts", "1", "--curve-out", w("good.csv")}, "same file"},
      {fit, "polyvol-fit", {"--csv", "good.csv", "--starts", "1", "--out", "x.json", "--curve-out", w("x.json")},
       "same file"},
  };
  EXPECT_GT(check_all(cases), 0) << "no CLI of these cases was built";
  EXPECT_EQ(read_bytes(work() / "fog.json"), fog);
  EXPECT_EQ(read_bytes(work() / "good.csv"), csv);
}

// User text with control characters still gives one line; an empty --check names --check.
TEST_F(CliErrors, MessagesStayOnOneLine) {
  const std::vector<Case> cases = {
      {media_exe, "polyvol-media", {"--medium", "no\nsuch"}, "no"},
      {preview, "polyvol-preview", {"--medium", "two\nlines.json"}, "two"},
      {fit, "polyvol-fit", {"--csv", "two\nlines.csv"}, "two"},
      {bake, "polyvol-bake", {"--medium", "a\nb", "--out", w("o.exr")}, "a"},
      {shadergen, "polyvol-shadergen", {"--medium", "a\r\nb", "--out", w("o.glsl")}, "a"},
      {bake, "polyvol-bake", {"--check", ""}, "--check"},
  };
  EXPECT_GT(check_all(cases), 0) << "no CLI of these cases was built";
  if (bake) {
    const Run r = run({bake, "polyvol-bake", {"--check", ""}, ""});
    EXPECT_EQ(r.err.find("--medium is required"), std::string::npos) << r.err;
  }
}

// Endless inputs stop at the reader's cap, with a message, instead of growing memory; a file
// over the cap is refused from its size (a sparse file: nothing is read).  /dev/zero as a LUT
// reaches the same refusal after the LUT cap, 512 MiB (seconds): tested through its size here.
TEST_F(CliErrors, EndlessInputsAreRefusedAtTheCap) {
  write_bytes(work() / "huge.exr", "");
  fs::resize_file(work() / "huge.exr", lut_file_max_bytes + 1);
  const std::vector<Case> cases = {
      {media_exe, "polyvol-media", {"--medium", "/dev/zero"}, "limit"},
      {bake, "polyvol-bake", {"--check", w("huge.exr")}, "limit"},
      {fit, "polyvol-fit", {"--csv", "/dev/zero"}, "limit"},
  };
  EXPECT_GT(check_all(cases), 0) << "no CLI of these cases was built";
}

// A device node at the output path is written through, never replaced by a regular file: a full
// device gives the system's reason in one line (libpng's own messages included), a null device
// takes the output.  Private nodes in the work folder (mknod needs root).
TEST_F(CliErrors, DevicesAtTheOutputAreWrittenThrough) {
  // Without CAP_MKNOD (not root) the system's own /dev/full and /dev/null: a regression could then
  // not replace them either (no write access to /dev).
  fs::path full = work() / "full", null = work() / "null";
  if (::mknod(full.c_str(), S_IFCHR | 0600, ::makedev(1, 7)) != 0) full = "/dev/full";
  if (::mknod(null.c_str(), S_IFCHR | 0600, ::makedev(1, 3)) != 0) null = "/dev/null";
  const std::string nospace = std::strerror(ENOSPC);
  const std::vector<Case> cases = {
      {media_exe, "polyvol-media", {"--medium", "fog", "--json", full.string()}, nospace},
      {preview, "polyvol-preview", {"--width", "16", "--height", "16", "--table-x", "8", "--table-z", "8", "--out", full.string()},
       nospace},
      {shadergen, "polyvol-shadergen", {"--medium", "fog", "--out", full.string()}, nospace},
      {bake, "polyvol-bake", {"--medium", "fog", "--out", full.string(), "--size", "8x8", "--samples", "10", "--max-error", "100"},
       nospace},  // an 8 x 8 table measures ~3: the case is about the full device, not the bound
      {fit, "polyvol-fit", {"--csv", "good.csv", "--starts", "1", "--out", full.string()}, nospace},
  };
  EXPECT_GT(check_all(cases), 0) << "no CLI of these cases was built";
  if (media_exe) {
    const Run r = run({media_exe, "polyvol-media", {"--medium", "fog", "--json", null.string()}, ""});
    EXPECT_EQ(r.status, 0) << r.err;
  }
  if (preview) {
    const Run r = run({preview, "polyvol-preview",
                       {"--width", "16", "--height", "16", "--table-x", "8", "--table-z", "8", "--out", null.string()}, ""});
    EXPECT_EQ(r.status, 0) << r.err;
  }
  EXPECT_TRUE(fs::is_character_file(full));
  EXPECT_TRUE(fs::is_character_file(null));
}

// A valid 250-byte file name (NAME_MAX is 255) is writable: the temporary's name is shortened.
TEST_F(CliErrors, ALongFileNameIsWritable) {
  ASSERT_NE(media_exe, nullptr) << "polyvol-media was not built";
  const std::string name(250, 'n');
  const Run r = run({media_exe, "polyvol-media", {"--medium", "fog", "--json", name}, ""});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(load_medium(w(name)).ok());
}

// ---- polyvol-fit: options that mean nothing together, the solver's log, the default density ----

// The Mie curve of 2 µm droplets, coarse and with few starts so each run takes ~0.02 s.
std::vector<std::string> quick_fit(std::vector<std::string> extra) {
  std::vector<std::string> a = {"--mie-diameter", "2", "--mie-angles", "91", "--starts", "1"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

TEST_F(CliErrors, FitRefusesOptionsThatConflict) {
  // HG + Draine is one HG and one Draine term: a lobe count means nothing there.
  std::vector<Case> cases = {
      {fit, "polyvol-fit", quick_fit({"--model", "hg-draine", "--lobes", "3"}), "--lobes"},
      {fit, "polyvol-fit", quick_fit({"--hg-draine", "--lobes", "2"}), "--lobes"},
      {fit, "polyvol-fit", quick_fit({"--model", "hg", "--hg-draine"}), "--hg-draine"},
      {fit, "polyvol-fit", quick_fit({"--visibility", "100", "--sigma-s", "1", "1", "1"}), "--visibility"},
      {fit, "polyvol-fit", quick_fit({"--visibility", "0"}), "--visibility"},
      {fit, "polyvol-fit", quick_fit({"--visibility", "-5"}), "--visibility"},
      {fit, "polyvol-fit", quick_fit({"--visibility", "nan"}), "--visibility"},
      {fit, "polyvol-fit", quick_fit({"--visibility", "inf"}), "--visibility"},
      {fit, "polyvol-fit", quick_fit({"--sigma-s", "1", "nan", "1"}), "--sigma-s"},
      {fit, "polyvol-fit", quick_fit({"--sigma-s", "0", "0", "0"}), "--sigma-s"},
  };
  EXPECT_GT(check_all(cases), 0) << "polyvol-fit was not built";
}

TEST_F(CliErrors, FitKeepsTheSolverLogOffTheTerminal) {
  ASSERT_NE(fit, nullptr) << "polyvol-fit was not built (POLYVOL_FIT, Ceres)";
  // 20 HG + Draine starts from random seeds: some trial steps leave the finite range (a logit of
  // -1e3 saturates the Draine weight), which Ceres used to report on stderr as pages of
  // "Error in evaluating the ResidualBlock" through glog.  A successful fit prints nothing there.
  const std::vector<std::string> models[] = {{"--model", "hg-draine"}, {"--model", "hg", "--lobes", "4"}};
  for (const std::vector<std::string>& model : models) {
    SCOPED_TRACE(model[1]);
    std::vector<std::string> a = {"--mie-diameter", "2", "--mie-angles", "91", "--starts", "20"};
    a.insert(a.end(), model.begin(), model.end());
    const Run r = run({fit, "polyvol-fit", a, ""});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
  }
}

TEST_F(CliErrors, FitWritesAPhysicalDensity) {
  ASSERT_NE(fit, nullptr) << "polyvol-fit was not built (POLYVOL_FIT, Ceres)";
  // Koschmieder (media/artist.h): a grey, non-absorbing medium of visibility V has
  // σ_s = σ_t = 3.912 / V in every channel.  The default is V = 250 world units; the JSON keeps
  // 17 digits, so the sum over the lobes matches to rounding (1e-12 allows for the lobe split).
  struct Want {
    std::vector<std::string> args;
    Rgb sigma_s;
    std::string visibility;  // as the report prints it
  };
  const std::vector<Want> wants = {
      {{}, Rgb(3.912 / 250.0), "visibility         250"},
      {{"--visibility", "1000"}, Rgb(3.912 / 1000.0), "visibility         1000"},
      {{"--sigma-s", "0.1", "0.2", "0.4"}, Rgb(0.1, 0.2, 0.4),
       "visibility         20.2505"},  // 3.912 / lum(σ_s), lum = Rec. 709 luminance
  };
  for (const Want& want : wants) {
    std::vector<std::string> a = quick_fit(want.args);
    a.push_back("--out");
    a.push_back(w("m.json"));
    SCOPED_TRACE(a.back());
    const Run r = run({fit, "polyvol-fit", a, ""});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto m = load_medium(w("m.json"));
    ASSERT_TRUE(m.ok()) << m.error().message;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m.value().sigma_s()[c], want.sigma_s[c], 1e-12 * want.sigma_s[c]);
    EXPECT_NE(r.out.find(want.visibility), std::string::npos) << r.out;
  }
  // The defaults are in --help.
  const Run h = run({fit, "polyvol-fit", {"--help"}, ""});
  EXPECT_NE(h.out.find("--visibility"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("default 250"), std::string::npos) << h.out;
}

}  // namespace
}  // namespace media
