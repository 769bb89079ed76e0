// SPDX-License-Identifier: Apache-2.0
// One frame of polyvol's Vulkan layer as an engine records it: its own instance and device, a
// scene depth, one spotlight's shadow map, the four per-frame calls, a read-back written as PNG.
//   volumetric_frame TABLE.exr OUT.png
// TABLE.exr is a medium's table baked once by polyvol-bake (the build does it: CMakeLists.txt) and
// loaded at start-up.  The scene — a floor, a back wall and a plate under the spotlight — is ray
// cast on the CPU into both depth images, standing in for the engine's depth and shadow passes.
// Exit status 0 only when every call succeeds, the validation layer (when installed) reports
// nothing, and the frame is finite with light scattered into it.
#include <media/vulkan/volumetric.h>
#include <media/lut/lut_file.h>  // polyvol::lut: load_lut
#include "engine.h"  // the engine side: instance, device, memory, barriers
#include <png.h>
#include <glm/gtc/matrix_transform.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <tuple>
#include <vector>

namespace vk = media::vk;

// polyvol's calls return a media::Result: ok(), or error().message naming the call and field.
static bool succeeded(const media::Result<void>& r, const char* what) {
  if (!r) std::fprintf(stderr, "volumetric_frame: %s: %s\n", what, r.error().message.c_str());
  return r.ok();
}

// The engine's depth pass, by ray casting: Vulkan depth [0, 1] of the nearest of a floor (y = 0),
// a back wall (z = −40) and a 2 × 2 plate at height 4 under the light; row 0 is NDC y = −1.
static std::vector<float> depth_pass(const glm::mat4& view_proj, glm::vec3 origin, VkExtent2D e) {
  const glm::mat4 inv = glm::inverse(view_proj);
  std::vector<float> depth(std::size_t(e.width) * e.height, 1.0f);
  for (uint32_t y = 0; y < e.height; ++y)
    for (uint32_t x = 0; x < e.width; ++x) {
      const glm::vec4 far = inv * glm::vec4(2.0f * (x + 0.5f) / e.width - 1.0f, 2.0f * (y + 0.5f) / e.height - 1.0f, 1, 1);
      const glm::vec3 d = glm::vec3(far) / far.w - origin;
      float t = INFINITY;
      if (d.y < 0) t = -origin.y / d.y;
      if (d.z < 0) t = std::min(t, (-40.0f - origin.z) / d.z);
      const float tp = (4.0f - origin.y) / d.y;
      const glm::vec3 p = origin + tp * d;
      if (tp > 0 && std::abs(p.x) < 1 && std::abs(p.z + 12) < 1) t = std::min(t, tp);
      const glm::vec4 c = view_proj * glm::vec4(origin + t * d, 1.0f);
      if (std::isfinite(t) && t < 1.0f) depth[y * e.width + x] = std::clamp(c.z / c.w, 0.0f, 1.0f);
    }
  return depth;
}

static bool write_png(const char* path, const std::vector<float>& rgba, VkExtent2D e) {
  std::vector<unsigned char> rgb(std::size_t(e.width) * e.height * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    const float v = rgba[i / 3 * 4 + i % 3];
    rgb[i] = static_cast<unsigned char>(255.0f * std::pow(v / (1.0f + v), 1.0f / 2.2f) + 0.5f);  // Reinhard, gamma
  }
  png_image img{};
  img.version = PNG_IMAGE_VERSION, img.width = e.width, img.height = e.height, img.format = PNG_FORMAT_RGB;
  return png_image_write_to_file(&img, path, 0, rgb.data(), 0, nullptr) != 0;
}

static int render_frame(const char* table_path, const char* png_path) {
  media::Result<media::LoadedLut> table = media::load_lut(table_path);  // baked once, loaded at start-up
  if (!table) return std::fprintf(stderr, "volumetric_frame: %s\n", table.error().message.c_str()), 1;
  Engine gpu;
  if (!gpu.init()) return 1;
  const VkExtent2D size{160, 90}, shadow_size{128, 128};

  // Start-up: the context on the engine's device, and the medium from the file.
  vk::ContextCreateInfo info{gpu.pd, gpu.device, gpu.family, gpu.queue, size, &gpu.f2};
  auto context = vk::VolumetricContext::create(info);
  if (!context) return std::fprintf(stderr, "volumetric_frame: %s\n", context.error().message.c_str()), 1;
  std::unique_ptr<vk::VolumetricContext> ctx = std::move(context).value();
  gpu.destroy.push_back([&ctx] { ctx.reset(); });  // before the device goes
  auto medium = ctx->create_medium(table.value().lut);
  if (!medium) return std::fprintf(stderr, "volumetric_frame: %s\n", medium.error().message.c_str()), 1;

  // The camera and the spotlight (Vulkan clip space: y down, depth [0, 1]).
  vk::Viewer viewer;
  viewer.eye = {0.0f, 1.7f, 0.0f};
  glm::mat4 proj = glm::perspectiveRH_ZO(glm::radians(60.0f), float(size.width) / size.height, 0.1f, 100.0f);
  proj[1][1] *= -1.0f;
  viewer.view_proj = proj * glm::lookAt(viewer.eye, glm::vec3(0.0f, 2.0f, -12.0f), glm::vec3(0, 1, 0));
  viewer.extent = size;
  vk::Light light;  // spot, fixed falloff (the table's spotlight layers), inverse-square
  light.position = {0.0f, 7.0f, -12.0f};
  light.direction = {0.0f, -1.0f, 0.0f};
  light.intensity = glm::vec3(4000.0f, 3800.0f, 3400.0f);
  light.cos_outer = std::cos(glm::radians(30.0f));
  vk::ShadowMap shadow;
  shadow.extent = shadow_size;
  glm::mat4 light_proj = glm::perspectiveRH_ZO(glm::radians(62.0f), 1.0f, 0.1f, 30.0f);  // covers the cone
  light_proj[1][1] *= -1.0f;
  shadow.light_view_proj = light_proj * glm::lookAt(light.position, light.position + light.direction, glm::vec3(0, 0, -1));

  // The engine's images: scene depth, shadow map (from the "depth passes"), HDR colour target.
  const VkImageUsageFlags depth_usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  auto [depth_image, depth_view] = gpu.image(VK_FORMAT_D32_SFLOAT, size, depth_usage, VK_IMAGE_ASPECT_DEPTH_BIT);
  auto [shadow_image, shadow_view] = gpu.image(VK_FORMAT_D32_SFLOAT, shadow_size, depth_usage, VK_IMAGE_ASPECT_DEPTH_BIT);
  const VkFormat color_format = VK_FORMAT_R32G32B32A32_SFLOAT;
  const VkImageUsageFlags color_usage =
      VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  auto [color_image, color_view] = gpu.image(color_format, size, color_usage, VK_IMAGE_ASPECT_COLOR_BIT);
  vk::SceneDepth scene_depth{depth_image, depth_view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_FORMAT_D32_SFLOAT, depth_usage};
  shadow.image = shadow_image, shadow.view = shadow_view, shadow.usage = depth_usage;
  vk::ColorTarget target{color_image, color_view, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, color_format, color_usage};

  const std::vector<float> depth = depth_pass(viewer.view_proj, viewer.eye, size);
  const std::vector<float> shadow_depth = depth_pass(shadow.light_view_proj, light.position, shadow_size);
  auto [depth_upload, depth_data] = gpu.buffer(depth.size() * 4, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  auto [shadow_upload, shadow_data] = gpu.buffer(shadow_depth.size() * 4, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  std::memcpy(depth_data, depth.data(), depth.size() * 4);
  std::memcpy(shadow_data, shadow_depth.data(), shadow_depth.size() * 4);
  const VkDeviceSize pixels = VkDeviceSize(size.width) * size.height;
  auto [readback, readback_data] = gpu.buffer(pixels * 16, VK_BUFFER_USAGE_TRANSFER_DST_BIT);

  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO, nullptr, gpu.pool,
                                 VK_COMMAND_BUFFER_LEVEL_PRIMARY, 1};
  VkCommandBuffer cmd{};
  vkAllocateCommandBuffers(gpu.device, &ai, &cmd);
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  vkBeginCommandBuffer(cmd, &bi);
  // The engine's passes so far: depth and shadow depth uploaded, the scene's colour cleared.
  const VkImageAspectFlags D = VK_IMAGE_ASPECT_DEPTH_BIT, C = VK_IMAGE_ASPECT_COLOR_BIT;
  for (auto [buf, img, e] : {std::tuple{depth_upload, depth_image, size}, std::tuple{shadow_upload, shadow_image, shadow_size}}) {
    barrier(cmd, img, D, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
    VkBufferImageCopy region{0, 0, 0, {D, 0, 0, 1}, {0, 0, 0}, {e.width, e.height, 1}};
    vkCmdCopyBufferToImage(cmd, buf, img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    barrier(cmd, img, D, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  }
  barrier(cmd, color_image, C, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  const VkClearColorValue background{{0.02f, 0.02f, 0.03f, 1.0f}};
  const VkImageSubresourceRange all{C, 0, 1, 0, 1};
  vkCmdClearColorImage(cmd, color_image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &background, 1, &all);
  barrier(cmd, color_image, C, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);

  // polyvol's per-frame calls.
  bool ok = succeeded(ctx->begin_accumulation(cmd, scene_depth, viewer, medium.value()), "begin_accumulation") &&
            succeeded(ctx->render_volume(cmd, shadow, light), "render_volume") &&  // once per light
            succeeded(ctx->end_accumulation(cmd), "end_accumulation") &&
            succeeded(ctx->apply_lighting(cmd, target), "apply_lighting");  // C = L_in + C_scene · T

  barrier(cmd, color_image, C, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  VkBufferImageCopy region{0, 0, 0, {C, 0, 0, 1}, {0, 0, 0}, {size.width, size.height, 1}};
  vkCmdCopyImageToBuffer(cmd, color_image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback, 1, &region);
  vkEndCommandBuffer(cmd);
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.commandBufferCount = 1, si.pCommandBuffers = &cmd;
  ok = ok && check(vkQueueSubmit(gpu.queue, 1, &si, VK_NULL_HANDLE) == VK_SUCCESS, "vkQueueSubmit") &&
       check(vkQueueWaitIdle(gpu.queue) == VK_SUCCESS, "vkQueueWaitIdle");
  if (!ok) return 1;

  // The frame: finite, and brighter than the background where the cone scatters light.
  std::vector<float> rgba(pixels * 4);
  std::memcpy(rgba.data(), readback_data, rgba.size() * 4);
  float brightest = 0.0f;
  bool finite = true;
  for (std::size_t i = 0; i < rgba.size(); ++i)
    if (i % 4 != 3) finite &= std::isfinite(rgba[i]), brightest = std::max(brightest, rgba[i]);  // RGB
  // The background is at most 0.03 (times T ≤ 1); the in-scatter near the light is ~1.5 here, so
  // 0.1 is far from both: below it, no light reached the frame.
  std::printf("brightest value %.4g (background 0.03)\n", brightest);
  ok = check(finite, "finite frame") && check(brightest > 0.1f, "in-scatter in the frame") &&
       check(write_png(png_path, rgba, size), "writing the PNG");
  if (ok) std::printf("wrote %s (%ux%u)\n", png_path, size.width, size.height);
  return ok ? 0 : 1;
}

int main(int argc, char** argv) {
  if (argc != 3) return std::fprintf(stderr, "usage: volumetric_frame TABLE.exr OUT.png\n"), 2;
  int rc = 1;
  try {
    rc = render_frame(argv[1], argv[2]);
  } catch (const std::exception& e) {  // the engine helpers' failures (engine.h)
    std::fprintf(stderr, "volumetric_frame: %s\n", e.what());
  }
  // Checked once the context, the engine's objects and the device are gone: their destruction
  // is validated too.
  return rc == 0 && check(validation_messages == 0, "a run without validation messages") ? 0 : 1;
}
