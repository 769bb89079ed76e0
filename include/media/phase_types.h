// SPDX-License-Identifier: Apache-2.0
// The phase types: one row per type, and the table every consumer iterates.
//
// A row says, for one PhaseType: its name (JSON "type", Python kind, to_string); its scalar
// parameters (name = JSON key = Python keyword = GLSL constant suffix, member, range check); its
// GPU encoding (media/gpu_structs.h type id and params) and GLSL kernel call, both modes; its
// evaluation (templated over Real, as the kernels in media/kernels are), mean cosine and how
// PhaseSampler samples it.  The JSON reader/writer, the shader generator, the Python bindings, the
// GPU packing and PhaseFunction's own methods all read the rows here instead of switching on the
// type, so a new type is one new row.
//
//   phase_type_info(t)     the row of `t` as data (PhaseTypeInfo), e.g. for loops over params;
//   phase_types()          every row, in PhaseType order;
//   visit_phase_type(t, f) f(Row{}) with the row as a type, for the templated evaluation;
//   gpu_phase_encoding     a term's GPU type id and params in a mode (or none);
//   glsl_phase_call        a term's GLSL kernel call in a mode (or empty);
//   phase_peak_width       the half-width of a phase's forward/backward peak (point tables).
#ifndef MEDIA_PHASE_TYPES_H
#define MEDIA_PHASE_TYPES_H

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

#include "errors.h"
#include "gpu_structs.h"
#include "kernels/phase.h"
#include "kernels/phase_sampling.h"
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

// A scalar parameter of a phase type.
struct PhaseParam {
  std::string_view name;            // JSON key, Python keyword, GLSL constant "<term>_<name>"
  double PhaseFunction::*member;
  void (*check)(const std::string& field, double v);  // throws ValidationError naming `field`
};

// How PhaseSampler samples a type without a closed-form (or exact tabulated) inverse: as the
// mixture (1 − w)·HG(g_hg) + w·f, f sampled through a WarpedPhaseTable in the HG(g_warp) warp.
struct PhaseMixture {
  PhaseFunction warped;  // f
  double g_warp = 0.0;
  double w = 1.0;        // 1: f alone (no HG component)
  double g_hg = 0.0;
};

// A GPU phase term: MEDIA_GPU_PHASE_* id and GpuMedium::term_params.
struct GpuPhaseEncoding {
  int id = 0;
  std::array<float, 4> params{};
};

// One row as data.
struct PhaseTypeInfo {
  PhaseType type;
  std::string_view name;
  std::span<const PhaseParam> params;  // in validation and JSON order
  bool tabulated;                      // table-valued: keys "mu" and "value" (a TabulatedPhase)
  int gpu_id;                          // MEDIA_GPU_PHASE_* in physical mode; -1: none on the GPU
  int gpu_id_gameworks;                // the same in gameworks mode; -1: no GameWorks shape
  std::string_view glsl;               // GLSL kernel called as glsl(mu, <term>_<param>...); empty: none
  std::string_view glsl_gameworks;     // the same in gameworks mode
  double gameworks_sphere_integral;    // ∫ p dΩ of the GameWorks shape (0: none)
  double (*mean_cosine)(const PhaseFunction&);
  double (*sample)(const PhaseFunction&, double u);  // closed-form or exact inverse; null: mixture
  PhaseMixture (*mixture)(const PhaseFunction&);     // null where sample is set
  std::array<float, 4> (*gpu_params)(const PhaseFunction&);
  double (*peak_width)(const PhaseFunction&, bool forward);          // phase_peak_width
};

namespace phase_rows {

inline void check_asymmetry(const std::string& field, double v) { require_open_range(field, v, -1.0, 1.0); }
inline void check_coefficient(const std::string& field, double v) { require_coefficient(field, v); }
inline void check_diameter(const std::string& field, double v) {
  if (!(v > 0.0 && v <= 50.0)) fail(field, v, "must lie in (0, 50] µm (the fitted range)");
}

inline constexpr std::array<PhaseParam, 1> g_only{{{"g", &PhaseFunction::g, check_asymmetry}}};
inline constexpr std::array<PhaseParam, 2> g_alpha{
    {{"g", &PhaseFunction::g, check_asymmetry}, {"alpha", &PhaseFunction::alpha, check_coefficient}}};
inline constexpr std::array<PhaseParam, 1> diameter{{{"diameter_um", &PhaseFunction::diameter_um, check_diameter}}};

// Half-width of an HG-like lobe of asymmetry g (see phase_peak_width); 1 when it points the
// other way.
inline double lobe_width(double g, bool forward) {
  return (forward ? g > 0.0 : g < 0.0) ? (1.0 - std::abs(g)) / (2.0 * std::sqrt(std::abs(g))) : 1.0;
}

inline double draine_mean_cosine(double g, double alpha) {
  return g * (1.0 + alpha * (3.0 + 2.0 * g * g) / 5.0) / (1.0 + alpha * (1.0 + 2.0 * g * g) / 3.0);
}

// Defaults of a row: no parameters, GPU params = the scalar parameters in order (gpu_params_of),
// no GameWorks shape, no scattering peak.  A row samples by `sample` (closed form or exact) or,
// without one, by `mixture`.
struct Row {
  static constexpr std::span<const PhaseParam> params{};
  static constexpr bool tabulated = false;
  static constexpr int gpu_id_gameworks = -1;
  static constexpr std::string_view glsl_gameworks{};
  static constexpr double gameworks_sphere_integral = 0.0;
  // No forward or backward peak.
  static double peak_width(const PhaseFunction&, bool) { return 1.0; }
};

struct Isotropic : Row {
  static constexpr PhaseType type = PhaseType::isotropic;
  static constexpr std::string_view name = "isotropic";
  static constexpr int gpu_id = MEDIA_GPU_PHASE_ISOTROPIC, gpu_id_gameworks = MEDIA_GPU_PHASE_GAMEWORKS_ISOTROPIC;
  static constexpr std::string_view glsl = "phase_isotropic", glsl_gameworks = "phase_gameworks_isotropic";
  static constexpr double gameworks_sphere_integral = 4.0 * MEDIA_PI;
  template <class Real> static Real evaluate(const PhaseFunction&, Real mu) { return kernels::phase_isotropic(mu); }
  template <class Real> static Real evaluate_gameworks(const PhaseFunction&, Real mu) {
    return kernels::phase_gameworks_isotropic(mu);
  }
  static double mean_cosine(const PhaseFunction&) { return 0.0; }
  static double sample(const PhaseFunction&, double u) { return kernels::sample_isotropic(u); }
};

struct Rayleigh : Row {
  static constexpr PhaseType type = PhaseType::rayleigh;
  static constexpr std::string_view name = "rayleigh";
  static constexpr int gpu_id = MEDIA_GPU_PHASE_RAYLEIGH, gpu_id_gameworks = MEDIA_GPU_PHASE_GAMEWORKS_RAYLEIGH;
  static constexpr std::string_view glsl = "phase_rayleigh", glsl_gameworks = "phase_gameworks_rayleigh";
  static constexpr double gameworks_sphere_integral = 4.0 * MEDIA_PI;
  template <class Real> static Real evaluate(const PhaseFunction&, Real mu) { return kernels::phase_rayleigh(mu); }
  template <class Real> static Real evaluate_gameworks(const PhaseFunction&, Real mu) {
    return kernels::phase_gameworks_rayleigh(mu);
  }
  static double mean_cosine(const PhaseFunction&) { return 0.0; }
  static double sample(const PhaseFunction&, double u) { return kernels::sample_rayleigh(u); }
};

struct HenyeyGreenstein : Row {
  static constexpr PhaseType type = PhaseType::henyey_greenstein;
  static constexpr std::string_view name = "henyey_greenstein";
  static constexpr std::span<const PhaseParam> params = g_only;
  static constexpr int gpu_id = MEDIA_GPU_PHASE_HG, gpu_id_gameworks = MEDIA_GPU_PHASE_GAMEWORKS_HG;
  static constexpr std::string_view glsl = "phase_hg", glsl_gameworks = "phase_gameworks_hg";
  static constexpr double gameworks_sphere_integral = 4.0 * MEDIA_PI;
  template <class Real> static Real evaluate(const PhaseFunction& p, Real mu) { return kernels::phase_hg(mu, Real(p.g)); }
  template <class Real> static Real evaluate_gameworks(const PhaseFunction& p, Real mu) {
    return kernels::phase_gameworks_hg(mu, Real(p.g));
  }
  static double mean_cosine(const PhaseFunction& p) { return p.g; }
  static double peak_width(const PhaseFunction& p, bool forward) { return lobe_width(p.g, forward); }
  static double sample(const PhaseFunction& p, double u) { return kernels::sample_hg(u, p.g); }
};

struct CornetteShanks : Row {
  static constexpr PhaseType type = PhaseType::cornette_shanks;
  static constexpr std::string_view name = "cornette_shanks";
  static constexpr std::span<const PhaseParam> params = g_only;
  static constexpr int gpu_id = MEDIA_GPU_PHASE_CORNETTE_SHANKS;
  static constexpr std::string_view glsl = "phase_cornette_shanks";
  template <class Real> static Real evaluate(const PhaseFunction& p, Real mu) {
    return kernels::phase_cornette_shanks(mu, Real(p.g));
  }
  static double peak_width(const PhaseFunction& p, bool forward) { return lobe_width(p.g, forward); }
  static double mean_cosine(const PhaseFunction& p) { return draine_mean_cosine(p.g, 1.0); }
  static PhaseMixture mixture(const PhaseFunction& p) { return {p, p.g, 1.0, 0.0}; }
};

struct Draine : Row {
  static constexpr PhaseType type = PhaseType::draine;
  static constexpr std::string_view name = "draine";
  static constexpr std::span<const PhaseParam> params = g_alpha;
  static constexpr int gpu_id = MEDIA_GPU_PHASE_DRAINE;
  static constexpr std::string_view glsl = "phase_draine";
  template <class Real> static Real evaluate(const PhaseFunction& p, Real mu) {
    return kernels::phase_draine(mu, Real(p.g), Real(p.alpha));
  }
  static double peak_width(const PhaseFunction& p, bool forward) { return lobe_width(p.g, forward); }
  static double mean_cosine(const PhaseFunction& p) { return draine_mean_cosine(p.g, p.alpha); }
  static PhaseMixture mixture(const PhaseFunction& p) { return {p, p.g, 1.0, 0.0}; }
};

struct MieHazy : Row {
  static constexpr PhaseType type = PhaseType::mie_hazy;
  static constexpr std::string_view name = "mie_hazy";
  static constexpr int gpu_id = MEDIA_GPU_PHASE_MIE_HAZY, gpu_id_gameworks = MEDIA_GPU_PHASE_GAMEWORKS_MIE_HAZY;
  static constexpr std::string_view glsl = "phase_mie_hazy", glsl_gameworks = "phase_gameworks_mie_hazy";
  static constexpr double gameworks_sphere_integral = 8.0 * MEDIA_PI;
  template <class Real> static Real evaluate(const PhaseFunction&, Real mu) { return kernels::phase_mie_hazy(mu); }
  template <class Real> static Real evaluate_gameworks(const PhaseFunction&, Real mu) {
    return kernels::phase_gameworks_mie_hazy(mu);
  }
  static double mean_cosine(const PhaseFunction&) { return 0.4; }
  // ((1 + μ)/2)⁸ of the forward spike: a half-width of ~0.35 in the table's coordinate.
  static double peak_width(const PhaseFunction&, bool forward) { return forward ? 0.35 : 1.0; }
  static double sample(const PhaseFunction&, double u) { return kernels::sample_mie_hazy(u); }
};

struct MieMurky : Row {
  static constexpr PhaseType type = PhaseType::mie_murky;
  static constexpr std::string_view name = "mie_murky";
  static constexpr int gpu_id = MEDIA_GPU_PHASE_MIE_MURKY, gpu_id_gameworks = MEDIA_GPU_PHASE_GAMEWORKS_MIE_MURKY;
  static constexpr std::string_view glsl = "phase_mie_murky", glsl_gameworks = "phase_gameworks_mie_murky";
  static constexpr double gameworks_sphere_integral = 332.0 * MEDIA_PI / 33.0;
  template <class Real> static Real evaluate(const PhaseFunction&, Real mu) { return kernels::phase_mie_murky(mu); }
  template <class Real> static Real evaluate_gameworks(const PhaseFunction&, Real mu) {
    return kernels::phase_gameworks_mie_murky(mu);
  }
  static double mean_cosine(const PhaseFunction&) { return 8.0 / 17.0; }
  // ((1 + μ)/2)³² ≈ e^{−32Y²}: a half-width of ~0.18.
  static double peak_width(const PhaseFunction&, bool forward) { return forward ? 0.18 : 1.0; }
  static double sample(const PhaseFunction&, double u) { return kernels::sample_mie_murky(u); }
};

struct JendersieDeon : Row {
  static constexpr PhaseType type = PhaseType::jendersie_deon;
  static constexpr std::string_view name = "jendersie_deon";
  static constexpr std::span<const PhaseParam> params = diameter;
  static constexpr int gpu_id = MEDIA_GPU_PHASE_HG_DRAINE_MIX;
  static constexpr std::string_view glsl = "phase_jendersie_deon";
  template <class Real> static Real evaluate(const PhaseFunction& p, Real mu) {
    return kernels::phase_jendersie_deon(mu, Real(p.diameter_um));
  }
  struct Fit {
    double g_hg = 0, g_d = 0, alpha = 0, w_d = 0;
  };
  static Fit fit(const PhaseFunction& p) {
    Fit f;
    kernels::jendersie_deon_params(p.diameter_um, f.g_hg, f.g_d, f.alpha, f.w_d);
    return f;
  }
  static double mean_cosine(const PhaseFunction& p) {
    const Fit f = fit(p);
    return (1.0 - f.w_d) * f.g_hg + f.w_d * draine_mean_cosine(f.g_d, f.alpha);
  }
  static PhaseMixture mixture(const PhaseFunction& p) {
    const Fit f = fit(p);
    return {PhaseFunction::draine(f.g_d, f.alpha), f.g_d, f.w_d, f.g_hg};
  }
  // The four parameters fitted on the host in double (MEDIA_GPU_PHASE_HG_DRAINE_MIX).
  static std::array<float, 4> gpu_params(const PhaseFunction& p) {
    const Fit f = fit(p);
    return {float(f.g_hg), float(f.g_d), float(f.alpha), float(f.w_d)};
  }
  static double peak_width(const PhaseFunction& p, bool forward) {
    const Fit f = fit(p);
    return std::min(lobe_width(f.g_hg, forward), lobe_width(f.g_d, forward));
  }
};

struct Tabulated : Row {
  static constexpr PhaseType type = PhaseType::tabulated;
  static constexpr std::string_view name = "tabulated";
  static constexpr bool tabulated = true;
  static constexpr int gpu_id = -1;
  static constexpr std::string_view glsl{};
  // Evaluated in double: a TabulatedPhase has no derivative for ceres::Jet.
  template <class Real> static Real evaluate(const PhaseFunction& p, Real mu) {
    if constexpr (std::is_floating_point_v<Real>) {
      return Real(p.table->evaluate(double(mu)));
    } else {
      MEDIA_ASSERT(false && "tabulated phase has no derivative");
      return Real(0);
    }
  }
  static double mean_cosine(const PhaseFunction& p) { return p.table->mean_cosine(); }
  static double sample(const PhaseFunction& p, double u) { return p.table->sample(u); }
  static double peak_width(const PhaseFunction& p, bool forward) { return lobe_width(p.table->mean_cosine(), forward); }
};

template <class... Rows>
struct RowList {};
using All = RowList<Isotropic, Rayleigh, HenyeyGreenstein, CornetteShanks, Draine, MieHazy, MieMurky, JendersieDeon,
                    Tabulated>;

// The physical GPU params of a row: its own rule, or the scalar parameters in order.
template <class R>
std::array<float, 4> gpu_params_of(const PhaseFunction& p) {
  if constexpr (requires { R::gpu_params(p); }) {
    return R::gpu_params(p);
  } else {
    std::array<float, 4> out{};
    for (std::size_t i = 0; i < R::params.size(); ++i) out[i] = float(p.*(R::params[i].member));
    return out;
  }
}

template <class R>
constexpr double (*sample_of())(const PhaseFunction&, double) {
  if constexpr (requires(const PhaseFunction& p) { R::sample(p, 0.0); }) return &R::sample;
  return nullptr;
}
template <class R>
constexpr PhaseMixture (*mixture_of())(const PhaseFunction&) {
  if constexpr (requires(const PhaseFunction& p) { R::mixture(p); }) return &R::mixture;
  return nullptr;
}

template <class R>
constexpr PhaseTypeInfo info_of() {
  return {R::type,
          R::name,
          R::params,
          R::tabulated,
          R::gpu_id,
          R::gpu_id_gameworks,
          R::glsl,
          R::glsl_gameworks,
          R::gameworks_sphere_integral,
          &R::mean_cosine,
          sample_of<R>(),
          mixture_of<R>(),
          &gpu_params_of<R>,
          &R::peak_width};
}

template <class... R>
constexpr std::array<PhaseTypeInfo, sizeof...(R)> table_of(RowList<R...>) {
  return {info_of<R>()...};
}

}  // namespace phase_rows

// Every row, in PhaseType order (static_assert'ed below).
inline constexpr auto kPhaseTypes = phase_rows::table_of(phase_rows::All{});
static_assert([] {
  for (std::size_t i = 0; i < kPhaseTypes.size(); ++i) {
    if (kPhaseTypes[i].type != PhaseType(i)) return false;
  }
  return true;
}());

inline std::span<const PhaseTypeInfo> phase_types() { return kPhaseTypes; }

// The row of `t`; nullptr for a value outside the enum (a cast from a bad integer).
inline const PhaseTypeInfo* find_phase_type(PhaseType t) {
  const auto i = std::size_t(t);
  return i < kPhaseTypes.size() ? &kPhaseTypes[i] : nullptr;
}
// The row of `t`, which must be an enumerator.
inline const PhaseTypeInfo& phase_type_info(PhaseType t) {
  const PhaseTypeInfo* r = find_phase_type(t);
  MEDIA_ASSERT(r && "PhaseType outside the enum");
  return r ? *r : kPhaseTypes[0];
}

// f(Row{}) for the row of `t` (the value-initialised result where `t` is outside the enum).
template <class F>
auto visit_phase_type(PhaseType t, F&& f) {
  return [&]<class... R>(phase_rows::RowList<R...>) {
    using Out = decltype(f(phase_rows::Isotropic{}));
    Out out{};
    (void)((R::type == t ? (out = f(R{}), true) : false) || ...);
    return out;
  }(phase_rows::All{});
}

// The GPU encoding of `p` in `mode` (params in float as the GPU reads them); none for a type
// without one (tabulated, and in gameworks mode the types without a GameWorks shape).
inline std::optional<GpuPhaseEncoding> gpu_phase_encoding(const PhaseFunction& p, PhaseMode mode) {
  const PhaseTypeInfo* r = find_phase_type(p.type);
  if (!r) return std::nullopt;
  const bool gw = mode == PhaseMode::gameworks && r->gpu_id_gameworks >= 0;
  const int id = gw ? r->gpu_id_gameworks : r->gpu_id;
  if (id < 0) return std::nullopt;
  return GpuPhaseEncoding{id, r->gpu_params(p)};
}

// The GLSL call of `p`'s kernel in `mode`, its parameters named term + "_" + param
// ("phase_hg(mu, t_g)"); empty for a type without a GLSL kernel (tabulated).
inline std::string glsl_phase_call(const PhaseFunction& p, PhaseMode mode, const std::string& term) {
  const PhaseTypeInfo* r = find_phase_type(p.type);
  if (!r) return {};
  const bool gw = mode == PhaseMode::gameworks && !r->glsl_gameworks.empty();
  const std::string_view fn = gw ? r->glsl_gameworks : r->glsl;
  if (fn.empty()) return {};
  std::string call = std::string(fn) + "(mu";
  for (const PhaseParam& q : r->params) call += ", " + term + "_" + std::string(q.name);
  return call + ")";
}

// The angular half-width of `p`'s forward (or backward) scattering peak in the point tables'
// q coordinate, 1 for none: an HG-like lobe of asymmetry g in that direction has
// b = (1 − |g|)² + 4|g|Y² near the peak, half-width (1 − |g|)/(2√|g|) (HG, Cornette–Shanks,
// Draine by g; Jendersie–d'Eon by both its lobes; a tabulated curve by its mean cosine); the
// Mie shapes have fixed forward spikes (Mie-Murky ~0.18, Mie-Hazy ~0.35).  MediumLut sizes its
// peak resolution by the least of these over the medium's terms.
inline double phase_peak_width(const PhaseFunction& p, bool forward) {
  const PhaseTypeInfo* r = find_phase_type(p.type);
  return r ? r->peak_width(p, forward) : 1.0;
}

}  // namespace media

#endif  // MEDIA_PHASE_TYPES_H
