// SPDX-License-Identifier: Apache-2.0
// The CPU reference on real content: Crytek Sponza (scenes/sponza/sponza.glb, 262 267
// triangles) in its shipped medium (scenes/sponza/dust.json), rendered by the Vulkan scene
// renderer (lavapipe) and integrated by the CPU reference from the same read-back shadow map and
// depth (src/render/reference.h), for
//   1. the sun through the open roof (SUN1 + CAM1 of scenes/sponza/README.md: shafts between the
//      first-floor arches of the +Z gallery), and
//   2. a spotlight in that gallery (near its −X end, aimed along it and down).
// Bars: PSNR ≥ 40 dB and relative RMSE ≤ 1 % — what is left between the two is the GPU's own
// error (the medium table's interpolation, float arithmetic, rasterisation of the light volumes);
// the 512 × 128 table's interpolation error is ~1e-3 relative (docs/measurements/core.md), 10×
// below the 1 % bar.  Also printed: the same metrics over the pixels within 2 of a lit/unlit
// transition of the visible surfaces (src/render/shadow_edges.h), where a global figure hides
// local errors.  Size 96 × 54 (POLYVOL_SPONZA_REF_SIZE=WxH renders another, e.g. 640x360 for the
// docs); both times printed.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>

#include "gltf_loader.h"
#include "gltf_scene.h"
#include "headless.h"
#include "media/io/medium_json.h"
#include "metrics.h"
#include "reference.h"
#include "scene_renderer.h"
#include "shadow_edges.h"

namespace {

namespace fs = std::filesystem;
namespace gltf = media::render::gltf;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void image_size(int& w, int& h) {
  w = 96;
  h = 54;
  const char* s = std::getenv("POLYVOL_SPONZA_REF_SIZE");
  std::cmatch m;
  if (s && std::regex_match(s, m, std::regex(R"(([0-9]{2,4})x([0-9]{2,4}))"))) {
    w = std::stoi(m[1]);
    h = std::stoi(m[2]);
  }
}

struct Case {
  const char* name;
  media::render::LightSetup light;
};

TEST(GltfSponzaReference, SunAndGallerySpotMatchTheReference) {
  const fs::path glb = POLYVOL_SPONZA_GLB;
  ASSERT_TRUE(fs::is_regular_file(glb)) << glb;
  auto medium_r = media::load_medium((glb.parent_path() / "dust.json").string());
  ASSERT_TRUE(medium_r) << medium_r.error().message;
  const media::Medium medium = medium_r.value();

  // SUN1 + CAM1 (scenes/sponza/README.md), through the CLI's own scene choice.
  gltf::SceneOptions o;
  o.camera = "-10,5,3.3,6,4.4,2.4,70";
  o.sun = "0,-1,0.57";
  const auto t_load = Clock::now();
  gltf::SceneChoice choice = gltf::choose_scene(glb.string(), "", "", o);
  std::printf("sponza: %zu triangles loaded in %.2f s\n", choice.scene.mesh.triangle_count(), since(t_load));
  ASSERT_EQ(choice.scene.mesh.triangle_count(), 262267u);
  // The gallery spot: 2 m below the first floor's vault, near the gallery's −X end, aimed along +X
  // and down at the gallery floor (y ≈ 4.05); 40° outer cone.
  gltf::KhrLight k;
  k.type = gltf::KhrLightType::spot;
  k.position = {-8.0, 6.8, 3.0};
  k.direction = glm::normalize(glm::dvec3(1.0, -0.55, -0.05));
  k.intensity = 683.0 * 40.0;  // 40 W/sr
  k.outer_cone = 40.0 * 3.14159265358979323846 / 180.0;
  media::render::LightSetup spot = gltf::light_from_khr(k);
  gltf::fit_shadow_range(choice.scene.mesh, spot);
  const Case cases[] = {{"sun", choice.scene.directional}, {"gallery spot", spot}};

  int w = 0, h = 0;
  image_size(w, h);
  media::LutOptions lo;
  lo.nx = 512;
  lo.nz = 128;
  const auto t_bake = Clock::now();
  const media::MediumLut lut = media::MediumLut::build(medium, lo);
  std::printf("table 512x128 baked in %.2f s\n", since(t_bake));
  auto dev_r = media::vk::HeadlessDevice::create();
  ASSERT_TRUE(dev_r) << dev_r.error().message;
  auto dev = std::move(dev_r).value();
  auto renderer_r = media::render::SceneRenderer::create(*dev, lut, VkExtent2D{uint32_t(w), uint32_t(h)});
  ASSERT_TRUE(renderer_r) << renderer_r.error().message;
  auto renderer = std::move(renderer_r).value();

  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    media::render::RenderSettings rs;
    rs.width = w;
    rs.height = h;
    rs.light = c.light.kind;
    const auto t_gpu = Clock::now();
    auto f = renderer->render(choice.scene, c.light, rs);
    ASSERT_TRUE(f) << f.error().message;
    const double gpu_s = since(t_gpu);
    const media::render::FrameResult& frame = f.value();
    media::render::ReferenceStats stats;
    const media::render::ImageRgb ref =
        media::render::render_reference(medium, frame.light, frame.shadows, frame.view, 0, &stats);
    const media::render::ImageError e = media::render::compare_images(frame.inscatter, ref);
    const auto mask = media::render::shadow_edge_mask(frame.light, frame.shadows, frame.view, 2);
    const media::render::EdgeError edge = media::render::compare_on_mask(frame.inscatter, ref, mask);
    std::printf("%s %dx%d: GPU frame %.2f s, reference %.2f s (%d threads); PSNR %.2f dB, relative RMSE %.3e; "
                "shadow edges (%d px within 2 of a lit/unlit transition): PSNR %.2f dB (own peak) / %.2f dB "
                "(global peak), relative RMSE %.3e, max |error| %.3g (whole image: %.3g at (%d, %d))\n",
                c.name, w, h, gpu_s, stats.seconds, stats.threads, e.psnr_db, e.relative_rmse, edge.pixels,
                edge.error.psnr_db, edge.psnr_global_peak_db, edge.error.relative_rmse, edge.error.max_abs,
                e.max_abs, e.max_x, e.max_y);
    // The view holds in-scatter at all (a black image would pass any relative bar vacuously).
    EXPECT_GT(e.peak, 0.0);
    EXPECT_GE(e.psnr_db, 40.0);
    EXPECT_LE(e.relative_rmse, 0.01);
    EXPECT_GT(edge.pixels, 0) << "the view has no shadow edge";
  }
}

}  // namespace
