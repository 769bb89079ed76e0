// SPDX-License-Identifier: Apache-2.0
// The froxel grid's geometry, shared by froxel_inject/integrate/apply.comp (a FroxelFrame block
// named `frame` must be declared before including this).  Slice boundaries in view depth, for a
// continuous slice coordinate s ∈ [0, N]: b(s) = near·s on [0, 1] (the eye's slice), then
// b(1 + (N − 1)u) = near·(far/near)^u (exponential) or near + (far − near)u (linear), u ∈ [0, 1].

float froxel_depth(float s) {
  float near = frame.slices.x, far = frame.slices.y;
  if (s <= 1.0) return near * s;
  float u = (s - 1.0) / float(frame.grid.z - 1);
  return frame.slices.z > 0.5 ? near * pow(far / near, u) : near + (far - near) * u;
}

// The inverse of froxel_depth, clamped to [0, N].
float froxel_slice(float z, float near, float far) {
  if (z <= near) return max(z / near, 0.0);
  float u = frame.slices.z > 0.5 ? log(z / near) / log(far / near) : (z - near) / (far - near);
  return min(1.0 + float(frame.grid.z - 1) * u, float(frame.grid.z));
}

// The unit view ray through the centre of cell column (i, j) and its cosine to the view axis.
vec3 froxel_ray(ivec2 c, out float cos_axis) {
  vec2 ndc = (vec2(c) + 0.5) / vec2(frame.grid.xy) * 2.0 - 1.0;
  vec4 h = frame.inv_view_proj * vec4(ndc, 0.5, 1.0);
  vec3 v = normalize(h.xyz / h.w - frame.eye.xyz);
  cos_axis = dot(frame.axis.xyz, v);
  return v;
}
