// SPDX-License-Identifier: Apache-2.0
// GLSL code generation for a medium: one self-contained GLSL header per media::Medium.
//
// The header holds, in this order (docs/shadergen.md has an example and the binding layout):
//   1. a generated-by comment block: the polyvol version, the options and the medium as JSON;
//   2. the kernels, include/media/kernels/all.h with every #include "…" flattened in place
//      (prelude first).  Each kernel file's lines are emitted byte for byte — the very text the
//      C++ tests check, embedded into this library at build time — except that each resolved
//      include line is turned into a comment.  The include guards are kept, so two generated
//      headers (two media) can share one shader: the second one's kernel block is skipped;
//   3. the medium's constants as GLSL `const` (term count; σ_s, σ_a, σ_t and the albedo as vec3;
//      each term's σ_s and its phase parameters).  Each is float(the C++ double) printed as a
//      literal that every correctly rounding parser maps back to exactly that float (glsl_float);
//   4. functions built only from kernel calls: per-term phases, Σ_i σ_s,i p_i(μ) in the medium's
//      evaluation mode (physical or GameWorks-compatible), the effective phase, transmittance and
//      the directional in-scatter variants;
//   5. optionally the point/spot table binding (a sampler2DArray at a chosen set/binding) with
//      the constants and fetch helpers its lookups need (LutInfo, pack_lut_rgba for the layout).
// Every generated name starts with Options::prefix + "_", so media coexist in one shader.
//
// Errors: invalid options or a medium the GLSL kernels cannot express (a tabulated phase term)
// throw media::ValidationError naming the field, like every validated construction in polyvol.
#ifndef MEDIA_SHADERGEN_H
#define MEDIA_SHADERGEN_H

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "media/lut_defaults.h"
#include "media/medium.h"

namespace media {
class MediumLut;   // media/tables/medium_lut.h
struct LutOptions;
}  // namespace media

namespace media::shadergen {

// What the GLSL lookup needs to know of a MediumLut (everything but its data).
struct LutInfo {
  int nx = lut_default_nx;               // texels along x (ξ), >= 8 (lut_defaults.h, as LutOptions)
  int nz = lut_default_nz;               // texels along z (optical scale), >= 8 (lut_defaults.h)
  int layers = 3;                        // 1 (point lights only) or 3 (+ the spot sin/cos tails)
  double peak_width = 1.0;               // MediumLut::peak_width()
  double back_peak_width = 1.0;          // MediumLut::back_peak_width()
  LutFilter filter = lut_default_filter;  // MediumLut::filter(): how the generated fetch filters

  // The metadata of an existing table.
  static LutInfo from(const MediumLut& lut);
  // The metadata a table built by MediumLut::build(medium, options) will have (no bake needed);
  // the first form for the default LutOptions.
  static LutInfo for_medium(const Medium& medium);
  static LutInfo for_medium(const Medium& medium, const LutOptions& options);
};

struct Options {
  std::string prefix = "medium";  // GLSL identifier; names are prefix + "_…" (no "__", no gl_)
  int set = 0;                    // descriptor set of the table's sampler2DArray
  int binding = 0;                // binding of the table's sampler2DArray
  bool include_lut = true;        // emit the table binding, its constants and fetch helpers
  std::optional<LutInfo> lut;     // the table's metadata; empty: LutInfo::for_medium(medium)
  bool include_kernels = true;    // emit the flattened kernels (false: the caller provides them)
  bool emit_version = false;      // begin with "#version 450" (default: a header to include)
  // Define the hook kernels/point_inscatter.h declares for its direct path in GLSL,
  // `float media_point_sigma_s_phase(int channel, float mu)`, as this medium's
  // prefix_point_sigma_s_phase.  The hook is unprefixed, so at most one medium per shader can
  // define it: set false for the others (their direct path cannot be served; see docs/shadergen.md).
  bool define_point_hook = true;
};

// The GLSL header for `medium`.  Deterministic: the same medium and options give the same bytes.
std::string generate_glsl(const Medium& medium, const Options& options = {});

// ---- building blocks (also used by the tests) --------------------------------------------------

// One kernel header as embedded at build time: its file name in include/media/kernels/ and its
// exact bytes.
struct KernelSource {
  std::string_view name;
  std::string_view text;
};
// Every header of include/media/kernels/ (sorted by name), embedded when this library was built.
std::span<const KernelSource> kernel_sources();
// The kernel block of generate_glsl: all.h with its includes flattened (see the top of this file).
std::string flattened_kernels();

// A GLSL float literal for f (finite) that parses back to exactly f, whether the parser rounds the
// decimal straight to float or first to double and then to float (as glslang does): the shortest
// round-trip digits (std::to_chars) where both paths give f, else 9 significant digits, which
// always do (9 digits put the decimal within 5e-9 relative of f, while f's rounding interval is
// at least ±2.9e-8 wide, so the intermediate double rounding, ±1.1e-16, cannot leave it).  Always
// contains '.' or 'e', so GLSL reads a float, not an int.
std::string glsl_float(float f);

// The polyvol version this library was built as (the CMake project version), e.g. "0.1.0".
std::string_view polyvol_version();

// ---- the table on the GPU ---------------------------------------------------------------------
// The generated lookups read MediumLut's data from one sampler2DArray, RGBA, linear filtering,
// clamp-to-edge, unnormalised coordinates off, one mip level: width nx, height nz, and
// layers × lut_groups(terms) array layers.  Four phase terms share an RGBA texel: term i of table
// layer l sits in array layer l·lut_groups + i/4, component i%4 (unused components 0).

// Array layers per table layer: ⌈terms / 4⌉.
constexpr int lut_groups(int terms) { return (terms + 3) / 4; }
// The array layer of term `term` in table layer `table_layer`.
constexpr int lut_array_layer(int table_layer, int term, int terms) {
  return table_layer * lut_groups(terms) + term / 4;
}
// MediumLut data repacked in that layout: [array layer][iz][ix][rgba], ready for an upload to an
// R32G32B32A32_SFLOAT (or, converted, R16G16B16A16_SFLOAT) 2D array image.
std::vector<float> pack_lut_rgba(const MediumLut& lut);

}  // namespace media::shadergen

#endif  // MEDIA_SHADERGEN_H
