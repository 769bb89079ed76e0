// SPDX-License-Identifier: Apache-2.0
// The original library's per-light in-scatter table (InscatterTable::original_per_light,
// media/vulkan/volumetric.h): its descriptor set 2, its shape and the one definition of a ray's
// span inside the light's range sphere, shared by the build (original_table.comp) and the faces'
// read (volume_light.glsl with POLYVOL_ORIGINAL_TABLE).  Include after volume_common.glsl.
#ifndef POLYVOL_ORIGINAL_TABLE_COMMON
#define POLYVOL_ORIGINAL_TABLE_COMMON
#define ORIGINAL_TABLE_SAMPLES 128  // N: the distance axis (columns)
#define ORIGINAL_TABLE_ROWS 512     // the angle axis: row y holds θ_y = π (y + 0.5)/512
// Set 2 (OriginalTablePass): the table as a storage image (the build) and as a linear,
// clamp-to-edge sampler (the faces), both in GENERAL; the block x: the range sphere's radius R,
// y: the layers built (1, or 3 for the fixed spot falloff).
layout(set = 2, binding = 2, std140) uniform OriginalTableUbo { vec4 sphere; } original_block;

// The span [t_a, t_a + Δ] of the ray at distance t0 (along it) and h (off it) from the light
// inside the sphere of radius R about the light, t ≥ 0 (the eye at t = 0); Δ = 0 when the ray
// misses it.
void original_span(float t0, float h, float R, out float ta, out float delta) {
  float disc = R * R - h * h;
  if (!(disc > 0.0)) {
    ta = 0.0;
    delta = 0.0;
    return;
  }
  float s = sqrt(disc);
  ta = max(t0 - s, 0.0);
  delta = max(t0 + s, 0.0) - ta;
}
#endif
