// SPDX-License-Identifier: Apache-2.0
// CPU reference renderer: the single-scattering in-scatter of one light in a homogeneous
// medium, integrated per pixel in double from the very same shadow map(s) and scene depth that
// the GPU rendered (read back), so the only differences left against the Vulkan images are the
// GPU's own errors (float arithmetic, the medium table, rasterisation rules).
//
// Method, per pixel (x, y):
//  1. The view ray: the pixel centre's NDC (2(x + ½)/W − 1, 2(y + ½)/H − 1, d) with the
//     read-back depth d (a far-plane texel gives the far distance), unprojected with the inverse
//     view-projection: v = (X − eye)/|X − eye|, the segment t ∈ [0, |X − eye|].
//  2. The lit set along the segment, per shadow face (kernels/shadow_volume.h defines it; omni
//     lights: the union over the six cube faces; cascaded directional maps: face k on the ray's
//     part in view-depth slice k only, the GPU's cascade selection).  A ray maps to a straight line in the face's
//     NDC, affinely in the projective parameter λ (t = t_a + (t_b − t_a) λ w_a/((1 − λ) w_b + λ w_a)
//     between the ends t_a, t_b of the ray's part inside the frustum square, found exactly from
//     the four linear inequalities |x_c| ≤ w_c, |y_c| ≤ w_c).  Along that line ζ is affine in λ and
//     ζ̂ is piecewise affine, with breakpoints where the texel-space position f crosses an integer
//     in x, in y, or in x − y (the cell diagonal); the sampling is therefore every breakpoint
//     (denser than any fixed sub-texel spacing: ≤ 1/3 texel apart), g = ζ − ζ̂ is exactly affine
//     between two of them, and each sign change of g (and the near-plane crossing ζ = 0) is a
//     transition, located by bisection on the lit predicate itself to 1e-9 relative of the
//     segment (so the transitions are the kernel's, not a re-derived formula's).
//  3. The in-scatter over each lit interval [a, b], in double:
//       directional: E σ_s p(μ) e^{−σ_t a} (1 − e^{−σ_t (b − a)})/σ_t  (closed form, μ = −v·l);
//       spot:        media::compute_spot_inscatter_reference (adaptive Gauss–Kronrod in t, cone
//                    clipped exactly, falloff from the geometry; the light's attenuation A(r)
//                    and range, split at its kinks);
//       omni:        media::compute_point_inscatter_reference (adaptive Gauss–Kronrod in t; with
//                    an attenuation other than inverse-square or a finite range, the
//                    media/tables/point_light_table.h one: A(r) over r ≤ range, in ξ, split at the kinks).
//     The Gauss–Kronrod integrals run at 1e-12 relative tolerance, independent of the tables.
// Threads: rows are handed out dynamically to std::thread workers.
#ifndef POLYVOL_SRC_RENDER_REFERENCE_H
#define POLYVOL_SRC_RENDER_REFERENCE_H

#include <cmath>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "image.h"
#include "media/medium.h"
#include "media/parallel.h"
#include "media/shadow_prefilter.h"
#include "scenes.h"

namespace media::render {

// One shadow face as the GPU rendered it: the float matrix it used and its read-back depths
// (row j = NDC y from −1, i.e. texel row 0 first).
struct ShadowFace {
  glm::mat4 view_proj{1.0f};  // world → light clip
  int width = 0, height = 0;
  std::vector<float> depth;   // stored depths d ∈ [0, 1], width*height
};

struct ShadowSet {
  std::vector<ShadowFace> faces;  // 1 (directional, spot) or 6 (omni); cascaded: one per cascade
  bool reversed_z = false;
  double bias = 0.0;              // forward-depth units (shadow_volume.h)
  // Cascaded directional maps (media::vk::ShadowCascades, as the GPU got them): faces.size() + 1
  // view-depth splits; empty = not cascaded.  Face k is the lit set only on the ray interval
  // [t_k, t_{k+1}], t_k = split_k / (f·v), f the camera's clip-w row (ReferenceView::view_proj).
  std::vector<double> cascade_splits;
  // The pre-filter the GPU applied before meshing (VolumeDesc::prefilter; media/
  // shadow_prefilter.h): render_reference applies the same C++ filter to each face's depths, so
  // the reference is that of the filtered map (set none on a copy for the unfiltered truth).
  ShadowPrefilter prefilter{};
};

// The lit test of kernels/shadow_volume.h for one face, in double, with the texel depths ζ_ij
// precomputed.
class LitFace {
 public:
  LitFace(const ShadowFace& face, bool reversed_z, double bias);
  bool lit(glm::dvec3 x) const;
  // Appends the lit sub-intervals of t ∈ [t0, t1] along o + t v (see the header comment).
  void lit_intervals(glm::dvec3 o, glm::dvec3 v, double t0, double t1,
                     std::vector<std::pair<double, double>>& out) const;
  double zeta_hat(double fx, double fy) const;  // at texel-space position f (clamped inside)

 private:
  glm::dmat4 p_;
  int nx_, ny_;
  bool reversed_;
  std::vector<double> zeta_;  // ζ_ij
};

struct ReferenceView {
  glm::mat4 view_proj{1.0f};  // the camera's (float, as the GPU used it)
  glm::dvec3 eye{0.0};
  int width = 0, height = 0;
  bool reversed_z = false;
  std::vector<float> depth;  // read-back scene depth, width*height, row 0 = top
};

struct ReferenceStats {
  double seconds = 0.0;
  std::uint64_t lit_intervals = 0;
  int threads = 1;
};

// Lit intervals of one ray over the union of the faces (sorted, merged).
std::vector<std::pair<double, double>> lit_intervals(const std::vector<LitFace>& faces, glm::dvec3 o,
                                                     glm::dvec3 v, double t0, double t1);

// Cascaded maps: the ray distance of view-depth split d along the unit ray v (f·v from the
// camera's clip-w row f): 0 for d = 0, d/(f·v), +∞ where f·v ≤ 0 (the GPU's formula in double).
double cascade_ray_distance(const glm::dmat4& view_proj, glm::dvec3 v, double d);
// Lit intervals of one ray over cascaded faces: face k restricted to [t_k, t_{k+1}] ∩ [t0, t1]
// (sorted, merged across splits).
std::vector<std::pair<double, double>> cascade_lit_intervals(const std::vector<LitFace>& faces,
                                                             const std::vector<double>& splits,
                                                             const glm::dmat4& view_proj, glm::dvec3 o, glm::dvec3 v,
                                                             double t0, double t1);

// The in-scatter of `light` over [a, b] along (o, v), in double (step 3 above).
Rgb reference_segment(const Medium& m, const LightSetup& light, glm::dvec3 o, glm::dvec3 v, double a, double b);

// The whole image: linear RGB in-scatter per pixel.  threads = 0: hardware_concurrency.
// view_depth_limit: integrate only the part of each ray whose view depth (the camera's w_clip −
// w_clip(eye)) is below it (e.g. the in-scatter near the eye, where cascades add texels).
// progress (optional): called on the calling thread with the fraction of rows done, after each
// row that thread finishes and with 1 at the end.
// cancel (optional): polled before each row; once requested, the workers stop and it throws
// media::Cancelled (after joining them).
ImageRgb render_reference(const Medium& m, const LightSetup& light, const ShadowSet& shadows,
                          const ReferenceView& view, int threads = 0, ReferenceStats* stats = nullptr,
                          double view_depth_limit = HUGE_VAL, const std::function<void(double)>& progress = {},
                          const Cancel* cancel = nullptr);

// The view ray of pixel (x, y) from the read-back depth: direction and length.
void pixel_ray(const ReferenceView& view, const glm::dmat4& inv_view_proj, int x, int y, glm::dvec3& dir,
               double& length);
// f(x, y, dir, length) for every pixel of `view`, row by row: its pixel_ray.
template <class F>
void for_each_pixel_ray(const ReferenceView& view, F&& f) {
  const glm::dmat4 inv = glm::inverse(glm::dmat4(view.view_proj));
  for (int y = 0; y < view.height; ++y) {
    for (int x = 0; x < view.width; ++x) {
      glm::dvec3 dir;
      double length = 0.0;
      pixel_ray(view, inv, x, y, dir, length);
      f(x, y, dir, length);
    }
  }
}

// media::SpotLight / PointLight of a LightSetup.
SpotLight to_spot(const LightSetup& l);
PointLight to_point(const LightSetup& l);

}  // namespace media::render

#endif  // POLYVOL_SRC_RENDER_REFERENCE_H
