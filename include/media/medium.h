// SPDX-License-Identifier: Apache-2.0
// A homogeneous participating medium: a list of phase terms plus absorption (docs/design.md §3).
//
//   σ_s,c = Σ_i σ_s,i,c,   σ_t,c = σ_s,c + σ_a,c,   p_c(μ) = Σ_i σ_s,i,c p_i(μ) / σ_s,c.
// Any number of terms (no cap of 4), none included: a vacuum (σ_a = 0) or a pure absorber, whose
// in-scatter is 0 and whose transmittance is e^{−σ_a d}.  Coefficients are in 1/length of the
// caller's world unit, each in [0, kMaxCoefficient = 1e30] (media/errors.h says why).
// The queries taking μ refuse μ outside [−1, 1] (PhaseFunction::evaluate).
#ifndef MEDIA_MEDIUM_H
#define MEDIA_MEDIUM_H

#include <string>
#include <utility>
#include <vector>

#include "color.h"
#include "errors.h"
#include "phase.h"

namespace media {

class Medium {
 public:
  Medium() = default;  // vacuum
  // Validates every field; throws ValidationError naming it, e.g. "terms[1].sigma_s.g".
  Medium(std::vector<PhaseTerm> terms, Rgb absorption, PhaseMode mode = PhaseMode::physical,
         std::string name = {})
      : terms_(std::move(terms)), sigma_a_(absorption), mode_(mode), name_(std::move(name)) {
    validate();
    sigma_s_ = Rgb(0.0);
    for (const PhaseTerm& t : terms_) sigma_s_ += t.sigma_s;
  }

  const std::vector<PhaseTerm>& terms() const { return terms_; }
  const Rgb& absorption() const { return sigma_a_; }
  const Rgb& sigma_s() const { return sigma_s_; }
  Rgb sigma_t() const { return sigma_s_ + sigma_a_; }
  // Single-scattering albedo σ_s/σ_t per channel (0 where σ_t = 0).
  Rgb albedo() const {
    const Rgb st = sigma_t();
    return {st.r > 0 ? sigma_s_.r / st.r : 0.0, st.g > 0 ? sigma_s_.g / st.g : 0.0,
            st.b > 0 ? sigma_s_.b / st.b : 0.0};
  }
  PhaseMode mode() const { return mode_; }
  const std::string& name() const { return name_; }

  // Σ_i σ_s,i,c p_i(μ)  [1/(length·sr)] — what the in-scatter integrals multiply.
  Rgb sigma_s_phase(double mu) const {
    mu = checked_mu(mu);
    Rgb s(0.0);
    for (const PhaseTerm& t : terms_) s += t.sigma_s * t.phase.evaluate(mu, mode_);
    return s;
  }
  // The effective per-channel phase p_c(μ) [1/sr]; where σ_s,c = 0 the equal-weight average of
  // the terms' shapes (any choice is physically irrelevant there; this one stays continuous).
  Rgb phase(double mu) const {
    mu = checked_mu(mu);
    const Rgb s = sigma_s_phase(mu);
    Rgb out;
    for (int c = 0; c < 3; ++c) {
      if (sigma_s_[c] > 0.0) {
        out[c] = s[c] / sigma_s_[c];
      } else {
        double avg = 0.0;
        for (const PhaseTerm& t : terms_) avg += t.phase.evaluate(mu, mode_);
        out[c] = terms_.empty() ? 1.0 / (4.0 * MEDIA_PI) : avg / double(terms_.size());
      }
    }
    return out;
  }
  // Per-channel mean cosine Σ σ_s,i g_i / σ_s (physical mode).
  Rgb mean_cosine() const {
    Rgb m(0.0);
    for (const PhaseTerm& t : terms_) m += t.sigma_s * t.phase.mean_cosine();
    for (int c = 0; c < 3; ++c) m[c] = sigma_s_[c] > 0.0 ? m[c] / sigma_s_[c] : 0.0;
    return m;
  }

 private:
  void validate() const {
    static const char* ch[3] = {"r", "g", "b"};
    for (std::size_t i = 0; i < terms_.size(); ++i) {
      const std::string f = "terms[" + std::to_string(i) + "]";
      terms_[i].phase.validate(f);
      for (int c = 0; c < 3; ++c) {
        require_coefficient(f + ".sigma_s." + ch[c], terms_[i].sigma_s[c]);
      }
      if (mode_ == PhaseMode::gameworks && !terms_[i].phase.has_gameworks_shape()) {
        fail(f + ".type", to_string(terms_[i].phase.type),
             "has no GameWorks-compatible shape (only isotropic, rayleigh, henyey_greenstein, "
             "mie_hazy, mie_murky)");
      }
    }
    for (int c = 0; c < 3; ++c) require_coefficient(std::string("absorption.") + ch[c], sigma_a_[c]);
  }

  std::vector<PhaseTerm> terms_;
  Rgb sigma_a_{0.0};
  Rgb sigma_s_{0.0};
  PhaseMode mode_ = PhaseMode::physical;
  std::string name_;
};

}  // namespace media

#endif  // MEDIA_MEDIUM_H
