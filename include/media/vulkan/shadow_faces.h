// SPDX-License-Identifier: Apache-2.0
// Light projections the volume renderer expects (glm only, no Vulkan): the six faces of an omni
// light's cube shadow map, in Vulkan's cube-map convention, so a caller that renders face f with
// cube_face_view_proj(f, …) into array layer f gets a cube map that samplerCube lookups and
// VolumetricContext::render_volume both read correctly.
//
// Face f ∈ {0: +X, 1: −X, 2: +Y, 3: −Y, 4: +Z, 5: −Z} of a light-view direction r = (r_x, r_y, r_z)
// (Vulkan spec, "Cube Map Face Selection"): major axis m = ±r_f, and
//   +X: (s_c, t_c) = (−r_z, −r_y)   −X: (r_z, −r_y)   +Y: (r_x, r_z)   −Y: (r_x, −r_z)
//   +Z: (r_x, −r_y)                 −Z: (−r_x, −r_y)
// with (s, t) = ((s_c/|m| + 1)/2, (t_c/|m| + 1)/2).  The face's clip coordinates are
//   x_c = s_c, y_c = t_c, w_c = |m|, z_c = A |m| + B,
// a 90° perspective along the major axis with depth z = A + B/|m| ∈ [0, 1]:
//   standard   A = f/(f − n),  B = −f n/(f − n)   (z = 0 at |m| = n, 1 at |m| = f);
//   reversed   A = −n/(f − n), B = f n/(f − n)    (z = 1 at |m| = n, 0 at |m| = f).
// The stored depth is therefore a function of the major-axis distance, not of |r|.
#ifndef MEDIA_VULKAN_SHADOW_FACES_H
#define MEDIA_VULKAN_SHADOW_FACES_H

#include <glm/mat4x4.hpp>

namespace media::vk {

// Light view → face clip for face f (see above).  Compose with the light's view matrix
// (world → light view, the light at the origin): face_clip = cube_face_projection(…) · view.
inline glm::dmat4 cube_face_projection(int face, double near_plane, double far_plane, bool reversed_z) {
  // Rows of the 4×4 map on (r_x, r_y, r_z, 1): s_c, t_c, and the major axis m.
  glm::dvec4 rs(0.0), rt(0.0), rm(0.0);
  switch (face) {
    case 0: rs = {0, 0, -1, 0}; rt = {0, -1, 0, 0}; rm = {1, 0, 0, 0}; break;
    case 1: rs = {0, 0, 1, 0}; rt = {0, -1, 0, 0}; rm = {-1, 0, 0, 0}; break;
    case 2: rs = {1, 0, 0, 0}; rt = {0, 0, 1, 0}; rm = {0, 1, 0, 0}; break;
    case 3: rs = {1, 0, 0, 0}; rt = {0, 0, -1, 0}; rm = {0, -1, 0, 0}; break;
    case 4: rs = {1, 0, 0, 0}; rt = {0, -1, 0, 0}; rm = {0, 0, 1, 0}; break;
    default: rs = {-1, 0, 0, 0}; rt = {0, -1, 0, 0}; rm = {0, 0, -1, 0}; break;
  }
  const double n = near_plane, f = far_plane;
  const double a = reversed_z ? -n / (f - n) : f / (f - n);
  const double b = reversed_z ? f * n / (f - n) : -f * n / (f - n);
  const glm::dvec4 rz = a * rm + glm::dvec4(0, 0, 0, b);
  glm::dmat4 m(0.0);
  for (int c = 0; c < 4; ++c) {  // glm is column-major: m[column][row]
    m[c][0] = rs[c];
    m[c][1] = rt[c];
    m[c][2] = rz[c];
    m[c][3] = rm[c];
  }
  return m;
}

inline glm::dmat4 cube_face_view_proj(int face, const glm::dmat4& light_view, double near_plane, double far_plane,
                                      bool reversed_z) {
  return cube_face_projection(face, near_plane, far_plane, reversed_z) * light_view;
}

}  // namespace media::vk

#endif  // MEDIA_VULKAN_SHADOW_FACES_H
