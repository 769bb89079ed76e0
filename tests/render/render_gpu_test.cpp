// SPDX-License-Identifier: Apache-2.0
// The Vulkan in-scatter (polygonal light volumes, VolumetricContext) against the CPU reference
// for every demo scene and light type, on the very same read-back shadow maps and scene depth.
//
// Bars: PSNR ≥ 40 dB (peak = the reference's brightest channel value) and relative RMSE ≤ 1 %.
// Error budget: the volume has no geometric approximation of its own (kernels/shadow_volume.h),
// so what is left is the medium table's interpolation error (≤ ~1e-3 relative at 512 × 128 for
// this fog), float arithmetic in the shaders (~1e-6 relative, up to ~1e-4 in the exponents of
// long rays), and rasterisation at silhouettes where a pixel centre grazes a volume face (isolated
// pixels).  A systematic disagreement (a missing lit segment, a wrong sign) costs far more than
// 1 %.  Validation layers must stay silent.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <tuple>

#include "render_fixture.h"

namespace mr = media::render;
namespace fx = media::render::fixture;

namespace {

constexpr int kWidth = 128, kHeight = 72;

class SceneLight : public ::testing::TestWithParam<std::tuple<std::string, mr::LightKind>> {};

TEST_P(SceneLight, VolumeMatchesTheReference) {
  const auto& [name, kind] = GetParam();
  const mr::Scene scene = *mr::make_scene(name);
  const mr::RenderSettings s = fx::settings(kind, kWidth, kHeight);
  fx::device().clear_validation_messages();
  const fx::Comparison c = fx::render_and_compare(scene, scene.light(kind), s);
  std::printf("%s / %s: %s\n", name.c_str(), std::string(mr::to_string(kind)).c_str(), fx::describe(c).c_str());
  for (const auto& p : c.frame.gpu_ms) std::printf("  gpu %-22s %8.3f ms\n", p.pass.c_str(), p.ms);
  fx::expect_matches_reference(name + " / " + std::string(mr::to_string(kind)), c);
}

std::string param_name(const ::testing::TestParamInfo<SceneLight::ParamType>& info) {
  std::string n = std::get<0>(info.param) + "_" + std::string(mr::to_string(std::get<1>(info.param)));
  for (char& ch : n) {
    if (ch == '-') ch = '_';
  }
  return n;
}

INSTANTIATE_TEST_SUITE_P(AllScenes, SceneLight,
                         ::testing::Combine(::testing::Values("dusty-room", "street", "forest"),
                                            ::testing::Values(mr::LightKind::directional, mr::LightKind::spot,
                                                              mr::LightKind::omni)),
                         param_name);

}  // namespace
