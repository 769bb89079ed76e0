// SPDX-License-Identifier: Apache-2.0
// Shared setup of the GPU-vs-CPU tests (tests/gpu/gpu_*_test.cpp): the process-wide validated
// headless device (test_device.h), a helper to run a compute shader over an input buffer, and the
// fp32 error model constants the tolerances are derived from (relative errors: test_util.h's
// rel_err).
#ifndef POLYVOL_TESTS_GPU_TEST_UTIL_H
#define POLYVOL_TESTS_GPU_TEST_UTIL_H

#include <gtest/gtest.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "compute.h"
#include "headless.h"
#include "test_device.h"
#include "test_util.h"

namespace media::gpu_test {

// fp32 unit roundoff 2^-24 (half an ulp of 1).
inline constexpr double eps_f = 5.9604644775390625e-8;

using ::media::test::device;
using ::media::test::device_error;
using ::media::test::device_ptr;

#define POLYVOL_ASSERT_OK(expr)                                                   \
  do {                                                                          \
    const auto& polyvol_r_ = (expr);                                            \
    ASSERT_TRUE(polyvol_r_.ok()) << #expr << ": " << polyvol_r_.error().message; \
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

}  // namespace media::gpu_test

#endif
