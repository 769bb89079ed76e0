// SPDX-License-Identifier: Apache-2.0
// GPU structs, one declaration for C++ and GLSL (docs/design.md §5, docs/style.md practice 6).
//
// The same text compiles as C++ (namespace media::gpu, glm members, static_assert'ed layout) and
// as GLSL (#include after media/kernels/prelude.h, GL_GOOGLE_include_directive), where the
// structs are used as members of std140 uniform blocks or std430 storage blocks:
//   layout(std140, binding = 2) uniform MediumBlock { GpuMedium medium; };
// Layout rule that makes both agree without padding tricks: every member is a 16-byte vec4 or
// ivec4 (or an array of them), so std140 and std430 offsets and array strides are all multiples
// of 16 and identical to the C++ layout of alignas(16) structs of glm::vec4/ivec4.  Scalars are
// packed into the components of those vectors and each field's comment says which.
//
// What is here (minimal; the volume renderer adds its own structs):
//   GpuMedium            coefficients, phase terms, and the medium-only point/spot table's
//                        constants (peak widths, size, channel count): what a point-light or
//                        spotlight LUT lookup needs;
//   GpuLight             every light kind in one layout: the renderer's per-light block embeds
//                        it and the GPU kernel tests read it (both packed by
//                        media::vk::pack_gpu_light, media/vulkan/light.h);
//   GpuLightTable        the header of a packed PointLightTable (any attenuation model);
//   phase_term_evaluate  Σ-free evaluation of one phase term from its GPU encoding (a kernel in
//                        the C++/GLSL common subset, so C++ tests check it equals the C++
//                        PhaseFunction::evaluate).
// The C++ builders: GpuMedium in src/vulkan/compute.h, GpuLight in media/vulkan/light.h.
#ifndef MEDIA_GPU_STRUCTS_H
#define MEDIA_GPU_STRUCTS_H

#include "kernels/phase.h"

// Most phase terms a GpuMedium holds.
#define MEDIA_GPU_MAX_TERMS 8

// Phase-term type ids (GpuMedium::term_sigma_s[i].w, as a float holding a small integer).
#define MEDIA_GPU_PHASE_ISOTROPIC 0
#define MEDIA_GPU_PHASE_RAYLEIGH 1
#define MEDIA_GPU_PHASE_HG 2                 // params.x = g
#define MEDIA_GPU_PHASE_CORNETTE_SHANKS 3    // params.x = g
#define MEDIA_GPU_PHASE_DRAINE 4             // params.x = g, params.y = α
#define MEDIA_GPU_PHASE_MIE_HAZY 5
#define MEDIA_GPU_PHASE_MIE_MURKY 6
#define MEDIA_GPU_PHASE_HG_DRAINE_MIX 7      // Jendersie–d'Eon with its four parameters fitted on
                                             // the host in double: params = (g_HG, g_D, α, w_D)
#define MEDIA_GPU_PHASE_GAMEWORKS_ISOTROPIC 8
#define MEDIA_GPU_PHASE_GAMEWORKS_RAYLEIGH 9
#define MEDIA_GPU_PHASE_GAMEWORKS_HG 10      // params.x = g
#define MEDIA_GPU_PHASE_GAMEWORKS_MIE_HAZY 11
#define MEDIA_GPU_PHASE_GAMEWORKS_MIE_MURKY 12

// Light kinds (GpuLight::params.x).
#define MEDIA_GPU_LIGHT_DIRECTIONAL 0
#define MEDIA_GPU_LIGHT_SPOT 1
#define MEDIA_GPU_LIGHT_OMNI 2

// Spotlight falloff modes (GpuLight::params.y).
#define MEDIA_GPU_FALLOFF_NONE 0
#define MEDIA_GPU_FALLOFF_FIXED 1
#define MEDIA_GPU_FALLOFF_CUSTOM 2
#define MEDIA_GPU_FALLOFF_SMOOTH 3           // KHR_lights_punctual's: spot.z = cos θ_i, spot.w = sin θ_i

// GpuMedium::lut_layout.w flags.
#define MEDIA_GPU_LUT_MANUAL_BILINEAR 1      // filter with texelFetch + fp32 weights (docs/gpu.md)
#define MEDIA_GPU_LUT_CATMULL_ROM 2          // the table's filter is Catmull–Rom (MediumLut::filter())

#ifdef __cplusplus
#include <cstddef>
#include <glm/vec4.hpp>
#define MEDIA_GPU_BEGIN namespace media { namespace gpu {
#define MEDIA_GPU_END } }
#define MEDIA_GPU_STRUCT(name) struct alignas(16) name
#define MEDIA_GPU_VEC4 glm::vec4
#define MEDIA_GPU_IVEC4 glm::ivec4
#else
#define MEDIA_GPU_BEGIN
#define MEDIA_GPU_END
#define MEDIA_GPU_STRUCT(name) struct name
#define MEDIA_GPU_VEC4 vec4
#define MEDIA_GPU_IVEC4 ivec4
#endif

MEDIA_GPU_BEGIN

// A homogeneous medium and the layout of its medium-only table (media/tables/medium_lut.h) as a
// sampler2DArray: table layer L (0: w = 1, 1: sin ξ, 2: cos ξ), phase term i lives in array layer
// L·lut_layout.z + i/4, component i%4 (RGBA32F or RGBA16F texels; unused components 0).
MEDIA_GPU_STRUCT(GpuMedium) {
  MEDIA_GPU_VEC4 sigma_t;                            // rgb: σ_t = σ_s + σ_a [1/length]; a: 0
  MEDIA_GPU_VEC4 lut_shape;                          // x: w, y: w_b (peak widths), z: nx, w: nz
  MEDIA_GPU_IVEC4 lut_layout;                        // x: terms, y: table layers (1 or 3),
                                                     // z: array layers per table layer (terms+3)/4,
                                                     // w: flags (MEDIA_GPU_LUT_*)
  MEDIA_GPU_VEC4 term_sigma_s[MEDIA_GPU_MAX_TERMS];  // rgb: σ_s,i [1/length]; a: type id
  MEDIA_GPU_VEC4 term_params[MEDIA_GPU_MAX_TERMS];   // per type, see MEDIA_GPU_PHASE_*
};

// A light of any kind.  Point and spot lights: radiant intensity I (per channel), h clamped by
// kernels::light_distance_clamp (h_eff = max(h, min_distance, 1e-6 |P − o|)); a spotlight is a
// point light restricted to the cone of half-angle θ_o around `axis`; a directional light travels
// along `axis` with irradiance E.
MEDIA_GPU_STRUCT(GpuLight) {
  MEDIA_GPU_VEC4 position;   // xyz: position (spot, omni; the renderer's is eye-relative);
                             // w: min_distance, the clamp's absolute floor
  MEDIA_GPU_VEC4 axis;       // xyz: unit spot axis / the direction a directional light travels;
                             // w: cos θ_o (spot)
  MEDIA_GPU_VEC4 intensity;  // rgb: I (spot, omni) or E (directional); a: sin θ_o (spot; both
                             // given: kernels/cone.h trap 6)
  MEDIA_GPU_VEC4 spot;       // x: spot falloff exponent N (custom; 1 otherwise), y: 1 when the light has
                             // an attenuation table, z: cos θ_i, w: sin θ_i (smooth falloff; both
                             // given as for the outer cone; 0 otherwise)
  MEDIA_GPU_IVEC4 params;    // x: MEDIA_GPU_LIGHT_*, y: MEDIA_GPU_FALLOFF_* (spot), z: shadow faces
                             // (the renderer's), w: Gauss–Legendre nodes (spot custom and fixed's
                             // fallback rule)
};

// A point-light table of any attenuation model (media/tables/point_light_table.h PointLightTable::pack_gpu):
// this header at the start of a storage buffer, followed by the table's float data (layout in
// kernels/light_table_lookup.h, which unpacks the header with light_table_shape_unpack):
//   layout(std430, binding = B) readonly buffer T { GpuLightTable header; float data[]; };
MEDIA_GPU_STRUCT(GpuLightTable) {
  MEDIA_GPU_VEC4 radii;      // x: table radius R, y: lookup range R_u ≤ R, z: h_min,
                             // w: kink radius r1 of a two-block table (0: one block)
  MEDIA_GPU_VEC4 att;        // the attenuation's A, B, C, D (media/attenuation.h)
  MEDIA_GPU_VEC4 att_radii;  // x: polynomial cut-off r0 (0 when B = C = 0 or another model),
                             // y: inverse polynomial clamp radius when finite and > 0 (else 0); zw: 0
  MEDIA_GPU_VEC4 columns;    // x: Δs = 2/(N − 1), y: column warp β, z: tanh β (1 for β = 0), w: 0
  MEDIA_GPU_VEC4 kink_w;     // xy: w at the inner block's kink nodes (w_lo, w_hi); zw: 0
  MEDIA_GPU_VEC4 sigma_t;    // rgb: the medium's σ_t the table was built for; a: 0
  MEDIA_GPU_VEC4 blocks;     // x, y: outer block's coordinate maximum η_max and row warp ν;
                             // z, w: the inner block's ρ_max and ν (0 without one)
  MEDIA_GPU_IVEC4 config;    // x: MEDIA_ATTENUATION_*, y: columns N, z: blocks (1, 2),
                             // w: 1 if the inverse polynomial is clamped on the whole table
  MEDIA_GPU_IVEC4 rows;      // x, y: rows per block; z, w: the inner block's kink nodes i_lo, i_hi
  MEDIA_GPU_IVEC4 offsets;   // x, y: coefficient offset per block, z: kink offset, w: floats in all
  MEDIA_GPU_IVEC4 alive;     // xyz: 1 where the channel scatters (σ_s > 0); w: 0
  MEDIA_GPU_IVEC4 same;      // xyz: the first channel with the same σ_t; w: 0
};

MEDIA_GPU_END

#ifdef __cplusplus
namespace media::gpu {
static_assert(sizeof(GpuMedium) == 48 + 32 * MEDIA_GPU_MAX_TERMS);
static_assert(offsetof(GpuMedium, lut_shape) == 16 && offsetof(GpuMedium, lut_layout) == 32);
static_assert(offsetof(GpuMedium, term_sigma_s) == 48);
static_assert(offsetof(GpuMedium, term_params) == 48 + 16 * MEDIA_GPU_MAX_TERMS);
static_assert(sizeof(GpuLight) == 80 && offsetof(GpuLight, axis) == 16 && offsetof(GpuLight, intensity) == 32 &&
              offsetof(GpuLight, spot) == 48 && offsetof(GpuLight, params) == 64);
static_assert(sizeof(GpuLightTable) == 16 * 12 && offsetof(GpuLightTable, config) == 16 * 7 &&
              offsetof(GpuLightTable, same) == 16 * 11);
}  // namespace media::gpu
#endif

MEDIA_BEGIN_KERNELS

// One phase term p_i(μ) from its GPU encoding (type id, params); 0 for an unknown id.
MEDIA_KERNEL Real phase_term_evaluate(int type, Real p0, Real p1, Real p2, Real p3, Real mu) {
  Real p = Real(0);
  if (type == MEDIA_GPU_PHASE_ISOTROPIC) p = phase_isotropic(mu);
  if (type == MEDIA_GPU_PHASE_RAYLEIGH) p = phase_rayleigh(mu);
  if (type == MEDIA_GPU_PHASE_HG) p = phase_hg(mu, p0);
  if (type == MEDIA_GPU_PHASE_CORNETTE_SHANKS) p = phase_cornette_shanks(mu, p0);
  if (type == MEDIA_GPU_PHASE_DRAINE) p = phase_draine(mu, p0, p1);
  if (type == MEDIA_GPU_PHASE_MIE_HAZY) p = phase_mie_hazy(mu);
  if (type == MEDIA_GPU_PHASE_MIE_MURKY) p = phase_mie_murky(mu);
  if (type == MEDIA_GPU_PHASE_HG_DRAINE_MIX) p = (Real(1) - p3) * phase_hg(mu, p0) + p3 * phase_draine(mu, p1, p2);
  if (type == MEDIA_GPU_PHASE_GAMEWORKS_ISOTROPIC) p = phase_gameworks_isotropic(mu);
  if (type == MEDIA_GPU_PHASE_GAMEWORKS_RAYLEIGH) p = phase_gameworks_rayleigh(mu);
  if (type == MEDIA_GPU_PHASE_GAMEWORKS_HG) p = phase_gameworks_hg(mu, p0);
  if (type == MEDIA_GPU_PHASE_GAMEWORKS_MIE_HAZY) p = phase_gameworks_mie_hazy(mu);
  if (type == MEDIA_GPU_PHASE_GAMEWORKS_MIE_MURKY) p = phase_gameworks_mie_murky(mu);
  return p;
}

MEDIA_END_KERNELS

#endif  // MEDIA_GPU_STRUCTS_H
