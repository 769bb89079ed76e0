// SPDX-License-Identifier: Apache-2.0
// Phase functions p(μ) — values and pdfs (solid-angle measure).
//
// Convention (docs/design.md §3): μ = cos θ, θ between the direction the light travels at the
// scattering point and the direction towards the eye; μ = +1 is forward scattering.  Every
// function here is normalised, ∫_{S²} p dΩ = 2π ∫_{-1}^{1} p(μ) dμ = 1, units 1/sr, and tested
// for it.  Valid range: μ ∈ [-1, 1], |g| < 1, α ≥ 0.
//
// Because each function is its own pdf in solid angle, pdf_* == phase_* (kept as one source).
#ifndef MEDIA_KERNELS_PHASE_H
#define MEDIA_KERNELS_PHASE_H

#include "prelude.h"

MEDIA_BEGIN_KERNELS

// Isotropic: p = 1/(4π).
MEDIA_KERNEL Real phase_isotropic(Real mu) {
  MEDIA_UNUSED(mu);
  return Real(MEDIA_INV_4PI);
}

// Rayleigh (small particles, unpolarised): p = 3(1 + μ²)/(16π).  Mean cosine 0.
MEDIA_KERNEL Real phase_rayleigh(Real mu) {
  return Real(3.0 / (16.0 * MEDIA_PI)) * (Real(1) + mu * mu);
}

// The HG denominator base 1 + g² − 2gμ, written as (1 − |g|)² + 2|g|(1 − sgn(g) μ): a sum of two
// non-negative terms, so the peak (μ → sgn g, |g| → 1) keeps full relative precision.  The naive
// form loses log10(1/(1 − |g|)²) digits there, and so does (1 − g)² + 2g(1 − μ) for g < 0: its
// two terms cancel at the backward peak (in float, g = −0.9999 at μ = −1 gave b = 0 and p = Inf).
// sgn(0) is taken as +1 so the form stays smooth in g at 0 (ceres::Jet derivatives).
MEDIA_KERNEL Real hg_base(Real mu, Real g) {
  Real s = g < Real(0) ? Real(-1) : Real(1);
  Real ag = s * g;
  return (Real(1) - ag) * (Real(1) - ag) + Real(2) * ag * (Real(1) - s * mu);
}

// Henyey–Greenstein 1941: p = (1 − g²) / (4π (1 + g² − 2gμ)^{3/2}).  Mean cosine g.
// 1 − g² is formed as (1 − g)(1 + g): 1 − g is exact for g ∈ [0.5, 1] (Sterbenz), whereas 1 − g·g
// loses log10(1/(1 − g²)) digits to the rounding of g·g.
MEDIA_KERNEL Real phase_hg(Real mu, Real g) {
  Real b = hg_base(mu, g);
  return Real(MEDIA_INV_4PI) * ((Real(1) - g) * (Real(1) + g)) / (b * sqrt(b));
}

// Cornette & Shanks 1992: p = 3(1 − g²)(1 + μ²) / (8π (2 + g²)(1 + g² − 2gμ)^{3/2}).
// Mean cosine 3g(4 + g²)/(5(2 + g²)).  Identical to Draine(g, α = 1).
MEDIA_KERNEL Real phase_cornette_shanks(Real mu, Real g) {
  Real b = hg_base(mu, g);
  return Real(3.0 / (8.0 * MEDIA_PI)) * ((Real(1) - g) * (Real(1) + g)) * (Real(1) + mu * mu) /
         ((Real(2) + g * g) * b * sqrt(b));
}

// Draine 2003: p = HG(g, μ)(1 + αμ²) / (1 + α(1 + 2g²)/3).  α = 0 is HG, α = 1 Cornette–Shanks.
// Mean cosine g(1 + α(3 + 2g²)/5) / (1 + α(1 + 2g²)/3).
MEDIA_KERNEL Real phase_draine(Real mu, Real g, Real alpha) {
  return phase_hg(mu, g) * (Real(1) + alpha * mu * mu) /
         (Real(1) + alpha * (Real(1) + Real(2) * g * g) / Real(3));
}

// x⁴ and x¹⁶ of x = (1 + μ)/2 by repeated squaring: the Mie-Hazy (x⁸) and Mie-Murky (x³²) lobes,
// physical and GameWorks forms alike.
MEDIA_KERNEL Real mie_x4(Real mu) {
  Real x = Real(0.5) * (Real(1) + mu);
  Real x2 = x * x;
  return x2 * x2;
}
MEDIA_KERNEL Real mie_x16(Real mu) {
  Real x4 = mie_x4(mu);
  Real x8 = x4 * x4;
  return x8 * x8;
}

// Mie-Hazy (Nishita et al. 1993 shape, normalised): p = (1 + 9x⁸)/(8π), x = (1 + μ)/2.
// Mean cosine exactly 2/5.
MEDIA_KERNEL Real phase_mie_hazy(Real mu) {
  Real x4 = mie_x4(mu);
  return Real(1.0 / (8.0 * MEDIA_PI)) * (Real(1) + Real(9) * x4 * x4);
}

// Mie-Murky (normalised): p = (1 + 33x³²)/(8π), x = (1 + μ)/2.  Mean cosine exactly 8/17.
MEDIA_KERNEL Real phase_mie_murky(Real mu) {
  Real x16 = mie_x16(mu);
  return Real(1.0 / (8.0 * MEDIA_PI)) * (Real(1) + Real(33) * x16 * x16);
}

// Jendersie & d'Eon 2023, "An Approximate Mie Scattering Function for Fog and Cloud Rendering":
// p = (1 − w_D)·HG(g_HG) + w_D·Draine(g_D, α), with the four parameters fitted to Lorenz–Mie
// water-droplet phase functions as functions of the droplet diameter d in µm, valid for
// 0 < d ≤ 50 (four fitted ranges: d ≤ 0.1, 0.1 < d < 1.5, 1.5 ≤ d < 5, 5 ≤ d ≤ 50).
MEDIA_KERNEL void jendersie_deon_params(Real d, MEDIA_OUT(Real) g_hg, MEDIA_OUT(Real) g_d,
                                        MEDIA_OUT(Real) alpha, MEDIA_OUT(Real) w_d) {
  if (d >= Real(5)) {
    g_hg = exp(Real(-0.0990567) / (d - Real(1.67154)));
    g_d = exp(Real(-2.20679) / (d + Real(3.91029)) - Real(0.428934));
    alpha = exp(Real(3.62489) - Real(8.29288) / (d + Real(5.52825)));
    w_d = exp(Real(-0.599085) / (d - Real(0.641583)) - Real(0.665888));
  } else if (d >= Real(1.5)) {
    Real ld = log(d);
    Real lld = log(ld);
    g_hg = Real(0.0604931) * lld + Real(0.940256);
    g_d = Real(0.500411) - Real(0.081287) / (Real(-2) * ld + tan(ld) + Real(1.27551));
    alpha = Real(7.30354) * ld + Real(6.31675);
    w_d = Real(0.026914) * (ld - cos(Real(5.68947) * (lld - Real(0.0292149)))) + Real(0.376475);
  } else if (d > Real(0.1)) {
    Real ld = log(d);
    g_hg = Real(0.862) - Real(0.143) * ld * ld;
    g_d = Real(0.379685) *
              cos(Real(1.19692) * cos((ld - Real(0.238604)) * (ld + Real(1.00667)) /
                                      (Real(0.507522) - Real(0.15677) * ld)) +
                  Real(1.37932) * ld + Real(0.0625835)) +
          Real(0.344213);
    alpha = Real(250);
    w_d = Real(0.146209) * cos(Real(3.38707) * ld + Real(2.11193)) + Real(0.316072) +
          Real(0.0778917) * ld;
  } else {
    g_hg = Real(13.8) * d * d;
    g_d = Real(1.1456) * d * sin(Real(9.29044) * d);
    alpha = Real(250);
    w_d = Real(0.252977) - Real(312.983) * pow(d, Real(4.3));
  }
}

MEDIA_KERNEL Real phase_jendersie_deon(Real mu, Real diameter_um) {
  Real g_hg = Real(0);
  Real g_d = Real(0);
  Real alpha = Real(0);
  Real w_d = Real(0);
  jendersie_deon_params(diameter_um, g_hg, g_d, alpha, w_d);
  return (Real(1) - w_d) * phase_hg(mu, g_hg) + w_d * phase_draine(mu, g_d, alpha);
}

// ---- GameWorks-compatible shapes ---------------------------------------------------------------
// The classical un-normalised shapes that real-time content of the GameWorks era was tuned with
// (Nishita et al. 1993 for the Mie approximations).  They are NOT probability densities; their
// sphere integrals ∫ p dΩ are stated per function and tested.  Opt-in only (PhaseMode::gameworks).
//   isotropic  1                                  ∫ = 4π
//   Rayleigh   (3/4)(1 + μ²)                      ∫ = 4π
//   HG         (1 − g²)/(1 + g² − 2gμ)^{3/2}      ∫ = 4π
//   Mie-Hazy   1 + 9x⁸                            ∫ = 8π
//   Mie-Murky  1 + 50x³²                          ∫ = 4π(1 + 50/33) = 332π/33
MEDIA_KERNEL Real phase_gameworks_isotropic(Real mu) {
  MEDIA_UNUSED(mu);
  return Real(1);
}
MEDIA_KERNEL Real phase_gameworks_rayleigh(Real mu) { return Real(0.75) * (Real(1) + mu * mu); }
MEDIA_KERNEL Real phase_gameworks_hg(Real mu, Real g) {
  Real b = hg_base(mu, g);
  return ((Real(1) - g) * (Real(1) + g)) / (b * sqrt(b));
}
MEDIA_KERNEL Real phase_gameworks_mie_hazy(Real mu) {
  Real x4 = mie_x4(mu);
  return Real(1) + Real(9) * x4 * x4;
}
MEDIA_KERNEL Real phase_gameworks_mie_murky(Real mu) {
  Real x16 = mie_x16(mu);
  return Real(1) + Real(50) * x16 * x16;
}

MEDIA_END_KERNELS

#endif  // MEDIA_KERNELS_PHASE_H
