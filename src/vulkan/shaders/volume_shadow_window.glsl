// SPDX-License-Identifier: Apache-2.0
// The largest forward depth ζ over the shadow texels [x0, x1] × [y0, y1] of face `face` (0 for an
// empty window; `face` is ignored without VOLUME_CUBE).  Shared by the coarse mesh
// (volume_vertices_body.glsl) and the adaptive mesh's refine pass (volume_adaptive_body.glsl):
// their vertices carry the largest ζ of every texel the exact interpolant uses in the cells around
// them, so their lit volume contains the exact one.  Include after the light block and the
// shadow_map binding (shadow_faces with VOLUME_CUBE).
float max_forward_depth(int x0, int x1, int y0, int y1, int face, bool reversed) {
  float zeta = 0.0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
#ifdef VOLUME_CUBE
      float d = texelFetch(shadow_faces, ivec3(x, y, face), 0).r;
#else
      float d = texelFetch(shadow_map, ivec2(x, y), 0).r;
#endif
      zeta = max(zeta, shadow_volume_texel_depth(d, light.shadow.z, reversed));
    }
  return zeta;
}
