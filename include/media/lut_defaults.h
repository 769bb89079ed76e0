// SPDX-License-Identifier: Apache-2.0
// The default size of the medium-only point/spot-light table (media/tables/medium_lut.h): the one source
// of truth for LutOptions, media::shadergen::LutInfo, polyvol-bake, polyvol-shadergen,
// polyvol-render, polyvol-preview and Python's polyvol.lut.DEFAULT_SIZE, so that a shader
// generated with the defaults matches a table baked with the defaults.  At this size (64 512
// texels: 252 KB per phase term and layer in fp32) and with the default Catmull–Rom filter the
// table is within ≤ 1e-4 relative in-scatter error in fp32 and ≤ 2e-3 in fp16 over the error
// model's media, HG |g| = 0.9999 both ways, Draine α = 250 and Jendersie–d'Eon fog of 2 and 20 µm
// included (media/tables/medium_lut.h; tests/point_lut_test.cpp asserts it).  The shape follows the error:
// Catmull–Rom's third-order error along x (the phase's shape: Draine α = 250's μ² factor) and
// along z (a backward lobe's two optical scales) balance at about 2.3 : 1.
#ifndef MEDIA_LUT_DEFAULTS_H
#define MEDIA_LUT_DEFAULTS_H

#include <string_view>

namespace media {

// How lookups filter the table: Catmull–Rom (4×4 texels, third order: 16× fewer texels than
// bilinear for the same error) or bilinear (2×2 texels, the GPU's texture()).
enum class LutFilter { bilinear, catmull_rom };
inline std::string_view to_string(LutFilter f) { return f == LutFilter::bilinear ? "bilinear" : "catmull_rom"; }
inline constexpr LutFilter lut_default_filter = LutFilter::catmull_rom;

inline constexpr int lut_default_nx = 384;  // texels along x (ξ)
inline constexpr int lut_default_nz = 168;  // texels along z (optical scale)

}  // namespace media

#endif  // MEDIA_LUT_DEFAULTS_H
