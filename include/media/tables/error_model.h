// SPDX-License-Identifier: Apache-2.0
// The measured error model of a point-light table: how far inscatter_point (two lookups per
// channel, media/tables/medium_lut.h) strays from the adaptive-quadrature reference
// compute_point_inscatter_reference for the table's own medium.  polyvol-bake stores the result
// as a LUT file's polyvol.error_bound and re-measures it with --check.  It measures the point-light
// path (layer 0); the spotlight layers share its parameterisation and builder.
//
// Sampling (deterministic for a seed; mt19937_64 raw output, so identical on every platform),
// mixing three kinds of ray so that the maximum finds where the table errs, not only where rays
// fall most often:
//  - even samples, scene rays: a scale L with σ_t,max·L log-uniform in [1e-4, 1e2] (σ_t,max = the
//    medium's largest per-channel extinction; L log-uniform in [1e-4, 1e2] for a medium with
//    σ_t = 0); the eye at the origin, a unit-intensity point light uniform in the cube [−L, L]³
//    with min_distance = 1e-3·L, a uniformly random unit view direction, t_a = 0 and t_b uniform
//    in [0, 2L];
//  - samples 1, 5, 9, …, texel-targeted rays: the first endpoint reads a random cell of the table (half
//    the time where its filter errs most: the centre for bilinear, t = 1/2 ± √3/6 per axis for
//    Catmull–Rom, whose cubic error vanishes at the centre; else anywhere in it) for the
//    channel of largest σ_t, the second endpoint 1 to 64 columns further on — every cell equally
//    likely, so the narrow peaks and the small optical scales a scene ray rarely hits (a strongly
//    backward lobe's mass at u ~ w_b) are measured too;
//  - samples 3, 7, 11, …, close rays: the light at distance h from the line, σ_t,max·h log-uniform
//    in [1e-7, 1e-1], the eye at the origin, the segment [0, t_b] along the line with t_b up to 3L,
//    L/h log-uniform in [1, 1e3]: long segments at small optical scale, where κ nears its limit 2
//    (doubling the table's error) and where the direct path integrates a strongly backward lobe.
// The error of a sample is max over the channels whose reference is > 1e-250 of |lut − ref| / ref;
// the result is the maximum over the samples (0 when no sample has a positive reference).  Sample
// i is the same ray for every sample count, so more samples can only raise the maximum.
#ifndef POLYVOL_LUT_ERROR_MODEL_H
#define POLYVOL_LUT_ERROR_MODEL_H

#include <cstdint>

#include "media/tables/medium_lut.h"

namespace media {

// The seed of the error model's rays, used by polyvol-bake both to measure a new table's bound
// and to re-measure it with --check.  The bound is a maximum over a heavy-tailed distribution, so
// a different set of rays routinely moves it by more than 10 %: --check therefore re-traces the
// same rays, and any drift beyond its tolerance means the table, its medium or the sampler or
// reference code changed since the bake.
inline constexpr std::uint64_t lut_error_seed = 0x706f6c7976ULL;

// Max relative error over `samples` random rays and lights (above).  samples ≤ 0 gives 0.
// `threads` ≤ 0: std::thread::hardware_concurrency(); the result does not depend on it.
double measure_point_lut_error(const MediumLut& lut, int samples, std::uint64_t seed, int threads = 0);

}  // namespace media

#endif  // POLYVOL_LUT_ERROR_MODEL_H
