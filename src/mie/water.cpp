// SPDX-License-Identifier: Apache-2.0
// Complex refractive index of liquid water in the near UV, visible and near IR (see media/mie/mie.h).
#include <array>
#include <cmath>
#include <cstddef>

#include "media/errors.h"
#include "media/mie/mie.h"

namespace media::mie {
namespace {

// Daimon & Masumura 2007, Appl. Opt. 46, 3811, Table 3, distilled water at 20.0 °C:
// n² − 1 = Σ A_i λ²/(λ² − B_i), λ in µm, B_i in µm².
constexpr std::array<double, 4> kSellmeierA = {5.684027565e-1, 1.726177391e-1, 2.086189578e-2,
                                               1.130748688e-1};
constexpr std::array<double, 4> kSellmeierB = {5.101829712e-3, 1.821153936e-2, 2.620722293e-2,
                                               1.069792721e1};

// Peck & Reeder 1972, J. Opt. Soc. Am. 62, 958: standard dry air, σ = 1/λ in µm⁻¹.
double air_index(double wavelength_um) {
  const double s2 = 1.0 / (wavelength_um * wavelength_um);
  return 1.0 + 1e-8 * (8060.51 + 2480990.0 / (132.274 - s2) + 17455.7 / (39.32957 - s2));
}

// Hale & Querry 1973, Appl. Opt. 12, 555, Table I: imaginary index k of water (25 °C).
struct KPoint {
  double lambda_um;
  double k;
};
constexpr std::array<KPoint, 31> kHaleQuerryK = {{
    {0.250, 3.35e-8}, {0.275, 2.35e-8}, {0.300, 1.60e-8}, {0.325, 1.08e-8}, {0.345, 6.50e-9},
    {0.375, 3.50e-9}, {0.400, 1.86e-9}, {0.425, 1.30e-9}, {0.445, 1.02e-9}, {0.475, 9.35e-10},
    {0.500, 1.00e-9}, {0.525, 1.32e-9}, {0.550, 1.96e-9}, {0.575, 3.60e-9}, {0.600, 1.09e-8},
    {0.625, 1.39e-8}, {0.650, 1.64e-8}, {0.675, 2.23e-8}, {0.700, 3.35e-8}, {0.725, 9.15e-8},
    {0.750, 1.56e-7}, {0.775, 1.48e-7}, {0.800, 1.25e-7}, {0.825, 1.82e-7}, {0.850, 2.93e-7},
    {0.875, 3.91e-7}, {0.900, 4.86e-7}, {0.925, 1.06e-6}, {0.950, 2.93e-6}, {0.975, 3.48e-6},
    {1.000, 2.89e-6},
}};

}  // namespace

RefractiveIndex water_refractive_index(double wavelength_um) {
  require_closed_range("water.wavelength_um", wavelength_um, 0.25, 1.0);
  const double n_air = air_index(wavelength_um);
  const double lambda_vac = wavelength_um * n_air;
  const double l2 = lambda_vac * lambda_vac;
  double n2 = 1.0;
  for (std::size_t i = 0; i < kSellmeierA.size(); ++i) n2 += kSellmeierA[i] * l2 / (l2 - kSellmeierB[i]);

  std::size_t i = 1;
  while (i + 1 < kHaleQuerryK.size() && kHaleQuerryK[i].lambda_um < wavelength_um) ++i;
  const KPoint& p0 = kHaleQuerryK[i - 1];
  const KPoint& p1 = kHaleQuerryK[i];
  const double t = (wavelength_um - p0.lambda_um) / (p1.lambda_um - p0.lambda_um);
  const double k = std::exp(std::log(p0.k) + t * (std::log(p1.k) - std::log(p0.k)));
  return {std::sqrt(n2) / n_air, k};
}

}  // namespace media::mie
