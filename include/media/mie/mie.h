// SPDX-License-Identifier: Apache-2.0
// Lorenz–Mie scattering by homogeneous spheres, size-distribution averages, and their reduction to
// the three colour channels of a polyvol Medium (docs/design.md §3).  Feeds the phase fitter
// (media/fit/fit.h) and the presets.
//
// ---- Conventions -------------------------------------------------------------------------------
//
// Refractive index.  m = n − i k relative to the surrounding medium, k ≥ 0 absorbing.  This is the
// sign convention of Wiscombe 1979/1980 (MIEV0) and of miepython, with time dependence e^{+iωt};
// Bohren & Huffman 1983 (BHMIE) write the same physics as m = n + i k with e^{−iωt}.  The two are
// complex conjugates of one another: every efficiency, |S1|², |S2|², S11 and Re S(0) is identical,
// while the amplitudes S1, S2 (and a_n, b_n) returned here are the complex conjugates of BHMIE's.
//
// Size parameter.  x = 2π r / λ = k r, with r the sphere radius and λ the wavelength in the
// surrounding medium (λ_vacuum / n_med).  Every wavelength in this module is such a wavelength —
// for air, the "air wavelength" of spectroscopy, λ_vacuum / 1.00028 — and m is relative to the same
// medium, so that the internal argument mx = 2π r n_particle / λ_vacuum comes out exact.  Valid
// range kMinSizeParameter ≤ x ≤ kMaxSizeParameter = 1e4.
//
// Angles.  θ is the scattering angle between the incident direction of travel and the scattered
// direction; μ = cos θ, μ = +1 forward (docs/design.md §3: the angle between the way the light
// travels and the direction towards the eye).
//
// ---- The series (Bohren & Huffman 1983 §4.4, Wiscombe 1980) ------------------------------------
//
//   a_n = [(D_n(mx)/m + n/x) ψ_n(x) − ψ_{n−1}(x)] / [(D_n(mx)/m + n/x) ξ_n(x) − ξ_{n−1}(x)]
//   b_n = [(m D_n(mx) + n/x) ψ_n(x) − ψ_{n−1}(x)] / [(m D_n(mx) + n/x) ξ_n(x) − ξ_{n−1}(x)]
//
// with the Riccati–Bessel functions ψ_n(ρ) = ρ j_n(ρ), χ_n(ρ) = −ρ y_n(ρ), ξ_n = ψ_n + i χ_n (the
// outgoing wave for e^{+iωt}) and the logarithmic derivative D_n(z) = ψ_n'(z)/ψ_n(z).  Then
//
//   Q_ext  = (2/x²) Σ (2n+1) Re(a_n + b_n)                       (optical theorem: 4/x² Re S(0))
//   Q_sca  = (2/x²) Σ (2n+1) (|a_n|² + |b_n|²)
//   Q_abs  = (2/x²) Σ (2n+1) (Re a_n − |a_n|² + Re b_n − |b_n|²)
//   Q_back = (1/x²) |Σ (2n+1) (−1)^n (a_n − b_n)|²  = 4 |S1(μ = −1)|² / x²
//   g Q_sca = (4/x²) [Σ n(n+2)/(n+1) Re(a_n a*_{n+1} + b_n b*_{n+1}) + Σ (2n+1)/(n(n+1)) Re(a_n b*_n)]
//   S1(μ) = Σ (2n+1)/(n(n+1)) (a_n π_n(μ) + b_n τ_n(μ)),  S2(μ) = Σ (2n+1)/(n(n+1)) (a_n τ_n + b_n π_n)
//
// Q_back is the radar backscattering efficiency of BH eq. 4.82 / Wiscombe (4π dC_sca/dΩ(θ = π) per
// geometric cross section πr²), not the "normalised" variants some codes print.  Q = C/(πr²).
//
// Phase function.  For unpolarised light dC_sca/dΩ = S11/k² with S11 = (|S1|² + |S2|²)/2, and
// C_sca = (1/k²) ∫ S11 dΩ, so the normalised phase function (1/sr) is
//
//   p(μ) = S11(μ) / (k² C_sca) = (|S1|² + |S2|²) / (2 k² C_sca) = S11(μ) / (π x² Q_sca),
//
// with ∫_{S²} p dΩ = 2π ∫_{-1}^{1} p dμ = 1 and 2π ∫ μ p dμ = g.
//
// ---- Numerics (the traps and how they are avoided) ---------------------------------------------
//
//  - Number of terms: N = ⌊x + 7 x^{1/3} + 5⌋.  Wiscombe's (1980) N_stop = x + 4 x^{1/3} + 1…2
//    stops where the terms are ~1e-8 of the sums, and Q_back, which is linear in a_n − b_n, kept
//    that error (1e-8 relative at m = 1.5 − 0.1i, x = 2π).  The coefficients decay like Airy
//    functions past n ≈ x, over a scale x^{1/3}; measured against N + 60 terms over
//    1e-3 ≤ x ≤ 1e4 and m from 0.2 − 3.1i to 10 − 10i (near 1 included), the terms needed for
//    1e-12 relative in Q_ext, Q_sca, Q_back and g all lie within x + 6.8 x^{1/3} + 4 (the worst
//    case is m → 1 at large x).  Compared with an independent arbitrary-precision computation
//    (tests/mie_reference.py, mpmath; 37 spheres over the domain) the errors are rounding, not
//    truncation: ≤ 3e-14 relative in Q_ext, Q_sca, Q_abs, 2e-15 in g, and in Q_back (a sum of
//    alternating terms) 2e-14 at x ≤ 100 growing to 5e-12 at x = 1e4; 1e-10 is the tested bar.
//    Not covered by any term count: resonances of a non-absorbing sphere of large index in a
//    mode n > N, whose widths in x shrink like the tunnelling factor ψ_n(x)/χ_n(x) and are far
//    narrower than any practical sampling in x.  Pass n_terms for more.
//  - D_n(mx) through t_n(mx) by downward recurrence 1/t_n = (2n+1)/z − t_{n+1} (the same continued
//    fraction as D_{n−1} = n/z − 1/(D_n + n/z)) from t = 0 at n_start = max(N, |mx|) + 8 |mx|^{1/3} + 16
//    (and likewise for x).  Upward recurrence of D_n is unstable whenever
//    Im(mx) is not small (absorbing spheres).  Starting from 0 is the continued fraction truncated
//    at n_start; its error at index n decays like |ψ_{n_start}(z)/ψ_n(z)|², and ψ decays like an
//    Airy function beyond n ≈ |z|, so 8|z|^{1/3} terms past max(N, |z|) make the start error
//    < 1e-19 at n = N (Bohren & Huffman use max(N, |mx|) + 15, which is marginal for m < 1).
//  - ψ_n(x): upward recurrence ψ_{n+1} = (2n+1)/x ψ_n − ψ_{n−1} is only neutrally stable while
//    n ≤ x and unstable beyond (ψ is the minimal solution there), and ψ_1 = sin x/x − cos x
//    cancels catastrophically as x → 0 (ψ_1 ≈ x²/3).  So: upward from ψ_0 = sin x, ψ_1 for
//    n ≤ ⌊x⌋ (x ≥ 1), and ψ_n = ψ_{n−1} t_n(x) beyond, with the real t_n(x) computed downward
//    like t_n(mx).  ψ_{n−1} ≠ 0 for n − 1 ≥ ⌊x⌋ (the first zero of ψ_n lies beyond
//    n + 1.8 n^{1/3}), so these ratios are well conditioned.  χ_n (dominant) goes upward.
//  - Q_abs is summed from Re a_n − |a_n|² = Im(P R*)/|P + iR|², P = Aψ_n − ψ_{n−1},
//    R = Aχ_n − χ_{n−1} (A = D_n(mx)/m + n/x, a_n = P/(P + iR)), and the Wronskian
//    ψ_{n−1}χ_n − ψ_nχ_{n−1} = 1 reduces Im(P R*) to Im(A): Re a_n − |a_n|² = Im A / |A ξ_n − ξ_{n−1}|²
//    (B = m D_n(mx) + n/x for b_n).  Not Q_ext − Q_sca: no cancellation for weakly absorbing
//    spheres (m = 1.33 − 1e-9 i), Q_abs ≥ 0, and Q_abs = 0 exactly when k = 0.
//  - The numerators.  With t_n(ρ) = ψ_n(ρ)/ψ_{n−1}(ρ), D_n(mx) = (n+1)/(mx) − t_{n+1}(mx) and
//    ψ_{n−1} = (2n+1)/x ψ_n − ψ_{n+1}, the numerators Aψ_n − ψ_{n−1} and Bψ_n − ψ_{n−1} of a_n, b_n
//    become, with w = ψ_n(x) (t_{n+1}(mx) − t_{n+1}(x)),
//      P_a = [−(n+1)(m² − 1) ψ_n/(mx) + (m − 1) ψ_{n+1} − w] / m,   P_b = −(m − 1) ψ_{n+1} − m w,
//    and the difference u_n = t_n(mx) − t_n(x) has its own downward recurrence
//    u_n = t_n(mx) t_n(x) (u_{n+1} − (2n+1)(1/(mx) − 1/x)), which carries the factor m − 1
//    through every step.  So every term of P is explicitly proportional to m − 1 (n − 1 and k
//    are exact in floating point): a_n = b_n = 0 exactly at m = 1, and near it they keep full
//    relative precision (Aψ_n − ψ_{n−1} itself cancels to ε/|m − 1| there).  As m → 1 the
//    results tend continuously to Rayleigh–Gans (tested at m = 1 ± 1e-12, 1 − 1e-12 i).  w is
//    formed from the larger of ψ_n, ψ_{n+1}, so zeros of ψ_n(x) cost no precision.
//  - Small x: the formulation above has no cancellation in a_1 (and the (n+1)/x that cancels
//    in Bψ_n − ψ_{n−1} as x → 0 does not appear in P_b), and the phase/g are ratios of sums
//    (x² cancels), so x down to kMinSizeParameter = 1e-12 is exact to rounding (Rayleigh:
//    Q_sca = (8/3) x⁴ |(m²−1)/(m²+2)|² (1 + O(x²))).
//  - m = 1 (n = 1, k = 0) exactly gives a_n = b_n = 0 and Q = 0, for which g = 0 and
//    p = 1/(4π) are returned (finite, by definition).
//  - π_n(μ) recurrence: dividing by n (not multiplying by a rounded 1/n) makes every step exact
//    integer arithmetic at μ = ±1, so the optical theorem holds to rounding even at N = 1e4.
//  - Conditioning in μ: for x ≫ 1 the forward peak has width Δμ ~ 1/x², so p near μ = 1 moves by
//    ~x² ε relative per ulp of μ (1e-8 at x = 1e4).  That is the input's precision, not the
//    series'; quadrature over μ near the forward direction inherits it.
//  - Large x: N ≈ x terms; x = 1e4 with 1000 angles takes ~0.03 s at -O2 (the angular sum is
//    O(N · n_μ), the coefficients O(N + |mx|)).
//
// ---- Errors ------------------------------------------------------------------------------------
//
// Bad user parameters throw media::ValidationError (an std::invalid_argument, media/errors.h)
// whose message names the field and value, e.g. "mie.x = -1: must be finite and > 0".
//
// Units in the polydisperse part: radius and wavelength in µm, cross sections in µm², number
// density N in particles per m³, scattering/absorption coefficients σ in 1/m
// (σ = N · C · 1e-12 m²/µm²).  Fog: N ≈ 1e8 m⁻³, r_eff ≈ 10 µm → σ_s ≈ 0.07 m⁻¹.
#ifndef MEDIA_MIE_H
#define MEDIA_MIE_H

#include <array>
#include <complex>
#include <cstddef>
#include <functional>
#include <span>
#include <variant>
#include <vector>

namespace media::mie {

inline constexpr double kMaxSizeParameter = 1.0e4;
inline constexpr double kMinSizeParameter = 1.0e-12;
// |m| x bounds the length of the D_n(mx) table (16 bytes per term).
inline constexpr double kMaxMx = 1.0e6;

// m = n − i k relative to the surrounding medium; n > 0, k ≥ 0 (absorbing).
struct RefractiveIndex {
  double n = 1.0;
  double k = 0.0;
  // The complex index in this module's convention, n − i k.
  [[nodiscard]] std::complex<double> value() const noexcept { return {n, -k}; }
};

// ---- Homogeneous sphere --------------------------------------------------------------------------

// The number of series terms N = ⌊x + 7 x^{1/3} + 5⌋ for size parameter x (see above).
// Throws for x outside the valid range.
[[nodiscard]] std::size_t series_terms(double x);

// The Mie coefficients a_n, b_n, n = 1 … N (stored at index n − 1), in the n − ik convention,
// and absorption[n − 1] = Re a_n − |a_n|² + Re b_n − |b_n|² computed without cancellation.
struct Coefficients {
  double x = 0.0;
  std::vector<std::complex<double>> a;
  std::vector<std::complex<double>> b;
  std::vector<double> absorption;
  [[nodiscard]] std::size_t size() const noexcept { return a.size(); }
};

// n_terms = 0 uses series_terms(x); another count is allowed (for convergence tests), up to
// 4 series_terms(x) + 1000.
[[nodiscard]] Coefficients compute_coefficients(RefractiveIndex m, double x, std::size_t n_terms = 0);

// Dimensionless efficiencies Q = C/(πr²) and the asymmetry parameter g = <μ>.
struct Efficiencies {
  double q_ext = 0.0;
  double q_sca = 0.0;
  double q_abs = 0.0;
  double q_back = 0.0;
  double g = 0.0;
  std::size_t n_terms = 0;
};

[[nodiscard]] Efficiencies efficiencies_from(const Coefficients& c);
[[nodiscard]] Efficiencies compute_efficiencies(RefractiveIndex m, double x);

// S1(μ_j), S2(μ_j) for every μ_j ∈ [−1, 1] (the angular functions π_n, τ_n by their upward
// recurrences, which are stable).  Cost O(N · mu.size()).
struct Amplitudes {
  std::vector<std::complex<double>> s1;
  std::vector<std::complex<double>> s2;
};
[[nodiscard]] Amplitudes amplitudes_from(const Coefficients& c, std::span<const double> mu);

// p(μ) = S11 / (π x² Q_sca), 1/sr; 1/(4π) when q_sca == 0 (the invisible sphere m = 1).
[[nodiscard]] double phase_from_s11(double s11, double x, double q_sca) noexcept;

// Everything for one sphere at the given μ grid.
struct SphereScattering {
  Efficiencies q;
  std::vector<double> mu;
  std::vector<std::complex<double>> s1;
  std::vector<std::complex<double>> s2;
  std::vector<double> s11;    // (|S1|² + |S2|²)/2, dimensionless
  std::vector<double> phase;  // p(μ), 1/sr, ∫ p dΩ = 1
};
[[nodiscard]] SphereScattering compute_sphere(RefractiveIndex m, double x, std::span<const double> mu);

// ---- Size distributions (number distributions n(r), 1/µm, ∫_0^∞ n(r) dr = 1) --------------------

// Log-normal: n(r) = exp(−(ln r − ln r_g)² / (2 ln² σ_g)) / (√(2π) r ln σ_g).
// r_g = median radius (µm) > 0, σ_g = geometric standard deviation > 1.
// Moments: <r^k> = r_g^k exp(k² s²/2), s = ln σ_g; r_eff = r_g e^{5s²/2}, v_eff = e^{s²} − 1.
struct LogNormal {
  double median_radius_um = 1.0;
  double geometric_std_dev = 1.5;
};

// Gamma (Hansen & Travis 1974, eq. 2.56): n(r) = C r^{(1−3b)/b} e^{−r/(ab)},
// C = (ab)^{(2b−1)/b} / Γ((1−2b)/b), with a = r_eff = <r³>/<r²> (µm) > 0 and b = v_eff =
// <(r − a)² r²> / (a² <r²>) ∈ (0, 0.5).  It is a gamma density of shape κ = (1 − 2b)/b and scale
// θ = ab; r^j n(r) is again gamma, shape κ + j.
struct Gamma {
  double effective_radius_um = 10.0;
  double effective_variance = 0.1;
};

using SizeDistribution = std::variant<LogNormal, Gamma>;

// n(r) in 1/µm (validates the distribution; r ≥ 0).
[[nodiscard]] double number_density_pdf(const SizeDistribution& d, double radius_um);
// Closed forms: r_eff = <r³>/<r²> (µm) and v_eff (dimensionless), as defined above.
[[nodiscard]] double effective_radius(const SizeDistribution& d);
[[nodiscard]] double effective_variance(const SizeDistribution& d);

// Quadrature over radius:  ∫_0^∞ f(r) n(r) dr ≈ Σ_i w_i f(r_i).
//
// How: composite 8-point Gauss–Legendre in u = ln r (weights w_i include n(r_i) r_i), on
// [u_lo, u_hi]:
//  - truncation: u_lo cuts a number fraction ≤ tail_mass below; u_hi cuts ≤ tail_mass of the
//    r⁴-weighted distribution above (the forward diffraction peak S11(0)/k² ∝ r⁴ is the most
//    steeply weighted quantity once x > 1; cross sections go like r²), extended to the
//    r⁶-weighted quantile while that lies at x < 1 (Rayleigh: C_sca ∝ r⁶).  Log-normal quantiles
//    are exact (Gaussian in u); gamma quantiles use the Chernoff bound P ≤ exp(−κ'(y − 1 − ln y)),
//    which is conservative.  No node is placed below x = kMinSizeParameter: those particles carry
//    < 1e-60 of any cross section, but for a very broad gamma (v_eff → 0.5, n ∝ r^{κ−1}, κ → 0)
//    they can be a visible number fraction, so Σ w_i may then fall short of 1.
//  - shape: panels no wider than half the standard deviation of ln r (and ≤ 0.25), so the
//    distribution itself is integrated to rounding (Σ w_i = 1 − 2·tail_mass to ~1e-13, and the
//    moments behind r_eff, v_eff to ~1e-10; tested).
//  - Mie structure: where the area-weighted density r² n exceeds resolve_threshold × its peak,
//    panels are also narrowed until adjacent nodes are ≤ max_dx apart in size parameter.  This
//    resolves the interference structure (period ≈ π/(n − 1) in x, ≈ 9.5 for water) and the broad
//    resonances; ripples narrower than max_dx are sampled, not resolved.  Measured against
//    max_dx = 0.0025–0.005 at 550 nm (gamma r_eff = 10 µm, v_eff = 0.1; log-normal r_g = 0.5 and
//    1 µm, σ_g = 1.5; 91–181 angles), relative errors:
//      max_dx   undamped ripples (k = 0; m = 1.333, 1.53)   damped (m = 1.53 − 0.01i, 1.33 − 1e-3i)
//               C_sca    g        phase max / rms            C_sca, g   C_abs   phase max
//      0.1      3e-4     2e-4     2e-2 / 4e-3                4e-6       5e-5    3e-4
//      0.05     2e-4     1e-4     4e-3 / 9e-4                1e-8       4e-7    2e-6
//    The phase maxima sit at θ > 110° (glory, surface waves), where ripples dominate.  Undamped,
//    the error is sampling noise: it falls slowly with max_dx but averages out over the
//    wavelengths of an RGB band.  With absorption it converges spectrally; note that m = 1.53
//    needs k ≈ 1e-2 for that where m = 1.33 needs 1e-3 (higher index, sharper resonances).  The
//    default 0.1 costs ~1.2 s per wavelength for the fog case with 181 angles (6 000 nodes).
//    Trap: for nearly transparent droplets (water, k ≈ 1e-9) <C_abs> is dominated by resonances
//    of width ~k in x, which no practical node spacing resolves; it is then only
//    order-of-magnitude (and ~1e-6 of <C_sca>, so irrelevant for rendering).
//  - Throws if more than max_nodes nodes would be needed, or if the distribution reaches
//    x > kMaxSizeParameter at this wavelength.
struct QuadratureOptions {
  double tail_mass = 1.0e-12;
  double max_dx = 0.1;
  double resolve_threshold = 1.0e-6;
  std::size_t max_nodes = 200000;
};

struct RadiusNode {
  double radius_um = 0.0;
  double weight = 0.0;  // dimensionless (number fraction)
};

[[nodiscard]] std::vector<RadiusNode> radius_quadrature(const SizeDistribution& d,
                                                        double wavelength_um,
                                                        const QuadratureOptions& options = {});

// ---- Polydisperse medium at one wavelength -------------------------------------------------------

// Mean cross sections per particle <C> = ∫ C(r) n(r) dr (µm²), coefficients σ = N <C> (1/m),
// g = <C_sca g>/<C_sca> and p(μ) = <dC_sca/dΩ>/<C_sca> = <S11/k²>/<C_sca> (1/sr) at the given μ.
struct BulkScattering {
  double wavelength_um = 0.0;
  RefractiveIndex m;
  double c_ext_um2 = 0.0;
  double c_sca_um2 = 0.0;
  double c_abs_um2 = 0.0;
  double sigma_s = 0.0;  // 1/m
  double sigma_a = 0.0;  // 1/m
  double sigma_t = 0.0;  // 1/m
  double g = 0.0;
  std::vector<double> mu;
  std::vector<double> phase;
  std::size_t n_nodes = 0;  // radius nodes used
};

// number_density_per_m3 ≥ 0 (N = 0 still gives the phase function and <C>).
[[nodiscard]] BulkScattering compute_polydisperse(const SizeDistribution& d, RefractiveIndex m,
                                                  double wavelength_um, double number_density_per_m3,
                                                  std::span<const double> mu,
                                                  const QuadratureOptions& options = {});

// ---- Reduction to RGB ----------------------------------------------------------------------------

// A channel is a weighted set of wavelengths; weights ≥ 0, normalised to sum 1 internally.
struct SpectralChannel {
  std::vector<double> wavelengths_um;
  std::vector<double> weights;
};
struct RgbBands {
  std::array<SpectralChannel, 3> channels;  // R, G, B
};

// The default: boxes 40 nm wide centred on 680, 550, 440 nm (docs/references.md's wavelengths for
// Rayleigh coefficients), each sampled at 5 equally weighted midpoints (±16, ±8, 0 nm).  A plain
// band average, not CIE-weighted: polyvol's RGB is three independent spectral samples.  Averaging
// over 40 nm also washes out the ripple structure a single wavelength would alias into a channel.
[[nodiscard]] RgbBands default_rgb_bands();
// One wavelength per channel (680, 550, 440 nm).
[[nodiscard]] RgbBands single_wavelength_bands();

// Per channel c with normalised weights w_j at wavelengths λ_j:
//   σ_s,c = Σ w_j σ_s(λ_j),  σ_a,c = Σ w_j σ_a(λ_j),
//   g_c = Σ w_j σ_s(λ_j) g(λ_j) / σ_s,c,  p_c(μ) = Σ w_j σ_s(λ_j) p(μ; λ_j) / σ_s,c
// (the scattering-weighted effective phase of docs/design.md §3; still ∫ p_c dΩ = 1).
struct RgbScattering {
  std::array<double, 3> sigma_s{};  // 1/m
  std::array<double, 3> sigma_a{};  // 1/m
  std::array<double, 3> g{};
  std::vector<double> mu;
  std::array<std::vector<double>, 3> phase;  // 1/sr
};

[[nodiscard]] RgbScattering compute_rgb(const SizeDistribution& d,
                                        const std::function<RefractiveIndex(double)>& index_of_wavelength_um,
                                        double number_density_per_m3, std::span<const double> mu,
                                        const RgbBands& bands = default_rgb_bands(),
                                        const QuadratureOptions& options = {});

// ---- Liquid water ---------------------------------------------------------------------------------

// Water relative to air, λ (in air, as everywhere here) in µm, valid 0.25 ≤ λ ≤ 1.0.  The
// vacuum-wavelength formulas below are evaluated at λ_vac = λ · n_air(λ) (skipping that would
// shift n by −4e-6 … −4e-5, more in the UV; n_air itself is insensitive to it, 1e-9).
//  - n = n_water / n_air with
//    n_water: Daimon & Masumura 2007, Appl. Opt. 46, 3811, four-term Sellmeier for distilled
//    water at 20 °C, n² − 1 = Σ_i A_i λ²/(λ² − B_i), fitted over 0.182–1.129 µm to ~1e-5.  It is
//    the absolute (vacuum-relative) index: 1.33335 at 589.3 nm = 1.33299 (the handbook n_D of
//    water at 20 °C, which is relative to air) × 1.000277;
//    n_air: Peck & Reeder 1972, J. Opt. Soc. Am. 62, 958, standard dry air (15 °C, 101 325 Pa),
//    n − 1 = 1e-8 (8060.51 + 2480990/(132.274 − σ²) + 17455.7/(39.32957 − σ²)), σ = 1/λ in µm⁻¹.
//    Without it m would be 2.7e-4 too high, which shifts Mie ripples by Δx ≈ x · 2e-4.
//  - k: Hale & Querry 1973, Appl. Opt. 12, 555, Table I (25 °C), interpolated linearly in ln k
//    between the tabulated wavelengths (k ≈ 1e-9 in the blue-green, 3e-8 at 700 nm, 3e-6 at
//    1 µm).  The bulk absorption coefficient is 4πk/λ (≈ 0.05 m⁻¹ at 550 nm).  k is taken
//    unchanged relative to air (the air correction of k is 3e-4 relative).
[[nodiscard]] RefractiveIndex water_refractive_index(double wavelength_um);

}  // namespace media::mie

#endif  // MEDIA_MIE_H
