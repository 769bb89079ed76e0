// SPDX-License-Identifier: Apache-2.0
// Order-statistic pre-filter of a shadow face before its light volume is meshed (for dense
// occluders), defined once for the GPU pass (src/vulkan/shaders/shadow_prefilter.comp) and the
// CPU reference (media/shadow_prefilter.h, prefilter_shadow_depths).
//
// Why.  Foliage makes the exact mesh (kernels/shadow_volume.h) a forest of tiny walls: every
// pixel ray crosses many faces (fragment cost) and sub-texel shafts alias.  Filtering the map
// first trades that for a bounded, one-sided bias.  The filters are ORDER STATISTICS of the
// FORWARD depth ζ (0 at the light's near plane, 1 at its far plane; z, or 1 − z reversed-Z) over
// the square window of (2r + 1)² texels around each texel, so every filtered texel holds a real
// depth of the map (an average would be a surface that exists nowhere):
//   max  (kind 1) ζ' = max ζ over the window — the farthest occluder.  ζ' ≥ ζ per texel, so the
//        interpolant ζ̂' ≥ ζ̂ everywhere and the lit region 0 ≤ ζ ≤ ζ̂' CONTAINS the exact one:
//        occluders narrower than the window vanish (a morphological opening of the shadow), no
//        shaft is ever lost; the error is extra light within r texels of shadow edges.
//   min  (kind 2) ζ' = min ζ — the nearest occluder; the lit region is CONTAINED in the exact
//        one: gaps narrower than the window close, no light is ever added.
// Both commute with the depth bias (ζ ↦ clamp(ζ + bias, 0, 1) is monotone), so the filter acts
// on the STORED depths d and returns one of them unchanged (bit-exact, no 1 − (1 − z) rounding):
// "ζ larger" is "d larger" for standard depth and "d smaller" for reversed-Z.
//
// Borders: the window is clamped to the face (clamp-to-edge addressing; for an order statistic,
// repeating the edge texel changes nothing, so the window is simply truncated).  Each face of a
// cube or cascaded map is filtered on its own: per face the containment above holds, hence also
// for the union (cube) and for the slice-restricted sum (cascades).
//
// Separable.  A window max (min) over a square is the max over the rows of the max over the
// columns; the GPU runs two 1D passes (x, then y), 2(2r + 1) reads per texel instead of
// (2r + 1)².  The result is identical (max and min are exact), so the brute-force 2D window is
// the test's oracle.
#ifndef MEDIA_KERNELS_SHADOW_PREFILTER_H
#define MEDIA_KERNELS_SHADOW_PREFILTER_H

#include "prelude.h"

#define MEDIA_SHADOW_PREFILTER_NONE 0
#define MEDIA_SHADOW_PREFILTER_MAX 1
#define MEDIA_SHADOW_PREFILTER_MIN 2

#ifdef __cplusplus
#define MEDIA_SP_FN inline
#else
#define MEDIA_SP_FN
#endif

MEDIA_BEGIN_KERNELS

// Whether the filter keeps the LARGER stored depth of two: max (farthest, ζ larger) with standard
// depth, or min (nearest) with reversed-Z.
MEDIA_SP_FN bool shadow_prefilter_keeps_larger(int kind, bool reversed_z) {
  return (kind == MEDIA_SHADOW_PREFILTER_MAX) != reversed_z;
}

// One step of the reduction: of the stored depths acc and d, the one the filter keeps.
MEDIA_KERNEL Real shadow_prefilter_select(Real acc, Real d, bool keeps_larger) {
  return keeps_larger ? max(acc, d) : min(acc, d);
}

// The window of texel i on an axis of n texels, radius r: [lo, hi] = [max(i − r, 0),
// min(i + r, n − 1)] (clamp-to-edge).
MEDIA_SP_FN void shadow_prefilter_window(int i, int r, int n, MEDIA_OUT(int) lo, MEDIA_OUT(int) hi) {
  lo = max(i - r, 0);
  hi = min(i + r, n - 1);
}

MEDIA_END_KERNELS

#undef MEDIA_SP_FN

#endif  // MEDIA_KERNELS_SHADOW_PREFILTER_H
