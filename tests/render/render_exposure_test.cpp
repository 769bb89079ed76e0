// SPDX-License-Identifier: Apache-2.0
// The PNG exposure adapted to the image (src/render/image.h auto_exposure) against its closed
// form on synthetic HDR images.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "image.h"

namespace media::render {
namespace {

ImageRgb grey_image(const std::vector<double>& y) {
  ImageRgb img(int(y.size()), 1);
  for (std::size_t i = 0; i < y.size(); ++i) {
    for (int c = 0; c < 3; ++c) img.rgb[3 * i + std::size_t(c)] = float(y[i]);
  }
  return img;
}

// Rec. 709 weights sum to 1, so a grey pixel's Y is its value (to one rounding of the weighted
// sum); the values below are fp32-exact (powers of two).  A log-average of N values carries
// ≤ N · 2.2e-16 of summation error (N ≤ 100) and exp one more rounding: the bar is 1e-12.
TEST(Exposure, ClosedFormOfAnHdrImage) {
  // 50 pixels at 1/64, 49 at 4, one at 16384 (a light source, 10^6 above the rest): nearest ranks
  // Y_1 = 1/64, Y_99 = 4 (rank 98 of 0…99), floor 4e-4: every pixel counts.
  std::vector<double> y(100, 1.0 / 64.0);
  for (int i = 50; i < 99; ++i) y[std::size_t(i)] = 4.0;
  y[99] = 16384.0;
  const double lbar = std::exp((50.0 * std::log(1.0 / 64.0) + 49.0 * std::log(4.0) + std::log(16384.0)) / 100.0);
  // A fixed key: key / L̄.
  EXPECT_LE(std::abs(auto_exposure(grey_image(y), kExposureKey) / (kExposureKey / lbar) - 1.0), 1e-12);
  EXPECT_LE(std::abs(auto_exposure(grey_image(y), 0.5) / (0.5 / lbar) - 1.0), 1e-12);
  // The estimated key: 0.18 · 4^((2 log₂ L̄ − log₂ Y_1 − log₂ Y_99)/(log₂ Y_99 − log₂ Y_1)),
  // log₂ Y_1 = −6, log₂ Y_99 = 2 (a few roundings more: the same bar).
  const double key = 0.18 * std::pow(4.0, (2.0 * std::log2(lbar) + 6.0 - 2.0) / 8.0);
  EXPECT_LE(std::abs(auto_exposure_key(grey_image(y)) / key - 1.0), 1e-12);
  EXPECT_LE(std::abs(auto_exposure(grey_image(y)) / (key / lbar) - 1.0), 1e-12);
  // Scale invariance: exposure(k img) = exposure(img)/k (k a power of two: exact).
  for (double& v : y) v *= 1024.0;
  EXPECT_LE(std::abs(auto_exposure(grey_image(y)) * 1024.0 / (key / lbar) - 1.0), 1e-12);
}

// A low-key image (most pixels near the bottom of the range, a bright 1 %) gets a key below 0.18,
// a high-key one above; both within [0.045, 0.72] (the exponent clamped to [−1, 1]).
TEST(Exposure, EstimatedKeyFollowsTheImage) {
  std::vector<double> low(200, 0.01), high(200, 1.0);
  for (int i = 0; i < 4; ++i) low[std::size_t(i)] = 1.0, high[std::size_t(i)] = 0.01;
  low[5] = 0.5, high[5] = 0.02;
  const double kl = auto_exposure_key(grey_image(low)), kh = auto_exposure_key(grey_image(high));
  EXPECT_LT(kl, 0.18);
  EXPECT_GT(kh, 0.18);
  EXPECT_GE(kl, 0.045);
  EXPECT_LE(kh, 0.72);
  EXPECT_EQ(auto_exposure_key(grey_image(std::vector<double>(16, 0.3))), 0.18);  // no range: 0.18
}

TEST(Exposure, UnlitBackgroundIsLeftOut) {
  // 90 % black (and 5 % at 1e-6, below the floor 1e-4 · 2): the lit 5 % at 2 decide, 0.18/2.
  std::vector<double> y(100, 0.0);
  for (int i = 90; i < 95; ++i) y[std::size_t(i)] = 1e-6;
  for (int i = 95; i < 100; ++i) y[std::size_t(i)] = 2.0;
  EXPECT_DOUBLE_EQ(auto_exposure(grey_image(y), kExposureKey), 0.09);
  // Colour: Y = 0.2126 R + 0.7152 G + 0.0722 B.
  ImageRgb img(4, 4);
  for (std::size_t p = 0; p < 16; ++p) img.rgb[3 * p] = 1.0f, img.rgb[3 * p + 1] = 0.5f, img.rgb[3 * p + 2] = 0.25f;
  EXPECT_LE(std::abs(auto_exposure(img, kExposureKey) / (0.18 / (0.2126 + 0.7152 * 0.5 + 0.0722 * 0.25)) - 1.0), 1e-12);
}

TEST(Exposure, DegenerateImages) {
  EXPECT_EQ(auto_exposure(ImageRgb()), 1.0);                          // no pixels
  EXPECT_EQ(auto_exposure(grey_image(std::vector<double>(64, 0.0))), 1.0);  // no light
  std::vector<double> y(64, 0.5);
  y[3] = std::numeric_limits<double>::quiet_NaN();
  y[7] = std::numeric_limits<double>::infinity();
  const double e = auto_exposure(grey_image(y));  // the non-finite pixels are skipped; uniform: key 0.18
  EXPECT_DOUBLE_EQ(e, 0.36);
  EXPECT_TRUE(std::isfinite(e));
}

}  // namespace
}  // namespace media::render
