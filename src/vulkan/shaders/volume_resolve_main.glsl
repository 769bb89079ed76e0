// SPDX-License-Identifier: Apache-2.0
// The body of volume_resolve.frag and volume_resolve_original.frag (POLYVOL_ORIGINAL_TABLE:
// InscatterTable::original_per_light).  The stencil resolve: adds c·L_s(eye → scene) at the pixels whose stencil count is c
// (VolumetricContext::Impl::resolve_stencil_count: the signed count of volume faces behind the
// scene, +1 where the scene point is inside the lit volume, other values where depth rounding
// at the scene surface moved faces across it; one draw per count, each resetting its pixels' count
// to 0).
#include "volume_common.glsl"
#include "volume_light.glsl"
// Early tests: the stencil selects the pixels BEFORE the shader runs, so the draws for rare
// counts cost only their (scissored) stencil test where no pixel holds that count.
layout(early_fragment_tests) in;
layout(location = 0) out vec4 out_color;
layout(push_constant) uniform Push { ivec4 face; } push;  // x: the cascade (cascaded maps: one resolve each), y: the count c
void main() {
  vec3 v = pixel_ray(gl_FragCoord.xy);
  out_color = vec4(float(push.face.y) * volume_inscatter(v, pixel_scene_distance(gl_FragCoord.xy), push.face.x), 0.0);
}
