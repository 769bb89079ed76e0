// SPDX-License-Identifier: Apache-2.0
// Image error metrics against a reference, over all pixels and all three channels:
//   relative RMSE = ‖a − r‖₂ / ‖r‖₂        (dimensionless; 0.01 = 1 %),
//   PSNR = 10 log10(peak² / MSE),  MSE = ‖a − r‖₂² / (3 W H),  peak = max over the REFERENCE
//          image of its channel values (the brightest reference channel; not 1, since the images
//          are linear radiance of arbitrary scale).
#ifndef POLYVOL_SRC_RENDER_METRICS_H
#define POLYVOL_SRC_RENDER_METRICS_H

#include "image.h"

namespace media::render {

struct ImageError {
  double psnr_db = 0.0;        // +inf when identical
  double relative_rmse = 0.0;  // NaN when the reference is all zero
  double peak = 0.0;           // the reference's maximum channel value
  double max_abs = 0.0;        // max |a − r|
  int max_x = 0, max_y = 0;    // where max_abs occurs
};

// Throws ValidationError when the sizes differ.
ImageError compare_images(const ImageRgb& a, const ImageRgb& reference);

}  // namespace media::render

#endif  // POLYVOL_SRC_RENDER_METRICS_H
