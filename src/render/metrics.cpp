// SPDX-License-Identifier: Apache-2.0
#include "metrics.h"

#include <cmath>
#include <limits>

namespace media::render {

ImageError compare_images(const ImageRgb& a, const ImageRgb& r) {
  if (a.width != r.width || a.height != r.height || a.rgb.size() != r.rgb.size()) {
    fail("compare_images.size", double(a.rgb.size()), "images must have the same size");
  }
  ImageError e;
  double se = 0.0, sr = 0.0;
  for (std::size_t i = 0; i < r.rgb.size(); ++i) {
    const double ref = r.rgb[i], d = double(a.rgb[i]) - ref;
    se += d * d;
    sr += ref * ref;
    e.peak = std::max(e.peak, ref);
    if (std::abs(d) > e.max_abs || std::isnan(d)) {
      e.max_abs = std::isnan(d) ? std::numeric_limits<double>::infinity() : std::abs(d);
      const std::size_t p = i / 3;
      e.max_x = int(p % std::size_t(r.width));
      e.max_y = int(p / std::size_t(r.width));
    }
  }
  const double mse = se / double(r.rgb.size());
  e.psnr_db = mse > 0.0 ? 10.0 * std::log10(e.peak * e.peak / mse) : std::numeric_limits<double>::infinity();
  e.relative_rmse = sr > 0.0 ? std::sqrt(se / sr) : std::numeric_limits<double>::quiet_NaN();
  return e;
}

}  // namespace media::render
