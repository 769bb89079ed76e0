// SPDX-License-Identifier: Apache-2.0
// Importance sampling of phase functions by inverting their CDFs in μ.
//
// Each sample_* maps u ∈ [0, 1] to μ ∈ [-1, 1] with density 2π·p(μ) in μ (the azimuth is uniform
// and the caller's).  The matching pdf in solid angle is the phase function itself (phase.h).
// Closed-form inverses: isotropic, Rayleigh (Cardano), HG.  Mie-Hazy and Mie-Murky have
// polynomial CDFs, inverted by Newton's method from a bracketing start (converges monotonically,
// see below).  Cornette–Shanks, Draine, Jendersie–d'Eon and tabulated functions use the tabulated
// inverse in media/phase_sampler.h (C++ only).
#ifndef MEDIA_KERNELS_PHASE_SAMPLING_H
#define MEDIA_KERNELS_PHASE_SAMPLING_H

#include "phase.h"

MEDIA_BEGIN_KERNELS

MEDIA_KERNEL Real sample_isotropic(Real u) { return Real(2) * u - Real(1); }

// Rayleigh: CDF(μ) = (μ³ + 3μ + 4)/8.  With z = 4u − 2 the depressed cubic μ³ + 3μ − 2z = 0 has
// the single real root μ = A − 1/A, A = ∛(z + √(z² + 1)).  For z < 0 that sum cancels, so the
// odd symmetry μ(−z) = −μ(z) is used to evaluate it for |z| only.
MEDIA_KERNEL Real sample_rayleigh(Real u) {
  Real z = Real(4) * u - Real(2);
  Real az = abs(z);
  Real a = media_cbrt(az + sqrt(az * az + Real(1)));
  Real m = a - Real(1) / a;
  return z < Real(0) ? -m : m;
}

// HG: CDF(μ) = (1 − g²)/(2g)·[(1 + g² − 2gμ)^{-1/2} − 1/(1 + g)], inverted with ζ = 2u − 1:
//   s = (1 − g²)/(1 + gζ),  μ = (1 + g² − s²)/(2g).
// Numerical traps: (1) as g → 0 the textbook μ cancels catastrophically (pbrt switches to
// isotropic below |g| = 1e-3, which is not exact); expanding s gives
//   μ = [ζ + g(ζ² + 3)/2 + g²ζ + g³(ζ² − 1)/2] / (1 + gζ)²,
// exact at g = 0 and accurate to a few ulp (absolute) for |g| < 1/2, where 1 + gζ ≥ 1/2.
// (2) as g → 1, 1 + gζ cancels; written as (1 − g) + 2gu it is a sum of non-negative terms and,
// with 1 − g² = (1 − g)(1 + g), the textbook μ is accurate to a few ulp for g ≥ 1/2.
// Negative g use the symmetry HG(g, μ) = HG(−g, −μ): μ(u; g) = −μ(1 − u; −g).
MEDIA_KERNEL Real sample_hg_forward(Real u, Real g) {  // g ≥ 1/2
  Real sq = (Real(1) - g) * (Real(1) + g) / ((Real(1) - g) + Real(2) * g * u);
  return clamp((Real(1) + g * g - sq * sq) / (Real(2) * g), Real(-1), Real(1));
}

MEDIA_KERNEL Real sample_hg(Real u, Real g) {
  if (g >= Real(0.5)) return sample_hg_forward(u, g);
  if (g <= Real(-0.5)) return -sample_hg_forward(Real(1) - u, -g);
  Real z = Real(2) * u - Real(1);
  Real z2 = z * z;
  Real num = z + g * (Real(0.5) * (z2 + Real(3)) + g * (z + Real(0.5) * g * (z2 - Real(1))));
  Real den = Real(1) + g * z;
  return clamp(num / (den * den), Real(-1), Real(1));
}

// HG CDF in a stable form (the inverse of sample_hg), for g ≥ 0:
//   ζ = (2μ − 3g + g³) / (√b ((1 − g²) + √b)),  b = 1 + g² − 2gμ,  CDF = (ζ + 1)/2,
// with the numerator regrouped as (1 − g)²(2 + g) − 2(1 − μ) and 1 − g² as (1 − g)(1 + g), so
// nothing cancels near the forward peak (μ → 1, g → 1) and the form is exact at g = 0.
// Negative g: CDF(μ; g) = 1 − CDF(−μ; −g).
MEDIA_KERNEL Real cdf_hg_nonnegative(Real mu, Real g) {
  Real sb = sqrt(hg_base(mu, g));
  Real omg = Real(1) - g;
  Real num = omg * omg * (Real(2) + g) - Real(2) * (Real(1) - mu);
  Real z = num / (sb * (omg * (Real(1) + g) + sb));
  return clamp(Real(0.5) * (z + Real(1)), Real(0), Real(1));
}

MEDIA_KERNEL Real cdf_hg(Real mu, Real g) {
  if (g < Real(0)) return Real(1) - cdf_hg_nonnegative(-mu, -g);
  return cdf_hg_nonnegative(mu, g);
}

// Newton on f(x) = x + x^n − 2u for x ∈ [0, 1] (n = 9 Mie-Hazy, 33 Mie-Murky; x = (1 + μ)/2).
// f is increasing and convex, and x0 = min(2u, (2u)^{1/n}) satisfies f(x0) ≥ 0, so the Newton
// iterates decrease monotonically to the root and never leave [0, 1].  Stops when the step no
// longer shrinks x (at most 40 iterations; ≤ 10 are used in practice).
MEDIA_KERNEL Real mie_shape_root(Real u, Real n) {
  Real t = Real(2) * u;
  Real x = min(t, pow(max(t, Real(0)), Real(1) / n));
  for (int i = 0; i < 40; ++i) {
    Real xn1 = pow(x, n - Real(1));
    Real f = x + x * xn1 - t;
    Real step = f / (Real(1) + n * xn1);
    Real next = x - step;
    if (!(next < x)) break;
    x = next;
  }
  return max(x, Real(0));
}

MEDIA_KERNEL Real sample_mie_hazy(Real u) { return Real(2) * mie_shape_root(u, Real(9)) - Real(1); }
MEDIA_KERNEL Real sample_mie_murky(Real u) {
  return Real(2) * mie_shape_root(u, Real(33)) - Real(1);
}

MEDIA_KERNEL Real pdf_isotropic(Real mu) { return phase_isotropic(mu); }
MEDIA_KERNEL Real pdf_rayleigh(Real mu) { return phase_rayleigh(mu); }
MEDIA_KERNEL Real pdf_hg(Real mu, Real g) { return phase_hg(mu, g); }
MEDIA_KERNEL Real pdf_mie_hazy(Real mu) { return phase_mie_hazy(mu); }
MEDIA_KERNEL Real pdf_mie_murky(Real mu) { return phase_mie_murky(mu); }

MEDIA_END_KERNELS

#endif  // MEDIA_KERNELS_PHASE_SAMPLING_H
