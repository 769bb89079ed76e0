// SPDX-License-Identifier: Apache-2.0
// The device bake of the medium-only table (VolumetricContext::create_medium / update_medium of a
// Medium; src/vulkan/medium_bake_pass.h, kernels/point_tail.h): texel by texel against
// MediumLut::build (double), a render with the GPU-baked medium against the CPU-baked one,
// update_medium's swap, and the refusals (validation on, lavapipe or a GPU).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "media/kernels/point_tail.h"
#include "media/vulkan/volumetric.h"
#include "volumetric_impl.h"  // DeviceMedium's image, for the read-back
#include "vulkan_caller.h"

namespace {

using namespace media;
using namespace media::vk;
using namespace media::vk::test;

const VkExtent2D kExtent{64, 36};

// The caller's device, every validation message a failure (tests/support/vulkan_caller.h).
class VulkanMediumBake : public CallerTest {};

std::unique_ptr<VolumetricContext> make_context() {
  auto ctx = VolumetricContext::create(caller().context_info(kExtent));
  EXPECT_TRUE(ctx) << ctx.error().message;
  return ctx ? std::move(ctx).value() : nullptr;
}
// One context for the cases (a context's creation is ~0.3 s on lavapipe); null if it failed.
VolumetricContext* shared_context() {
  static std::unique_ptr<VolumetricContext> ctx = make_context();
  return ctx.get();
}

// Every array layer of a DeviceMedium's table (RGBA32F, SHADER_READ_ONLY_OPTIMAL), as
// [array layer][iz][ix][rgba] (MediumLut::pack_rgba's order).
std::vector<float> read_table(const DeviceMedium& dm, uint32_t nx, uint32_t nz, uint32_t layers) {
  Caller& c = caller();
  OwnedBuffer buf = host_buffer(c, VkDeviceSize(nx) * nz * layers * 16, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  c.submit([&](VkCommandBuffer cmd) {
    test_barrier(cmd, dm.lut.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                 VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    VkBufferImageCopy r{};
    r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, layers};
    r.imageExtent = {nx, nz, 1};
    vkCmdCopyImageToBuffer(cmd, dm.lut.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buf.buffer, 1, &r);
    test_barrier(cmd, dm.lut.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                 VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  });
  std::vector<float> out(std::size_t(nx) * nz * layers * 4);
  std::memcpy(out.data(), buf.mapped, out.size() * sizeof(float));
  return out;
}

// The texel comparisons' table: 48 × 20, three layers (every edge and the texels between).
LutOptions small_table() {
  LutOptions o;
  o.nx = 48;
  o.nz = 20;
  return o;
}

// Media the GPU bakes within a useful fp32 bound, with κ = max |d ln p/dμ| (3|g|/(1 − |g|)² for
// HG, 1 for Rayleigh, 3.6 for Mie-Hazy; the Draine factor (1 + αμ²) adds ≤ 2α/(1 + α)... ≤ 2;
// GameWorks shapes as their physical ones; the largest term's κ counts).
struct BakeMedium {
  const char* name;
  Medium m;
  double kappa;
};
std::vector<BakeMedium> bake_media() {
  return {{"hg0.9+rayleigh",
           Medium({{PhaseFunction::henyey_greenstein(0.9), Rgb(0.02)}, {PhaseFunction::rayleigh(), Rgb(0.01)}},
                  Rgb(0.001)),
           3 * 0.9 / (0.1 * 0.1)},
          {"hg-0.7", Medium({{PhaseFunction::henyey_greenstein(-0.7), Rgb(0.05)}}, Rgb(0.0)), 3 * 0.7 / (0.3 * 0.3)},
          {"draine0.5,a=2+mie-hazy+iso+cs0.3+murky(5 terms)",
           Medium({{PhaseFunction::draine(0.5, 2.0), Rgb(0.01)},
                   {PhaseFunction::mie_hazy(), Rgb(0.03)},
                   {PhaseFunction::isotropic(), Rgb(0.01)},
                   {PhaseFunction::cornette_shanks(0.3), Rgb(0.01)},
                   {PhaseFunction::mie_murky(), Rgb(0.01)}},
                  Rgb(0.0)),
           // Mie-Murky: d ln p/dμ = 33·16 x³¹/(2(1 + 33x³²)) ≤ 8; Draine 0.5: 3·0.5/0.25 + 2.
           8.0},
          {"gameworks hg0.6", Medium({{PhaseFunction::henyey_greenstein(0.6), Rgb(0.02)}}, Rgb(0.01), PhaseMode::gameworks),
           3 * 0.6 / (0.4 * 0.4)}};
}

// The GPU table against MediumLut::build's: each texel within the fp32 bound
// (kernels::point_tail_fp32_bound: the float bake against the exact texel, derived there) plus
// the double bake's own 1e-8 (PointLut.BakedTexelsMatchIndependentQuadrature) and its fp32
// storage 2^-24, relative to the term's layer-0 texel (the sin and cos layers change sign).
// Returns the worst error in units of the bound.
double compare_tables(const MediumLut& cpu, const std::vector<float>& gpu, double kappa, const char* what) {
  const std::vector<float> want = cpu.pack_rgba();
  EXPECT_EQ(gpu.size(), want.size());
  if (gpu.size() != want.size()) return HUGE_VAL;
  const double bound = kernels::point_tail_fp32_bound(kappa) + 1e-8 + 0x1p-24;
  const int groups = cpu.rgba_groups();
  double worst = 0.0;
  int reported = 0;
  for (int l = 0; l < cpu.layers(); ++l) {
    for (int iz = 0; iz < cpu.nz(); ++iz) {
      for (int ix = 0; ix < cpu.nx(); ++ix) {
        for (int i = 0; i < cpu.channels(); ++i) {
          const std::size_t at =
              ((std::size_t(l * groups + i / 4) * cpu.nz() + iz) * cpu.nx() + ix) * 4 + std::size_t(i % 4);
          const double scale = std::abs(double(cpu.texel(0, ix, iz, i)));
          const double e = std::abs(double(gpu[at]) - double(want[at])) / scale;
          worst = std::max(worst, e / bound);
          if (!(e <= bound) && reported++ < 5) {
            ADD_FAILURE() << what << ": layer " << l << " ix " << ix << " iz " << iz << " term " << i << ": gpu "
                          << gpu[at] << " cpu " << want[at] << " (relative " << e << ", bound " << bound << ")";
          }
        }
      }
    }
  }
  return worst;
}

TEST_F(VulkanMediumBake, GpuBakeMatchesTheCpuBakeTexelByTexel) {
  VolumetricContext* ctx = shared_context();
  ASSERT_TRUE(ctx);
  const LutOptions o = small_table();
  for (const BakeMedium& bm : bake_media()) {
    auto dm = ctx->create_medium(bm.m, o);
    ASSERT_TRUE(dm) << bm.name << ": " << dm.error().message;
    const MediumLut cpu = MediumLut::build(bm.m, o);
    const double worst = compare_tables(cpu, read_table(**dm, 48, 20, uint32_t(cpu.rgba_array_layers())), bm.kappa,
                                        bm.name);
    std::printf("%s: worst texel error %.3g of the fp32 bound %.3g\n", bm.name, worst,
                kernels::point_tail_fp32_bound(bm.kappa));
  }
}

TEST_F(VulkanMediumBake, DefaultSizeBakeMatchesAndIsTimed) {
  VolumetricContext* ctx = shared_context();
  ASSERT_TRUE(ctx);
  const BakeMedium bm = bake_media()[0];
  LutOptions tiny;
  tiny.nx = 8;
  tiny.nz = 8;
  (void)ctx->create_medium(bm.m, tiny);  // the pipeline's creation, outside the timing
  const auto t0 = std::chrono::steady_clock::now();
  auto dm = ctx->create_medium(bm.m);  // the default LutOptions (lut_defaults.h)
  const double gpu_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(dm) << dm.error().message;
  const MediumLut cpu = MediumLut::build(bm.m);
  EXPECT_EQ(cpu.nx(), lut_default_nx);
  const double worst = compare_tables(
      cpu, read_table(**dm, uint32_t(cpu.nx()), uint32_t(cpu.nz()), uint32_t(cpu.rgba_array_layers())), bm.kappa,
      "default size");
  std::printf("default %dx%d, 2 terms x 3 layers: device bake %.3f s; worst %.3g of the bound\n", cpu.nx(), cpu.nz(),
              gpu_s, worst);
}

// One frame of an omni light (unshadowed: its cube map at the far plane) over a flat scene depth;
// the accumulation image.
std::vector<float> render_omni(VolumetricContext& ctx, const std::shared_ptr<DeviceMedium>& dm) {
  Caller& c = caller();
  const VkExtent2D shadow_extent{16, 16};
  const double n = 0.1, f = 40.0;
  // The scene depth: a flat surface at distance 9; the cube map at its far plane (unshadowed).
  const DepthImage depth(c, kExtent, 1, float(f * (9.0 - n) / (9.0 * (f - n))), VK_IMAGE_USAGE_SAMPLED_BIT);
  const DepthImage shadow(c, shadow_extent, 6, 1.0f, VK_IMAGE_USAGE_SAMPLED_BIT);
  const glm::dvec3 eye(0.0, 1.0, 6.0), pos(0.4, 1.5, 0.0);
  Viewer viewer;
  viewer.view_proj = glm::mat4(perspective_vk(glm::radians(60.0), double(kExtent.width) / kExtent.height, n, f) *
                               glm::lookAt(eye, glm::dvec3(0.0, 0.5, 0.0), glm::dvec3(0, 1, 0)));
  viewer.eye = glm::vec3(eye);
  viewer.extent = kExtent;
  ShadowMap sm;
  sm.kind = ShadowMapKind::cube;
  sm.image = shadow.image;
  sm.view = shadow.view;
  sm.extent = shadow_extent;
  sm.light_view_proj = glm::mat4(glm::lookAt(pos, pos + glm::dvec3(0.3, -0.2, -1.0), glm::dvec3(0, 1, 0)));
  sm.near_plane = 0.05f;
  sm.far_plane = 30.0f;
  Light light;
  light.type = LightType::omni;
  light.position = glm::vec3(pos);
  light.intensity = glm::vec3(20.0f, 16.0f, 12.0f);
  bool ok = true;
  c.submit([&](VkCommandBuffer cmd) {
    SceneDepth sd{depth.image, depth.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_FORMAT_D32_SFLOAT};
    auto r1 = ctx.begin_accumulation(cmd, sd, viewer, dm);
    auto r2 = r1 ? ctx.render_volume(cmd, sm, light) : r1;
    auto r3 = r2 ? ctx.end_accumulation(cmd) : r2;
    ok = r3.ok();
    if (!ok) ADD_FAILURE() << r3.error().message;
  });
  if (!ok) return {};
  std::vector<float> img = read_image(c, ctx.accumulation_image(), kExtent);
  expect_radiance_rgba(img, kExtent.width, "accumulation");
  return img;
}

// The worst pixel difference relative to the image's peak (rgb).
double image_difference(const std::vector<float>& a, const std::vector<float>& b, double* peak) {
  double worst = 0.0, p = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    if (i % 4 == 3) continue;
    worst = std::max(worst, std::abs(double(a[i]) - double(b[i])));
    p = std::max(p, double(b[i]));
  }
  *peak = p;
  return p > 0.0 ? worst / p : worst;
}

TEST_F(VulkanMediumBake, RenderWithTheGpuBakedMediumMatchesTheCpuBakedOne) {
  VolumetricContext* ctx = shared_context();
  ASSERT_TRUE(ctx);
  // Dense enough (optical depths ~ 1 – 10 across the frame) that the two-lookup difference, not
  // the direct path of thin segments (κ > 2), gives most pixels.
  const BakeMedium bm{"dense hg0.9+rayleigh",
                      Medium({{PhaseFunction::henyey_greenstein(0.9), Rgb(0.6, 0.8, 1.0)},
                              {PhaseFunction::rayleigh(), Rgb(0.3)}},
                             Rgb(0.05)),
                      3 * 0.9 / (0.1 * 0.1)};
  LutOptions o;
  o.nx = 96;
  o.nz = 32;
  auto gpu = ctx->create_medium(bm.m, o);
  ASSERT_TRUE(gpu) << gpu.error().message;
  auto cpu = ctx->create_medium(MediumLut::build(bm.m, o));
  ASSERT_TRUE(cpu) << cpu.error().message;
  const std::vector<float> a = render_omni(*ctx, *gpu), b = render_omni(*ctx, *cpu);
  ASSERT_FALSE(a.empty());
  double peak = 0.0;
  const double d = image_difference(a, b, &peak);
  // Each pixel sums Catmull–Rom lookups (Σ|w| ≤ 1.6 over the 4 × 4 texels) of texels within the
  // table bound B of each other; the two-lookup difference amplifies them ≤ κ_limit = 2 (the
  // direct path takes over beyond), and the rest of the frame is the same code on the same input:
  // ≤ 2 · 1.6 · B of the pixel, well within 4B of the peak.
  const double bound = 4.0 * (kernels::point_tail_fp32_bound(bm.kappa) + 1e-8 + 0x1p-24);
  EXPECT_GT(peak, 0.0);
  EXPECT_LE(d, bound) << "peak " << peak;
  std::printf("render, gpu vs cpu bake: worst %.3g of the peak %.3g (bound %.3g)\n", d, peak, bound);
}

TEST_F(VulkanMediumBake, UpdateMediumSwapsTheTableForTheNextFrame) {
  VolumetricContext* ctx = shared_context();
  ASSERT_TRUE(ctx);
  const LutOptions o = small_table();
  const Medium a = bake_media()[0].m, b = bake_media()[1].m;
  auto dm = ctx->create_medium(a, o);
  ASSERT_TRUE(dm) << dm.error().message;
  auto fresh_b = ctx->create_medium(b, o);
  ASSERT_TRUE(fresh_b) << fresh_b.error().message;
  const std::vector<float> img_a = render_omni(*ctx, *dm), img_b = render_omni(*ctx, *fresh_b);
  double peak = 0.0;
  ASSERT_GT(image_difference(img_a, img_b, &peak), 0.05);  // the two media differ visibly

  // Refusals leave the handle unchanged.
  EXPECT_EQ(ctx->update_medium(nullptr, b).error().message, "handle: is null");
  auto other = make_context();
  ASSERT_TRUE(other);
  const Result<void> foreign = other->update_medium(*dm, b);
  ASSERT_FALSE(foreign);
  EXPECT_EQ(foreign.error().message, "handle: was created by another VolumetricContext");
  // A bake still pending when its context goes: the context waits for it and frees it with the
  // handle's other resources; the handle, dropped later, is empty (and refused by name).
  auto held = other->create_medium(a, o);
  ASSERT_TRUE(held) << held.error().message;
  ASSERT_TRUE(other->update_medium(*held, b, o));
  other.reset();
  const Result<void> gone = ctx->update_medium(*held, b, o);
  ASSERT_FALSE(gone);
  EXPECT_EQ(gone.error().message.rfind("handle: was released", 0), 0u) << gone.error().message;
  LutOptions bad = small_table();
  bad.nx = 4;
  const Result<void> small = ctx->update_medium(*dm, b, bad);
  ASSERT_FALSE(small);
  EXPECT_EQ(small.error().code, ErrorCode::invalid_data);
  EXPECT_EQ(small.error().message.rfind("lut.nx", 0), 0u) << small.error().message;
  EXPECT_EQ(render_omni(*ctx, *dm), img_a);

  // The swap: submitted without a wait.  A frame begun at once shows a or b whole (whichever the
  // fence says), never a mix; once the upload queue's work is done (the test waits, off the
  // render path), the next frame renders medium b exactly as a fresh handle of b does.
  ASSERT_TRUE(ctx->update_medium(*dm, b, o));
  const std::vector<float> at_once = render_omni(*ctx, *dm);
  EXPECT_TRUE(at_once == img_a || at_once == img_b);
  vkQueueWaitIdle(caller().queue);
  EXPECT_EQ(render_omni(*ctx, *dm), img_b);
  // And back, twice in a row (the first update superseded before any frame saw it).
  ASSERT_TRUE(ctx->update_medium(*dm, b, o));
  ASSERT_TRUE(ctx->update_medium(*dm, a, o));
  vkQueueWaitIdle(caller().queue);
  EXPECT_EQ(render_omni(*ctx, *dm), img_a);
  // A medium without terms: nothing scatters.
  ASSERT_TRUE(ctx->update_medium(*dm, Medium({}, Rgb(0.01))));
  vkQueueWaitIdle(caller().queue);
  for (float v : render_omni(*ctx, *dm)) EXPECT_EQ(v, 0.0f);
}

TEST_F(VulkanMediumBake, RefusesWhatTheDeviceCannotBake) {
  VolumetricContext* ctx = shared_context();
  ASSERT_TRUE(ctx);
  auto table = std::make_shared<const TabulatedPhase>(std::vector<double>{-1.0, 1.0},
                                                      std::vector<double>{MEDIA_INV_4PI, MEDIA_INV_4PI});
  const Medium tabulated({{PhaseFunction::isotropic(), Rgb(0.01)}, {PhaseFunction::tabulated(table), Rgb(0.01)}},
                         Rgb(0.0));
  auto r = ctx->create_medium(tabulated);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::unsupported);
  EXPECT_EQ(r.error().message, "medium.terms[1].phase: tabulated has no GPU form");
  std::vector<PhaseTerm> many(MEDIA_GPU_MAX_TERMS + 1, PhaseTerm{PhaseFunction::isotropic(), Rgb(0.01)});
  auto m = ctx->create_medium(Medium(many, Rgb(0.0)));
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().code, ErrorCode::unsupported);
  EXPECT_NE(m.error().message.find("medium.terms"), std::string::npos) << m.error().message;
  LutOptions huge;
  huge.nx = 16384;
  huge.nz = 16384;
  auto h = ctx->create_medium(bake_media()[0].m, huge);
  ASSERT_FALSE(h);
  EXPECT_EQ(h.error().code, ErrorCode::invalid_data);
  EXPECT_EQ(h.error().message.rfind("lut.size", 0), 0u) << h.error().message;
}

}  // namespace
