// SPDX-License-Identifier: Apache-2.0
// Resource hygiene of the Vulkan layer: creating and destroying a VolumetricContext (with
// an uploaded medium) 100 times on one device leaks nothing; images created without the usage the
// context needs are refused with an error naming the field, not recorded (WrongUsage… below).
//
// How a leak would show: every context owns device memory (the accumulation target, its
// depth-stencil, uniform and vertex buffers, the LUT image: ≥ 0.5 MB here); on lavapipe device
// memory is host memory, so a context that fails to free it grows the process's resident set
// by ≥ 50 MB over 100 cycles.  The bar, 8 MB, leaves room for allocator caches and the
// validation layer's bookkeeping: measured growth after the warm-up is +3.5 MB (~35 KB per
// cycle, an order of magnitude below one context's device memory; whether it is the layer's or
// the driver's caches is not yet pinned down).  In the sanitizer tree (part of `make test`) the
// same test asks LeakSanitizer instead of the resident set (below).  Validation must stay silent
// (object lifetimes, destroy order).
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "headless.h"
#include "vulkan_caller.h"

#if defined(__SANITIZE_ADDRESS__)
#define POLYVOL_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define POLYVOL_TEST_ASAN 1
#endif
#endif
#ifdef POLYVOL_TEST_ASAN
#include <sanitizer/lsan_interface.h>
#endif
#include "media/tables/point_light_table.h"
#include "media/tables/medium_lut.h"
#include "media/vulkan/volumetric.h"

namespace media {
namespace {

using vk::test::context_info;  // a context on a device for frames up to an extent (vulkan_caller.h)

void expect_validation_silent(const vk::HeadlessDevice& dev) {
  const std::vector<std::string> msgs = dev.validation_messages();
  EXPECT_TRUE(msgs.empty()) << msgs.size() << " validation message(s), first: " << (msgs.empty() ? "" : msgs.front());
}

// begin_accumulation of `ctx` with `medium` over a whole `extent` frame, in a submitted command
// buffer; its result (the tests here expect a refusal, so nothing is recorded to end).
Result<void> begin_with(vk::HeadlessDevice& dev, vk::VolumetricContext& ctx,
                        const std::shared_ptr<vk::DeviceMedium>& medium, VkExtent2D extent) {
  Result<void> begun;
  const Result<void> sub = dev.submit_and_wait([&](VkCommandBuffer cmd) {
    vk::Viewer viewer;
    viewer.extent = extent;
    begun = ctx.begin_accumulation(cmd, vk::SceneDepth{}, viewer, medium);
  });
  if (!sub) return sub.error();
  return begun;
}

long resident_kib() {
  std::ifstream f("/proc/self/status");
  std::string key;
  while (f >> key) {
    if (key == "VmRSS:") {
      long v = 0;
      f >> v;
      return v;
    }
    std::getline(f, key);
  }
  return -1;
}

TEST(VulkanLifecycle, HundredContextsLeakNothing) {
  auto dev_r = vk::HeadlessDevice::create();
  ASSERT_TRUE(dev_r.ok()) << dev_r.error().message;
  std::unique_ptr<vk::HeadlessDevice> dev = std::move(dev_r).value();
  LutOptions o;
  o.nx = 64;
  o.nz = 16;
  o.spot_layers = false;
  const MediumLut lut = MediumLut::build(Medium({{PhaseFunction::henyey_greenstein(0.37), Rgb(0.01, 0.02, 0.03)}},
                                                Rgb(0.001)),
                                         o);
  const vk::ContextCreateInfo ci = context_info(*dev, VkExtent2D{128, 72});
  auto cycle = [&]() {
    auto ctx = vk::VolumetricContext::create(ci);
    ASSERT_TRUE(ctx.ok()) << ctx.error().message;
    auto dm = ctx.value()->create_medium(lut);
    ASSERT_TRUE(dm.ok()) << dm.error().message;
  };
  for (int i = 0; i < 5; ++i) cycle();  // warm-up: driver and allocator caches
  vkDeviceWaitIdle(dev->device());
  const long before = resident_kib();
  for (int i = 0; i < 100; ++i) cycle();
  vkDeviceWaitIdle(dev->device());
  const long after = resident_kib();
  std::printf("[vulkan] 100 context create/destroy cycles: resident set %ld -> %ld KiB (%+ld KiB)\n", before, after,
              after - before);
  ASSERT_GT(before, 0);
#ifdef POLYVOL_TEST_ASAN
  // Under AddressSanitizer the resident set says nothing: its quarantine holds freed memory back
  // (256 MB by default; measured +22 MB here).  LeakSanitizer does the accounting instead, now,
  // with the device alive (so the driver's own allocations are reachable): any allocation the
  // 105 cycles left unreachable is reported and fails the test (scripts/test-sanitizers.sh runs
  // with detect_leaks=1; the driver's suppressions apply, lsan-mesa.supp).
  EXPECT_EQ(__lsan_do_recoverable_leak_check(), 0) << "LeakSanitizer found leaks after 100 cycles";
#else
  EXPECT_LT(after - before, 8 * 1024);
#endif
  expect_validation_silent(*dev);
}

// Images created without the usage the library needs: a scene depth and a shadow map that are not
// SAMPLED, a colour target that is not a COLOR_ATTACHMENT.  Recording a sample from such an image
// is undefined behaviour on a real device (validation would flag it at record time); the context
// must refuse each with invalid_data naming the field and the declared usage, record nothing
// for it, and stay usable.  The command buffer is never submitted, and validation stays silent.
TEST(VulkanLifecycle, WrongUsageIsAnErrorNotACrash) {
  auto dev_r = vk::HeadlessDevice::create();
  ASSERT_TRUE(dev_r.ok()) << dev_r.error().message;
  std::unique_ptr<vk::HeadlessDevice> dev = std::move(dev_r).value();
  VkDevice d = dev->device();
  const VkExtent2D ext{32, 16};
  // A depth image usable only as an attachment (no SAMPLED bit), and a sampled one.
  const VkPhysicalDevice pd = dev->physical_device();
  vk::OwnedImage bad = vk::test::depth_image(pd, d, ext, 1, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT);
  vk::OwnedImage good =
      vk::test::depth_image(pd, d, ext, 1, VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT);
  ASSERT_TRUE(bad.image && good.image);
  const VkImage bad_img = bad.image, good_img = good.image;
  const VkImageView bad_view = bad.view, good_view = good.view;
  LutOptions o;
  o.nx = 64;
  o.nz = 16;
  o.spot_layers = false;
  const MediumLut lut = MediumLut::build(Medium({{PhaseFunction::isotropic(), Rgb(0.01)}}, Rgb(0.001)), o);
  const vk::ContextCreateInfo ci = context_info(*dev, ext);
  {
    auto ctx_r = vk::VolumetricContext::create(ci);
    ASSERT_TRUE(ctx_r.ok()) << ctx_r.error().message;
    auto& ctx = *ctx_r.value();
    auto dm = ctx.create_medium(lut);
    ASSERT_TRUE(dm.ok()) << dm.error().message;
    VkCommandPoolCreateInfo pi{};
    pi.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    pi.queueFamilyIndex = dev->queue_family();
    VkCommandPool pool = VK_NULL_HANDLE;
    ASSERT_EQ(vkCreateCommandPool(d, &pi, nullptr, &pool), VK_SUCCESS);
    Result<VkCommandBuffer> allocated = vk::allocate_command_buffer(d, pool);
    ASSERT_TRUE(allocated.ok()) << allocated.error().message;
    const VkCommandBuffer cmd = allocated.value();
    VkCommandBufferBeginInfo bi{};
    bi.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    ASSERT_EQ(vkBeginCommandBuffer(cmd, &bi), VK_SUCCESS);
    vk::Viewer viewer;
    viewer.view_proj = glm::mat4(1.0f);
    viewer.view_proj[2][3] = 1.0f;  // a non-singular projective matrix
    viewer.view_proj[3][3] = 0.0f;
    viewer.view_proj[3][2] = 0.1f;
    viewer.extent = ext;
    auto expect_usage_error = [](const auto& r, const char* field) {
      ASSERT_FALSE(r.ok()) << field << " accepted";
      EXPECT_EQ(r.error().code, ErrorCode::invalid_data);
      EXPECT_NE(r.error().message.find(field), std::string::npos) << r.error().message;
      EXPECT_NE(r.error().message.find("DEPTH_STENCIL_ATTACHMENT"), std::string::npos) << r.error().message;
      EXPECT_EQ(r.error().message.find('\n'), std::string::npos) << r.error().message;
    };
    // The scene depth: declared (truthfully) without SAMPLED.
    vk::SceneDepth bad_depth{bad_img, bad_view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_FORMAT_D32_SFLOAT,
                             VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT};
    expect_usage_error(ctx.begin_accumulation(cmd, bad_depth, viewer, dm.value()), "scene_depth.usage");
    // The context is still usable: a frame with a good depth, a shadow map lacking SAMPLED.
    vk::SceneDepth good_depth{good_img, good_view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_FORMAT_D32_SFLOAT,
                              VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT};
    auto begun = ctx.begin_accumulation(cmd, good_depth, viewer, dm.value());
    ASSERT_TRUE(begun.ok()) << begun.error().message;
    vk::ShadowMap shadow;
    shadow.image = bad_img;
    shadow.view = bad_view;
    shadow.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
    shadow.extent = ext;
    vk::Light light;
    light.type = vk::LightType::spot;
    light.position = glm::vec3(0.0f, 2.0f, 0.0f);
    expect_usage_error(ctx.render_volume(cmd, shadow, light), "shadow_map.usage");
    auto ended = ctx.end_accumulation(cmd);
    ASSERT_TRUE(ended.ok()) << ended.error().message;
    // The colour target: declared without COLOR_ATTACHMENT.
    vk::ColorTarget target;
    target.image = bad_img;
    target.view = bad_view;
    target.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
    expect_usage_error(ctx.apply_lighting(cmd, target), "target.usage");
    vkEndCommandBuffer(cmd);
    vkDestroyCommandPool(d, pool, nullptr);  // never submitted
  }
  bad.reset();
  good.reset();
  expect_validation_silent(*dev);
}

// Handles outlive their context and the device: ~VolumetricContext frees the resources of the
// handles still held, so dropping a DeviceMedium or DeviceLightTable afterwards — here after the
// device too, the order that used to call vkDestroyImage on a destroyed device and crash — frees
// nothing; a second context refuses the released medium with an error naming it.
TEST(VulkanLifecycle, HandlesReleasedAfterTheirContextAndDevice) {
  auto dev_r = vk::HeadlessDevice::create();
  ASSERT_TRUE(dev_r.ok()) << dev_r.error().message;
  std::unique_ptr<vk::HeadlessDevice> dev = std::move(dev_r).value();
  LutOptions o;
  o.nx = 32;
  o.nz = 8;
  o.spot_layers = false;
  const Medium medium({{PhaseFunction::henyey_greenstein(0.37), Rgb(0.01, 0.02, 0.03)}}, Rgb(0.001));
  const MediumLut lut = MediumLut::build(medium, o);
  const vk::ContextCreateInfo ci = context_info(*dev, VkExtent2D{32, 18});
  std::shared_ptr<vk::DeviceMedium> dm, vacuum;
  std::shared_ptr<vk::DeviceLightTable> table;
  {
    auto ctx = vk::VolumetricContext::create(ci);
    ASSERT_TRUE(ctx.ok()) << ctx.error().message;
    auto m = (*ctx)->create_medium(lut);
    ASSERT_TRUE(m.has_value()) << m.error().message;
    dm = *m;
    auto v = (*ctx)->create_medium(Medium({}, Rgb(0.01)));
    ASSERT_TRUE(v.has_value()) << v.error().message;
    vacuum = *v;
    auto t = (*ctx)->create_light_table(PointLightTable(medium, Attenuation::polynomial(0.5, 0.1, 0.01), 10.0,
                                                        PointLightTableOptions{8, 8}));
    ASSERT_TRUE(t.has_value()) << t.error().message;
    table = *t;
    vkDeviceWaitIdle(dev->device());
  }  // the context goes first, the handles stay held
  {
    auto ctx2 = vk::VolumetricContext::create(ci);
    ASSERT_TRUE(ctx2.ok()) << ctx2.error().message;
    const Result<void> begun = begin_with(*dev, **ctx2, dm, ci.max_extent);
    ASSERT_FALSE(begun.ok());
    EXPECT_EQ(begun.error().code, ErrorCode::invalid_data);
    EXPECT_EQ(begun.error().message.rfind("medium: was released", 0), 0u) << begun.error().message;
  }
  expect_validation_silent(*dev);
  dev.reset();  // then the device
  dm.reset();   // and only now the handles: nothing left to free, no call on the dead device
  vacuum.reset();
  table.reset();
  SUCCEED();
}

// A handle belongs to the context that created it: another context's frame refuses it by name
// (its resources are freed with their own context, which may go while the other's frame runs).
TEST(VulkanLifecycle, HandlesOfAnotherContextAreRefused) {
  auto dev_r = vk::HeadlessDevice::create();
  ASSERT_TRUE(dev_r.ok()) << dev_r.error().message;
  std::unique_ptr<vk::HeadlessDevice> dev = std::move(dev_r).value();
  const vk::ContextCreateInfo ci = context_info(*dev, VkExtent2D{32, 18});
  auto a = vk::VolumetricContext::create(ci);
  auto b = vk::VolumetricContext::create(ci);
  ASSERT_TRUE(a.ok() && b.ok());
  auto dm = (*a)->create_medium(Medium({}, Rgb(0.01)));
  ASSERT_TRUE(dm.has_value()) << dm.error().message;
  const Result<void> begun = begin_with(*dev, **b, *dm, ci.max_extent);
  ASSERT_FALSE(begun.ok());
  EXPECT_EQ(begun.error().code, ErrorCode::invalid_data);
  EXPECT_EQ(begun.error().message, "medium: was created by another VolumetricContext");
  expect_validation_silent(*dev);
}

// A failed Vulkan call keeps its VkResult for the caller (Error::vk_result), besides its name in
// the message.
TEST(VulkanLifecycle, VulkanErrorKeepsTheVkResult) {
  const Error e = vk::vulkan_error("vkAllocateMemory", VK_ERROR_OUT_OF_DEVICE_MEMORY);
  EXPECT_EQ(e.code, ErrorCode::vulkan);
  EXPECT_EQ(e.vk_result, VK_ERROR_OUT_OF_DEVICE_MEMORY);
  EXPECT_EQ(e.message, "vkAllocateMemory failed: VK_ERROR_OUT_OF_DEVICE_MEMORY");
  const Result<void> r = e;
  EXPECT_EQ(r.error().vk_result, VK_ERROR_OUT_OF_DEVICE_MEMORY);
}

}  // namespace
}  // namespace media
