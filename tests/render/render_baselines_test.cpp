// SPDX-License-Identifier: Apache-2.0
// polyvol-render --bench --parts baselines (src/render/bench_baselines.h) at a tiny size on one
// scene (dusty-room, its sun): the Markdown tables are printed, every number of the result is
// finite, and the physics of the baselines shows in them:
//   - the froxel error falls as the grid refines toward the reference: the shafts' edges cross
//     the cells, so the error is first order in the cell size h (froxels.h: O(h) at every lit/unlit
//     transition); two doublings of every axis (40×23×16 → 160×90×64) divide h by 4, and the bar
//     is half of that, a 2× fall (room for the temporal jitter's noise and for the edges that the
//     image's 64 × 36 pixels cannot resolve);
//   - polygonal volumes beat froxels 160×90×64 at the shadow edges: the volume layer is exact in
//     the lit intervals up to the medium table's interpolation (~1e-3 relative for the test's
//     512 × 128 table, docs/measurements/core.md), while a froxel cell straddling an edge averages
//     lit and unlit (the 0.26 relative RMSE of docs/measurements/froxels.md): the bar is 10×.
// And the derived figures' log-log interpolation is exact on a power law.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench.h"
#include "render_fixture.h"

namespace bench = media::render::bench;
namespace fx = media::render::fixture;
using nlohmann::json;

namespace {

// The row of `method` with `setting`, or null.
json row(const json& c, const std::string& method, const std::string& setting) {
  for (const json& r : c["rows"]) {
    if (r["method"] == method && r["setting"] == setting) return r;
  }
  return nullptr;
}

TEST(RenderBaselines, InterpolationIsExactOnAPowerLaw) {
  // y = 3 x^−1.5 sampled at x = 1, 2, 4, 8: any x0 inside is exact; outside there is none.
  const std::vector<double> xs{1, 2, 4, 8};
  std::vector<double> ys;
  for (double x : xs) ys.push_back(3.0 * std::pow(x, -1.5));
  double y = 0.0;
  ASSERT_TRUE(bench::interpolate_loglog(xs, ys, 3.0, y));
  EXPECT_NEAR(y, 3.0 * std::pow(3.0, -1.5), 1e-12);
  // The inverse (x at y) on the same samples: the errors decrease along the sweep.
  ASSERT_TRUE(bench::interpolate_loglog(ys, xs, 3.0 * std::pow(5.0, -1.5), y));
  EXPECT_NEAR(y, 5.0, 1e-12);
  EXPECT_FALSE(bench::interpolate_loglog(xs, ys, 9.0, y));
  EXPECT_FALSE(bench::interpolate_loglog(xs, ys, 0.5, y));
}

// The froxel knobs the tables sweep, as --froxels takes them: the grid and the slice distribution.
TEST(RenderBaselines, FroxelGridTextCarriesTheSliceDistribution) {
  auto e = media::render::parse_froxel_grid("160x90x64");
  ASSERT_TRUE(e) << e.error().message;
  EXPECT_TRUE(e.value().exponential);
  auto u = media::render::parse_froxel_grid("80x45x32:uniform");
  ASSERT_TRUE(u) << u.error().message;
  EXPECT_EQ(u.value().x, 80);
  EXPECT_EQ(u.value().slices, 32);
  EXPECT_FALSE(u.value().exponential);
  auto x = media::render::parse_froxel_grid("80x45x32:exponential");
  ASSERT_TRUE(x) << x.error().message;
  EXPECT_TRUE(x.value().exponential);
  auto bad = media::render::parse_froxel_grid("80x45x32:cubic");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("cubic"), std::string::npos) << bad.error().message;
}

TEST(RenderBaselines, TablesAtATinySizeShowFroxelsConvergingAndPolygonalWinningAtEdges) {
  bench::BenchOptions o;
  o.width = 64;
  o.height = 36;
  o.scenes = {"dusty-room"};
  o.table = o.equal_error = o.emitters = o.temporal = false;
  o.baselines = true;
  o.baseline.cases = bench::builtin_baseline_cases(fx::test_lut().medium(), "fog", "dusty-room");
  o.baseline.cases.resize(1);  // the sun
  o.baseline.sweep_max = 32;
  o.baseline.froxel_frames = 1;  // temporal off: one frame per grid keeps the test short
  o.baseline.froxel_steps = 3;
  auto factory = [](const media::vk::RenderSettings& q) {
    return media::render::SceneRenderer::create(fx::device(), fx::test_lut(), fx::kMaxExtent, 1, q);
  };
  o.presets = {bench::QualityPreset{}};
  const json r = bench::run_bench(factory, fx::test_lut().medium(), o);
  const std::string md = bench::markdown(r);
  std::printf("%s", md.c_str());
  EXPECT_NE(md.find("| froxels as shipped | 160x90x64 |"), std::string::npos);
  EXPECT_NE(md.find("time at polygonal's rel. RMSE"), std::string::npos);
  ASSERT_TRUE(r.contains("baselines"));
  // Every measured number finite: the bench writes a non-finite value as null (JSON has no NaN),
  // and nlohmann dumps a NaN or infinity it holds as null too.  (A derived figure is null by
  // design where the sweep does not bracket polygonal's time or error.)
  const json& c = r["baselines"]["cases"].at(0);
  for (const char* k : {"rows", "polygonal", "edge_pixels", "reference_s"}) {
    EXPECT_EQ(c[k].dump().find("null"), std::string::npos) << k << ": " << c[k].dump(1);
  }
  EXPECT_GT(c["edge_pixels"].get<int>(), 0) << "the view has no shadow edge";
  for (const json& x : c["rows"]) {
    for (const char* k : {"ms", "relative_rmse", "edge_relative_rmse"}) EXPECT_TRUE(x[k].is_number()) << x.dump();
  }
  const json coarse = row(c, "froxels, grid sweep", "40x23x16"), fine = row(c, "froxels, grid sweep", "160x90x64");
  const json poly = row(c, "polygonal", "default table"), shipped = row(c, "froxels as shipped", "160x90x64");
  ASSERT_TRUE(coarse.is_object() && fine.is_object() && poly.is_object() && shipped.is_object()) << c.dump();
  EXPECT_LT(fine["relative_rmse"].get<double>(), 0.5 * coarse["relative_rmse"].get<double>());
  EXPECT_LT(poly["edge_relative_rmse"].get<double>(), 0.1 * shipped["edge_relative_rmse"].get<double>());
}

}  // namespace
