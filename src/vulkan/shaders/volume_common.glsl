// SPDX-License-Identifier: Apache-2.0
// Shared by the volume renderer's shaders: descriptor set 0 (frame), the pixel ray, the scene
// distance, and L_s(eye → t) per light type — a cumulative integral from the eye, so the
// ± accounting of the volume faces is exact (media/vulkan/volumetric.h).
// Include after "#version 450" and GL_GOOGLE_include_directive.
#include "media/kernels/prelude.h"
#include "media/gpu_structs.h"
#include "media/vulkan/volume_structs.h"

layout(std140, set = 0, binding = 0) uniform FrameUbo { VolumeFrameBlock frame; };
layout(std140, set = 0, binding = 1) uniform MediumUbo { GpuMedium medium; };
layout(set = 0, binding = 2) uniform sampler2DArray lut_tex;   // texelFetch only (manual bilinear)
layout(set = 0, binding = 3) uniform sampler2D scene_depth;    // the caller's depth, texelFetch
// (at the internal resolution: the downsampled depth of depth_downsample.frag)
layout(set = 0, binding = 4) uniform sampler2D scene_depth_full;  // the caller's full-res depth

// The pixel ray's unit direction.  `precise`: every pass must get the same bits for one pixel,
// so that the ± terms of its fragments cancel exactly where they should.
vec3 pixel_ray(vec2 p) {
  precise vec3 n = frame.ray_dir[0].xyz + p.x * frame.ray_dir[1].xyz + p.y * frame.ray_dir[2].xyz;
  precise vec3 v = n / length(n);
  return v;
}

// Distance from the eye to the scene point of pixel p with stored depth z.
float scene_distance(vec2 p, float z) {
  precise vec3 a = frame.dist_a[3].xyz + p.x * frame.dist_a[0].xyz + p.y * frame.dist_a[1].xyz + z * frame.dist_a[2].xyz;
  precise float w = frame.dist_w.w + p.x * frame.dist_w.x + p.y * frame.dist_w.y + z * frame.dist_w.z;
  return length(a) / abs(w);
}

float pixel_scene_distance(vec2 p) {
  return scene_distance(p, texelFetch(scene_depth, ivec2(p), 0).r);
}
