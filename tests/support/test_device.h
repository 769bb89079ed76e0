// SPDX-License-Identifier: Apache-2.0
// The process-wide Vulkan device of the GPU and render tests (tests/gpu, tests/render): one
// validated HeadlessDevice per test binary, created on first use, and the checks every such test
// makes of it.  (The tests of the volume renderer bring their own device as a caller would:
// vulkan_caller.h.)
//
// Device choice: HeadlessDevice picks a discrete/integrated GPU over a CPU device (Mesa's
// lavapipe); POLYVOL_VK_DEVICE=<substring of the name> overrides (e.g. POLYVOL_VK_DEVICE=llvmpipe).
// Validation: always on; a missing VK_LAYER_KHRONOS_validation fails the test (never a skip), and
// every test ends with EXPECT_NO_VALIDATION_MESSAGES().
#ifndef POLYVOL_TESTS_TEST_DEVICE_H
#define POLYVOL_TESTS_TEST_DEVICE_H

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "headless.h"

namespace media::test {

// Why there is no device (empty while there is one).
inline std::string& device_error() {
  static std::string e;
  return e;
}

// The process-wide device, or nullptr with device_error() saying why.
inline vk::HeadlessDevice* device_ptr() {
  static std::unique_ptr<vk::HeadlessDevice> dev = [] {
    Result<std::unique_ptr<vk::HeadlessDevice>> r = vk::HeadlessDevice::create();
    if (!r) {
      device_error() = r.error().message;
      return std::unique_ptr<vk::HeadlessDevice>();
    }
    std::unique_ptr<vk::HeadlessDevice> d = std::move(r).value();
    std::printf("[gpu] device: %s, subTexelPrecisionBits = %u, maintenance4 = %d\n", d->device_name().c_str(),
                d->subtexel_precision_bits(), int(d->maintenance4_enabled()));
    return d;
  }();
  return dev.get();
}

// The device; throws (the test fails with the reason) when there is none.
inline vk::HeadlessDevice& device() {
  vk::HeadlessDevice* d = device_ptr();
  if (!d) throw std::runtime_error("no Vulkan device: " + device_error());
  return *d;
}

}  // namespace media::test

// First statement of every GPU test: fails (never skips) without a validated Vulkan 1.3 device.
#define POLYVOL_REQUIRE_DEVICE() \
  ASSERT_NE(::media::test::device_ptr(), nullptr) << "no Vulkan device: " << ::media::test::device_error()

#define EXPECT_NO_VALIDATION_MESSAGES()                                                          \
  do {                                                                                           \
    const std::vector<std::string> polyvol_msgs_ = ::media::test::device().validation_messages(); \
    EXPECT_TRUE(polyvol_msgs_.empty()) << polyvol_msgs_.size() << " validation message(s), first: " \
                                       << (polyvol_msgs_.empty() ? "" : polyvol_msgs_.front());     \
  } while (0)

#endif  // POLYVOL_TESTS_TEST_DEVICE_H
