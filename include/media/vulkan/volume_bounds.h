// SPDX-License-Identifier: Apache-2.0
// Screen-space bounds of a light volume (glm only, no Vulkan): the pixels a shadow face's volume
// mesh can cover on the viewer's screen.  render_volume scissors each light's mesh draw and its
// full-screen stencil resolve to this rectangle, so a light costs what its volume covers instead
// of a full-screen pass (many small lights: the emitter-scaling benchmark); a caller may use it for
// its own light culling or tiling.
//
// Why it is exact (the scissor changes no pixel).  Every vertex of a face's mesh is the image of
// a point of the light's NDC box [−1, 1]² × [0, 1] under light_face_view_proj⁻¹
// (kernels/shadow_volume.h: texel-centre or frustum-edge (x, y), ζ clamped to [0, 1]), so the
// mesh lies in that box's world image, a convex polyhedron (a projective image of a cube that
// does not reach infinity).  When all eight corners lie strictly in front of the viewer's eye
// plane (clip w > 0), so does the whole hull, and its screen projection is the convex hull of
// the eight projected corners: no fragment of the mesh, and so no non-zero stencil count, lies
// outside their bounding box.  The resolve only writes where the stencil is non-zero, so pixels
// outside the box would receive nothing anyway.  A margin of `margin` pixels covers the fp32
// rounding of the GPU's vertex positions (relative ~1e-6, far below a pixel while w is not tiny:
// corners with w below 1e-6 of the largest |w| count as crossing the eye plane).  When the hull
// reaches the eye plane (the camera inside or beside the volume) the rectangle is the whole
// viewport.
#ifndef MEDIA_VULKAN_VOLUME_BOUNDS_H
#define MEDIA_VULKAN_VOLUME_BOUNDS_H

#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace media::vk {

// A rectangle of pixels [x0, x1) × [y0, y1) of a framebuffer (y down).
struct PixelRect {
  int32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

inline PixelRect union_of(const PixelRect& a, const PixelRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

// The pixels of a framebuffer of `extent` pixels whose centres the world image of the NDC box
// [−1, 1]² × [0, 1] of `light_face_view_proj` (world → light clip) can cover, seen through
// `raster_view_proj` (world → the viewer's clip) with a viewport of `viewport_size` pixels at the
// origin (Vulkan: x_fb = (x_ndc + 1)/2 · W, y_fb = (y_ndc + 1)/2 · H), widened by `margin`
// pixels and clamped to the framebuffer.  The whole framebuffer when the box reaches the eye
// plane or any value is not finite.
inline PixelRect light_volume_screen_rect(const glm::dmat4& raster_view_proj, glm::dvec2 viewport_size,
                                          glm::ivec2 extent, const glm::dmat4& light_face_view_proj, int margin = 2) {
  const PixelRect full{0, 0, extent.x, extent.y};
  const glm::dmat4 inv = glm::inverse(light_face_view_proj);
  glm::dvec4 clip[8];
  double wmax = 0.0;
  for (int k = 0; k < 8; ++k) {
    const glm::dvec4 h = inv * glm::dvec4(k & 1 ? 1.0 : -1.0, k & 2 ? 1.0 : -1.0, k & 4 ? 1.0 : 0.0, 1.0);
    if (!(std::abs(h.w) > 0.0) || !std::isfinite(h.w)) return full;
    clip[k] = raster_view_proj * glm::dvec4(glm::dvec3(h) / h.w, 1.0);
    wmax = std::max(wmax, std::abs(clip[k].w));
  }
  double lo_x = INFINITY, lo_y = INFINITY, hi_x = -INFINITY, hi_y = -INFINITY;
  for (const glm::dvec4& c : clip) {
    if (!(c.w > 1e-6 * wmax)) return full;  // at or behind the eye plane (or NaN)
    const double x = (c.x / c.w + 1.0) * 0.5 * viewport_size.x, y = (c.y / c.w + 1.0) * 0.5 * viewport_size.y;
    lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x);
    lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
  }
  if (!std::isfinite(lo_x + hi_x + lo_y + hi_y)) return full;
  // Pixel i's centre is i + 0.5: the covered centres of [lo, hi] are floor(lo − 0.5) + 1 …
  // ceil(hi − 0.5) − 1; the margin makes the rounding conventions moot.
  auto clampi = [](double v, int32_t n) { return int32_t(std::clamp(v, 0.0, double(n))); };
  PixelRect r{clampi(std::floor(lo_x) - margin, extent.x), clampi(std::floor(lo_y) - margin, extent.y),
              clampi(std::ceil(hi_x) + margin, extent.x), clampi(std::ceil(hi_y) + margin, extent.y)};
  return r;
}

}  // namespace media::vk

#endif  // MEDIA_VULKAN_VOLUME_BOUNDS_H
