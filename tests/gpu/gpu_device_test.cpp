// SPDX-License-Identifier: Apache-2.0
// The headless Vulkan device and the compute helpers: device choice, validation policy (the
// messenger really records messages), error results, buffer and image round trips.
#include <gtest/gtest.h>

#include <cstdlib>

#include "gpu_device_test_shaders.h"
#include "gpu_test_util.h"
#include "media/half.h"

namespace media {
namespace {

TEST(GpuDevice, CreatesValidatedDevice) {
  POLYVOL_REQUIRE_DEVICE();
  vk::HeadlessDevice& d = gpu_test::device();
  EXPECT_GE(d.properties().apiVersion, VK_API_VERSION_1_3);
  EXPECT_GE(d.subtexel_precision_bits(), 4u);  // the spec's minimum
  std::printf("[gpu] %s: Vulkan %u.%u, subTexelPrecisionBits %u, mipmapPrecisionBits %u, maintenance4 %d\n",
              d.device_name().c_str(), VK_API_VERSION_MAJOR(d.properties().apiVersion),
              VK_API_VERSION_MINOR(d.properties().apiVersion), d.subtexel_precision_bits(),
              d.properties().limits.mipmapPrecisionBits, int(d.maintenance4_enabled()));
  EXPECT_NO_VALIDATION_MESSAGES();
}

TEST(GpuDevice, MessengerRecordsValidationErrors) {
  POLYVOL_REQUIRE_DEVICE();
  vk::HeadlessDevice& d = gpu_test::device();
  ASSERT_TRUE(d.validation_messages().empty());
  // A deliberate error (VUID-VkBufferCreateInfo-size-00912: size must be > 0) proves that the
  // layer is active and the messenger records; then the list is cleared.
  VkBufferCreateInfo bi{};
  bi.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  bi.size = 0;
  bi.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  VkBuffer b = VK_NULL_HANDLE;
  if (vkCreateBuffer(d.device(), &bi, nullptr, &b) == VK_SUCCESS && b != VK_NULL_HANDLE) {
    vkDestroyBuffer(d.device(), b, nullptr);
  }
  const std::vector<std::string> msgs = d.validation_messages();
  ASSERT_FALSE(msgs.empty());
  EXPECT_NE(msgs.front().find("00912"), std::string::npos) << msgs.front();
  d.clear_validation_messages();
  EXPECT_NO_VALIDATION_MESSAGES();
}

TEST(GpuDevice, UnknownDeviceNameIsAnError) {
  // POLYVOL_VK_DEVICE would override device_name: take it out of the environment for this call
  // (and put it back), so the test runs whatever device the suite was pointed at.
  const char* env = std::getenv("POLYVOL_VK_DEVICE");
  const std::string saved = env ? env : "";
  if (env) ::unsetenv("POLYVOL_VK_DEVICE");
  vk::HeadlessOptions o;
  o.device_name = "no such device 8d1f";
  Result<std::unique_ptr<vk::HeadlessDevice>> r = vk::HeadlessDevice::create(o);
  if (env) ::setenv("POLYVOL_VK_DEVICE", saved.c_str(), 1);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::unsupported);
  EXPECT_NE(r.error().message.find("no such device 8d1f"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("devices:"), std::string::npos) << r.error().message;
}

TEST(GpuDevice, ErrorsNameTheCall) {
  EXPECT_EQ(vk::to_string(VK_ERROR_DEVICE_LOST), "VK_ERROR_DEVICE_LOST");
  EXPECT_EQ(vk::to_string(VkResult(-123456)), "VkResult(-123456)");
  const Error e = vk::vulkan_error("vkQueueSubmit", VK_ERROR_OUT_OF_DEVICE_MEMORY);
  EXPECT_EQ(e.code, ErrorCode::vulkan);
  EXPECT_EQ(e.message, "vkQueueSubmit failed: VK_ERROR_OUT_OF_DEVICE_MEMORY");
}

TEST(GpuDevice, BufferRoundTripAndBounds) {
  POLYVOL_REQUIRE_DEVICE();
  vk::HeadlessDevice& d = gpu_test::device();
  const std::vector<float> v = {1.0f, 2.5f, -3.0f, 0.125f};
  auto b = vk::Buffer::create_from(d, std::span<const float>(v));
  POLYVOL_ASSERT_OK(b);
  auto back = b.value().download_vector<float>(4);
  POLYVOL_ASSERT_OK(back);
  EXPECT_EQ(back.value(), v);
  vk::Buffer buf = std::move(b).value();
  EXPECT_FALSE(buf.upload(v.data(), 17, 0).ok());
  EXPECT_FALSE(buf.download_vector<float>(5).ok());
  EXPECT_NO_VALIDATION_MESSAGES();
}

TEST(GpuDevice, ImageUploadAndPipelineDispatch) {
  POLYVOL_REQUIRE_DEVICE();
  vk::HeadlessDevice& d = gpu_test::device();
  // Half and float 2D-array images upload without validation messages; a wrong texel count is
  // an invalid_data error.
  std::vector<float> texels(8 * 4 * 3 * 4);
  for (std::size_t i = 0; i < texels.size(); ++i) texels[i] = float(i) * 0.37f;
  for (vk::TexelFormat f : {vk::TexelFormat::rgba32f, vk::TexelFormat::rgba16f}) {
    vk::ImageDesc desc{8, 4, 3, f, VK_FILTER_LINEAR};
    auto img = vk::SampledImage::create(d, desc, texels);
    POLYVOL_ASSERT_OK(img);
    EXPECT_NE(img.value().view(), VkImageView(VK_NULL_HANDLE));
  }
  vk::ImageDesc bad{8, 4, 2, vk::TexelFormat::rgba32f, VK_FILTER_LINEAR};
  auto img = vk::SampledImage::create(d, bad, texels);
  ASSERT_FALSE(img.ok());
  EXPECT_EQ(img.error().code, ErrorCode::invalid_data);
  // A dispatch through the embedded SPIR-V.
  struct In {
    float a[4], b[4], c[4];
  };
  std::vector<In> in(100, In{{0.3f, 0.5f, 0.0f, 10.0f}, {0.5f, 0, 0, 0}, {0.5f, 0.2f, 1.0f, 0.3f}});
  std::string err;
  const std::vector<float> out = gpu_test::run_kernel(phase_comp_spirv, in, 20, &err);
  ASSERT_EQ(out.size(), 2000u) << err;
  EXPECT_NEAR(out[0], MEDIA_INV_4PI, 1e-7);
  EXPECT_NEAR(out[20 * 99 + 13], 0.0, 1e-7);  // sample_isotropic(0.5) = 0
  EXPECT_NO_VALIDATION_MESSAGES();
}

}  // namespace
}  // namespace media
