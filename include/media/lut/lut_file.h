// SPDX-License-Identifier: Apache-2.0
// The medium LUT file format: a MediumLut (media/tables/medium_lut.h) with its medium and its measured
// error bound in one OpenEXR file, so a baked table reloads bit-exactly on the CPU and uploads to
// the GPU without conversion.
//
// Layout (format version 2): a single-part scanline OpenEXR image, ZIP-compressed (lossless),
//   width  = nx, height = nz × layers: the layers are stacked vertically, so image row
//            layer·nz + iz holds texels (ix = 0 … nx−1, iz) of that layer (the data window starts
//            at (0, 0); the display window equals it);
//   channels "term0", "term1", … — one per phase term of the medium, in the medium's order —
//            of pixel type FLOAT for precision f32 and HALF for f16 (the builder already rounds
//            f16 tables to binary16, so HALF storage is lossless).
// Row-major image order is exactly MediumLut::data()'s [layer][iz][ix][term] layout.
//
// Header attributes (all required; the loader validates every one):
//   polyvol.format_version   int     2 (a version-1 file, from before the cubic filter and the graded
//                                    z map, is refused with the polyvol-bake command that re-bakes it)
//   polyvol.parameterisation string  lut_parameterisation below: the (x, z) ↔ (u, y) map and the
//                                    stored quantity R = T/F of media/kernels/point_light.h
//   polyvol.peak_width       double  the map's w, = MediumLut::peak_width_for(medium) (to 1e-12)
//   polyvol.back_peak_width  double  the map's w_b, = MediumLut::back_peak_width_for(medium) (to 1e-12)
//   polyvol.medium           string  the medium as JSON (media::to_json; schema in media/io/medium_json.h)
//   polyvol.nx, polyvol.nz   int     table size, = image width and height / layers
//   polyvol.layers           int     1 (point lights) or 3 (also the spotlight sin ξ, cos ξ layers)
//   polyvol.precision        string  "f32" | "f16", = every channel's pixel type
//   polyvol.filter           string  "catmull_rom" | "bilinear": how lookups filter it (LutFilter)
//   polyvol.error_bound      double  measured max relative in-scatter error (media/tables/error_model.h)
//   polyvol.error_samples    int     number of random rays behind error_bound (≥ 0)
// Other attributes (OpenEXR's own, or a tool's) are ignored.
//
// Errors (media::Result; nothing is thrown, a corrupt or truncated file never crashes):
//   io_open       the file cannot be opened (load) or the destination cannot be created (save)
//   io_read       not a readable OpenEXR file: garbage, truncated, undecodable pixel data
//   io_write      writing or the final rename failed (save)
//   invalid_data  a readable EXR that is not a valid polyvol LUT: a missing or mistyped
//                 attribute, an unsupported version or parameterisation, sizes inconsistent with
//                 the image, a medium that does not parse or whose term count differs from the
//                 channel count, a precision/pixel-type mismatch, a non-finite texel, or (save) a
//                 table whose f16 data are not exactly representable in binary16.
// The message names the file and the attribute or texel at fault.
//
// Limits the loader enforces before allocating: nx, nz ∈ [8, 16384], at most 256 terms (and image
// channels), and pixel data of at most lut_file_max_expansion × the file size + 1 MiB (no lossless
// OpenEXR compression expands more than deflate's 1032:1; a tiny file claiming gigabytes is
// rejected as invalid_data instead of being allocated).
// Saves are atomic: the file is encoded in memory, written to a temporary next to `path` (next to
// its target when `path` is a symbolic link), synced and renamed over it; on failure the temporary
// is removed and `path` is untouched.  A device at `path` (/dev/null) is written through, never
// replaced (src/io/atomic_write.h).
#ifndef POLYVOL_LUT_LUT_FILE_H
#define POLYVOL_LUT_LUT_FILE_H

#include <cstdint>
#include <string>
#include <string_view>

#include "media/errors.h"
#include "media/tables/medium_lut.h"

namespace media {

// The format version this build writes and reads.
inline constexpr int lut_format_version = 2;

// Identifies the table parameterisation of media/kernels/point_light.h.  A file whose
// polyvol.parameterisation differs is rejected: change this string (the "-vN" tag) whenever the
// map or the stored quantity changes, so stale tables cannot be misread.
inline constexpr std::string_view lut_parameterisation =
    "point-tail-v4: x = [ln(1+q/w) - ln(1+(1-q)/w_b) + ln(1+1/w_b)] / [ln(1+1/w) + ln(1+1/w_b)], "
    "q = y/(1+y); z = t/(1+t), sqrt(k) = t^2/(1+t), k = u(w_z+y), w_z = w+(1-w_b)/sqrt(w_b); "
    "R = T/F, F = 2/((1+y)(1+k))";

inline constexpr int lut_file_max_size = lut_max_size;  // nx, nz upper limit (media/tables/medium_lut.h's)
inline constexpr int lut_file_max_terms = lut_max_terms;
inline constexpr int lut_file_max_expansion = 4096;  // stored pixel bytes per file byte, at most
// load_lut reads at most this many bytes: a larger regular file is refused from its size, a
// stream (/dev/zero, a FIFO) once it has delivered that much.  A default-size table (384x168,
// three layers, f32) is 0.74 MiB per term; 512 MiB holds an 8192x8192 single-term point table
// uncompressed, more with the file's ZIP compression.
inline constexpr std::uint64_t lut_file_max_bytes = std::uint64_t(512) << 20;

// Metadata stored next to the table.
struct LutFileInfo {
  double error_bound = 0.0;  // measured max relative error of inscatter_point (finite, ≥ 0)
  int error_samples = 0;     // random rays behind error_bound (≥ 0; 0 = not measured)
};

struct LoadedLut {
  MediumLut lut;
  LutFileInfo info;
};

// Writes `lut` to `path` (atomically; see above).  Returns true or an Error.
Result<void> save_lut(const MediumLut& lut, const std::string& path, const LutFileInfo& info);
// Reads and validates a LUT file.
Result<LoadedLut> load_lut(const std::string& path);
// The same for a file's bytes already in memory (an archive member, a network buffer, a fuzzer's
// input); `name` stands for the path in messages.  Same checks, limits and errors, except that
// io_open cannot occur.
Result<LoadedLut> load_lut_from_memory(std::string_view bytes, const std::string& name = "(memory)");

}  // namespace media

#endif  // POLYVOL_LUT_LUT_FILE_H
