// SPDX-License-Identifier: Apache-2.0
// Phase-curve CSV text → media::PhaseCurve (the input format of polyvol-fit --csv).
//
// Format: a header line "theta_deg,value" or "mu,value", then one "x,value" pair per line.
// Blank lines and lines starting with '#' (after leading blanks) are skipped anywhere; fields are
// trimmed of spaces, tabs and CR (so CRLF files read).  Numbers are C strtod syntax and must be
// finite; values must be >= 0; x must be strictly increasing; theta_deg must lie in [0, 180].
// At least 8 samples.  A theta_deg curve is returned in increasing μ = cos θ (reversed), with
// θ = 0 / 180 mapped to exactly μ = 1 / −1.  The parser checks the syntax and the rules above;
// media::validate (media/fit/fit.h, the fit library) checks the curve as a whole (μ range, strict order after cos rounding).
//
// Errors: Result's Error{ErrorCode::parse, message}; the message starts with
// "<source>:<line>: " for a bad line, "<source>: " for a file-level problem, and is one line.
// Never throws for any input text (std::bad_alloc aside).
#ifndef MEDIA_PHASE_CURVE_CSV_H
#define MEDIA_PHASE_CURVE_CSV_H

#include <cstdint>
#include <string>
#include <string_view>

#include "media/errors.h"
#include "media/phase_curve.h"

namespace media {

// `source` names the text in messages (a file path, "<stdin>", …).
Result<PhaseCurve> parse_phase_curve_csv(std::string_view text, const std::string& source = "<csv>");

// Reads and parses a CSV file (messages name `path`).  A file of more than
// phase_curve_csv_max_bytes is refused (a regular file from its size, a stream such as /dev/zero
// once it has delivered that much), naming the limit; a missing or unreadable file gives
// Error{io_open or io_read, "cannot open <path>: <reason>"}.
inline constexpr std::uint64_t phase_curve_csv_max_bytes = std::uint64_t(64) << 20;  // 64 MiB
Result<PhaseCurve> load_phase_curve_csv(const std::string& path);

}  // namespace media

#endif  // MEDIA_PHASE_CURVE_CSV_H
