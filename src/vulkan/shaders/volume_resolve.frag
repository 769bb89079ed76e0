// Where the stencil count is +1 the scene point is inside the lit volume: add L_s(eye → scene);
// where it is −1 (a front face within depth rounding of the scene failed the depth test while its
// back face passed and already added ≈ L_s(eye → scene)) subtract it.  Drawn once per sign; the
// pipeline's stencil test (EQUAL to 1 or 255) selects the pixels and resets them to 0.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "volume_common.glsl"
#include "volume_light.glsl"
layout(location = 0) out vec4 out_color;
layout(push_constant) uniform Push { ivec4 face; } push;  // x: the cascade (cascaded maps: one resolve each), y: the sign
void main() {
  vec3 v = pixel_ray(gl_FragCoord.xy);
  out_color = vec4(float(push.face.y) * volume_inscatter(v, pixel_scene_distance(gl_FragCoord.xy), push.face.x), 0.0);
}
