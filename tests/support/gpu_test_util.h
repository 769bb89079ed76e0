// SPDX-License-Identifier: Apache-2.0
// Shared setup of the GPU-vs-CPU tests (tests/gpu/gpu_*_test.cpp): one validated headless device per
// test binary (also the render tests' device: render_fixture.h), helpers to run a compute shader
// over an input buffer, and the fp32 error model constants the tolerances are derived from
// (relative errors: test_util.h's rel_err).
//
// Device choice: HeadlessDevice picks a discrete/integrated GPU over a CPU device (Mesa's
// lavapipe); POLYVOL_VK_DEVICE=<substring of the name> overrides (e.g. POLYVOL_VK_DEVICE=llvmpipe).
// Validation: always on; a missing VK_LAYER_KHRONOS_validation fails the test (never a skip), and
// every test ends with EXPECT_NO_VALIDATION_MESSAGES().
#ifndef POLYVOL_TESTS_GPU_TEST_UTIL_H
#define POLYVOL_TESTS_GPU_TEST_UTIL_H

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "compute.h"
#include "headless.h"
#include "test_util.h"

namespace media::gpu_test {

// fp32 unit roundoff 2^-24 (half an ulp of 1).
inline constexpr double eps_f = 5.9604644775390625e-8;

// The process-wide device (created on first use; validation on), or nullptr with
// device_error() saying why.
inline std::string& device_error() {
  static std::string e;
  return e;
}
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
  if (!device_ptr()) throw std::runtime_error("no Vulkan device: " + device_error());
  return *device_ptr();
}

// First statement of every GPU test: fails (never skips) without a validated Vulkan 1.3 device.
#define POLYVOL_REQUIRE_DEVICE() \
  ASSERT_NE(::media::gpu_test::device_ptr(), nullptr) << "no Vulkan device: " << ::media::gpu_test::device_error()

#define POLYVOL_ASSERT_OK(expr)                                                   \
  do {                                                                          \
    const auto& polyvol_r_ = (expr);                                            \
    ASSERT_TRUE(polyvol_r_.ok()) << #expr << ": " << polyvol_r_.error().message; \
  } while (0)

#define EXPECT_NO_VALIDATION_MESSAGES()                                                             \
  do {                                                                                              \
    const std::vector<std::string> polyvol_msgs_ = ::media::gpu_test::device().validation_messages(); \
    EXPECT_TRUE(polyvol_msgs_.empty()) << polyvol_msgs_.size() << " validation message(s), first: "   \
                                       << (polyvol_msgs_.empty() ? "" : polyvol_msgs_.front());       \
  } while (0)

// Runs `spirv` (bindings: 0 = input storage buffer, 1 = output storage buffer, then `extra`) over
// n items with local size 64; returns the output (out_per_item floats per item).
template <class In>
std::vector<float> run_kernel(std::span<const uint32_t> spirv, const std::vector<In>& input, std::size_t out_per_item,
                              std::string* error) {
  vk::HeadlessDevice& dev = device();
  auto fail = [&](const Error& e) {
    *error = e.message;
    return std::vector<float>();
  };
  Result<vk::Buffer> in = vk::Buffer::create_from(dev, std::span<const In>(input));
  if (!in) return fail(in.error());
  Result<vk::Buffer> out = vk::Buffer::create(dev, input.size() * out_per_item * sizeof(float));
  if (!out) return fail(out.error());
  auto pipe = vk::ComputePipeline::create(
      dev, spirv, {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, 4);
  if (!pipe) return fail(pipe.error());
  vk::ComputePipeline p = std::move(pipe).value();
  if (auto r = p.bind(0, in.value()); !r) return fail(r.error());
  if (auto r = p.bind(1, out.value()); !r) return fail(r.error());
  const uint32_t n = uint32_t(input.size());
  if (auto r = p.dispatch_with(n, (n + 63) / 64); !r) return fail(r.error());
  Result<std::vector<float>> v = out.value().download_vector<float>(input.size() * out_per_item);
  if (!v) return fail(v.error());
  return std::move(v).value();
}

// A direction uniform on the sphere: rejection from the cube [-1, 1]³, keeping lengths in
// (0.1, 1] (away from the origin, so the normalisation is accurate); three uni(rng) per try.
inline glm::dvec3 random_unit(std::mt19937_64& rng, std::uniform_real_distribution<double>& uni) {
  for (;;) {
    glm::dvec3 v(2 * uni(rng) - 1, 2 * uni(rng) - 1, 2 * uni(rng) - 1);
    const double l = glm::length(v);
    if (l > 0.1 && l <= 1) return v / l;
  }
}

// A kernel over rays (tests/gpu/*.comp): binding 0 = the input storage buffer, 1 = the output
// storage buffer (out_bytes), 2 = a uniform block (ubo_bytes), then `extra`; 0–2 are bound, the
// caller binds the rest and fills the uniform block.
struct RayKernel {
  vk::Buffer in, out, ubo;
  vk::ComputePipeline pipe;
};
template <class In>
Result<RayKernel> make_ray_kernel(std::span<const uint32_t> spirv, const std::vector<In>& input, VkDeviceSize out_bytes,
                                  VkDeviceSize ubo_bytes, const std::vector<VkDescriptorType>& extra,
                                  uint32_t push_bytes) {
  vk::HeadlessDevice& dev = device();
  RayKernel k;
  Result<vk::Buffer> in = vk::Buffer::create_from(dev, std::span<const In>(input));
  if (!in) return in.error();
  Result<vk::Buffer> out = vk::Buffer::create(dev, out_bytes);
  if (!out) return out.error();
  Result<vk::Buffer> ubo = vk::Buffer::create(dev, ubo_bytes, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  if (!ubo) return ubo.error();
  std::vector<VkDescriptorType> bindings = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                            VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER};
  bindings.insert(bindings.end(), extra.begin(), extra.end());
  Result<vk::ComputePipeline> pipe = vk::ComputePipeline::create(dev, spirv, std::move(bindings), push_bytes);
  if (!pipe) return pipe.error();
  k.in = std::move(in).value();
  k.out = std::move(out).value();
  k.ubo = std::move(ubo).value();
  k.pipe = std::move(pipe).value();
  if (auto r = k.pipe.bind(0, k.in); !r) return r.error();
  if (auto r = k.pipe.bind(1, k.out); !r) return r.error();
  if (auto r = k.pipe.bind(2, k.ubo); !r) return r.error();
  return k;
}

}  // namespace media::gpu_test

#endif
