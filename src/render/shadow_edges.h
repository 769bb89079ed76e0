// SPDX-License-Identifier: Apache-2.0
// The GPU-vs-reference error near shadow edges, where a global PSNR hides local errors: the
// pixels within `radius` (Chebyshev distance, in pixels) of a lit/unlit transition of the visible
// surfaces.  A pixel's surface point is X = eye + t·v from the read-back depth (reference.h
// pixel_ray); it is lit when the light reaches it: inside the spot's cone and the light's range,
// and lit in the read-back shadow faces by the very test the reference integrates (LitFace; the
// union over the faces: omni cube faces, or the cascades).  A transition is two pixels within
// `radius` of each other with different states.
#ifndef POLYVOL_SRC_RENDER_SHADOW_EDGES_H
#define POLYVOL_SRC_RENDER_SHADOW_EDGES_H

#include <nlohmann/json.hpp>
#include <vector>

#include "image.h"
#include "metrics.h"
#include "reference.h"
#include "scenes.h"

namespace media::render {

// Per pixel (row-major, row 0 = top): 1 on a shadow edge (see above), else 0.
std::vector<char> shadow_edge_mask(const LightSetup& light, const ShadowSet& shadows, const ReferenceView& view,
                                   int radius = 2);

struct EdgeError {
  int pixels = 0;         // edge pixels
  ImageError error;       // over the edge pixels only (psnr_db with the edge pixels' own peak)
  double psnr_global_peak_db = 0.0;  // the same MSE against the whole reference's peak (comparable
                                     // with the global PSNR)
};

// compare_images over the pixels of `mask` (a 0-pixel mask: pixels = 0, the rest default).
EdgeError compare_on_mask(const ImageRgb& a, const ImageRgb& reference, const std::vector<char>& mask);

// The report of polyvol-render --reference: {pixels, psnr_db_global_peak, relative_rmse, metric}
// for radius 2 (null for a value that is not finite).
nlohmann::json shadow_edge_report(const LightSetup& light, const ShadowSet& shadows, const ReferenceView& view,
                                  const ImageRgb& gpu, const ImageRgb& reference);

}  // namespace media::render

#endif  // POLYVOL_SRC_RENDER_SHADOW_EDGES_H
