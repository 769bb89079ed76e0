// SPDX-License-Identifier: Apache-2.0
// polyvol-render --scene FILE.gltf|FILE.glb with --camera, --light and --sun (src/render/
// gltf_scene.h): a scene this test writes (a floor under a box, a spot and a camera) renders
// what was asked for, and bad options and broken files fail with one line and exit 2, writing
// nothing.  Tiny images and tables: the CLI path is under test here, not the accuracy.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "gltf_test_scene.h"

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string err;
};

CliRun render(const std::string& args, const fs::path& dir) {
  const std::string e = (dir / "stderr.txt").string();
  const int status = std::system((std::string(POLYVOL_RENDER_EXE) + " " + args + " >/dev/null 2>" + e).c_str());
  std::ifstream f(e);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, std::string(std::istreambuf_iterator<char>(f), {})};
}

struct GltfCli : ::testing::Test {
  fs::path dir = polyvol_test::fresh_dir("gltf_cli");
  void TearDown() override { fs::remove_all(dir); }
  const std::string small = " --medium fog --size 32x18 --lut-size 64x16 ";
};

TEST_F(GltfCli, RendersTheFileLightAndCamera) {
  const std::string room = polyvol_test::write_room(dir);
  const CliRun a = render("--scene " + room + small + "--light lamp --camera view --reference --out " + (dir / "a").string(), dir);
  ASSERT_EQ(a.code, 0) << a.err;
  std::ifstream fa(dir / "a" / "report.json");
  const nlohmann::json ra = nlohmann::json::parse(fa);
  EXPECT_EQ(ra["light"], "spot");
  EXPECT_EQ(ra["settings"]["triangles"], 3);
  // --reference reports the error near shadow edges (src/render/shadow_edges.h).
  EXPECT_TRUE(ra["reference"]["shadow_edges"]["pixels"].is_number()) << ra["reference"].dump();
  // The spot's shadow map as fitted to a file's scene (gltf_scene.h fit_shadow_range).
  EXPECT_EQ(ra["settings"]["shadow_size"], 512);
  // (--sun, --camera eye,target,fov and --light by index/kind: gltf_loader_test, through choose_scene.)
}

TEST_F(GltfCli, BadOptionsAndFilesFailWithOneLine) {
  const std::string room = polyvol_test::write_room(dir);
  const std::string broken = R"({"asset": {"version": "2.0"}, "scene": "x"})";
  polyvol_test::write_bytes(dir / "broken.gltf", broken.data(), broken.size());
  const std::pair<std::string, std::string> cases[] = {
      {"--scene " + room + " --light nope", "--light 'nope': no light of that name"},
      {"--scene " + room + " --light 3", "--light 3: no light of that index"},
      {"--scene " + room + " --camera nope", "--camera 'nope': no camera of that name"},
      {"--scene " + room + " --camera 1,2,3", "expected ex,ey,ez,tx,ty,tz,fov"},
      {"--scene " + room + " --sun 0,0,0", "--sun '0,0,0': the direction is zero"},
      {"--scene " + room + " --sun 0,-1,0 --light lamp", "--sun and --light both choose the light"},
      {"--scene " + (dir / "broken.gltf").string(), "broken.gltf: scene must be a non-negative integer"},
      {"--scene " + (dir / "absent.glb").string(), "absent.glb: not a readable file"},
      {"--scene nowhere", "unknown scene 'nowhere'"},
  };
  for (const auto& [args, expect] : cases) {
    const fs::path out = dir / "out";
    const CliRun r = render(args + small + "--out " + out.string(), dir);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err << "\n  expected: " << expect;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

}  // namespace
