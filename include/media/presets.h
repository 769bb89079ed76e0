// SPDX-License-Identifier: Apache-2.0
// Media with physical provenance.  Coefficients are per metre scaled by `length_unit_m` (the
// length of one world unit in metres), so presets drop into scenes of any unit.
#ifndef MEDIA_PRESETS_H
#define MEDIA_PRESETS_H

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "medium.h"

namespace media::presets {

// Koschmieder 1924: the meteorological visibility V (2 % contrast threshold) of a homogeneous
// medium is ln(50)/σ_t ≈ 3.912/σ_t.
inline constexpr double koschmieder_constant = 3.912;

// Rayleigh scattering coefficient of sea-level air, β(λ) = 1.24062e-6 · λ[µm]⁻⁴ m⁻¹
// (Bruneton 2017, precomputed_atmospheric_scattering; within 0.05 % of Preetham et al. 1999).
inline double rayleigh_sea_level_per_m(double wavelength_nm) {
  require_positive("wavelength_nm", wavelength_nm);
  const double um = wavelength_nm * 1e-3;
  return 1.24062e-6 / (um * um * um * um);
}

// Clear air: Rayleigh scattering of molecules at `density_scale` × sea-level number density, at
// the three channel wavelengths (default 680, 550, 440 nm).  Ozone absorption is neglected.
inline Medium clear_air(double density_scale = 1.0, double length_unit_m = 1.0,
                        std::array<double, 3> wavelengths_nm = {680.0, 550.0, 440.0}) {
  require_nonnegative("density_scale", density_scale);
  require_positive("length_unit_m", length_unit_m);
  Rgb s;
  for (int c = 0; c < 3; ++c) {
    s[c] = rayleigh_sea_level_per_m(wavelengths_nm[std::size_t(c)]) * density_scale * length_unit_m;
  }
  return Medium({{PhaseFunction::rayleigh(), s}}, Rgb(0.0), PhaseMode::physical, "clear-air");
}

// Haze: aerosol with the Jendersie–d'Eon 2023 phase of droplets of `diameter_um` (default 1 µm,
// typical of hygroscopic haze), spectrally flat extinction from the visibility (Koschmieder), and
// single-scattering albedo 0.9 (continental aerosol at 550 nm, OPAC: Hess, Koepke & Schult 1998).
// Rayleigh scattering of the air itself is added on top.
inline Medium haze(double visibility_m = 8000.0, double diameter_um = 1.0, double length_unit_m = 1.0) {
  require_positive("visibility_m", visibility_m);
  require_positive("length_unit_m", length_unit_m);
  const double st = koschmieder_constant / visibility_m * length_unit_m;
  const double albedo = 0.9;
  const Medium air = clear_air(1.0, length_unit_m);
  return Medium({{PhaseFunction::jendersie_deon(diameter_um), Rgb(albedo * st)}, air.terms()[0]},
                Rgb((1.0 - albedo) * st), PhaseMode::physical, "haze");
}

// Haze with the classical Mie-Hazy shape (Nishita et al. 1993) instead of Jendersie–d'Eon.
inline Medium haze_mie_hazy(double visibility_m = 8000.0, double length_unit_m = 1.0) {
  require_positive("visibility_m", visibility_m);
  const double st = koschmieder_constant / visibility_m * length_unit_m;
  const Medium air = clear_air(1.0, length_unit_m);
  return Medium({{PhaseFunction::mie_hazy(), Rgb(0.9 * st)}, air.terms()[0]}, Rgb(0.1 * st),
                PhaseMode::physical, "haze-mie-hazy");
}

// Fog: water droplets of `diameter_um` (default 10 µm, radiation fog), Jendersie–d'Eon phase,
// extinction from the visibility.  Liquid water absorbs negligibly in the visible (k ≈ 1e-9 at
// 550 nm, Hale & Querry 1973: albedo ≈ 1 − 1e-5 for 10 µm drops), so absorption is 0.
inline Medium fog(double visibility_m = 250.0, double diameter_um = 10.0, double length_unit_m = 1.0) {
  require_positive("visibility_m", visibility_m);
  require_positive("length_unit_m", length_unit_m);
  const double st = koschmieder_constant / visibility_m * length_unit_m;
  return Medium({{PhaseFunction::jendersie_deon(diameter_um), Rgb(st)}}, Rgb(0.0),
                PhaseMode::physical, "fog");
}

// Fog with the classical Mie-Murky shape.
inline Medium fog_mie_murky(double visibility_m = 250.0, double length_unit_m = 1.0) {
  require_positive("visibility_m", visibility_m);
  const double st = koschmieder_constant / visibility_m * length_unit_m;
  return Medium({{PhaseFunction::mie_murky(), Rgb(st)}}, Rgb(0.0), PhaseMode::physical,
                "fog-mie-murky");
}

// The original GameWorks sample's media.  Only the Rayleigh channel ratios 0.596 : 1.324 : 3.310
// are the sample's (docs/references.md); the absolute scale (×1e-5 per unit, i.e. sea-level air in
// metres) and the aerosol terms are polyvol's choice, made to resemble the sample's look:
//   gameworks-air    Rayleigh only
//   gameworks-haze   Rayleigh + Mie-Hazy (σ_s = 2e-4) + absorption 2e-5
//   gameworks-murky  Rayleigh + Mie-Murky (σ_s = 1e-3) + absorption 1e-4
inline Rgb gameworks_rayleigh_sigma() { return Rgb(0.596e-5, 1.324e-5, 3.310e-5); }
inline Medium gameworks_air() {
  return Medium({{PhaseFunction::rayleigh(), gameworks_rayleigh_sigma()}}, Rgb(0.0),
                PhaseMode::physical, "gameworks-air");
}
inline Medium gameworks_haze() {
  return Medium({{PhaseFunction::rayleigh(), gameworks_rayleigh_sigma()},
                 {PhaseFunction::mie_hazy(), Rgb(2e-4)}},
                Rgb(2e-5), PhaseMode::physical, "gameworks-haze");
}
inline Medium gameworks_murky() {
  return Medium({{PhaseFunction::rayleigh(), gameworks_rayleigh_sigma()},
                 {PhaseFunction::mie_murky(), Rgb(1e-3)}},
                Rgb(1e-4), PhaseMode::physical, "gameworks-murky");
}

inline std::vector<std::string> names() {
  return {"clear-air", "haze", "haze-mie-hazy", "fog", "fog-mie-murky",
          "gameworks-air", "gameworks-haze", "gameworks-murky"};
}
// "clear-air, haze, …": the names for messages.
inline std::string name_list() {
  std::string s;
  for (const std::string& n : names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// A preset by name with its default parameters (metres), or nullopt.
inline std::optional<Medium> by_name(std::string_view name) {
  if (name == "clear-air") return clear_air();
  if (name == "haze") return haze();
  if (name == "haze-mie-hazy") return haze_mie_hazy();
  if (name == "fog") return fog();
  if (name == "fog-mie-murky") return fog_mie_murky();
  if (name == "gameworks-air") return gameworks_air();
  if (name == "gameworks-haze") return gameworks_haze();
  if (name == "gameworks-murky") return gameworks_murky();
  return std::nullopt;
}

}  // namespace media::presets

#endif  // MEDIA_PRESETS_H
