// SPDX-License-Identifier: Apache-2.0
// GPU structs of the scene renderer (src/render), one declaration for C++ and GLSL in the style
// of media/gpu_structs.h: every member a vec4/ivec4/mat4, so std140 = std430 = the C++ layout.
#ifndef POLYVOL_RENDER_STRUCTS_H
#define POLYVOL_RENDER_STRUCTS_H

#include "media/gpu_structs.h"

#ifdef __cplusplus
#include <glm/mat4x4.hpp>
#define RENDER_MAT4 glm::mat4
#else
#define RENDER_MAT4 mat4
#endif

MEDIA_GPU_BEGIN

// The light of a frame with its shadow faces (lit test: media/kernels/shadow_volume.h).
MEDIA_GPU_STRUCT(RenderLight) {
  GpuLight core;             // the light in world space (media::vk::pack_gpu_light, the volume
                             // renderer's packing): kind, position, axis, I or E, falloff; w of
                             // the position: the r clamp of the surface light; params.z: faces
  MEDIA_GPU_VEC4 shadow;     // x: n_x, y: n_y (per face), z: depth bias (forward units), w: 1 = reversed-Z
  MEDIA_GPU_VEC4 info;       // x: surface normal offset, y: 1 = cascaded directional (face f =
                             // cascade f), 0 otherwise; z: spot/omni attenuation kind
                             // (MEDIA_ATTENUATION_*), w: the lit radius r ≤ w (0: unbounded)
  MEDIA_GPU_VEC4 attenuation;  // spot/omni: the attenuation's A, B, C, D (media/attenuation.h)
  MEDIA_GPU_VEC4 ambient;    // rgb: ambient radiance factor (times albedo)
  MEDIA_GPU_VEC4 sigma_t;    // rgb: the medium's σ_t (light-path extinction of spot/omni surface light)
  RENDER_MAT4 face_view_proj[6];  // world → light clip per face
  // Cascaded (info.y = 1): view depth d(x) = dot(cascade_axis.xyz, x) + cascade_axis.w (the
  // camera's w_clip − w_clip(eye)); x belongs to cascade f where split f ≤ d < split f + 1,
  // split k = cascade_splits[k / 4][k % 4] (media::vk::ShadowCascades).
  MEDIA_GPU_VEC4 cascade_axis;
  MEDIA_GPU_VEC4 cascade_splits[2];
};

// The ray-marching baseline's per-frame constants.
MEDIA_GPU_STRUCT(RaymarchFrame) {
  RENDER_MAT4 inv_view_proj;  // NDC → world
  MEDIA_GPU_VEC4 eye;         // xyz: eye; w: unused
  MEDIA_GPU_IVEC4 extent;     // x: width, y: height, z: samples N, w: unused
};

MEDIA_GPU_END

#ifdef __cplusplus
static_assert(sizeof(media::gpu::RenderLight) == 80 + 5 * 16 + 6 * 64 + 3 * 16);
static_assert(sizeof(media::gpu::RaymarchFrame) == 64 + 32);
#endif

#endif  // POLYVOL_RENDER_STRUCTS_H
