// SPDX-License-Identifier: Apache-2.0
// A tabulated phase curve p(μ): what polyvol-fit fits (media/fit/fit.h) and what the CSV reader
// (media/io/phase_curve_csv.h, compiled in polyvol::io) returns.  Plain data: the fit library's
// media::validate(const PhaseCurve&) checks one as a whole.
#ifndef MEDIA_PHASE_CURVE_H
#define MEDIA_PHASE_CURVE_H

#include <vector>

namespace media {

// A phase curve p(μ) in any normalisation.  Valid: equal sizes, at least 8 samples, μ finite,
// strictly increasing, in [−1, 1]; values finite and ≥ 0, at least 8 of them > 0.
struct PhaseCurve {
  std::vector<double> mu;
  std::vector<double> value;
};

}  // namespace media

#endif  // MEDIA_PHASE_CURVE_H
