// SPDX-License-Identifier: Apache-2.0
// GPU-visible blocks of the volume renderer (media/vulkan/volumetric.h), one declaration for C++
// and GLSL, following media/gpu_structs.h: every member is a vec4 / ivec4 / mat4 (16-byte
// aligned), so std140 offsets equal the C++ layout of alignas(16) glm structs; static_asserts
// below pin it.  Include after media/gpu_structs.h (which defines the MEDIA_GPU_* macros).
//
// All world positions are EYE-RELATIVE (world − Viewer::eye, formed on the host in double), so
// the shaders never subtract two large coordinates.
#ifndef MEDIA_VULKAN_VOLUME_STRUCTS_H
#define MEDIA_VULKAN_VOLUME_STRUCTS_H

#include "media/gpu_structs.h"

#ifdef __cplusplus
#include <glm/mat4x4.hpp>
#define MEDIA_GPU_MAT4 glm::mat4
#else
#define MEDIA_GPU_MAT4 mat4
#endif

#define MEDIA_VOLUME_MAX_FACES 6
#define MEDIA_VOLUME_MAX_NODES 64  // SpotLight::nodes ∈ [1, 64]
// VolumeFrameBlock::knobs
#define MEDIA_VOLUME_DOWNSAMPLE_NEAREST 0
#define MEDIA_VOLUME_DOWNSAMPLE_CLOSEST 1
#define MEDIA_VOLUME_DOWNSAMPLE_FARTHEST 2
#define MEDIA_VOLUME_DOWNSAMPLE_CHECKERBOARD 3
#define MEDIA_VOLUME_UPSAMPLE_POINT 0
#define MEDIA_VOLUME_UPSAMPLE_BILINEAR 1
#define MEDIA_VOLUME_UPSAMPLE_BILATERAL 2
#define MEDIA_VOLUME_FLAG_TEMPORAL 1
#define MEDIA_VOLUME_FLAG_HISTORY 2

MEDIA_GPU_BEGIN

// Per frame (set 0, binding 0).  Pixel (p_x, p_y) = gl_FragCoord.xy (pixel centres at +0.5) and
// stored depth z define the eye-relative scene point X − eye = A·(p_x, p_y, z, 1) / (W·(p_x, p_y, z, 1))
// with A = [I | −eye]·(view_proj)⁻¹·viewport⁻¹ (3×4) and W its homogeneous row.
MEDIA_GPU_STRUCT(VolumeFrameBlock) {
  MEDIA_GPU_MAT4 rel_to_clip;   // eye-relative world → viewer clip: view_proj · translate(eye)
  MEDIA_GPU_VEC4 dist_a[4];     // xyz: the columns of A (for p_x, p_y, z, 1); w: 0
  MEDIA_GPU_VEC4 dist_w;        // the row W (coefficients of p_x, p_y, z, 1)
  MEDIA_GPU_VEC4 ray_dir[3];    // xyz: N = [0] + p_x [1] + p_y [2], the pixel ray's direction
                                // (unnormalised, pointing away from the eye)
  MEDIA_GPU_VEC4 viewport;      // x: width, y: height, z: 1 for a reversed-Z viewer, w: 0
  MEDIA_GPU_VEC4 post;          // x: exposure (apply_lighting), yzw: 0
  // Quality knobs (media/vulkan/volumetric.h RenderSettings).  The internal passes get a frame
  // block of the jittered low-res viewport; end_accumulation's passes one of the full-res one.
  MEDIA_GPU_MAT4 reproject;     // full-res pixel (p_x, p_y, z, 1) → the previous frame's clip
  MEDIA_GPU_VEC4 prev_w;        // 1/w_c of the previous frame from its (ndc_x, ndc_y, z, 1)
  MEDIA_GPU_VEC4 internal;      // x: scale s, y: bilateral σ, zw: jitter δ (low-res pixels)
  MEDIA_GPU_IVEC4 knobs;        // x: MEDIA_VOLUME_DOWNSAMPLE_*, y: MEDIA_VOLUME_UPSAMPLE_*,
                                // z: MSAA samples, w: MEDIA_VOLUME_FLAG_* bits
  MEDIA_GPU_IVEC4 cell;         // xy: the jitter's sub-pixel cell, zw: full-res extent
  MEDIA_GPU_VEC4 temporal;      // x: blend, y: depth tolerance, zw: previous frame's extent
};

// Per light (set 1, binding 0).
MEDIA_GPU_STRUCT(VolumeLightBlock) {
  MEDIA_GPU_MAT4 ndc_to_rel[MEDIA_VOLUME_MAX_FACES];  // face NDC → eye-relative world (homogeneous)
  // The light (media::vk::pack_gpu_light): position eye-relative, params.z the faces drawn, the
  // attenuation table (spot.y = 1) at set 1, binding 4.
  GpuLight core;
  MEDIA_GPU_VEC4 shadow;          // x: n_x, y: n_y texels, z: depth bias (forward units),
                                  // w: 1 for a reversed-Z shadow map
  // Gauss–Legendre rule on [−1, 1] for params.w nodes (media::quad::gauss_legendre):
  // gl_rule[k/2] = (x_2k', w_2k', x_2k'+1, w_2k'+1), node k at .xy (k even) or .zw (k odd).
  MEDIA_GPU_VEC4 gl_rule[MEDIA_VOLUME_MAX_NODES / 2];
  // x, y: shadow-map texels per axis (shadow.xy is the MESH grid, equal unless coarse);
  // z: 1 for a coarse mesh (vertex depth = max over its footprint), w: 0
  MEDIA_GPU_IVEC4 texels;
  // Cascaded directional shadow maps (ShadowMapKind::cascaded; face f = cascade f):
  // xyz: f, the viewer's clip-w row (eye-relative view depth d = f·X); w: cascade count (0: the
  // light is not cascaded, every path unchanged).
  MEDIA_GPU_VEC4 cascade_axis;
  // The view-depth splits: split k = cascade_splits[k / 4][k % 4], k = 0 … count (may be +∞).
  MEDIA_GPU_VEC4 cascade_splits[2];
};

MEDIA_GPU_END

#ifdef __cplusplus
namespace media::gpu {
static_assert(sizeof(VolumeFrameBlock) == 64 + 16 * 4 + 16 + 16 * 3 + 32 + 64 + 16 * 5);
static_assert(offsetof(VolumeFrameBlock, reproject) == 224 && offsetof(VolumeFrameBlock, temporal) == 352);
static_assert(offsetof(VolumeFrameBlock, dist_a) == 64 && offsetof(VolumeFrameBlock, dist_w) == 128);
static_assert(offsetof(VolumeFrameBlock, ray_dir) == 144 && offsetof(VolumeFrameBlock, viewport) == 192);
static_assert(sizeof(VolumeLightBlock) == 64 * MEDIA_VOLUME_MAX_FACES + 16 * 7 + 8 * MEDIA_VOLUME_MAX_NODES + 16 * 3);
static_assert(offsetof(VolumeLightBlock, cascade_axis) == 64 * MEDIA_VOLUME_MAX_FACES + 16 * 7 + 8 * MEDIA_VOLUME_MAX_NODES);
static_assert(offsetof(VolumeLightBlock, core) == 64 * MEDIA_VOLUME_MAX_FACES);
static_assert(offsetof(VolumeLightBlock, shadow) == 64 * MEDIA_VOLUME_MAX_FACES + 80);
static_assert(offsetof(VolumeLightBlock, gl_rule) == 64 * MEDIA_VOLUME_MAX_FACES + 96);
}  // namespace media::gpu
#endif

#endif  // MEDIA_VULKAN_VOLUME_STRUCTS_H
