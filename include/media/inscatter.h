// SPDX-License-Identifier: Apache-2.0
// Single-scattering integrals over a Medium, per colour channel (C++ API over the kernels).
#ifndef MEDIA_INSCATTER_H
#define MEDIA_INSCATTER_H

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "kernels/transmittance.h"
#include "medium.h"

namespace media {

// A path length the integrals accept: d ≥ 0, and +∞ only where every σ_t,c > 0 (elsewhere
// e^{−σ_t d} would be 0·∞).  ValidationError naming `field` otherwise.
inline void require_depth(std::string_view field, double d, const Rgb& sigma_t) {
  if (!(d >= 0.0)) fail(field, d, "must be >= 0");
  if (std::isinf(d) && !(sigma_t.r > 0.0 && sigma_t.g > 0.0 && sigma_t.b > 0.0)) {
    fail(field, d, "may be infinite only when every sigma_t > 0");
  }
}

// T(d) per channel (d as require_depth accepts it, field "distance").
inline Rgb transmittance(const Medium& m, double d) {
  const Rgb st = m.sigma_t();
  require_depth("distance", d, st);
  return {std::exp(-st.r * d), std::exp(-st.g * d), std::exp(-st.b * d)};
}

// Directional light, radiance per unit irradiance [1/sr] over the view segment [0, depth]:
//   L_c = Σ_i σ_s,i,c p_i(μ) (1 − e^{−σ_t,c d})/σ_t,c,   μ = −v·l.
// depth ≥ 0 (may be +∞ when every σ_t,c > 0), μ ∈ [−1, 1]: ValidationError "depth" or "mu".
inline Rgb inscatter_directional(const Medium& m, double mu, double depth) {
  const Rgb st = m.sigma_t();
  require_depth("depth", depth, st);
  const Rgb sp = m.sigma_s_phase(mu);
  Rgb out;
  for (int c = 0; c < 3; ++c) out[c] = kernels::inscatter_directional(sp[c], st[c], depth);
  return out;
}

// As above with light-path extinction from the light's entry plane (docs/design.md §4.2): the light
// has travelled ℓ0 + t(v·l) = ℓ0 − tμ through the medium at distance t along the ray; ℓ0 ≥ 0
// finite (ValidationError "light_entry").
inline Rgb inscatter_directional(const Medium& m, double mu, double depth, double light_entry) {
  const Rgb st = m.sigma_t();
  require_depth("depth", depth, st);
  require_nonnegative("light_entry", light_entry);
  const Rgb sp = m.sigma_s_phase(mu);
  Rgb out;
  for (int c = 0; c < 3; ++c) {
    out[c] = kernels::inscatter_directional_extinct(sp[c], st[c], depth, mu, light_entry);
  }
  return out;
}

// The float fast path a CPU renderer or benchmark uses: the medium compiled into plain arrays
// (as the GPU encodes them: Jendersie–d'Eon parameters resolved once, GameWorks mode folded in) and evaluated with the
// same kernels in float.  One phase evaluation per term, shared by the three channels.
class DirectionalInscatterF {
 public:
  explicit DirectionalInscatterF(const Medium& m) {
    for (const PhaseTerm& t : m.terms()) {
      Term c;
      // The GPU encoding: GameWorks shapes and the Jendersie–d'Eon fit resolved once, float
      // parameters; a type without one (tabulated) is evaluated through its table.
      if (const auto e = gpu_phase_encoding(t.phase, m.mode())) {
        c.id = e->id;
        c.params = e->params;
      } else {
        c.table = t.phase.table.get();
      }
      for (int ch = 0; ch < 3; ++ch) c.sigma_s[ch] = float(t.sigma_s[ch]);
      terms_.push_back(c);
    }
    const Rgb st = m.sigma_t();
    for (int c = 0; c < 3; ++c) sigma_t_[std::size_t(c)] = float(st[c]);
  }
  // Batched form for n rays (mu[i], depth[i]): writes rgb[3i + c] = L_c/E and, if not null,
  // transmittance[3i + c] = e^{−σ_t,c depth_i}.  Works in blocks of 64 rays so that the phase and
  // combine loops vectorise; the exps are shared between in-scatter and transmittance.
  // The inputs are checked first as inscatter_directional checks them (ValidationError "mu[i]",
  // "depth[i]"): one compare pass, cheap beside the exps.
  void evaluate_batch(std::size_t n, const float* mu, const float* depth, float* rgb,
                      float* transmittance = nullptr) const {
    for (std::size_t i = 0; i < n; ++i) check(mu[i], depth[i], i);
    constexpr std::size_t B = 64;
    float sp[3][B];
    float tr[3][B];
    for (std::size_t i0 = 0; i0 < n; i0 += B) {
      const std::size_t m = std::min(B, n - i0);
      const float* mu_b = mu + i0;
      const float* d_b = depth + i0;
      for (std::size_t c = 0; c < 3; ++c) {
        for (std::size_t i = 0; i < m; ++i) sp[c][i] = 0.0f;
      }
      for (const Term& t : terms_) {
        float p[B];
        t.phase_block(mu_b, m, p);
        for (std::size_t c = 0; c < 3; ++c) {
          const float s = t.sigma_s[c];
          for (std::size_t i = 0; i < m; ++i) sp[c][i] += s * p[i];
        }
      }
      for (std::size_t c = 0; c < 3; ++c) {
        const float st = sigma_t_[c];
        for (std::size_t i = 0; i < m; ++i) tr[c][i] = std::exp(-st * d_b[i]);
      }
      for (std::size_t c = 0; c < 3; ++c) {
        const float st = sigma_t_[c];
        for (std::size_t i = 0; i < m; ++i) {
          rgb[3 * (i0 + i) + c] = kernels::inscatter_directional_t(sp[c][i], st, d_b[i], tr[c][i]);
        }
      }
      if (transmittance) {
        for (std::size_t i = 0; i < m; ++i) {
          for (std::size_t c = 0; c < 3; ++c) transmittance[3 * (i0 + i) + c] = tr[c][i];
        }
      }
    }
  }

  // Writes L/E for the three channels of one ray.
  void evaluate(float mu, float depth, float* out) const {
    check(mu, depth, 0);
    float sp[3] = {0.f, 0.f, 0.f};
    for (const Term& t : terms_) {
      const float p = t.phase(mu);
      for (std::size_t c = 0; c < 3; ++c) sp[c] += t.sigma_s[c] * p;
    }
    for (std::size_t c = 0; c < 3; ++c) {
      out[c] = kernels::inscatter_directional(sp[c], sigma_t_[c], depth);
    }
  }
  std::size_t term_count() const { return terms_.size(); }

 private:
  void check(float mu, float depth, std::size_t i) const {
    if (mu >= -1.0f && mu <= 1.0f && depth >= 0.0f && depth <= FLT_MAX) return;
    const std::string at = "[" + std::to_string(i) + "]";
    if (!(mu >= -1.0f && mu <= 1.0f)) fail("mu" + at, double(mu), "must lie in [-1, 1]");
    require_depth("depth" + at, double(depth), Rgb(sigma_t_[0], sigma_t_[1], sigma_t_[2]));
  }
  struct Term {
    int id = MEDIA_GPU_PHASE_ISOTROPIC;  // MEDIA_GPU_PHASE_* (gpu_phase_encoding)
    std::array<float, 4> params{};
    float sigma_s[3] = {0, 0, 0};
    const TabulatedPhase* table = nullptr;  // set for a type without a GPU encoding
    // f(std::integral_constant<int, id>): with the id a constant, phase_term_evaluate's tests
    // fold to the one kernel, so each type gets a loop of its own that inlines and vectorises.
    template <class F>
    void with_id(F&& f) const {
      [&]<int... I>(std::integer_sequence<int, I...>) {
        (void)((id == I ? (f(std::integral_constant<int, I>{}), true) : false) || ...);
      }(std::make_integer_sequence<int, MEDIA_GPU_PHASE_GAMEWORKS_MIE_MURKY + 1>{});
    }
    // The phase of m rays.  Out of line: the thirteen loops inlined into evaluate_batch slowed
    // its exp loops by ~10% (measured, one-term media).
    [[gnu::noinline]] void phase_block(const float* mu, std::size_t m, float* p) const {
      if (table) {
        for (std::size_t i = 0; i < m; ++i) p[i] = float(table->evaluate(double(mu[i])));
        return;
      }
      const float p0 = params[0], p1 = params[1], p2 = params[2], p3 = params[3];  // p may alias *this
      with_id([&](auto type) {
        for (std::size_t i = 0; i < m; ++i) p[i] = kernels::phase_term_evaluate(type(), p0, p1, p2, p3, mu[i]);
      });
    }
    float phase(float mu) const {
      float p = 0.0f;
      phase_block(&mu, 1, &p);
      return p;
    }
  };
  std::vector<Term> terms_;
  std::array<float, 3> sigma_t_{};
};

}  // namespace media

#endif  // MEDIA_INSCATTER_H
