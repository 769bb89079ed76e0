// SPDX-License-Identifier: Apache-2.0
// Phase functions as values: the C++ API over kernels/phase.h.
//
// A PhaseFunction is a shape (type + parameters); a PhaseTerm adds its per-channel scattering
// coefficient.  Convention: μ = cos θ, μ = +1 forward, ∫ p dΩ = 1 (docs/design.md §3).
#ifndef MEDIA_PHASE_H
#define MEDIA_PHASE_H

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

#include "color.h"
#include "errors.h"
#include "kernels/phase.h"
#include "tabulated_phase.h"

namespace media {

enum class PhaseType {
  isotropic,
  rayleigh,
  henyey_greenstein,  // parameter g
  cornette_shanks,    // parameter g
  draine,             // parameters g, alpha
  mie_hazy,
  mie_murky,
  jendersie_deon,     // parameter diameter_um
  tabulated,          // a TabulatedPhase
};

// physical: normalised densities (default).  gameworks: the classical un-normalised shapes for
// the five original types (kernels/phase.h lists their sphere integrals), for porting content.
enum class PhaseMode { physical, gameworks };

std::string_view to_string(PhaseType t);
std::optional<PhaseType> phase_type_from_string(std::string_view s);
std::string_view to_string(PhaseMode m);
std::optional<PhaseMode> phase_mode_from_string(std::string_view s);

struct PhaseFunction {
  PhaseType type = PhaseType::isotropic;
  double g = 0.0;            // asymmetry: HG, Cornette–Shanks, Draine; |g| < 1
  double alpha = 0.0;        // Draine shape, 0 ≤ α ≤ 1e30 (kMaxCoefficient)
  double diameter_um = 0.0;  // Jendersie–d'Eon droplet diameter in µm, 0 < d ≤ 50
  std::shared_ptr<const TabulatedPhase> table;  // tabulated only

  static PhaseFunction make(PhaseType t, double g_ = 0.0, double alpha_ = 0.0, double d_um = 0.0,
                            std::shared_ptr<const TabulatedPhase> table_ = nullptr) {
    PhaseFunction p;
    p.type = t;
    p.g = g_;
    p.alpha = alpha_;
    p.diameter_um = d_um;
    p.table = std::move(table_);
    return p;
  }
  static PhaseFunction isotropic() { return make(PhaseType::isotropic); }
  static PhaseFunction rayleigh() { return make(PhaseType::rayleigh); }
  static PhaseFunction henyey_greenstein(double g_) { return make(PhaseType::henyey_greenstein, g_); }
  static PhaseFunction cornette_shanks(double g_) { return make(PhaseType::cornette_shanks, g_); }
  static PhaseFunction draine(double g_, double a) { return make(PhaseType::draine, g_, a); }
  static PhaseFunction mie_hazy() { return make(PhaseType::mie_hazy); }
  static PhaseFunction mie_murky() { return make(PhaseType::mie_murky); }
  static PhaseFunction jendersie_deon(double d_um) { return make(PhaseType::jendersie_deon, 0.0, 0.0, d_um); }
  static PhaseFunction tabulated(std::shared_ptr<const TabulatedPhase> t) {
    return make(PhaseType::tabulated, 0.0, 0.0, 0.0, std::move(t));
  }

  // Throws ValidationError naming `field` + ".g" etc.
  void validate(std::string_view field = "phase") const;

  // p(μ) [1/sr], templated so float fast paths and ceres::Jet share the kernel source.
  // The tabulated type is evaluated in double.  Floating-point μ goes through checked_mu.
  template <class Real>
  Real evaluate(Real mu, PhaseMode mode = PhaseMode::physical) const;
  double operator()(double mu) const { return evaluate(mu); }

  // ∫ μ p dΩ in closed form (the tabulated interpolant exactly).  Physical mode.
  double mean_cosine() const;
  // ∫ p dΩ: 1 in physical mode; the stated constant in gameworks mode.
  double sphere_integral(PhaseMode mode = PhaseMode::physical) const;
  // Whether the gameworks mode defines this type.
  bool has_gameworks_shape() const;
};

struct PhaseTerm {
  PhaseFunction phase;
  Rgb sigma_s{0.0};  // per-channel scattering coefficient of this term [1/length]
};

// ---- implementation -----------------------------------------------------------------------------

inline std::string_view to_string(PhaseType t) {
  switch (t) {
    case PhaseType::isotropic: return "isotropic";
    case PhaseType::rayleigh: return "rayleigh";
    case PhaseType::henyey_greenstein: return "henyey_greenstein";
    case PhaseType::cornette_shanks: return "cornette_shanks";
    case PhaseType::draine: return "draine";
    case PhaseType::mie_hazy: return "mie_hazy";
    case PhaseType::mie_murky: return "mie_murky";
    case PhaseType::jendersie_deon: return "jendersie_deon";
    case PhaseType::tabulated: return "tabulated";
  }
  return "unknown";
}

inline std::optional<PhaseType> phase_type_from_string(std::string_view s) {
  for (PhaseType t : {PhaseType::isotropic, PhaseType::rayleigh, PhaseType::henyey_greenstein,
                      PhaseType::cornette_shanks, PhaseType::draine, PhaseType::mie_hazy,
                      PhaseType::mie_murky, PhaseType::jendersie_deon, PhaseType::tabulated}) {
    if (to_string(t) == s) return t;
  }
  return std::nullopt;
}

inline std::string_view to_string(PhaseMode m) {
  return m == PhaseMode::gameworks ? "gameworks" : "physical";
}
inline std::optional<PhaseMode> phase_mode_from_string(std::string_view s) {
  if (s == "physical") return PhaseMode::physical;
  if (s == "gameworks") return PhaseMode::gameworks;
  return std::nullopt;
}

inline void PhaseFunction::validate(std::string_view field) const {
  const std::string f(field);
  switch (type) {
    case PhaseType::henyey_greenstein:
    case PhaseType::cornette_shanks:
      require_open_range(f + ".g", g, -1.0, 1.0);
      break;
    case PhaseType::draine:
      require_open_range(f + ".g", g, -1.0, 1.0);
      require_coefficient(f + ".alpha", alpha);
      break;
    case PhaseType::jendersie_deon:
      if (!(diameter_um > 0.0 && diameter_um <= 50.0)) {
        fail(f + ".diameter_um", diameter_um, "must lie in (0, 50] µm (the fitted range)");
      }
      break;
    case PhaseType::tabulated:
      if (!table) fail(f + ".table", "null", "a tabulated phase needs a table");
      break;
    default:
      break;
  }
}

template <class Real>
Real PhaseFunction::evaluate(Real mu, PhaseMode mode) const {
  namespace k = kernels;
  if constexpr (std::is_floating_point_v<Real>) {
    if (!(mu >= Real(-1) && mu <= Real(1))) mu = Real(checked_mu(double(mu)));
  }
  if (mode == PhaseMode::gameworks) {
    switch (type) {
      case PhaseType::isotropic: return k::phase_gameworks_isotropic(mu);
      case PhaseType::rayleigh: return k::phase_gameworks_rayleigh(mu);
      case PhaseType::henyey_greenstein: return k::phase_gameworks_hg(mu, Real(g));
      case PhaseType::mie_hazy: return k::phase_gameworks_mie_hazy(mu);
      case PhaseType::mie_murky: return k::phase_gameworks_mie_murky(mu);
      default: break;  // no GameWorks shape: the physical one (Medium rejects this combination)
    }
  }
  switch (type) {
    case PhaseType::isotropic: return k::phase_isotropic(mu);
    case PhaseType::rayleigh: return k::phase_rayleigh(mu);
    case PhaseType::henyey_greenstein: return k::phase_hg(mu, Real(g));
    case PhaseType::cornette_shanks: return k::phase_cornette_shanks(mu, Real(g));
    case PhaseType::draine: return k::phase_draine(mu, Real(g), Real(alpha));
    case PhaseType::mie_hazy: return k::phase_mie_hazy(mu);
    case PhaseType::mie_murky: return k::phase_mie_murky(mu);
    case PhaseType::jendersie_deon: return k::phase_jendersie_deon(mu, Real(diameter_um));
    case PhaseType::tabulated:
      if constexpr (std::is_floating_point_v<Real>) {
        return Real(table->evaluate(double(mu)));
      } else {
        MEDIA_ASSERT(false && "tabulated phase has no derivative");
        return Real(0);
      }
  }
  return Real(0);
}

inline double draine_mean_cosine(double g, double alpha) {
  return g * (1.0 + alpha * (3.0 + 2.0 * g * g) / 5.0) / (1.0 + alpha * (1.0 + 2.0 * g * g) / 3.0);
}

inline double PhaseFunction::mean_cosine() const {
  switch (type) {
    case PhaseType::isotropic:
    case PhaseType::rayleigh: return 0.0;
    case PhaseType::henyey_greenstein: return g;
    case PhaseType::cornette_shanks: return draine_mean_cosine(g, 1.0);
    case PhaseType::draine: return draine_mean_cosine(g, alpha);
    case PhaseType::mie_hazy: return 0.4;
    case PhaseType::mie_murky: return 8.0 / 17.0;
    case PhaseType::jendersie_deon: {
      double g_hg = 0, g_d = 0, a = 0, w = 0;
      kernels::jendersie_deon_params(diameter_um, g_hg, g_d, a, w);
      return (1.0 - w) * g_hg + w * draine_mean_cosine(g_d, a);
    }
    case PhaseType::tabulated: return table->mean_cosine();
  }
  return 0.0;
}

inline bool PhaseFunction::has_gameworks_shape() const {
  return type == PhaseType::isotropic || type == PhaseType::rayleigh ||
         type == PhaseType::henyey_greenstein || type == PhaseType::mie_hazy ||
         type == PhaseType::mie_murky;
}

inline double PhaseFunction::sphere_integral(PhaseMode mode) const {
  if (mode == PhaseMode::physical || !has_gameworks_shape()) return 1.0;
  if (type == PhaseType::mie_hazy) return 8.0 * MEDIA_PI;
  if (type == PhaseType::mie_murky) return 332.0 * MEDIA_PI / 33.0;
  return 4.0 * MEDIA_PI;
}

}  // namespace media

#endif  // MEDIA_PHASE_H
