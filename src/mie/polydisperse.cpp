// SPDX-License-Identifier: Apache-2.0
// Size-distribution averages of the Mie quantities at one wavelength, and their reduction to RGB.
#include <cmath>
#include <string>

#include "media/errors.h"
#include "media/mie/mie.h"

namespace media::mie {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kUm2ToM2 = 1.0e-12;

void validate_mu(std::span<const double> mu) {
  for (std::size_t j = 0; j < mu.size(); ++j) {
    if (!(mu[j] >= -1.0 && mu[j] <= 1.0)) {
      fail("mie.mu[" + std::to_string(j) + "]", mu[j], "must lie in [-1, 1]");
    }
  }
}

SpectralChannel box_band(double centre_um, double width_um, int samples) {
  SpectralChannel c;
  for (int i = 0; i < samples; ++i) {
    c.wavelengths_um.push_back(centre_um + width_um * ((i + 0.5) / samples - 0.5));
    c.weights.push_back(1.0);
  }
  return c;
}

}  // namespace

BulkScattering compute_polydisperse(const SizeDistribution& d, RefractiveIndex m, double wavelength_um,
                                    double number_density_per_m3, std::span<const double> mu,
                                    const QuadratureOptions& options) {
  require_positive("polydisperse.wavelength_um", wavelength_um);
  require_nonnegative("polydisperse.number_density_per_m3", number_density_per_m3);
  require_positive("mie.m.n", m.n);
  require_nonnegative("mie.m.k", m.k);
  validate_mu(mu);
  const std::vector<RadiusNode> nodes = radius_quadrature(d, wavelength_um, options);

  const double k = 2.0 * kPi / wavelength_um;  // 1/µm
  const double inv_k2 = 1.0 / (k * k);
  double c_ext = 0.0, c_sca = 0.0, c_abs = 0.0, c_sca_g = 0.0;
  std::vector<double> dcdo(mu.size(), 0.0);  // <dC_sca/dΩ>, µm²/sr
  for (const RadiusNode& node : nodes) {
    const double x = k * node.radius_um;
    const Coefficients c = compute_coefficients(m, x);
    const Efficiencies e = efficiencies_from(c);
    const double area = kPi * node.radius_um * node.radius_um;  // µm²
    const double w = node.weight * area;
    c_ext += w * e.q_ext;
    c_sca += w * e.q_sca;
    c_abs += w * e.q_abs;
    c_sca_g += w * e.q_sca * e.g;
    if (!mu.empty()) {
      const Amplitudes s = amplitudes_from(c, mu);
      for (std::size_t j = 0; j < mu.size(); ++j) {
        dcdo[j] += node.weight * 0.5 * (std::norm(s.s1[j]) + std::norm(s.s2[j])) * inv_k2;
      }
    }
  }

  BulkScattering r;
  r.wavelength_um = wavelength_um;
  r.m = m;
  r.c_ext_um2 = c_ext;
  r.c_sca_um2 = c_sca;
  r.c_abs_um2 = c_abs;
  r.sigma_s = number_density_per_m3 * c_sca * kUm2ToM2;
  r.sigma_a = number_density_per_m3 * c_abs * kUm2ToM2;
  r.sigma_t = r.sigma_s + r.sigma_a;
  r.g = c_sca > 0.0 ? c_sca_g / c_sca : 0.0;
  r.mu.assign(mu.begin(), mu.end());
  r.phase.resize(mu.size());
  for (std::size_t j = 0; j < mu.size(); ++j) {
    r.phase[j] = c_sca > 0.0 ? dcdo[j] / c_sca : 1.0 / (4.0 * kPi);
  }
  r.n_nodes = nodes.size();
  return r;
}

RgbBands default_rgb_bands() {
  RgbBands b;
  b.channels[0] = box_band(0.680, 0.040, 5);
  b.channels[1] = box_band(0.550, 0.040, 5);
  b.channels[2] = box_band(0.440, 0.040, 5);
  return b;
}

RgbBands single_wavelength_bands() {
  RgbBands b;
  b.channels[0] = {{0.680}, {1.0}};
  b.channels[1] = {{0.550}, {1.0}};
  b.channels[2] = {{0.440}, {1.0}};
  return b;
}

RgbScattering compute_rgb(const SizeDistribution& d,
                          const std::function<RefractiveIndex(double)>& index_of_wavelength_um,
                          double number_density_per_m3, std::span<const double> mu, const RgbBands& bands,
                          const QuadratureOptions& options) {
  if (!index_of_wavelength_um) fail("rgb.index_of_wavelength_um", "empty", "must be callable");
  validate_mu(mu);
  static const char* const kNames[3] = {"rgb.channels[0]", "rgb.channels[1]", "rgb.channels[2]"};
  for (int c = 0; c < 3; ++c) {
    const SpectralChannel& ch = bands.channels[c];
    const std::string base = kNames[c];
    if (ch.wavelengths_um.empty()) fail(base + ".wavelengths_um", "empty", "must not be empty");
    if (ch.wavelengths_um.size() != ch.weights.size()) {
      fail(base + ".weights.size", static_cast<double>(ch.weights.size()),
           "must equal wavelengths_um.size = " + std::to_string(ch.wavelengths_um.size()));
    }
    double sum = 0.0;
    for (std::size_t j = 0; j < ch.weights.size(); ++j) {
      require_positive(base + ".wavelengths_um[" + std::to_string(j) + "]", ch.wavelengths_um[j]);
      require_nonnegative(base + ".weights[" + std::to_string(j) + "]", ch.weights[j]);
      sum += ch.weights[j];
    }
    if (!(sum > 0.0)) fail(base + ".weights (sum)", sum, "must be > 0");
  }

  RgbScattering out;
  out.mu.assign(mu.begin(), mu.end());
  for (int c = 0; c < 3; ++c) {
    const SpectralChannel& ch = bands.channels[c];
    double wsum = 0.0;
    for (double w : ch.weights) wsum += w;
    double ss = 0.0, sa = 0.0, sg = 0.0;
    std::vector<double> sp(mu.size(), 0.0);
    for (std::size_t j = 0; j < ch.wavelengths_um.size(); ++j) {
      const double w = ch.weights[j] / wsum;
      if (w == 0.0) continue;
      const double lambda = ch.wavelengths_um[j];
      const BulkScattering b =
          compute_polydisperse(d, index_of_wavelength_um(lambda), lambda, number_density_per_m3, mu, options);
      // Weight the phase by <C_sca> rather than σ_s so that N = 0 still yields a phase curve.
      ss += w * b.c_sca_um2;
      sa += w * b.c_abs_um2;
      sg += w * b.c_sca_um2 * b.g;
      for (std::size_t i = 0; i < mu.size(); ++i) sp[i] += w * b.c_sca_um2 * b.phase[i];
    }
    out.sigma_s[c] = number_density_per_m3 * ss * kUm2ToM2;
    out.sigma_a[c] = number_density_per_m3 * sa * kUm2ToM2;
    out.g[c] = ss > 0.0 ? sg / ss : 0.0;
    out.phase[c].resize(mu.size());
    for (std::size_t i = 0; i < mu.size(); ++i) out.phase[c][i] = ss > 0.0 ? sp[i] / ss : 1.0 / (4.0 * kPi);
  }
  return out;
}

}  // namespace media::mie
