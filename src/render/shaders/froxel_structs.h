// SPDX-License-Identifier: Apache-2.0
// The froxel fog baseline's per-frame constants (src/render/froxels.h), one declaration for C++
// and GLSL in the style of render_structs.h (every member a vec4/ivec4/mat4).
#ifndef POLYVOL_RENDER_FROXEL_STRUCTS_H
#define POLYVOL_RENDER_FROXEL_STRUCTS_H

#include "render_structs.h"

MEDIA_GPU_BEGIN

MEDIA_GPU_STRUCT(FroxelFrame) {
  RENDER_MAT4 inv_view_proj;   // this frame: NDC → world
  RENDER_MAT4 prev_view_proj;  // the previous frame: world → clip (reprojection of the history)
  MEDIA_GPU_VEC4 eye;          // xyz: this frame's eye
  MEDIA_GPU_VEC4 axis;         // xyz: this frame's clip-w row f: view depth d(x) = f·(x − eye)
  MEDIA_GPU_VEC4 prev_eye;     // the previous frame's eye and clip-w row
  MEDIA_GPU_VEC4 prev_axis;
  MEDIA_GPU_IVEC4 grid;        // x: cells across, y: cells down, z: depth slices N, w: taps per cell
  MEDIA_GPU_IVEC4 extent;      // x: width, y: height (pixels), z: 1 = history valid, w: 1 = lit test on
  MEDIA_GPU_VEC4 slices;       // x: near, y: far (view depth), z: 1 = exponential / 0 = linear,
                               // w: this frame's depth jitter j ∈ [0, 1) (tap m at (m + j)/taps)
  MEDIA_GPU_VEC4 temporal;     // x: the new frame's weight w (history · (1 − w) + new · w)
};

MEDIA_GPU_END

#ifdef __cplusplus
static_assert(sizeof(media::gpu::FroxelFrame) == 2 * 64 + 8 * 16);
#endif

#endif  // POLYVOL_RENDER_FROXEL_STRUCTS_H
