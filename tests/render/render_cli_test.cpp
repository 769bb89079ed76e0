// SPDX-License-Identifier: Apache-2.0
// polyvol-render end to end: a good run writes every file with a complete report; bad inputs
// exit non-zero with exactly one line on stderr, nothing on stdout and no file in --out.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

#include <array>
#include <chrono>
#include <set>
#include <thread>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "image.h"

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int code = -1;
  std::string out, err;
};

CliRun run_cli(const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / ("polyvol_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string o = (dir / "stdout").string(), e = (dir / "stderr").string();
  const std::string cmd = std::string(POLYVOL_RENDER_EXE) + " " + args + " >" + o + " 2>" + e;
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  auto slurp = [](const std::string& p) {
    std::ifstream f(p);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  r.out = slurp(o);
  r.err = slurp(e);
  fs::remove_all(dir);
  return r;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("polyvol_render_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(RenderCli, GoodRunWritesEveryFileAndTheReport) {
  const fs::path d = fresh_dir("good");
  const CliRun r = run_cli("--scene street --light omni --medium fog --size 64x36 --lut-size 128x32 --reference "
                    "--raymarch 32 --validation --json --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"noscatter.png", "inscatter.png", "final.png", "inscatter.exr", "final.exr", "noscatter.exr",
                        "reference.png", "reference.exr", "raymarch.png", "raymarch.exr", "report.json"}) {
    EXPECT_TRUE(fs::exists(d / f)) << f;
    EXPECT_GT(fs::file_size(d / f), 0u) << f;
  }
  for (const auto& e : fs::directory_iterator(d)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "left over: " << e.path();
  }
  std::ifstream jf(d / "report.json");
  const nlohmann::json j = nlohmann::json::parse(jf);
  EXPECT_EQ(nlohmann::json::parse(r.out), j);  // --json prints the same report
  EXPECT_EQ(j["scene"], "street");
  EXPECT_EQ(j["light"], "omni");
  EXPECT_EQ(j["size"][0], 64);
  EXPECT_TRUE(j["gpu_ms"].is_object());
  EXPECT_TRUE(j["gpu_ms"].contains("volume_accumulation"));
  EXPECT_TRUE(j["reference"]["psnr_db"].is_number());
  EXPECT_TRUE(j["reference"]["relative_rmse"].is_number());
  EXPECT_TRUE(j["raymarch"]["error"]["relative_rmse"].is_number());
  EXPECT_TRUE(j["validation_messages"].empty());
  const auto img = media::render::read_exr((d / "inscatter.exr").string());
  ASSERT_TRUE(img) << img.error().message;
  EXPECT_EQ(img.value().width, 64);
  EXPECT_EQ(img.value().height, 36);
  fs::remove_all(d);
}

// Names of the entries of `dir` that contain ".tmp-" (temporaries, staging folders).
std::set<std::string> temporaries_in(const fs::path& dir) {
  std::set<std::string> s;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp-") != std::string::npos) s.insert(e.path().filename().string());
  }
  return s;
}

// A render's files appear as one set: a render killed while it works leaves no --out (its
// staging folder is removed by the next run), and a render into a folder that holds an earlier
// render replaces that set whole — no file of the earlier one (raymarch.*) stays beside it.
TEST(RenderCli, OutputsAppearAsOneSet) {
  const fs::path parent = fresh_dir("set");
  fs::create_directories(parent);
  const fs::path d = parent / "out";
  const std::string small = "--scene street --light omni --medium fog --size 32x18 --lut-size 32x8 ";
  // 1. Killed once its staging folder exists (before any image is made).
  const pid_t child = ::fork();
  if (child == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execl(POLYVOL_RENDER_EXE, POLYVOL_RENDER_EXE, "--scene", "street", "--light", "omni", "--reference", "--size",
            "320x180", "--out", d.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  bool staged = false;
  for (int i = 0; i < 2000 && !staged; ++i) {  // up to 20 s
    staged = !temporaries_in(parent).empty();
    if (!staged) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(staged) << "the render never staged its files beside --out";
  EXPECT_FALSE(fs::exists(d)) << "a killed render must leave no --out";
  // 2. A render with --raymarch, then one without, into the same folder.
  const CliRun a = run_cli(small + "--raymarch 8 --out " + d.string());
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_TRUE(temporaries_in(parent).empty()) << "the killed render's staging folder stayed";
  ASSERT_TRUE(fs::exists(d / "raymarch.exr"));
  std::ofstream(d / "notes.txt") << "the user's own file";
  const CliRun b = run_cli(small + "--out " + d.string());
  ASSERT_EQ(b.code, 0) << b.err;
  std::ifstream jf(d / "report.json");
  const nlohmann::json j = nlohmann::json::parse(jf);
  std::set<std::string> listed(j["files"].begin(), j["files"].end()), present;
  for (const auto& e : fs::directory_iterator(d)) present.insert(e.path().filename().string());
  listed.insert("notes.txt");
  EXPECT_EQ(present, listed) << "the folder must hold exactly the second render's set (and the user's file)";
  EXPECT_TRUE(temporaries_in(d).empty());
  EXPECT_TRUE(temporaries_in(parent).empty());
  fs::remove_all(parent);
}

TEST(RenderCli, BadInputsFailWithOneLineAndNoFiles) {
  const fs::path d = fresh_dir("bad");
  const std::string out = " --out " + d.string();
  const std::array<std::string, 24> bad = {
      "--scene kitchen --light spot" + out,
      "--scene street --light laser" + out,
      "--scene street --light spot --medium soup" + out,
      "--scene street --light spot --medium /nonexistent/medium.json" + out,
      "--scene street --light spot --size 0x0" + out,
      "--scene street --light spot --size 640by360" + out,
      "--scene street --light spot --raymarch 0" + out,
      "--scene street --light spot --out /proc/polyvol_cannot_create_this",
      "--scene street --light spot --frobnicate" + out,
      "--scene forest --light directional --cascades 0" + out,
      "--scene forest --light directional --cascades 7" + out,
      "--scene forest --light directional --cascades two" + out,
      "--scene forest --light spot --cascades 2" + out,
      "--scene forest --light directional --cascades 2 --cascade-lambda 1.5" + out,
      "--scene street --light omni --attenuation quadratic" + out,
      "--scene street --light omni --attenuation polynomial:0.1,0.2" + out,
      "--scene street --light omni --attenuation polynomial:1.5,0.1,0.01" + out,
      "--scene street --light omni --attenuation inverse_polynomial:1,0.1,x,0" + out,
      "--scene street --light omni --attenuation inverse_polynomial:0,0,0,0.5" + out,
      "--scene street --light directional --attenuation none" + out,
      "--scene forest --light directional --prefilter max:9" + out,
      "--scene forest --light directional --prefilter min:0" + out,
      "--scene forest --light directional --prefilter avg:1" + out,
      "--scene forest --light directional --prefilter max" + out,
  };
  for (const std::string& a : bad) {
    const CliRun r = run_cli(a);
    EXPECT_NE(r.code, 0) << a;
    EXPECT_EQ(count_lines(r.err), 1) << a << "\nstderr: " << r.err;
    EXPECT_TRUE(r.out.empty()) << a << "\nstdout: " << r.out;
    EXPECT_TRUE(!fs::exists(d) || fs::is_empty(d)) << a;
  }
  // An --out that is a file, and a read-only directory.
  fs::create_directories(d);
  std::ofstream(d / "file") << "x";
  const CliRun r1 = run_cli("--scene street --light spot --out " + (d / "file").string());
  EXPECT_NE(r1.code, 0);
  EXPECT_EQ(count_lines(r1.err), 1) << r1.err;
  const fs::path ro = d / "ro";
  fs::create_directories(ro);
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
  if (::access(ro.c_str(), W_OK) != 0) {  // (root ignores permissions: then skip this part)
    const CliRun r2 = run_cli("--scene street --light spot --out " + ro.string());
    EXPECT_NE(r2.code, 0);
    EXPECT_EQ(count_lines(r2.err), 1) << r2.err;
    EXPECT_TRUE(fs::is_empty(ro));
  }
  fs::permissions(ro, fs::perms::owner_all);
  fs::remove_all(d);
}

// User text with a newline (a file name, a medium) still gives one line on stderr.
TEST(RenderCli, MessagesQuotingUserTextStayOnOneLine) {
  const fs::path d = fresh_dir("one_line");
  for (const std::string& medium : std::vector<std::string>{"\"$(printf 'no\\nsuch')\"", "\"$(printf 'x\\ny.json')\""}) {
    const CliRun r = run_cli("--scene street --light spot --medium " + medium + " --out " + d.string());
    EXPECT_NE(r.code, 0) << medium;
    EXPECT_EQ(count_lines(r.err), 1) << medium << "\nstderr: " << r.err;
  }
  EXPECT_FALSE(fs::exists(d));
}

TEST(RenderCli, HelpExitsZero) {
  const CliRun r = run_cli("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--scene"), std::string::npos);
  EXPECT_NE(r.out.find("--cascades"), std::string::npos);
  EXPECT_NE(r.out.find("--cascade-lambda"), std::string::npos);
  EXPECT_NE(r.out.find("--attenuation"), std::string::npos);
  EXPECT_NE(r.out.find("--prefilter"), std::string::npos);
}

// A lamp with the inverse polynomial through its point-light table, against the reference.
TEST(RenderCli, AttenuatedOmniRunMatchesTheReference) {
  const fs::path d = fresh_dir("attenuation");
  const CliRun r = run_cli("--scene street --light omni --attenuation inverse_polynomial:0.5,0.1,0.02,0.05 --medium fog "
                           "--size 64x36 --lut-size 128x32 --reference --validation --json --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["settings"]["attenuation"], "inverse_polynomial:0.5,0.1,0.02,0.05");
  EXPECT_GT(j["settings"]["light_range"].get<double>(), 0.0);
  EXPECT_GE(j["reference"]["psnr_db"].get<double>(), 40.0);
  EXPECT_TRUE(j["validation_messages"].empty());
  fs::remove_all(d);
}

TEST(RenderCli, CascadedSunRunReportsTheSplitsAndMatchesTheReference) {
  const fs::path d = fresh_dir("cascades");
  const CliRun r = run_cli("--scene forest --light directional --cascades 3 --cascade-lambda 0.6 --medium fog "
                           "--size 64x36 --lut-size 128x32 --reference --validation --json --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["settings"]["cascades"], 3);
  EXPECT_EQ(j["settings"]["cascade_lambda"], 0.6);
  EXPECT_EQ(j["settings"]["shadow_faces"], 3);
  ASSERT_EQ(j["settings"]["cascade_splits"].size(), 4u);
  EXPECT_EQ(j["settings"]["cascade_splits"][0], 0.0);
  EXPECT_TRUE(j["settings"]["cascade_splits"][3].is_null());  // +inf
  EXPECT_GE(j["reference"]["psnr_db"].get<double>(), 40.0);
  EXPECT_TRUE(j["validation_messages"].empty());
  fs::remove_all(d);
}

// The pre-filtered shadow map (VolumeDesc::prefilter): reported, and the reference is that of the
// same filtered map; a bad value names the flag and the value on its one line.
TEST(RenderCli, PrefilterRunReportsItAndMatchesTheReference) {
  const fs::path d = fresh_dir("prefilter");
  const CliRun r = run_cli("--scene forest --light directional --prefilter max:2 --medium fog "
                           "--size 64x36 --lut-size 128x32 --reference --validation --json --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["settings"]["prefilter"], "max:2");
  EXPECT_GE(j["reference"]["psnr_db"].get<double>(), 40.0);
  EXPECT_TRUE(j["validation_messages"].empty());
  fs::remove_all(d);
  const CliRun bad = run_cli("--scene forest --light directional --prefilter max:9 --out " + d.string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--prefilter 'max:9'"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("prefilter.radius: 9"), std::string::npos) << bad.err;
  fs::remove_all(d);
}

// Options that mean nothing without another, bad values of the double options, unknown presets:
// exit 2 with one line naming the option, nothing on stdout, nothing written — and a --bench
// --json FILE that cannot be written is refused before the benchmark runs (nothing on stdout:
// the tables would be printed first).
TEST(RenderCli, MeaninglessOptionsAndBadValuesAreRefusedBeforeAnyWork) {
  const fs::path d = fresh_dir("meaningless");
  fs::create_directories(d);
  const std::string out = " --out " + (d / "out").string();
  const std::string small = " --scene street --light spot --size 16x9 --lut-size 16x8";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {small + " --preset bogus" + out, "--preset 'bogus'"},
      {small + " --parts table" + out, "--parts"},
      {small + " --emitters 4" + out, "--emitters"},
      {small + " --frames 3" + out, "--frames"},
      {small + " --repeat 2" + out, "--repeat"},
      {small + " --sweep-max 64" + out, "--sweep-max"},
      {small + " --json " + (d / "r.json").string() + out, "--json"},
      {small + " --exposure nan" + out, "--exposure"},
      {small + " --exposure inf" + out, "--exposure"},
      {small + " --exposure 0" + out, "--exposure"},
      {small + " --bias nan" + out, "--bias"},
      {small + " --cascade-lambda 0.3" + out, "--cascade-lambda"},
      {" --scene forest --light directional --cascades 2 --cascade-lambda nan" + out, "--cascade-lambda"},
      {" --bench --preset full --parts table" + small + out, "--out"},
      {" --bench --preset full --parts table" + small + " --exposure 2", "--exposure"},
      {" --bench --preset full --parts table" + small + " --json " + d.string(), "--json"},
      {" --bench --preset full --parts table" + small + " --json /nonexistent/polyvol/bench.json", "--json"},
  };
  for (const auto& [args, names] : bad) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << args << "\nstderr: " << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << args << "\nstderr: " << r.err;
    EXPECT_NE(r.err.find(names), std::string::npos) << args << "\nstderr: " << r.err;
    EXPECT_TRUE(r.out.empty()) << args << "\nstdout: " << r.out;
    EXPECT_FALSE(fs::exists(d / "out")) << args;
    EXPECT_FALSE(fs::exists(d / "r.json")) << args;
  }
  fs::remove_all(d);
}

// --preset applies to a render (the library's quality knobs, media::vk::quality_preset) and the
// settings used are in report.json; without it the library's defaults ("full").
TEST(RenderCli, PresetAppliesToARenderAndIsReported) {
  const fs::path d = fresh_dir("preset");
  const std::string common = "--scene street --light spot --medium fog --size 32x18 --lut-size 32x8 --json --out ";
  const CliRun full = run_cli(common + (d / "full").string());
  const CliRun medium = run_cli(common + (d / "medium").string() + " --preset medium");
  ASSERT_EQ(full.code, 0) << full.err;
  ASSERT_EQ(medium.code, 0) << medium.err;
  const nlohmann::json jf = nlohmann::json::parse(full.out), jm = nlohmann::json::parse(medium.out);
  EXPECT_EQ(jf["settings"]["quality_preset"]["name"], "full");
  EXPECT_EQ(jf["settings"]["quality_preset"]["internal_scale"], 1);
  EXPECT_EQ(jm["settings"]["quality_preset"]["name"], "medium");
  EXPECT_EQ(jm["settings"]["quality_preset"]["internal_scale"], 2);
  EXPECT_EQ(jm["settings"]["quality_preset"]["upsample"], "bilateral");
  // Applied, not only recorded: half-resolution volume passes give a different in-scatter.
  const auto a = media::render::read_exr((d / "full" / "inscatter.exr").string());
  const auto b = media::render::read_exr((d / "medium" / "inscatter.exr").string());
  ASSERT_TRUE(a && b);
  EXPECT_NE(a.value().rgb, b.value().rgb);
  fs::remove_all(d);
}

// With stderr on a terminal: the stages and the reference's percent, rewritten in place; at the
// end (terminal or not) one summary line naming the output folder.  Off a terminal nothing else.
TEST(RenderCli, ProgressOnATerminalAndOneSummaryLine) {
  const fs::path d = fresh_dir("progress");
  const std::string args = "--scene street --light spot --medium fog --size 32x18 --lut-size 32x8 --reference --out " +
                           d.string();
  const std::string cmd = std::string(POLYVOL_RENDER_EXE) + " " + args + " >/dev/null";
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::string tty;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n > 0) tty.append(buf, std::size_t(n));
    else if (n < 0 && errno == EINTR) continue;
    else break;  // EIO once the child has exited
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(master);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << tty;
  EXPECT_NE(tty.find("\rpolyvol-render: baking the medium table"), std::string::npos) << tty;
  EXPECT_NE(tty.find("\rpolyvol-render: rendering on "), std::string::npos) << tty;
  EXPECT_NE(tty.find("\rpolyvol-render: CPU reference 100 %"), std::string::npos) << tty;
  EXPECT_NE(tty.find("polyvol-render: " + d.string() + " (32x18"), std::string::npos) << tty;
  fs::remove_all(d);
  const CliRun r = run_cli(args);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("polyvol-render: " + d.string() + " (32x18, street / spot, medium ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("PSNR"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  fs::remove_all(d);
}

// A pure absorber (no phase terms, allowed by the medium schema) renders: in-scatter 0 like the
// reference's, no table baked (lut_size null), validation silent.
TEST(RenderCli, PureAbsorberRenders) {
  const fs::path d = fresh_dir("absorber");
  fs::create_directories(d);
  const fs::path m = d / "soot.json";
  std::ofstream(m) << R"({"polyvol_medium": 1, "mode": "physical", "name": "soot", "absorption": [0.05, 0.08, 0.12], )"
                   << R"("terms": []})";
  const CliRun r = run_cli("--scene street --light omni --medium " + m.string() +
                           " --size 32x18 --reference --validation --json --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["medium"], "soot");
  EXPECT_TRUE(j["settings"]["lut_size"].is_null());
  EXPECT_EQ(j["reference"]["max_abs_error"], 0.0);
  EXPECT_EQ(j["reference"]["peak"], 0.0);
  EXPECT_TRUE(j["validation_messages"].empty());
  const auto img = media::render::read_exr((d / "out" / "inscatter.exr").string());
  ASSERT_TRUE(img) << img.error().message;
  for (float v : img.value().rgb) ASSERT_EQ(v, 0.0f);
  fs::remove_all(d);
}

}  // namespace
