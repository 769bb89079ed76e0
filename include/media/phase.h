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
#include "phase_types.h"
#include "tabulated_phase.h"

namespace media {

// PhaseType, PhaseMode and PhaseFunction are declared in phase_types.h beside the table of
// types; the functions below read that table.

std::string_view to_string(PhaseType t);
std::optional<PhaseType> phase_type_from_string(std::string_view s);
std::string_view to_string(PhaseMode m);
std::optional<PhaseMode> phase_mode_from_string(std::string_view s);

struct PhaseTerm {
  PhaseFunction phase;
  Rgb sigma_s{0.0};  // per-channel scattering coefficient of this term [1/length]
};

// ---- implementation -----------------------------------------------------------------------------

inline std::string_view to_string(PhaseType t) {
  const PhaseTypeInfo* r = find_phase_type(t);
  return r ? r->name : "unknown";
}

inline std::optional<PhaseType> phase_type_from_string(std::string_view s) {
  for (const PhaseTypeInfo& r : phase_types()) {
    if (r.name == s) return r.type;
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
  const PhaseTypeInfo* r = find_phase_type(type);
  if (!r) return;
  const std::string f(field);
  for (const PhaseParam& q : r->params) q.check(f + "." + std::string(q.name), this->*q.member);
  if (r->tabulated && !table) fail(f + ".table", "null", "a tabulated phase needs a table");
}

template <class Real>
Real PhaseFunction::evaluate(Real mu, PhaseMode mode) const {
  if constexpr (std::is_floating_point_v<Real>) {
    if (!(mu >= Real(-1) && mu <= Real(1))) mu = Real(checked_mu(double(mu)));
  }
  // A type without a GameWorks shape evaluates its physical one (Medium rejects the combination).
  return visit_phase_type(type, [&](auto row) -> Real {
    using R = decltype(row);
    if constexpr (requires { R::evaluate_gameworks(*this, mu); }) {
      if (mode == PhaseMode::gameworks) return R::evaluate_gameworks(*this, mu);
    }
    return R::evaluate(*this, mu);
  });
}

inline double PhaseFunction::mean_cosine() const {
  const PhaseTypeInfo* r = find_phase_type(type);
  return r ? r->mean_cosine(*this) : 0.0;
}

inline bool PhaseFunction::has_gameworks_shape() const {
  const PhaseTypeInfo* r = find_phase_type(type);
  return r && r->gpu_id_gameworks >= 0;
}

inline double PhaseFunction::sphere_integral(PhaseMode mode) const {
  if (mode == PhaseMode::physical || !has_gameworks_shape()) return 1.0;
  return phase_type_info(type).gameworks_sphere_integral;
}

// The closed-form mean cosine of Draine(g, α) (also the fitter's).
using phase_rows::draine_mean_cosine;

}  // namespace media

#endif  // MEDIA_PHASE_H
