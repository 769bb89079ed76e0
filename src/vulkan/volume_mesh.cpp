// SPDX-License-Identifier: Apache-2.0
// Light-volume mesh topology (see volume_mesh.h).
#include "volume_mesh.h"

#include "media/kernels/adaptive_mesh.h"

namespace media::vk {

namespace {

// interior = false leaves out the cells between texel centres (the adaptive tiles' cells).
std::vector<uint32_t> mesh_indices(uint32_t nx, uint32_t ny, bool interior) {
  const uint32_t row = nx + 2, per_layer = row * (ny + 2);
  auto top = [&](uint32_t i, uint32_t j) { return j * row + i; };
  auto bot = [&](uint32_t i, uint32_t j) { return per_layer + j * row + i; };
  std::vector<uint32_t> idx;
  idx.reserve(6u * (nx + 1) * (ny + 1) + 18u * (nx + ny + 2));
  // Displaced grid, each cell split along its main diagonal (i, j)–(i+1, j+1); normals +ζ.
  for (uint32_t j = 0; j <= ny; ++j) {
    for (uint32_t i = 0; i <= nx; ++i) {
      if (!interior && i > 0 && i < nx && j > 0 && j < ny) continue;
      const uint32_t a = top(i, j), b = top(i + 1, j), c = top(i + 1, j + 1), d = top(i, j + 1);
      idx.insert(idx.end(), {a, b, c, a, c, d});
    }
  }
  // The border loop, counter-clockwise seen from +ζ, starting at the corner (0, 0).
  std::vector<std::pair<uint32_t, uint32_t>> loop;
  for (uint32_t i = 0; i <= nx + 1; ++i) loop.emplace_back(i, 0);
  for (uint32_t j = 1; j <= ny + 1; ++j) loop.emplace_back(nx + 1, j);
  for (uint32_t i = nx + 1; i-- > 0;) loop.emplace_back(i, ny + 1);
  for (uint32_t j = ny + 1; --j > 0;) loop.emplace_back(0, j);
  const std::size_t n = loop.size();
  // Side walls (outward: to the right of the loop's direction).
  for (std::size_t k = 0; k < n; ++k) {
    const auto p = loop[k], q = loop[(k + 1) % n];
    const uint32_t bk = bot(p.first, p.second), bq = bot(q.first, q.second);
    const uint32_t tk = top(p.first, p.second), tq = top(q.first, q.second);
    idx.insert(idx.end(), {bk, bq, tq, bk, tq, tk});
  }
  // Near cap ζ = 0 (normals −ζ): a fan from loop[0] over every other loop edge.
  const uint32_t c = bot(loop[0].first, loop[0].second);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    idx.insert(idx.end(), {c, bot(loop[k + 1].first, loop[k + 1].second), bot(loop[k].first, loop[k].second)});
  }
  return idx;
}

}  // namespace

std::vector<uint32_t> volume_mesh_indices(uint32_t nx, uint32_t ny) { return mesh_indices(nx, ny, true); }

std::vector<uint32_t> volume_mesh_border_indices(uint32_t nx, uint32_t ny) { return mesh_indices(nx, ny, false); }

std::vector<uint32_t> volume_mesh_adaptive_indices(uint32_t nx, uint32_t ny, const std::vector<int>& levels) {
  namespace k = media::kernels;
  const int tx = k::adaptive_tiles(int(nx)), ty = k::adaptive_tiles(int(ny));
  const uint32_t row = nx + 2;
  // The effective level: 0 past the map border and for a narrower (last) tile.
  auto level = [&](int a, int b) {
    if (a < 0 || b < 0 || a >= tx || b >= ty) return 0;
    if (k::adaptive_tile_cells(a, int(nx)) < MEDIA_ADAPTIVE_TILE || k::adaptive_tile_cells(b, int(ny)) < MEDIA_ADAPTIVE_TILE) {
      return 0;
    }
    return levels[std::size_t(b * tx + a)];
  };
  std::vector<uint32_t> idx = volume_mesh_border_indices(nx, ny);
  for (int b = 0; b < ty; ++b) {
    for (int a = 0; a < tx; ++a) {
      const int wx = k::adaptive_tile_cells(a, int(nx)), wy = k::adaptive_tile_cells(b, int(ny));
      const int l = level(a, b);
      const int s = 1 << l, mx = wx / s, my = wy / s;
      for (int cj = 0; cj < my; ++cj) {
        for (int ci = 0; ci < mx; ++ci) {
          int eb, er, et, el;
          k::adaptive_cell_steps(ci, cj, mx, l, level(a, b - 1), level(a + 1, b), level(a, b + 1), level(a - 1, b), eb,
                                 er, et, el);
          const int x0 = MEDIA_ADAPTIVE_TILE * a + ci * s, y0 = MEDIA_ADAPTIVE_TILE * b + cj * s;
          const int n = k::adaptive_cell_triangles(s, eb, er, et, el);
          for (int t = 0; t < n; ++t) {
            int ax, ay, bx, by, cx, cy;
            k::adaptive_cell_triangle(t, x0, y0, s, eb, er, et, el, ax, ay, bx, by, cx, cy);
            idx.insert(idx.end(), {uint32_t(ay + 1) * row + uint32_t(ax + 1), uint32_t(by + 1) * row + uint32_t(bx + 1),
                                   uint32_t(cy + 1) * row + uint32_t(cx + 1)});
          }
        }
      }
    }
  }
  return idx;
}

}  // namespace media::vk
