// SPDX-License-Identifier: Apache-2.0
// The body of volume_face.frag and volume_face_original.frag (InscatterTable::original_per_light:
// POLYVOL_ORIGINAL_TABLE defined).  A light-volume fragment that passed the depth test: back faces add, front faces subtract
// L_s(eye → t) at the point where the pixel-centre ray meets the fragment's triangle.
// (Fragments behind the scene are counted in the stencil instead.)
//
// t is EXACT up to fp32 rounding: the pixel-centre ray v (pixel_ray, bit-identical to the other
// passes) intersected with the plane n·X = d of the fragment's triangle through its three actual
// vertices (volume_mesh.vert): t = d / (n·v), the eye being the origin of eye-relative space.
// The interpolated position is NOT used where the plane is good: the rasteriser interpolates on
// the triangle snapped to its sub-pixel grid (8 bits on lavapipe), so that position lies on a
// ray up to 2^-9 px away from the pixel centre — ~1e-4 world units on oblique faces, which was
// the dominant error before (docs/renderer.md).
// Error of the plane t: the fp32 vertex positions' error normal to the face (≲ 8ε(t + 10) for
// eye-relative translations up to ~10), the pixel ray's (≲ 4ε t) and the dot products' (≲ 4ε t),
// over the incidence cos θ = |n·v|/|n|: the test's model 16ε(t + 10)/cos θ, measured ≤ 4ε(…).
// Fallback to |interpolated position| (no NaN/Inf can reach the output): a degenerate triangle
// (plane = 0 from the vertex shader), a ray within cos θ < 1e-6 of the face's plane, or a plane t
// that disagrees with the interpolated one by more than 1 % (only a garbage plane can: snapping
// moves the ray by ≪ 1 % of t for any cos θ > 1e-3).
#include "volume_common.glsl"
#include "volume_light.glsl"
layout(location = 0) in vec3 rel_position;
layout(location = 1) flat in vec4 plane;
layout(location = 0) out vec4 out_color;
layout(push_constant) uniform Push { ivec4 face; } push;  // x: the face (= the cascade of a cascaded map)
void main() {
  vec3 v = pixel_ray(gl_FragCoord.xy);
  float t = length(rel_position);
  precise float den = dot(plane.xyz, v);
  float nl = length(plane.xyz);
  if (nl > 0.0 && abs(den) > 1e-6 * nl) {
    precise float tp = plane.w / den;
    if (abs(tp - t) <= 1e-2 * t) t = tp;  // false for NaN/Inf
  }
  vec3 l = volume_inscatter(v, t, push.face.x);
  out_color = vec4(gl_FrontFacing ? -l : l, 0.0);
}
