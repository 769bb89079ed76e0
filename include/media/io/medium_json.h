// SPDX-License-Identifier: Apache-2.0
// Medium ⇄ JSON, compiled in polyvol::io (src/io/medium_json.cpp; not part of the header-only
// core's umbrella media.h).  Schema (version 1), strictly validated — unknown keys, wrong types,
// missing fields and invalid values are errors naming the JSON path:
//
//   {
//     "polyvol_medium": 1,                      required, the schema version
//     "name": "fog",                            optional string
//     "mode": "physical" | "gameworks",         optional, default "physical"
//     "absorption": [r, g, b],                  required, 1/length, in [0, 1e30]
//     "terms": [                                required array (may be empty: a vacuum or
//                                               a pure absorber); sigma_s in [0, 1e30]
//       { "type": "isotropic" | "rayleigh" | "mie_hazy" | "mie_murky", "sigma_s": [r, g, b] },
//       { "type": "henyey_greenstein" | "cornette_shanks", "sigma_s": [...], "g": 0.7 },
//       { "type": "draine", "sigma_s": [...], "g": 0.6, "alpha": 5 },
//       { "type": "jendersie_deon", "sigma_s": [...], "diameter_um": 10 },
//       { "type": "tabulated", "sigma_s": [...], "mu": [-1, ..., 1], "value": [...] }
//     ]
//   }
// Numbers are written with 17 significant digits, so a write/read round trip is exact.
#ifndef MEDIA_MEDIUM_JSON_H
#define MEDIA_MEDIUM_JSON_H

#include <cstdint>
#include <string>
#include <string_view>

#include "media/errors.h"
#include "media/medium.h"

namespace media {

// Serialises a medium (pretty-printed, 2-space indent).
std::string to_json(const Medium& m);
// Parses and validates; throws ValidationError (field = JSON path) on any problem.
Medium medium_from_json(std::string_view text);
// Result-returning forms for files.  save_medium writes a temporary and renames it (atomic; a
// link is followed, a device such as /dev/null written through: src/io/atomic_write.h).
// load_medium refuses a file of more than medium_file_max_bytes (a regular file from its size, a
// stream such as /dev/zero once it has delivered that much), naming the limit.
inline constexpr std::uint64_t medium_file_max_bytes = std::uint64_t(64) << 20;  // 64 MiB of JSON
Result<Medium> load_medium(const std::string& path);
Result<void> save_medium(const Medium& m, const std::string& path);
// What a user names a medium by (the CLIs' --medium, the bindings' medium=): a preset name
// (presets::by_name), else a medium JSON file (load_medium).  A name that is neither fails with
// io_open, its message naming the presets and why the file could not be opened.
Result<Medium> medium_by_name_or_file(const std::string& spec);

}  // namespace media

#endif  // MEDIA_MEDIUM_JSON_H
