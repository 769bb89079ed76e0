// SPDX-License-Identifier: Apache-2.0
// One default table size everywhere: the size polyvol-bake bakes, the size polyvol-shadergen's
// header declares, and the sizes polyvol-render and polyvol-preview build are all
// media/lut_defaults.h's (and LutOptions'), so a header generated with the defaults matches a
// table baked with the defaults.  Python's polyvol.lut.DEFAULT_SIZE: tests/python/test_lut.py.
// (The tools' own default values are read from their --help, which prints the variable each
// parses into; baking a default-size table here would cost ~20 CPU-s.)
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "media/lut_defaults.h"
#include "media/tables/medium_lut.h"
#include "media/shadergen/shadergen.h"

namespace {

namespace fs = std::filesystem;

std::string run(const std::string& cmd) {
  std::string out;
  if (std::FILE* p = ::popen((cmd + " 2>&1").c_str(), "r")) {
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    ::pclose(p);
  }
  return out;
}

const std::string nx = std::to_string(media::lut_default_nx), nz = std::to_string(media::lut_default_nz);

TEST(LutDefaults, OneConstantInTheLibrary) {
  EXPECT_EQ(media::LutOptions{}.nx, media::lut_default_nx);
  EXPECT_EQ(media::LutOptions{}.nz, media::lut_default_nz);
  EXPECT_EQ(media::shadergen::LutInfo{}.nx, media::lut_default_nx);
  EXPECT_EQ(media::shadergen::LutInfo{}.nz, media::lut_default_nz);
}

TEST(LutDefaults, EveryToolUsesIt) {
#if defined(POLYVOL_BAKE_EXE) && defined(POLYVOL_SHADERGEN_EXE)
  const std::string bake = run(POLYVOL_BAKE_EXE " --help");
  EXPECT_NE(bake.find("--size TEXT=" + nx + "x" + nz), std::string::npos) << bake;
  // The generated header's table size with every option at its default.
  const fs::path dir = fs::temp_directory_path() / ("polyvol_lut_defaults_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string glsl = (dir / "m.glsl").string();
  run(std::string(POLYVOL_SHADERGEN_EXE) + " --medium fog --out " + glsl);
  std::ifstream in(glsl);
  std::stringstream s;
  s << in.rdbuf();
  fs::remove_all(dir);
  EXPECT_NE(s.str().find("const float medium_lut_nx = " + nx + ".0;"), std::string::npos) << s.str().substr(0, 400);
  EXPECT_NE(s.str().find("const float medium_lut_nz = " + nz + ".0;"), std::string::npos);
#endif
#ifdef POLYVOL_PREVIEW_EXE
  const std::string preview = run(POLYVOL_PREVIEW_EXE " --help");
  EXPECT_NE(preview.find("--table-x INT:INT in [8 - 8192]=" + nx), std::string::npos) << preview;
  EXPECT_NE(preview.find("--table-z INT:INT in [8 - 8192]=" + nz), std::string::npos) << preview;
#endif
#ifdef POLYVOL_RENDER_EXE
  const std::string render = run(POLYVOL_RENDER_EXE " --help");
  EXPECT_NE(render.find("--lut-size TEXT=" + nx + "x" + nz), std::string::npos) << render;
#endif
}

}  // namespace
