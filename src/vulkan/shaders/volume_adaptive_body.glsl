// SPDX-License-Identifier: Apache-2.0
// The view-adaptive light-volume mesh (RenderSettings::adaptive_mesh_pixels; the rules are in
// media/kernels/adaptive_mesh.h), three compute passes after volume_vertices_body.glsl has
// written the full-resolution vertices of every face:
//   ADAPTIVE_LEVELS   one invocation per (face, tile): the tile's level from its texel cells'
//                     projected areas (frame.rel_to_clip, frame.viewport), and the face's
//                     VkDrawIndirectCommand reset to the static part (tile 0's invocation);
//   ADAPTIVE_REFINE   one invocation per (face, texel vertex): a vertex touching a tile of level
//                     L ≥ 1 takes the max forward depth over texels [x − 2^L, x + 2^L]²
//                     (VOLUME_CUBE: the shadow map is a 2D-array view, one layer per face);
//   ADAPTIVE_INDICES  one invocation per (face, tile): the tile's triangles, appended to the
//                     face's index region with an atomic add on its draw's vertexCount; then one
//                     invocation per (face, static triangle) copying the skirt / walls / cap
//                     (volume_mesh_border_indices) to the start of the face's region.
// Face f's indices live at [f·cap, f·cap + vertexCount) of binding 3 (local vertex ids, as the
// static mesh), and its draw has firstVertex = f·cap, so volume_mesh.vert reads them unchanged.
#include "media/kernels/prelude.h"
#include "media/gpu_structs.h"
#include "media/vulkan/volume_structs.h"
#include "media/kernels/shadow_volume.h"
#include "media/kernels/adaptive_mesh.h"
layout(local_size_x = 64) in;
// The frame block (the volume passes' one), bound in set 2: set 0 is not visible to compute.
layout(std140, set = 2, binding = 4) uniform FrameUbo { VolumeFrameBlock frame; };
layout(std140, set = 1, binding = 0) uniform LightUbo { VolumeLightBlock light; };
#if defined(ADAPTIVE_REFINE) && defined(VOLUME_CUBE)
layout(set = 1, binding = 1) uniform sampler2DArray shadow_faces;
#elif defined(ADAPTIVE_REFINE)
layout(set = 1, binding = 1) uniform sampler2D shadow_map;
#endif
#ifdef ADAPTIVE_REFINE
#include "volume_shadow_window.glsl"
#endif
layout(std430, set = 1, binding = 2) buffer Vertices { vec4 rel_position[]; } vertices;
layout(std430, set = 2, binding = 0) buffer Levels { int level[]; } levels;
layout(std430, set = 2, binding = 1) buffer Draws { uint word[]; } draws;  // VkDrawIndirectCommand per face
layout(std430, set = 2, binding = 2) readonly buffer Static { uint index[]; } fixed_part;
layout(std430, set = 2, binding = 3) writeonly buffer Out { uint index[]; } out_indices;
// n.x: static indices S, n.y: index capacity per face (the full mesh's count); f.x: target px.
layout(push_constant) uniform Push { ivec4 n; vec4 f; } push;

int nx() { return int(light.shadow.x); }
int ny() { return int(light.shadow.y); }

// Stored per tile: level | 4 when the tile is CULLED (see ADAPTIVE_LEVELS).
// The level of tile (a, b) of `face` for the stitching; 0 past the map border.
int tile_level(int face, int a, int b, int tx, int ty) {
  if (a < 0 || b < 0 || a >= tx || b >= ty) return 0;
  return levels.level[(face * ty + b) * tx + a] & 3;
}
// Its level for the vertex depths: 0 for a culled tile (its own triangles are invisible whatever
// their vertices' depths, so it neither raises its vertices nor its visible neighbours').
int footprint_level(int face, int a, int b, int tx, int ty) {
  if (a < 0 || b < 0 || a >= tx || b >= ty) return 0;
  int v = levels.level[(face * ty + b) * tx + a];
  return (v & 4) != 0 ? 0 : v;
}

// Outcode of a clip-space point: bit k set when it is outside the view's k-th bounding plane
// (x < −w, x > w, y < −w, y > w, w ≤ 0).
int outcode(vec4 c) {
  return (c.x < -c.w ? 1 : 0) | (c.x > c.w ? 2 : 0) | (c.y < -c.w ? 4 : 0) | (c.y > c.w ? 8 : 0) |
         (c.w <= 0.0 ? 16 : 0);
}

void main() {
  int tx = adaptive_tiles(nx()), ty = adaptive_tiles(ny());
  int tiles = tx * ty, faces = light.core.params.z;
  int row = nx() + 2, per_face = 2 * row * (ny() + 2);
  int id = int(gl_GlobalInvocationID.x);
#if defined(ADAPTIVE_LEVELS)
  if (id >= faces * tiles) return;
  int face = id / tiles, t = id - face * tiles;
  int b = t / tx, a = t - b * tx;
  if (t == 0) {
    draws.word[4 * face + 0] = uint(push.n.x);
    draws.word[4 * face + 1] = 1u;
    draws.word[4 * face + 2] = uint(face * push.n.y);
    draws.word[4 * face + 3] = 0u;
  }
  int l = 0;
  if (adaptive_tile_cells(a, nx()) == MEDIA_ADAPTIVE_TILE && adaptive_tile_cells(b, ny()) == MEDIA_ADAPTIVE_TILE) {
    vec2 prev[MEDIA_ADAPTIVE_TILE + 1], cur[MEDIA_ADAPTIVE_TILE + 1];
    bool behind = false;
    float max_area = 0.0;
    // Culling: a vertex is raised (ADAPTIVE_REFINE) along its light ray, between its exact
    // depth and the far plane ζ = 1; when every such segment of the tile lies outside one of the
    // view's planes (a half-space: convex), so does every triangle the tile can produce, and it
    // covers no pixel.  Such a tile takes level 3 and keeps exact vertex depths.
    bool reversed = light.shadow.w != 0.0;
    float far_ndc = shadow_volume_forward_depth(1.0, reversed);
    int outside = 31;
    for (int y = 0; y <= MEDIA_ADAPTIVE_TILE; ++y) {
      for (int x = 0; x <= MEDIA_ADAPTIVE_TILE; ++x) {
        int v = face * per_face + (MEDIA_ADAPTIVE_TILE * b + y + 1) * row + MEDIA_ADAPTIVE_TILE * a + x + 1;
        vec4 c = frame.rel_to_clip * vec4(vertices.rel_position[v].xyz, 1.0);
        behind = behind || !(c.w > 0.0);
        int vi = MEDIA_ADAPTIVE_TILE * a + x + 1, vj = MEDIA_ADAPTIVE_TILE * b + y + 1;
        vec2 unit = vec2(shadow_volume_vertex_unit(float(vi), float(nx())),
                         shadow_volume_vertex_unit(float(vj), float(ny())));
        vec4 hf = light.ndc_to_rel[face] * vec4(2.0 * unit - 1.0, far_ndc, 1.0);
        outside &= outcode(c) & outcode(frame.rel_to_clip * vec4(hf.xyz / hf.w, 1.0));
        cur[x] = (0.5 * c.xy / c.w + 0.5) * frame.viewport.xy;
      }
      if (y > 0 && !behind) {
        for (int x = 0; x < MEDIA_ADAPTIVE_TILE; ++x) {  // the texel cell's two triangles (main diagonal)
          vec2 p = prev[x], q = prev[x + 1], r = cur[x + 1], s = cur[x];
          vec2 e = q - p, g = r - p, h = s - p;
          float area = 0.5 * (abs(e.x * g.y - e.y * g.x) + abs(g.x * h.y - g.y * h.x));
          max_area = max(max_area, area);
        }
      }
      for (int x = 0; x <= MEDIA_ADAPTIVE_TILE; ++x) prev[x] = cur[x];
    }
    if (outside != 0) l = MEDIA_ADAPTIVE_MAX_LEVEL | 4;
    else l = behind ? 0 : adaptive_level(sqrt(max_area), push.f.x);
  }
  levels.level[id] = l;
#elif defined(ADAPTIVE_REFINE)
  int per = nx() * ny();
  if (id >= faces * per) return;
  int face = id / per, r = id - face * per;
  int y = r / nx(), x = r - y * nx();
  int a0, a1, b0, b1;
  adaptive_axis_tiles(x, tx, a0, a1);
  adaptive_axis_tiles(y, ty, b0, b1);
  int L = max(max(footprint_level(face, a0, b0, tx, ty), footprint_level(face, a1, b0, tx, ty)),
              max(footprint_level(face, a0, b1, tx, ty), footprint_level(face, a1, b1, tx, ty)));
  if (L == 0) return;
  // Only the vertices some triangle uses (ADAPTIVE_INDICES) are refined — each costs up to 17²
  // texel reads: map-border and tile-corner vertices; on a tile edge, those on the finer tile's
  // lattice; inside a tile of step s, the lattice and the cell centres (the fans' apex).
  bool used;
  bool ex = x % MEDIA_ADAPTIVE_TILE == 0, ey = y % MEDIA_ADAPTIVE_TILE == 0;
  if (x == 0 || y == 0 || x == nx() - 1 || y == ny() - 1 || (ex && ey)) {
    used = true;
  } else if (ex) {  // a vertical tile edge (b0 == b1)
    used = y % adaptive_edge_step(tile_level(face, a0, b0, tx, ty), tile_level(face, a1, b0, tx, ty)) == 0;
  } else if (ey) {  // a horizontal one (a0 == a1)
    used = x % adaptive_edge_step(tile_level(face, a0, b0, tx, ty), tile_level(face, a0, b1, tx, ty)) == 0;
  } else {
    int s = 1 << tile_level(face, a0, b0, tx, ty), u = x % s, v = y % s;
    used = (u == 0 && v == 0) || (u == s / 2 && v == s / 2);
  }
  if (!used) return;
  int w = adaptive_footprint(L);
  bool reversed = light.shadow.w != 0.0;
  float zeta =
      max_forward_depth(max(x - w, 0), min(x + w, nx() - 1), max(y - w, 0), min(y + w, ny() - 1), face, reversed);
  int i = x + 1, j = y + 1;
  vec2 unit = vec2(shadow_volume_vertex_unit(float(i), float(nx())), shadow_volume_vertex_unit(float(j), float(ny())));
  vec4 ndc = vec4(2.0 * unit - 1.0, shadow_volume_forward_depth(zeta, reversed), 1.0);
  vec4 h = light.ndc_to_rel[face] * ndc;
  vertices.rel_position[face * per_face + j * row + i] = vec4(h.xyz / h.w, 1.0);
#elif defined(ADAPTIVE_INDICES)
  if (id < faces * tiles) {
    int face = id / tiles, t = id - face * tiles;
    int b = t / tx, a = t - b * tx;
    int l = tile_level(face, a, b, tx, ty);
    int lb = tile_level(face, a, b - 1, tx, ty), lr = tile_level(face, a + 1, b, tx, ty);
    int lt = tile_level(face, a, b + 1, tx, ty), ll = tile_level(face, a - 1, b, tx, ty);
    int s = 1 << l, mx = adaptive_tile_cells(a, nx()) / s, my = adaptive_tile_cells(b, ny()) / s;
    int count = 0;
    for (int cj = 0; cj < my; ++cj)
      for (int ci = 0; ci < mx; ++ci) {
        int eb, er, et, el;
        adaptive_cell_steps(ci, cj, mx, l, lb, lr, lt, ll, eb, er, et, el);
        count += adaptive_cell_triangles(s, eb, er, et, el);
      }
    uint at = uint(face * push.n.y) + atomicAdd(draws.word[4 * face], uint(3 * count));
    for (int cj = 0; cj < my; ++cj)
      for (int ci = 0; ci < mx; ++ci) {
        int eb, er, et, el;
        adaptive_cell_steps(ci, cj, mx, l, lb, lr, lt, ll, eb, er, et, el);
        int x0 = MEDIA_ADAPTIVE_TILE * a + ci * s, y0 = MEDIA_ADAPTIVE_TILE * b + cj * s;
        int n = adaptive_cell_triangles(s, eb, er, et, el);
        for (int k = 0; k < n; ++k) {
          int ax, ay, bx, by, cx, cy;
          adaptive_cell_triangle(k, x0, y0, s, eb, er, et, el, ax, ay, bx, by, cx, cy);
          out_indices.index[at++] = uint((ay + 1) * row + ax + 1);
          out_indices.index[at++] = uint((by + 1) * row + bx + 1);
          out_indices.index[at++] = uint((cy + 1) * row + cx + 1);
        }
      }
    return;
  }
  int k = id - faces * tiles, per = push.n.x / 3;
  if (k >= faces * per) return;
  int face = k / per, t = k - face * per;
  for (int c = 0; c < 3; ++c) out_indices.index[face * push.n.y + 3 * t + c] = fixed_part.index[3 * t + c];
#endif
}
