// SPDX-License-Identifier: Apache-2.0
// View-adaptive light-volume mesh (RenderSettings::adaptive_mesh_pixels): the tile levels, the
// stitching rule and the triangulation of one grid cell, written once for the GPU passes
// (src/vulkan/shaders/volume_adaptive_*.comp) and the CPU mirror (src/vulkan/volume_mesh.cpp,
// which the watertightness test checks).
//
// Grid.  Texel coordinate x ∈ [0, n − 1] is grid vertex i = x + 1 (kernels/shadow_volume.h); the
// n − 1 cells between texel centres per axis are grouped into TILES of 8 × 8 cells, tile t
// covering x ∈ [8t, 8t + 8] (the last tile of an axis may be narrower: it keeps level 0).  The
// skirt cells (between the frustum edge and the first / last texel centre), the side walls and
// the near cap are the static topology of volume_mesh_indices, unchanged.
//
// Levels.  Tile level ℓ ∈ [0, 3]: its cells are 2^ℓ × 2^ℓ texel cells (a tile holds (8/2^ℓ)²).
// ℓ is the largest level whose cells stay within the target size on screen:
//   2^ℓ · s₀ ≤ target,   s₀ = √(max over the tile's texel cells of their projected area, px²),
// so a tile seen at a grazing angle (small projected area) or far away gets coarse cells, a tile
// holding a shadow edge's wall facing the viewer (large area) keeps fine ones.  A tile with a
// vertex at or behind the eye plane (clip w ≤ 0) keeps level 0.  A tile is CULLED when, for every
// vertex, the segment of its light ray from its exact depth to the far plane (where any raised
// depth lies) is outside one of the view's planes (x = ±w, y = ±w, w = 0): every triangle it can
// produce then covers no pixel, so it takes level 3 and counts as level 0 for the vertex depths
// below (its own triangles need no containment; its visible neighbours keep their vertices), and
// a tiny target still gives exactly the exact mesh on screen.
//
// Stitching (no T-junction).  The edge between two tiles carries the vertices of the FINER of the
// two (step 2^min(ℓa, ℓb)); a map-border edge of a tile borders the level-0 skirt, so it carries
// every texel vertex.  A cell whose four edges all have the cell's own step is split along its
// main diagonal (as volume_mesh_indices); a cell with a finer edge is a fan from its centre (a
// grid vertex: 2^ℓ ≥ 2 there) over its boundary vertices, counter-clockwise seen from +ζ (the
// static mesh's orientation).  Both sides of every edge then reference the same vertex ids, so
// the mesh stays a closed 2-manifold.
//
// Vertex depths (containment).  Each vertex of a tile of level ℓ ≥ 1 must be ≥ the exact
// interpolant ζ̂ over every triangle touching it, so that every triangle (linear between its
// vertices) lies above ζ̂ and the adaptive lit volume CONTAINS the exact one within the view
// (culled tiles are exempt: they cover no pixel), as the fixed coarse grid of
// VolumeDesc::mesh_resolution does: vertex x takes level L = the max level of the non-culled
// tiles touching it and, for L ≥ 1, the MAX forward depth over texels [x − 2^L, x + 2^L] per axis (every
// triangle touching it lies within one cell of size ≤ 2^L around it, and ζ̂ over a cell only uses
// the texels inside it); L = 0 keeps the exact texel depth, so a mesh whose tiles are all level 0
// is the exact mesh.  The error is extra light within one coarse cell of shadow edges.
#ifndef MEDIA_KERNELS_ADAPTIVE_MESH_H
#define MEDIA_KERNELS_ADAPTIVE_MESH_H

#include "prelude.h"

#ifdef __cplusplus
#define MEDIA_AM_INT inline int
#define MEDIA_AM_VOID inline void
#else
#define MEDIA_AM_INT int
#define MEDIA_AM_VOID void
#endif

#define MEDIA_ADAPTIVE_TILE 8
#define MEDIA_ADAPTIVE_MAX_LEVEL 3

MEDIA_BEGIN_KERNELS

// Tiles along an axis of n ≥ 2 texels: ceil((n − 1)/8).
MEDIA_AM_INT adaptive_tiles(int n) { return (n - 2 + MEDIA_ADAPTIVE_TILE) / MEDIA_ADAPTIVE_TILE; }
// Texel cells of tile t along that axis (8, or fewer for the last one).
MEDIA_AM_INT adaptive_tile_cells(int t, int n) { return min(MEDIA_ADAPTIVE_TILE, n - 1 - MEDIA_ADAPTIVE_TILE * t); }

// The level of a tile whose largest projected texel cell has size s0 pixels (√area), for a
// target cell size `target` pixels: the largest ℓ ≤ 3 with 2^ℓ s0 ≤ target (0 when even a texel
// cell is larger).
MEDIA_AM_INT adaptive_level(float s0, float target) {
  int l = 0;
  while (l < MEDIA_ADAPTIVE_MAX_LEVEL && s0 * float(2 << l) <= target) ++l;
  return l;
}

// The tiles [t0, t1] (one or two) touching texel coordinate x along an axis of `tiles` tiles.
MEDIA_AM_VOID adaptive_axis_tiles(int x, int tiles, MEDIA_OUT(int) t0, MEDIA_OUT(int) t1) {
  t1 = min(x / MEDIA_ADAPTIVE_TILE, tiles - 1);
  t0 = (x > 0 && x % MEDIA_ADAPTIVE_TILE == 0) ? x / MEDIA_ADAPTIVE_TILE - 1 : t1;
}

// Half-width (texels) of the depth footprint of a vertex of level L (the max level of the tiles
// touching it): 0 (its own texel) for L = 0, 2^L otherwise.
MEDIA_AM_INT adaptive_footprint(int L) { return L == 0 ? 0 : (1 << L); }

// The vertex step of the edge between a tile of level l and its neighbour of level ln (ln = 0
// past the map border).
MEDIA_AM_INT adaptive_edge_step(int l, int ln) { return 1 << min(l, ln); }

// Triangles of a cell of size s (texels) whose bottom, right, top and left edges have vertex
// steps eb, er, et, el (each divides s): 2 for a plain cell, else one per boundary segment.
MEDIA_AM_INT adaptive_cell_triangles(int s, int eb, int er, int et, int el) {
  return (eb == s && er == s && et == s && el == s) ? 2 : s / eb + s / er + s / et + s / el;
}

// Boundary vertex k of the cell with corner (x0, y0) and size s, counter-clockwise from (x0, y0):
// bottom edge (step eb), right (er), top (et), left (el); k = the boundary count wraps to 0.
MEDIA_AM_VOID adaptive_cell_boundary(int k, int x0, int y0, int s, int eb, int er, int et, int el,
                                      MEDIA_OUT(int) x, MEDIA_OUT(int) y) {
  int nb = s / eb, nr = s / er, nt = s / et;
  if (k < nb) {
    x = x0 + k * eb; y = y0;
  } else if (k < nb + nr) {
    x = x0 + s; y = y0 + (k - nb) * er;
  } else if (k < nb + nr + nt) {
    x = x0 + s - (k - nb - nr) * et; y = y0 + s;
  } else {
    int q = k - nb - nr - nt;
    x = x0; y = y0 + s - q * el;  // q = s/el: back at (x0, y0)
  }
}

// Triangle k of that cell (corners in texel coordinates, counter-clockwise seen from +ζ):
// a plain cell is (x0, y0) (x1, y0) (x1, y1) and (x0, y0) (x1, y1) (x0, y1) like
// volume_mesh_indices; a fan cell's triangle k is (centre, boundary k, boundary k + 1).
MEDIA_AM_VOID adaptive_cell_triangle(int k, int x0, int y0, int s, int eb, int er, int et, int el,
                                      MEDIA_OUT(int) ax, MEDIA_OUT(int) ay, MEDIA_OUT(int) bx, MEDIA_OUT(int) by,
                                      MEDIA_OUT(int) cx, MEDIA_OUT(int) cy) {
  if (eb == s && er == s && et == s && el == s) {
    ax = x0; ay = y0;
    if (k == 0) {
      bx = x0 + s; by = y0; cx = x0 + s; cy = y0 + s;
    } else {
      bx = x0 + s; by = y0 + s; cx = x0; cy = y0 + s;
    }
  } else {
    ax = x0 + s / 2; ay = y0 + s / 2;
    adaptive_cell_boundary(k, x0, y0, s, eb, er, et, el, bx, by);
    adaptive_cell_boundary(k + 1, x0, y0, s, eb, er, et, el, cx, cy);
  }
}

// The edge steps of cell (ci, cj) of a tile of level l with m = 8/2^l cells per side, whose
// bottom, right, top and left neighbour tiles have levels lb, lr, lt, ll.
MEDIA_AM_VOID adaptive_cell_steps(int ci, int cj, int m, int l, int lb, int lr, int lt, int ll, MEDIA_OUT(int) eb,
                                  MEDIA_OUT(int) er, MEDIA_OUT(int) et, MEDIA_OUT(int) el) {
  int s = 1 << l;
  eb = cj == 0 ? adaptive_edge_step(l, lb) : s;
  er = ci == m - 1 ? adaptive_edge_step(l, lr) : s;
  et = cj == m - 1 ? adaptive_edge_step(l, lt) : s;
  el = ci == 0 ? adaptive_edge_step(l, ll) : s;
}

MEDIA_END_KERNELS

#undef MEDIA_AM_INT
#undef MEDIA_AM_VOID

#endif  // MEDIA_KERNELS_ADAPTIVE_MESH_H
