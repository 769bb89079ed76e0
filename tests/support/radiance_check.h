// SPDX-License-Identifier: Apache-2.0
// The radiance check of every image a render or Vulkan test reads back (render_fixture.h's
// CheckedRenderer, vulkan_caller.h's accumulation reads): each colour value finite and ≥ 0,
// exactly — the library clamps the accumulation where it becomes final, and scene colours and
// the ray-marching baseline are sums of non-negative terms.  Reports the count and the worst
// value as a test failure.
#ifndef POLYVOL_TESTS_RADIANCE_CHECK_H
#define POLYVOL_TESTS_RADIANCE_CHECK_H

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>

namespace media::test {

// values: rows of `width` texels of `stride` floats, the first `channels` of each checked.
inline void expect_radiance(const float* values, std::size_t count, std::size_t stride, std::size_t channels,
                            std::size_t width, const char* what) {
  std::size_t bad = 0, worst = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (i % stride >= channels) continue;
    const float v = values[i];
    if (std::isfinite(v) && v >= 0.0f) continue;
    if (bad++ == 0 || !std::isfinite(v) || (std::isfinite(values[worst]) && v < values[worst])) worst = i;
  }
  if (bad == 0) return;
  const std::size_t px = worst / stride;
  ADD_FAILURE() << what << ": " << bad << " values negative or not finite, worst " << values[worst] << " at pixel ("
                << px % width << ", " << px / width << ") channel " << worst % stride;
}

}  // namespace media::test

#endif  // POLYVOL_TESTS_RADIANCE_CHECK_H
