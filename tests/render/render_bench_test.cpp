// SPDX-License-Identifier: Apache-2.0
// polyvol-render --bench at a small size: the JSON has every field, every number is
// finite; the equal-error search brackets its target (on a synthetic error curve and on the real
// ray-marching baseline against the CPU reference); the multi-light path renders k² narrow
// spotlights and matches the summed reference.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "bench.h"
#include "render_fixture.h"

namespace fs = std::filesystem;
using nlohmann::json;
namespace bench = media::render::bench;
namespace fx = media::render::fixture;

namespace {

// Every number in `j` finite (nlohmann stores NaN/inf as numbers; dump would write null).
void expect_finite(const json& j, const std::string& path) {
  if (j.is_number_float()) {
    EXPECT_TRUE(std::isfinite(j.get<double>())) << path;
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) expect_finite(it.value(), path + "." + it.key());
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) expect_finite(j[i], path + "[" + std::to_string(i) + "]");
  }
}

void expect_number(const json& j, const char* key, const std::string& where) {
  ASSERT_TRUE(j.contains(key)) << where << " lacks " << key;
  EXPECT_TRUE(j[key].is_number()) << where << "." << key << " = " << j[key].dump();
}

TEST(RenderBench, SearchBracketsASyntheticTarget) {
  // rmse = 1/N, time = 0.01 N: N* = 1/target exactly between two measured N.
  auto eval = [](int n) { return bench::MarchSample{n, 1.0 / n, 0.01 * n}; };
  const bench::EqualError e = bench::equal_error_search(1.0 / 300.0, eval, 8, 4096, 8);
  EXPECT_TRUE(e.bracketed);
  EXPECT_FALSE(e.extrapolated);
  EXPECT_LT(e.lo.n, e.hi.n);
  EXPECT_GE(e.lo.rmse, e.target);
  EXPECT_LE(e.hi.rmse, e.target);
  EXPECT_NEAR(e.n_star, 300.0, 1e-6);
  EXPECT_NEAR(e.ms_star, 3.0, 1e-6);
  // Beyond the sweep: extrapolated along the slope (exact for a power law).
  const bench::EqualError x = bench::equal_error_search(1.0 / 10000.0, eval, 8, 1024, 4);
  EXPECT_TRUE(x.extrapolated);
  EXPECT_NEAR(x.n_star, 10000.0, 1e-3);
  EXPECT_NEAR(x.ms_star, 100.0, 1e-3);
}

TEST(RenderBench, SearchBracketsTheRayMarchError) {
  const media::render::Scene scene = *media::render::make_scene("forest");
  media::render::RenderSettings s;
  s.width = 96;
  s.height = 54;
  s.volume = false;
  const auto light = scene.spot;
  s.raymarch_samples = 8;
  auto f0 = fx::renderer().render(scene, light, s);
  ASSERT_TRUE(f0) << f0.error().message;
  const media::render::ImageRgb ref =
      media::render::render_reference(fx::test_lut().medium(), f0.value().light, f0.value().shadows, f0.value().view);
  auto eval = [&](int n) {
    media::render::RenderSettings m = s;
    m.raymarch_samples = n;
    auto f = fx::renderer().render(scene, light, m);
    if (!f) throw std::runtime_error(f.error().message);
    return bench::MarchSample{n, media::render::compare_images(f.value().raymarch, ref).relative_rmse, 0.0};
  };
  const double e16 = eval(16).rmse, e64 = eval(64).rmse;
  ASSERT_GT(e16, e64);
  const double target = std::sqrt(e16 * e64);
  const bench::EqualError e = bench::equal_error_search(target, eval, 8, 256, 3);
  ASSERT_TRUE(e.bracketed) << bench::to_json(e).dump();
  EXPECT_LT(e.lo.n, e.hi.n);
  EXPECT_GE(e.lo.rmse, target);
  EXPECT_LE(e.hi.rmse, target);
  EXPECT_GE(e.n_star, e.lo.n);
  EXPECT_LE(e.n_star, e.hi.n);
}

TEST(RenderBench, NarrowSpotGridTilesTheBigCone) {
  const media::render::Scene scene = *media::render::make_scene("street");
  const auto grid = media::render::spot_grid(scene.spot, 16, true);
  ASSERT_EQ(grid.size(), 16u);
  EXPECT_TRUE(media::render::spot_grid(scene.spot, 15, false).empty());
  const double cov = media::render::coverage_ratio(scene.spot, grid);
  EXPECT_GT(cov, 1.0);
  EXPECT_LT(cov, 3.0);
  for (const auto& l : grid) EXPECT_EQ(l.shadow_size, scene.spot.shadow_size / 4);
  // Tangent cones: each inside its cell, so no two overlap (axes at least the sum of the
  // half-angles apart; 1e-3 rad: the cell boundary is sampled at 65 points per edge), and their
  // total solid angle is close to the big cone's (the inscribed circles fill the square as the big
  // circle does, up to the 1.05 margin and the perspective of the off-axis cells).
  const auto tangent = media::render::spot_grid(scene.spot, 16, true, true);
  ASSERT_EQ(tangent.size(), 16u);
  for (std::size_t i = 0; i < tangent.size(); ++i) {
    for (std::size_t j = i + 1; j < tangent.size(); ++j) {
      const double apart = std::acos(std::clamp(glm::dot(glm::normalize(tangent[i].direction),
                                                         glm::normalize(tangent[j].direction)), -1.0, 1.0));
      EXPECT_GE(apart, std::acos(tangent[i].cos_outer) + std::acos(tangent[j].cos_outer) - 1e-3) << i << " " << j;
    }
  }
  const double tcov = media::render::coverage_ratio(scene.spot, tangent);
  EXPECT_LT(tcov, cov);
  EXPECT_GT(tcov, 0.8);
  EXPECT_LT(tcov, 1.3);
  // Rendered in one frame: the in-scatter equals the sum of the per-light references.
  media::render::RenderSettings s;
  s.width = 64;
  s.height = 36;
  const auto four = media::render::spot_grid(scene.spot, 4, true);
  auto f = fx::renderer().render(scene, four, s);
  ASSERT_TRUE(f) << f.error().message;
  ASSERT_EQ(f.value().lights.size(), 4u);
  ASSERT_EQ(f.value().light_shadows.size(), 4u);
  media::render::ImageRgb sum(64, 36);
  for (std::size_t i = 0; i < 4; ++i) {
    const auto r = media::render::render_reference(fx::test_lut().medium(), f.value().lights[i],
                                                   f.value().light_shadows[i], f.value().view);
    for (std::size_t k = 0; k < sum.rgb.size(); ++k) sum.rgb[k] += r.rgb[k];
  }
  const auto err = media::render::compare_images(f.value().inscatter, sum);
  EXPECT_LT(err.relative_rmse, 1e-2) << err.psnr_db;
}

TEST(RenderBench, CliSmokeRunWritesEveryField) {
  const fs::path dir = fs::temp_directory_path() / ("polyvol_bench_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path jf = dir / "bench.json", md = dir / "bench.md", err = dir / "stderr";
  const std::string cmd = std::string(POLYVOL_RENDER_EXE) +
                          " --bench --preset full --scene forest --size 96x54 --lut-size 128x32 --sweep-max 256 --emitters 4 "
                          "--frames 3 --json " + jf.string() + " >" + md.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
  std::ifstream in(jf);
  const json j = json::parse(in);
  expect_finite(j, "$");
  for (const char* k : {"device", "device_type", "size", "light", "timing", "presets", "errors", "medium", "lut_size",
                        "table", "equal_error", "emitters", "temporal", "command"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  ASSERT_EQ(j["table"].size(), 1u);
  const json& t = j["table"][0];
  EXPECT_EQ(t["scene"], "forest");
  for (const char* k : {"volume_ms", "volume_wall_ms", "psnr_db", "relative_rmse", "peak", "reference_s"}) {
    expect_number(t, k, "table[0]");
  }
  EXPECT_TRUE(t["wall_ms"].contains("volume_accumulation+readback"));
  ASSERT_EQ(j["equal_error"].size(), 1u);
  const json& e = j["equal_error"][0];
  for (const char* k : {"target_rmse", "n_star", "raymarch_ms_at_n_star", "volume_ms", "speedup"}) {
    expect_number(e, k, "equal_error[0]");
  }
  EXPECT_TRUE(e["bracketed"].is_boolean());
  EXPECT_TRUE(e["extrapolated"].is_boolean());
  EXPECT_TRUE(e["bracketed"].get<bool>() || e["extrapolated"].get<bool>());
  EXPECT_GE(e["samples"].size(), 2u);
  EXPECT_GT(e["n_star"].get<double>(), 0.0);
  ASSERT_EQ(j["emitters"].size(), 8u);  // per view (scene camera, along the light axis): 1, 4, 4 split, 4 tangent
  for (const json& r : j["emitters"]) {
    for (const char* k : {"volume_ms", "ratio_to_single", "coverage_ratio", "screen_coverage_ratio",
                          "ratio_per_coverage", "psnr_db", "relative_rmse"}) {
      expect_number(r, k, "emitters");
    }
  }
  for (int v : {0, 4}) {  // each view's first row is its single light
    EXPECT_EQ(j["emitters"][v]["lights"].get<int>(), 1);
    EXPECT_DOUBLE_EQ(j["emitters"][v]["ratio_to_single"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(j["emitters"][v]["screen_coverage_ratio"].get<double>(), 1.0);
  }
  EXPECT_EQ(j["emitters"][0]["view"].get<std::string>(), "scene camera");
  EXPECT_EQ(j["emitters"][4]["view"].get<std::string>(), "along the light axis");
  const json& tm = j["temporal"];
  EXPECT_EQ(tm["off"]["moving_camera"]["frames"].size(), 3u);
  for (const char* k : {"volume", "reference", "error"}) expect_number(tm["off"]["flicker"], k, "flicker");
  expect_number(tm["off"]["moving_camera"], "mean_relative_rmse", "moving");
  std::ifstream m(md);
  const std::string text((std::istreambuf_iterator<char>(m)), {});
  EXPECT_NE(text.find("| preset | scene |"), std::string::npos) << text;
  EXPECT_NE(text.find("equal error"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
