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

}  // namespace media::vk

#endif  // POLYVOL_VULKAN_VOLUME_MESH_H
