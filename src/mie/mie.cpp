// SPDX-License-Identifier: Apache-2.0
// Lorenz–Mie series for a homogeneous sphere: coefficients, efficiencies, amplitudes.
// Derivation, conventions and the numerical choices are documented in include/media/mie/mie.h.
#include "media/mie/mie.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "media/errors.h"

namespace media::mie {
namespace {

using cplx = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

void validate_x(double x) {
  require_positive("mie.x", x);
  if (x < kMinSizeParameter || x > kMaxSizeParameter) {
    fail("mie.x", x, "must lie in [1e-12, 1e4] (the validated range of the Mie series)");
  }
}

void validate_index(RefractiveIndex m) {
  require_positive("mie.m.n", m.n);
  require_nonnegative("mie.m.k", m.k);
}

// The ratios t_n(ρ) = ψ_n(ρ)/ψ_{n−1}(ρ) at ρ = z = mx (complex) and at x (real), n = 1 … n_keep,
// and their difference u_n = t_n(z) − t_n(x), all by the downward recurrence
//   1/t_n = (2n + 1)/ρ − t_{n+1},     u_n = t_n(z) t_n(x) (u_{n+1} − (2n + 1) c),  c = 1/z − 1/x,
// started from t = u = 0 (ψ = 0) above n_start (see media/mie/mie.h for why n_start is enough).  u_n carries
// the factor c ∝ m − 1 through every step, so it has full relative precision however close m is
// to 1, and is exactly 0 at m = 1; t(z) − t(x) would be rounding noise there.
struct Ratios {
  std::vector<cplx> tz;
  std::vector<double> tx;
  std::vector<cplx> u;
};

Ratios ratios_downward(cplx z, double x, cplx c, std::size_t n_keep, std::size_t n_start) {
  Ratios r;
  r.tz.assign(n_keep + 1, cplx(0.0));
  r.tx.assign(n_keep + 1, 0.0);
  r.u.assign(n_keep + 1, cplx(0.0));
  const cplx inv_z = 1.0 / z;
  const double inv_x = 1.0 / x;
  cplx tz(0.0), u(0.0);
  double tx = 0.0;
  for (std::size_t n = n_start; n >= 1; --n) {
    const double w = static_cast<double>(2 * n + 1);
    cplx dz = w * inv_z - tz;  // = ψ_{n−1}(z)/ψ_n(z)
    double dx = w * inv_x - tx;
    // 0 exactly means ρ is a zero of ψ_{n−1}: t_n has a pole there.  Nudge to keep the recurrence
    // finite; measure-zero in floating point.
    if (dz == cplx(0.0)) dz = cplx(std::numeric_limits<double>::min());
    if (dx == 0.0) dx = std::numeric_limits<double>::min();
    const cplx tz_next = 1.0 / dz;
    const double tx_next = 1.0 / dx;
    u = (tz_next * (u - w * c)) * tx_next;
    // Next to a pole the product can overflow (or be ∞·0); the plain difference is then as good.
    if (!(std::isfinite(u.real()) && std::isfinite(u.imag()))) u = tz_next - tx_next;
    tz = tz_next;
    tx = tx_next;
    if (n <= n_keep) {
      r.tz[n] = tz;
      r.tx[n] = tx;
      r.u[n] = u;
    }
  }
  return r;
}

std::size_t start_index(double abs_z, std::size_t n_terms) {
  const double base = std::max(static_cast<double>(n_terms), abs_z);
  return static_cast<std::size_t>(std::ceil(base + 8.0 * std::cbrt(abs_z) + 16.0));
}

}  // namespace

std::size_t series_terms(double x) {
  validate_x(x);
  return static_cast<std::size_t>(x + 7.0 * std::cbrt(x) + 5.0);
}

Coefficients compute_coefficients(RefractiveIndex m, double x, std::size_t n_terms) {
  validate_index(m);
  validate_x(x);
  const cplx mc = m.value();
  const cplx z = mc * x;
  if (std::abs(z) > kMaxMx) fail("mie.|m|x", std::abs(z), "must be <= 1e6");
  const std::size_t n_stop = series_terms(x);
  const std::size_t nt = n_terms == 0 ? n_stop : n_terms;
  if (nt > 4 * n_stop + 1000) fail("mie.n_terms", static_cast<double>(nt), "must be <= 4 N_stop + 1000");

  // t_n(mx), t_n(x) and u_n = t_n(mx) − t_n(x), n = 1 … nt + 1.
  const cplx delta(m.n - 1.0, -m.k);  // m − 1, exact in both parts
  const cplx c_diff = -delta / (mc * x);  // 1/(mx) − 1/x
  const std::size_t n_start = std::max(start_index(std::abs(z), nt + 1), start_index(x, nt + 1));
  const Ratios t = ratios_downward(z, x, c_diff, nt + 1, n_start);

  // ψ_n(x), n = 0 … nt + 1, and χ_n(x), n = 0 … nt.
  std::vector<double> psi(nt + 2), chi(nt + 1);
  const double sx = std::sin(x);
  const double cx = std::cos(x);
  const double inv_x = 1.0 / x;
  psi[0] = sx;
  chi[0] = cx;
  chi[1] = cx * inv_x + sx;
  for (std::size_t n = 2; n <= nt; ++n) {
    chi[n] = static_cast<double>(2 * n - 1) * inv_x * chi[n - 1] - chi[n - 2];
  }
  const std::size_t n_up = x >= 1.0 ? std::min(nt + 1, static_cast<std::size_t>(x)) : 0;
  if (n_up >= 1) psi[1] = sx * inv_x - cx;
  for (std::size_t n = 2; n <= n_up; ++n) {
    psi[n] = static_cast<double>(2 * n - 1) * inv_x * psi[n - 1] - psi[n - 2];
  }
  for (std::size_t n = n_up + 1; n <= nt + 1; ++n) psi[n] = psi[n - 1] * t.tx[n];

  Coefficients c;
  c.x = x;
  c.a.resize(nt);
  c.b.resize(nt);
  c.absorption.resize(nt);
  const cplx inv_m = 1.0 / mc;
  const cplx delta_2 = delta * (2.0 + delta);  // m² − 1
  for (std::size_t n = 1; n <= nt; ++n) {
    const double nx = static_cast<double>(n) * inv_x;
    const cplx dn = static_cast<double>(n + 1) / z - t.tz[n + 1];  // D_n(mx) = (n+1)/(mx) − t_{n+1}(mx)
    const cplx A = dn * inv_m + nx;
    const cplx B = dn * mc + nx;
    // χ_n ~ (2n−1)!!/x^n overflows for n ≫ x when more terms than N_stop are requested at tiny
    // x; there a_n, b_n ~ x^{2n+1} underflow anyway.  Keep them 0 rather than inf·0 = NaN.
    if (!(std::max(std::abs(A), std::abs(B)) * std::abs(chi[n]) < 1e300)) {
      for (std::size_t r = n; r <= nt; ++r) c.a[r - 1] = c.b[r - 1] = 0.0;
      break;
    }
    // Numerators P = Aψ_n − ψ_{n−1} and Bψ_n − ψ_{n−1} (media/mie/mie.h), rewritten with
    // ψ_{n−1} = (2n+1)/x ψ_n − ψ_{n+1} and w = ψ_n u_{n+1} = ψ_n (t_{n+1}(mx) − t_{n+1}(x)) as
    //   P_a = [−(n+1)(m² − 1) ψ_n/(mx) + (m − 1) ψ_{n+1} − w] / m,   P_b = −(m − 1) ψ_{n+1} − m w:
    // every term carries m − 1 (0 exactly at m = 1, full relative precision near it), and the
    // (n+1)/x that cancels in Bψ_n − ψ_{n−1} as x → 0 is gone.  w is formed from the larger of
    // ψ_n, ψ_{n+1} (ψ_n = ψ_{n+1}/t_{n+1}(x)), so a zero of ψ_n(x) costs no precision.
    const double pn = psi[n], pn1 = psi[n + 1];
    const cplx w = std::abs(pn) >= std::abs(pn1) ? pn * t.u[n + 1] : pn1 * (t.u[n + 1] / t.tx[n + 1]);
    const cplx pa = (-static_cast<double>(n + 1) * delta_2 * pn / z + delta * pn1 - w) * inv_m;
    const cplx pb = -delta * pn1 - mc * w;
    const cplx i(0.0, 1.0);
    const cplx qa = pa + i * (A * chi[n] - chi[n - 1]);  // A ξ_n − ξ_{n−1}
    const cplx qb = pb + i * (B * chi[n] - chi[n - 1]);
    c.a[n - 1] = pa / qa;
    c.b[n - 1] = pb / qb;
    // Re a − |a|² = Im(P R*)/|qa|² with R = Aχ_n − χ_{n−1}, qa = P + iR, and
    // Im(P R*) = Im(A) (ψ_{n−1}χ_n − ψ_nχ_{n−1}) = Im(A) by the Wronskian.  Likewise for b.
    c.absorption[n - 1] = A.imag() / std::norm(qa) + B.imag() / std::norm(qb);
  }
  return c;
}

Efficiencies efficiencies_from(const Coefficients& c) {
  Efficiencies e;
  const std::size_t nt = c.size();
  e.n_terms = nt;
  double s_ext = 0.0, s_sca = 0.0, s_abs = 0.0, s_g = 0.0;
  cplx s_back(0.0, 0.0);
  for (std::size_t i = 0; i < nt; ++i) {
    const double n = static_cast<double>(i + 1);
    const double w = 2.0 * n + 1.0;
    const cplx a = c.a[i];
    const cplx b = c.b[i];
    s_ext += w * (a.real() + b.real());
    const double na = std::norm(a), nb = std::norm(b);
    s_sca += w * (na + nb);
    s_abs += w * c.absorption[i];
    const double sign = (i % 2 == 0) ? -1.0 : 1.0;  // (−1)^n, n = i + 1
    s_back += w * sign * (a - b);
    s_g += w / (n * (n + 1.0)) * (a * std::conj(b)).real();
    if (i + 1 < nt) {
      s_g += n * (n + 2.0) / (n + 1.0) *
             (a * std::conj(c.a[i + 1]) + b * std::conj(c.b[i + 1])).real();
    }
  }
  const double x2 = c.x * c.x;
  e.q_ext = 2.0 / x2 * s_ext;
  e.q_sca = 2.0 / x2 * s_sca;
  e.q_abs = 2.0 / x2 * s_abs;
  e.q_back = std::norm(s_back) / x2;
  e.g = s_sca > 0.0 ? 2.0 * s_g / s_sca : 0.0;
  return e;
}

Efficiencies compute_efficiencies(RefractiveIndex m, double x) {
  return efficiencies_from(compute_coefficients(m, x));
}

Amplitudes amplitudes_from(const Coefficients& c, std::span<const double> mu) {
  const std::size_t nm = mu.size();
  for (std::size_t j = 0; j < nm; ++j) {
    if (!(mu[j] >= -1.0 && mu[j] <= 1.0)) {
      fail("mie.mu[" + std::to_string(j) + "]", mu[j], "must lie in [-1, 1]");
    }
  }
  // Loop order: n outside, μ inside, on split real/imaginary arrays, so the inner loop is a
  // plain vectorisable stream over μ.
  std::vector<double> pi_prev(nm, 0.0), pi_cur(nm, 1.0);
  std::vector<double> s1r(nm, 0.0), s1i(nm, 0.0), s2r(nm, 0.0), s2i(nm, 0.0);
  const std::size_t nt = c.size();
  for (std::size_t i = 0; i < nt; ++i) {
    const double n = static_cast<double>(i + 1);
    const double f = (2.0 * n + 1.0) / (n * (n + 1.0));
    const double ar = f * c.a[i].real(), ai = f * c.a[i].imag();
    const double br = f * c.b[i].real(), bi = f * c.b[i].imag();
    const double np1 = n + 1.0, tnp1 = 2.0 * n + 1.0;
    for (std::size_t j = 0; j < nm; ++j) {
      const double p = pi_cur[j];
      const double q = pi_prev[j];
      const double tau = n * mu[j] * p - np1 * q;  // τ_n
      s1r[j] += ar * p + br * tau;
      s1i[j] += ai * p + bi * tau;
      s2r[j] += ar * tau + br * p;
      s2i[j] += ai * tau + bi * p;
      pi_prev[j] = p;
      // π_{n+1}.  Divide by n, do not multiply by a rounded 1/n: at μ = ±1 every step is then
      // exact integer arithmetic (π_n(1) = n(n+1)/2), while the rounded reciprocal biases each
      // step alike and the error grows linearly in n (2e-11 in S(0) at x = 1e4).
      pi_cur[j] = (tnp1 * mu[j] * p - np1 * q) / n;
    }
  }
  Amplitudes s;
  s.s1.resize(nm);
  s.s2.resize(nm);
  for (std::size_t j = 0; j < nm; ++j) {
    s.s1[j] = cplx(s1r[j], s1i[j]);
    s.s2[j] = cplx(s2r[j], s2i[j]);
  }
  return s;
}

double phase_from_s11(double s11, double x, double q_sca) noexcept {
  if (!(q_sca > 0.0)) return 1.0 / (4.0 * kPi);
  return s11 / (kPi * x * x * q_sca);
}

SphereScattering compute_sphere(RefractiveIndex m, double x, std::span<const double> mu) {
  const Coefficients c = compute_coefficients(m, x);
  SphereScattering r;
  r.q = efficiencies_from(c);
  Amplitudes s = amplitudes_from(c, mu);
  r.mu.assign(mu.begin(), mu.end());
  r.s11.resize(mu.size());
  r.phase.resize(mu.size());
  for (std::size_t j = 0; j < mu.size(); ++j) {
    r.s11[j] = 0.5 * (std::norm(s.s1[j]) + std::norm(s.s2[j]));
    r.phase[j] = phase_from_s11(r.s11[j], x, r.q.q_sca);
  }
  r.s1 = std::move(s.s1);
  r.s2 = std::move(s.s2);
  return r;
}

}  // namespace media::mie
