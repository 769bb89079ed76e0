// SPDX-License-Identifier: Apache-2.0
// The light-volume mesh of one shadow face, drawn NON-indexed: draw vertex k is corner k % 3 of
// triangle k / 3 of the index buffer (volume_mesh.h), read here as a storage buffer, and the
// positions come from the vertex buffer the compute pass (volume_vertices_body.glsl) wrote; face
// f's vertices start at f·2(n_x + 2)(n_y + 2).  The adaptive mesh (volume_adaptive_body.glsl)
// binds its generated index list instead and draws face f indirectly with firstVertex = the
// start of the face's index region, so gl_VertexIndex / 3 is the triangle there as well.
//
// Each invocation also forms its triangle's plane from the triangle's three (fp32, eye-relative)
// vertices and passes it flat (the provoking vertex's copy is used; all three copies are equal
// anyway), so volume_face.frag can intersect the EXACT pixel-centre ray with the triangle the
// mesh defines instead of trusting the interpolated position, which the rasteriser computes on
// the snapped (sub-pixel-precision) triangle — off the pixel ray by up to |∂X/∂p|·2^-(bits+1).
//
// Plane: n = the cross product of the triangle's two SHORTER edges (the pair at the vertex
// opposite the longest edge: e0 × e1 = e1 × e2 = e2 × e0 for a triangle, and the shorter pair
// has the best-conditioned cross product), d = n·P at that shared vertex.  A zero-area (or
// numerically degenerate, sin of the angle between the edges < 2^-20) triangle — the cap fan has
// some by construction — gets n = 0, which tells volume_face.frag to fall back.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "volume_common.glsl"
layout(std140, set = 1, binding = 0) uniform LightUbo { VolumeLightBlock light; };
layout(std430, set = 1, binding = 2) readonly buffer Vertices { vec4 rel_position[]; } vertices;
layout(std430, set = 1, binding = 3) readonly buffer Indices { uint index[]; } indices;
layout(push_constant) uniform Push { ivec4 face; } push;  // x: face index
layout(location = 0) out vec3 rel_position;
layout(location = 1) flat out vec4 plane;  // xyz: n (unnormalised), w: d = n·P (n·X = d on the plane)

void main() {
  int per_face = 2 * (int(light.shadow.x) + 2) * (int(light.shadow.y) + 2);
  int base = push.face.x * per_face;
  int tri = gl_VertexIndex / 3, corner = gl_VertexIndex - 3 * tri;
  vec3 p[3];
  for (int k = 0; k < 3; ++k) p[k] = vertices.rel_position[base + int(indices.index[3 * tri + k])].xyz;
  rel_position = p[corner];
  gl_Position = frame.rel_to_clip * vec4(rel_position, 1.0);

  // Edges e_k = p[k+1] − p[k]; the vertex opposite the longest edge is s, its edges a (out of s)
  // and b (into s), n = b × a with the orientation of e0 × e1.
  precise vec3 e0 = p[1] - p[0], e1 = p[2] - p[1], e2 = p[0] - p[2];
  float l0 = dot(e0, e0), l1 = dot(e1, e1), l2 = dot(e2, e2);
  vec3 a, b, ps;
  if (l2 >= l0 && l2 >= l1) {  // longest e2 (p2 → p0): vertex p1, edges e0 (in), e1 (out)
    b = e0; a = e1; ps = p[1];
  } else if (l0 >= l1) {       // longest e0: vertex p2, edges e1 (in), e2 (out)
    b = e1; a = e2; ps = p[2];
  } else {                     // longest e1: vertex p0, edges e2 (in), e0 (out)
    b = e2; a = e0; ps = p[0];
  }
  precise vec3 n = cross(b, a);
  float nn = dot(n, n);
  // sin²α = |n|²/(|a|²|b|²): below 2^-40 the fp32 normal is not trustworthy (or the triangle is
  // a fan's zero-area one).
  bool ok = nn > 9.094947e-13 * dot(a, a) * dot(b, b) && nn > 0.0;
  precise float d = dot(n, ps);
  plane = ok ? vec4(n, d) : vec4(0.0);
}
