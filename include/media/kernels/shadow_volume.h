// SPDX-License-Identifier: Apache-2.0
// The lit region of a shadow "face" (the polygonal light volume, docs/design.md §5), defined once
// for the GPU mesh (src/vulkan/shaders/volume_mesh.glsl) and the CPU reference renderer.
//
// A face is a depth image of n_x × n_y texels rendered with a projection P: world → light clip
// (orthographic for directional lights, perspective for spotlights and for each of the six 90°
// faces of an omni light's CUBE shadow map; Vulkan depth in [0, 1], optionally reversed-Z).
// Work in the face's NDC (x, y, z) = clip.xyz / clip.w, texture coordinates s = (x + 1)/2,
// t = (y + 1)/2 (Vulkan: texel row 0 is y = −1, no flip), and the FORWARD depth
//   ζ = z (standard)  or  ζ = 1 − z (reversed-Z),
// which is 0 on the light's near plane and 1 on its far plane either way.
//
// Texel depths.  Texel (i, j) has its centre at ((i + 0.5)/n_x, (j + 0.5)/n_y) and the forward
// occluder depth ζ_ij = clamp(ζ(d_ij) + bias, 0, 1); bias > 0 moves occluders AWAY from the light
// (in forward-depth units, whatever the Z convention).  A texel with no occluder holds the far
// plane (d = 1, or 0 reversed): ζ = 1, and the volume simply reaches the light's far plane there —
// the far plane bounds the light's range (no special case anywhere).
//
// Interpolated occluder depth ζ̂(s, t).  The texel-coordinate position f = (s n_x − 0.5,
// t n_y − 0.5) is CLAMPED to [0, n_x − 1] × [0, n_y − 1] (so ζ̂ is extended as a constant across
// the half-texel border to the frustum edge — the mesh's border skirt), then split into a cell
// (i0, j0) = min(floor(f), n − 2) and fractions (a, b) ∈ [0, 1]².  Each cell is split along its
// MAIN DIAGONAL, from corner (i0, j0) to (i0 + 1, j0 + 1):
//   lower triangle (a ≥ b): corners (i0, j0), (i0 + 1, j0),     (i0 + 1, j0 + 1),
//                           weights  1 − a,    a − b,           b;
//   upper triangle (a < b): corners (i0, j0), (i0, j0 + 1),     (i0 + 1, j0 + 1),
//                           weights  1 − b,    b − a,           a;
// and ζ̂ is the triangle-linear interpolant Σ w_k ζ_k (continuous across every edge; n ≥ 2 texels
// per axis).
//
// The lit region.  A point X with light clip coordinates (x_c, y_c, z_c, w_c) is lit by the face
// iff
//   w_c > 0,  |x_c| ≤ w_c,  |y_c| ≤ w_c  (inside the face's frustum square)  and  0 ≤ ζ ≤ ζ̂(s, t)
// (between the light's near plane and the occluder).  In NDC this is the solid under a height
// field over the square [−1, 1]²: its boundary is the triangle mesh through the vertices
// (x, y, ζ̂) of the (n_x + 2) × (n_y + 2) grid of texel centres plus the frustum edges (the grid
// below), four side walls down to ζ = 0, and the near cap at ζ = 0.  A projective map takes
// planes to planes, so each NDC triangle is exactly a world-space triangle: the rasterised mesh
// and a per-point test with this kernel agree up to rounding — the mesh has no approximation
// error of its own.  (With the constant extension ζ̂ is also linear on the border cells, so the
// grid reproduces it exactly there as well.)
//
// Omni lights use a cube shadow map: six perspective 90° faces, each exactly this construction,
// so the union stays exactly polygonal.  A dual-paraboloid map is NOT: its projection is not
// projective, straight NDC edges map to curved world edges, and a triangle mesh over it would
// only approximate the region the shadow test defines.
//
// Grid: vertex index k ∈ [0, n + 1] per axis; k = 0 and k = n + 1 are the frustum edges
// (unit coordinate 0 and 1), 1 ≤ k ≤ n the texel centres (k − 0.5)/n.  Vertex k takes the
// depth of texel clamp(k − 1, 0, n − 1).
#ifndef MEDIA_KERNELS_SHADOW_VOLUME_H
#define MEDIA_KERNELS_SHADOW_VOLUME_H

#include "prelude.h"

#ifdef __cplusplus
#define MEDIA_SV_INT inline int
#else
#define MEDIA_SV_INT int
#endif

MEDIA_BEGIN_KERNELS

// ζ from a stored depth z ∈ [0, 1]: z, or 1 − z for reversed-Z.  (And its own inverse.)
MEDIA_KERNEL Real shadow_volume_forward_depth(Real z, bool reversed_z) {
  return reversed_z ? Real(1) - z : z;
}

// ζ_ij of a texel from its stored depth d and the bias (forward units), clamped to [0, 1].
MEDIA_KERNEL Real shadow_volume_texel_depth(Real d, Real bias, bool reversed_z) {
  return clamp(shadow_volume_forward_depth(d, reversed_z) + bias, Real(0), Real(1));
}

// Texture coordinate s = (x + 1)/2 of an NDC coordinate x (the same map for y → t).
MEDIA_KERNEL Real shadow_volume_uv_from_ndc(Real x) { return Real(0.5) * (x + Real(1)); }

// The cell index i0 ∈ [0, n − 2] and fraction a ∈ [0, 1] of texture coordinate s on an axis of
// n ≥ 2 texels, with the clamp to the texel-centre range (constant extension to the edge).
MEDIA_KERNEL void shadow_volume_cell(Real s, Real n, MEDIA_OUT(int) i0, MEDIA_OUT(Real) a) {
  Real f = clamp(s * n - Real(0.5), Real(0), n - Real(1));
  Real c = min(floor(f), n - Real(2));
  i0 = int(c);
  a = f - c;
}

// The triangle of a cell holding fractions (a, b): the middle corner's offset (di, dj) from
// (i0, j0) — (1, 0) for the lower triangle (a ≥ b), (0, 1) for the upper — and the barycentric
// weights of the corners (i0, j0), (i0 + di, j0 + dj), (i0 + 1, j0 + 1).
MEDIA_KERNEL void shadow_volume_triangle(Real a, Real b, MEDIA_OUT(int) di, MEDIA_OUT(int) dj,
                                         MEDIA_OUT(Real) w0, MEDIA_OUT(Real) w1, MEDIA_OUT(Real) w2) {
  bool lower = a >= b;
  di = lower ? 1 : 0;
  dj = lower ? 0 : 1;
  w0 = Real(1) - (lower ? a : b);
  w1 = lower ? a - b : b - a;
  w2 = lower ? b : a;
}

// ζ̂ from the three corners' texel depths ζ_k (shadow_volume_texel_depth) and their weights.
MEDIA_KERNEL Real shadow_volume_depth(Real d0, Real d1, Real d2, Real w0, Real w1, Real w2) {
  return w0 * d0 + w1 * d1 + w2 * d2;
}

// Inside the face's frustum square: w > 0, |x| ≤ w, |y| ≤ w (clip coordinates).
MEDIA_KERNEL bool shadow_volume_in_square(Real xc, Real yc, Real wc) {
  return wc > Real(0) && abs(xc) <= wc && abs(yc) <= wc;
}

// The depth condition 0 ≤ ζ ≤ ζ̂ for a point of forward depth ζ (NDC, after the square test).
MEDIA_KERNEL bool shadow_volume_below(Real zeta, Real zeta_hat) {
  return zeta >= Real(0) && zeta <= zeta_hat;
}

// Grid vertex k ∈ [0, n + 1] → unit coordinate (0, (k − 0.5)/n for 1 ≤ k ≤ n, 1).
MEDIA_KERNEL Real shadow_volume_vertex_unit(Real k, Real n) {
  return k <= Real(0) ? Real(0) : (k >= n + Real(1) ? Real(1) : (k - Real(0.5)) / n);
}
// Grid vertex k → NDC coordinate 2·unit − 1.
MEDIA_KERNEL Real shadow_volume_vertex_ndc(Real k, Real n) {
  return Real(2) * shadow_volume_vertex_unit(k, n) - Real(1);
}
// Grid vertex k → the texel whose depth it carries, clamp(k − 1, 0, n − 1).
MEDIA_SV_INT shadow_volume_vertex_texel(int k, int n) { return clamp(k - 1, 0, n - 1); }

MEDIA_END_KERNELS

#undef MEDIA_SV_INT

#endif  // MEDIA_KERNELS_SHADOW_VOLUME_H
