// SPDX-License-Identifier: Apache-2.0
// Index buffer of one shadow face's light-volume mesh (kernels/shadow_volume.h): the displaced
// grid of (n_x + 2) × (n_y + 2) vertices (texel centres + frustum edges), four side walls down to
// the near plane, and the near cap — a closed, consistently oriented (outward normals in the
// face's (x, y, ζ) frame, right-handed) triangle mesh in which every edge is shared by exactly
// two triangles (the cap's fan includes the zero-area triangles along the two edges at its
// corner, so it has no T-junction with the walls).  Vertex ids as in
// shaders/volume_vertices_body.glsl.  The renderer binds this buffer as a STORAGE buffer and draws
// non-indexed (shaders/volume_mesh.vert reads a triangle's three indices for its exact plane).
#ifndef POLYVOL_VULKAN_VOLUME_MESH_H
#define POLYVOL_VULKAN_VOLUME_MESH_H

#include <cstdint>
#include <vector>

namespace media::vk {

std::vector<uint32_t> volume_mesh_indices(uint32_t nx, uint32_t ny);

// The view-adaptive mesh (kernels/adaptive_mesh.h): the static part — the skirt cells, the side
// walls and the near cap of volume_mesh_indices, in its order — then, per tile (row-major), the
// cells of the tile's level stitched to its neighbours.  `levels`: one per tile,
// adaptive_tiles(nx) × adaptive_tiles(ny) row-major, each in [0, 3] (narrower last tiles are
// level 0 whatever they hold).  The CPU mirror of shaders/volume_adaptive_indices.comp, for tests.
std::vector<uint32_t> volume_mesh_border_indices(uint32_t nx, uint32_t ny);
std::vector<uint32_t> volume_mesh_adaptive_indices(uint32_t nx, uint32_t ny, const std::vector<int>& levels);

}  // namespace media::vk

#endif  // POLYVOL_VULKAN_VOLUME_MESH_H
