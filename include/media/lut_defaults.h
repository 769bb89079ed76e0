// SPDX-License-Identifier: Apache-2.0
// The default size of the medium-only point/spot-light table (media/point_lut.h): the one source
// of truth for LutOptions, media::shadergen::LutInfo, polyvol-bake, polyvol-shadergen,
// polyvol-render, polyvol-preview and Python's polyvol.lut.DEFAULT_SIZE, so that a shader
// generated with the defaults matches a table baked with the defaults.  At this size the table
// is within ≤ 1e-4 relative in-scatter error in fp32 (point_lut.h's error model).
#ifndef MEDIA_LUT_DEFAULTS_H
#define MEDIA_LUT_DEFAULTS_H

namespace media {

inline constexpr int lut_default_nx = 2048;  // texels along x (ξ)
inline constexpr int lut_default_nz = 512;   // texels along z (optical scale)

}  // namespace media

#endif  // MEDIA_LUT_DEFAULTS_H
