// SPDX-License-Identifier: Apache-2.0
// The light-volume mesh's vertices of a light's shadow faces (kernels/shadow_volume.h), computed
// once per render_volume before the mesh is drawn: vertex id = layer·(n_x + 2)(n_y + 2) +
// j·(n_x + 2) + i per face, layer 0 the displaced grid (depth ζ̂ of texel (clamp(i − 1),
// clamp(j − 1))), layer 1 the near plane ζ = 0 (walls and near cap); output the eye-relative
// world position (homogeneous divide done), faces one after another.
//
// Why a compute pass and not texelFetch in the vertex shader: Mesa 22.3's lavapipe returns wrong
// texels (mostly 0) for texture reads in the vertex stage (observed with texelFetch and textureLod,
// for the shadow map and for the scene depth alike; fragment and compute reads of the same views
// are correct) — and reading each texel once here is cheaper anyway (each vertex is shared by
// up to six triangles).  VOLUME_CUBE: the shadow map is a 2D-array view of the 6 cube faces.
#include "media/kernels/prelude.h"
#include "media/gpu_structs.h"
#include "media/vulkan/volume_structs.h"
#include "media/kernels/shadow_volume.h"
layout(local_size_x = 64) in;
layout(std140, set = 1, binding = 0) uniform LightUbo { VolumeLightBlock light; };
#ifdef VOLUME_CUBE
layout(set = 1, binding = 1) uniform sampler2DArray shadow_faces;
#else
layout(set = 1, binding = 1) uniform sampler2D shadow_map;
#endif
layout(std430, set = 1, binding = 2) writeonly buffer Vertices { vec4 rel_position[]; } vertices;
#include "volume_shadow_window.glsl"

// Coarse grid (light.texels.z = 1, VolumeDesc::mesh_resolution < the map's size): grid vertex
// k ∈ [1, n] sits at texel coordinate u_k = (k − 1)(N − 1)/(n − 1) of the N texels (the same
// texel-centre range, skirt at k = 0, n + 1) and carries the MAX forward depth of the texels
// [floor(u_{k−1}), ceil(u_{k+1})] per axis: every texel that the exact interpolant uses anywhere
// in the coarse cells around the vertex, so each coarse cell's interpolant is ≥ the exact one
// (the coarse lit volume contains the exact one).
float coarse_axis(int k, int n, int big, out int lo, out int hi) {
  int c = clamp(k - 1, 0, n - 1);
  float step = float(big - 1) / float(n - 1);
  lo = clamp(int(floor(float(c - 1) * step)), 0, big - 1);
  hi = clamp(int(ceil(float(c + 1) * step)), 0, big - 1);
  return float(c) * step;  // u_k
}

void main() {
  int nx = int(light.shadow.x), ny = int(light.shadow.y);
  int row = nx + 2;
  int per_layer = row * (ny + 2);
  int id = int(gl_GlobalInvocationID.x);
  if (id >= 2 * per_layer * light.core.params.z) return;
  int face = id / (2 * per_layer);
  int rem = id - face * 2 * per_layer;
  int layer = rem / per_layer;
  rem -= layer * per_layer;
  int j = rem / row, i = rem - j * row;
  bool reversed = light.shadow.w != 0.0;
  float zeta = 0.0;
  vec2 unit;
  if (light.texels.z == 0) {
    if (layer == 0) {
      ivec2 texel = ivec2(shadow_volume_vertex_texel(i, nx), shadow_volume_vertex_texel(j, ny));
#ifdef VOLUME_CUBE
      float d = texelFetch(shadow_faces, ivec3(texel, face), 0).r;
#else
      float d = texelFetch(shadow_map, texel, 0).r;
#endif
      zeta = shadow_volume_texel_depth(d, light.shadow.z, reversed);
    }
    unit = vec2(shadow_volume_vertex_unit(float(i), float(nx)), shadow_volume_vertex_unit(float(j), float(ny)));
  } else {
    int tx = light.texels.x, ty = light.texels.y;
    int x0, x1, y0, y1;
    float ux = coarse_axis(i, nx, tx, x0, x1), uy = coarse_axis(j, ny, ty, y0, y1);
    if (layer == 0) zeta = max_forward_depth(x0, x1, y0, y1, face, reversed);
    unit.x = i <= 0 ? 0.0 : (i >= nx + 1 ? 1.0 : (ux + 0.5) / float(tx));
    unit.y = j <= 0 ? 0.0 : (j >= ny + 1 ? 1.0 : (uy + 0.5) / float(ty));
  }
  vec4 ndc = vec4(2.0 * unit - 1.0, shadow_volume_forward_depth(zeta, reversed), 1.0);
  vec4 h = light.ndc_to_rel[face] * ndc;
  vertices.rel_position[id] = vec4(h.xyz / h.w, 1.0);
}
