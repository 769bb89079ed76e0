// SPDX-License-Identifier: Apache-2.0
// Phase-function fitting with Ceres (media/fit/fit.h).  One cost function carries all N residuals
//   r_j = sqrt(w_j) (log p_fit(μ_j) − log p_data(μ_j)),
// with w_j the trapezoid weights in μ scaled to mean 1 (so a residual reads as a log error and the
// Cauchy scale is in log units).  p_fit is evaluated with media::kernels::phase_hg / phase_draine
// templated on ceres::Jet, so the derivatives come from the rendering kernels themselves.
#include "media/fit/fit.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "media/errors.h"
#include "media/kernels/phase.h"

namespace media {

namespace {

constexpr int kMaxLobes = 4;
constexpr double kDraineMaxLogAlpha = 8.0;  // α ≤ e⁸ ≈ 3000 (Jendersie–d'Eon's fits reach 250)
constexpr double kCauchyScale = 0.25;
// g = kGScale · tanh(a): a trial step to a large |a| rounds tanh to exactly ±1, where HG is 0/0 at
// μ = ∓1; the scale keeps |g| ≤ 1 − 2⁻⁴⁰ so every trial stays finite (Ceres then rejects it).
constexpr double kGScale = 1.0 - 0x1.0p-40;

// A residual and its derivatives are all finite.  ceres::isfinite(Jet) tests the value only, and a
// trial step can leave the value finite but not the derivatives; Ceres then prints the whole
// Jacobian through glog ("Error in evaluating the ResidualBlock", thousands of lines over a
// multi-start).  A cost function that returns false instead marks the step as failed, silently.
inline bool all_finite(double v) { return std::isfinite(v); }
template <class T, int N>
bool all_finite(const ceres::Jet<T, N>& v) {
  return std::isfinite(v.a) && v.v.allFinite();
}

// The logistic 1/(1 + e^{−z}) without ∞/∞ in its derivative for large |z| (e^{−z} overflows at
// z < −709; the mirrored form e^{z}/(1 + e^{z}) has e^{z} → 0 there).
template <class T>
T logistic(const T& z) {
  if (z >= T(0)) return T(1) / (T(1) + exp(-z));
  const T e = exp(z);
  return e / (T(1) + e);
}

// The samples the cost sees (value > 0 only).
struct FitData {
  std::vector<double> mu;
  std::vector<double> log_p;
  std::vector<double> sqrt_w;
};

// HG mixture, parameters x = [z_1 … z_{K−1}, a_0 … a_{K−1}]: weights softmax(0, z), g_k = tanh(a_k).
template <int K>
struct HgMixtureResidual {
  static constexpr int kParams = 2 * K - 1;
  const FitData* data;

  template <class T>
  static void decode(const T* x, T* w, T* g) {
    T z[K];
    z[0] = T(0);
    for (int k = 1; k < K; ++k) z[k] = x[k - 1];
    T zmax = z[0];
    for (int k = 1; k < K; ++k) {
      if (z[k] > zmax) zmax = z[k];
    }
    T s = T(0);
    for (int k = 0; k < K; ++k) {
      w[k] = exp(z[k] - zmax);  // shifted: no overflow for large logits
      s += w[k];
    }
    for (int k = 0; k < K; ++k) {
      w[k] /= s;
      g[k] = T(kGScale) * tanh(x[K - 1 + k]);
    }
  }

  template <class T>
  bool operator()(const T* x, T* r) const {
    T w[K];
    T g[K];
    decode(x, w, g);
    for (std::size_t j = 0; j < data->mu.size(); ++j) {
      const T mu(data->mu[j]);
      T p = T(0);
      for (int k = 0; k < K; ++k) p += w[k] * kernels::phase_hg(mu, g[k]);
      r[j] = data->sqrt_w[j] * (log(p) - data->log_p[j]);
      if (!all_finite(r[j])) return false;  // a failed trial step, not an error
    }
    return true;
  }
};

// HG + Draine, x = [z, a_hg, a_d, b]: w_d = 1/(1 + e^{−z}), g = tanh(a), α = exp(b).
struct HgDraineResidual {
  static constexpr int kParams = 4;
  const FitData* data;

  template <class T>
  static void decode(const T* x, T& w_d, T& g_hg, T& g_d, T& alpha) {
    w_d = logistic(x[0]);
    g_hg = T(kGScale) * tanh(x[1]);
    g_d = T(kGScale) * tanh(x[2]);
    alpha = exp(x[3]);
  }

  template <class T>
  bool operator()(const T* x, T* r) const {
    T w_d, g_hg, g_d, alpha;
    decode(x, w_d, g_hg, g_d, alpha);
    for (std::size_t j = 0; j < data->mu.size(); ++j) {
      const T mu(data->mu[j]);
      const T p = (T(1) - w_d) * kernels::phase_hg(mu, g_hg) + w_d * kernels::phase_draine(mu, g_d, alpha);
      r[j] = data->sqrt_w[j] * (log(p) - data->log_p[j]);
      if (!all_finite(r[j])) return false;  // a failed trial step, not an error
    }
    return true;
  }
};

// Deterministic uniform in [lo, hi) from a 64-bit Mersenne twister (its output sequence is fixed
// by the standard, unlike std::uniform_real_distribution's mapping).
double uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = double(rng() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * u;
}

struct Solved {
  std::vector<double> x;
  double cost = 0.0;
  bool usable = false;
};

// Ends a solve when the caller's Cancel is requested (fit_phase then throws Cancelled).
class CancelCallback : public ceres::IterationCallback {
 public:
  explicit CancelCallback(const Cancel* cancel) : cancel_(cancel) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return cancel_ != nullptr && cancel_->requested() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  const Cancel* cancel_;
};

template <class Residual>
Solved solve(const FitData& data, std::vector<double> x, bool robust, const std::vector<double>& upper,
             const Cancel* cancel) {
  if (cancel) cancel->check();
  ceres::Problem problem;
  auto* cost = new ceres::AutoDiffCostFunction<Residual, ceres::DYNAMIC, Residual::kParams>(
      new Residual{&data}, int(data.mu.size()));
  problem.AddResidualBlock(cost, robust ? new ceres::CauchyLoss(kCauchyScale) : nullptr, x.data());
  for (std::size_t i = 0; i < upper.size(); ++i) {
    if (std::isfinite(upper[i])) problem.SetParameterUpperBound(x.data(), int(i), upper[i]);
  }
  ceres::Solver::Options opt;
  opt.linear_solver_type = ceres::DENSE_QR;
  opt.logging_type = ceres::SILENT;
  opt.minimizer_progress_to_stdout = false;
  opt.max_num_iterations = 200;
  opt.function_tolerance = 1e-12;
  opt.gradient_tolerance = 1e-14;
  opt.parameter_tolerance = 1e-12;
  opt.num_threads = 1;
  CancelCallback cancelled(cancel);
  opt.callbacks.push_back(&cancelled);
  ceres::Solver::Summary summary;
  ceres::Solve(opt, &problem, &summary);
  if (cancel) cancel->check();
  Solved s;
  s.x = std::move(x);
  s.cost = summary.final_cost;
  s.usable = summary.IsSolutionUsable() && std::isfinite(summary.final_cost);
  for (double v : s.x) s.usable = s.usable && std::isfinite(v);
  return s;
}

double clamp_g(double g) { return std::clamp(g, -0.95, 0.95); }

template <int K>
std::vector<FitLobe> fit_hg_mixture(const FitData& data, const FitOptions& o, double g_data, Solved& best,
                                    int& usable) {
  using R = HgMixtureResidual<K>;
  std::mt19937_64 rng(0x706f6c7976ULL + std::uint64_t(K));  // "polyv" + K: deterministic
  for (int s = 0; s < o.starts; ++s) {
    std::vector<double> x(R::kParams, 0.0);
    if (s == 0) {
      // Equal weights, g spread around the data's mean cosine (forward lobe first).
      for (int k = 0; k < K; ++k) {
        const double t = K == 1 ? 0.0 : double(k) / double(K - 1);
        x[std::size_t(K - 1 + k)] = std::atanh((1.0 / kGScale) * clamp_g(K == 1 ? g_data : (1.0 - t) * 0.9 + t * -0.4));
      }
    } else {
      for (int k = 1; k < K; ++k) x[std::size_t(k - 1)] = uniform(rng, -2.0, 2.0);
      for (int k = 0; k < K; ++k) x[std::size_t(K - 1 + k)] = std::atanh(uniform(rng, -0.95, 0.95));
    }
    Solved r = solve<R>(data, std::move(x), o.robust, {}, o.cancel);
    if (r.usable) {
      ++usable;
      if (best.x.empty() || r.cost < best.cost) best = std::move(r);
    }
  }
  std::vector<FitLobe> lobes;
  if (best.x.empty()) return lobes;
  double w[K];
  double g[K];
  R::decode(best.x.data(), w, g);
  for (int k = 0; k < K; ++k) lobes.push_back({PhaseType::henyey_greenstein, w[k], g[k], 0.0});
  std::sort(lobes.begin(), lobes.end(), [](const FitLobe& a, const FitLobe& b) { return a.g > b.g; });
  return lobes;
}

std::vector<FitLobe> fit_hg_draine(const FitData& data, const FitOptions& o, double g_data, Solved& best,
                                   int& usable) {
  using R = HgDraineResidual;
  std::mt19937_64 rng(0x706f6c7964ULL);
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> upper{inf, inf, inf, kDraineMaxLogAlpha};
  for (int s = 0; s < o.starts; ++s) {
    std::vector<double> x(4);
    if (s == 0) {
      // Jendersie–d'Eon's fog-like shape: w_d ≈ 0.4, a sharp HG lobe, a broad Draine one.
      x = {std::log(0.4 / 0.6), std::atanh(clamp_g(std::max(g_data, 0.8))), std::atanh(0.4), std::log(10.0)};
    } else {
      x = {uniform(rng, -2.0, 2.0), std::atanh(uniform(rng, -0.95, 0.95)), std::atanh(uniform(rng, -0.9, 0.9)),
           uniform(rng, -2.0, 6.0)};
    }
    Solved r = solve<R>(data, std::move(x), o.robust, upper, o.cancel);
    if (r.usable) {
      ++usable;
      if (best.x.empty() || r.cost < best.cost) best = std::move(r);
    }
  }
  std::vector<FitLobe> lobes;
  if (best.x.empty()) return lobes;
  double w_d = 0, g_hg = 0, g_d = 0, alpha = 0;
  R::decode(best.x.data(), w_d, g_hg, g_d, alpha);
  lobes.push_back({PhaseType::henyey_greenstein, 1.0 - w_d, g_hg, 0.0});
  lobes.push_back({PhaseType::draine, w_d, g_d, alpha});
  return lobes;
}

double lobe_phase(const FitLobe& l, double mu) {
  return l.type == PhaseType::draine ? kernels::phase_draine(mu, l.g, l.alpha) : kernels::phase_hg(mu, l.g);
}

double lobe_mean_cosine(const FitLobe& l) {
  return l.type == PhaseType::draine ? draine_mean_cosine(l.g, l.alpha) : l.g;
}

std::string json_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string make_fragment(const std::vector<FitLobe>& lobes, const Rgb& sigma_s_total) {
  std::string s = "[\n";
  for (std::size_t i = 0; i < lobes.size(); ++i) {
    const FitLobe& l = lobes[i];
    const Rgb ss = l.weight * sigma_s_total;
    s += "  {\"type\": \"" + std::string(to_string(l.type)) + "\", \"sigma_s\": [" + json_number(ss.r) + ", " +
         json_number(ss.g) + ", " + json_number(ss.b) + "], \"g\": " + json_number(l.g);
    if (l.type == PhaseType::draine) s += ", \"alpha\": " + json_number(l.alpha);
    s += i + 1 < lobes.size() ? "},\n" : "}\n";
  }
  return s + "]";
}

}  // namespace

void validate(const PhaseCurve& c) {
  if (c.mu.size() != c.value.size()) {
    fail("curve.value", "size " + std::to_string(c.value.size()),
         "must have as many samples as curve.mu (" + std::to_string(c.mu.size()) + ")");
  }
  if (c.mu.size() < 8) fail("curve.mu", "size " + std::to_string(c.mu.size()), "needs at least 8 samples");
  std::size_t positive = 0;
  for (std::size_t i = 0; i < c.mu.size(); ++i) {
    const std::string fm = "curve.mu[" + std::to_string(i) + "]";
    require_closed_range(fm, c.mu[i], -1.0, 1.0);
    if (i > 0 && !(c.mu[i] > c.mu[i - 1])) {
      fail(fm, c.mu[i], "must be strictly increasing (previous " + format_value(c.mu[i - 1]) + ")");
    }
    require_nonnegative("curve.value[" + std::to_string(i) + "]", c.value[i]);
    if (c.value[i] > 0.0) ++positive;
  }
  if (positive < 8) fail("curve.value", std::to_string(positive) + " positive", "needs at least 8 samples > 0");
}

FitResult fit_phase(const PhaseCurve& curve, const FitOptions& o) {
  validate(curve);
  if (!o.hg_draine && (o.lobes < 1 || o.lobes > kMaxLobes)) {
    fail("options.lobes", double(o.lobes), "must lie in [1, 4]");
  }
  if (o.starts < 1) fail("options.starts", double(o.starts), "must be >= 1");
  for (int c = 0; c < 3; ++c) require_nonnegative("options.sigma_s_total", o.sigma_s_total[c]);

  // Trapezoid weights in μ and the normalisation 2π ∫ value dμ.
  const std::size_t n = curve.mu.size();
  std::vector<double> tw(n, 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double h = 0.5 * (curve.mu[i + 1] - curve.mu[i]);
    tw[i] += h;
    tw[i + 1] += h;
  }
  double integral = 0.0;
  double first_moment = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    integral += tw[i] * curve.value[i];
    first_moment += tw[i] * curve.mu[i] * curve.value[i];
  }
  integral *= 2.0 * MEDIA_PI;
  first_moment *= 2.0 * MEDIA_PI;
  if (!(integral > 0.0) || !std::isfinite(integral)) {
    fail("curve.value", integral, "integral must be finite and > 0");
  }
  const double g_data = first_moment / integral;

  FitData data;
  double w_sum = 0.0;
  std::size_t used = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (curve.value[i] > 0.0) {
      w_sum += tw[i];
      ++used;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!(curve.value[i] > 0.0)) continue;
    data.mu.push_back(curve.mu[i]);
    data.log_p.push_back(std::log(curve.value[i] / integral));
    data.sqrt_w.push_back(std::sqrt(tw[i] * double(used) / w_sum));  // mean weight 1
  }

  FitResult res;
  Solved best;
  int usable = 0;
  if (o.hg_draine) {
    res.lobes = fit_hg_draine(data, o, g_data, best, usable);
  } else {
    switch (o.lobes) {
      case 1: res.lobes = fit_hg_mixture<1>(data, o, g_data, best, usable); break;
      case 2: res.lobes = fit_hg_mixture<2>(data, o, g_data, best, usable); break;
      case 3: res.lobes = fit_hg_mixture<3>(data, o, g_data, best, usable); break;
      default: res.lobes = fit_hg_mixture<4>(data, o, g_data, best, usable); break;
    }
  }
  if (res.lobes.empty()) throw std::runtime_error("fit_phase: no start produced a usable solution");
  res.cost = best.cost;
  res.starts_usable = usable;
  res.data_mean_cosine = g_data;

  double e2 = 0.0;
  for (std::size_t j = 0; j < data.mu.size(); ++j) {
    const double d = std::log(evaluate_fit(res, data.mu[j])) - data.log_p[j];
    e2 += data.sqrt_w[j] * data.sqrt_w[j] * d * d;
  }
  res.rms_log_error = std::sqrt(e2 / double(data.mu.size()));
  double g_fit = 0.0;
  for (const FitLobe& l : res.lobes) g_fit += l.weight * lobe_mean_cosine(l);
  res.mean_cosine_error = g_fit - g_data;
  auto rel = [&](std::size_t i) {
    const double p = curve.value[i] / integral;
    return p > 0.0 ? (evaluate_fit(res, curve.mu[i]) - p) / p : std::numeric_limits<double>::infinity();
  };
  res.forward_error = rel(n - 1);
  res.backward_error = rel(0);
  res.medium_json_fragment = make_fragment(res.lobes, o.sigma_s_total);
  return res;
}

double evaluate_fit(const FitResult& r, double mu) {
  double p = 0.0;
  for (const FitLobe& l : r.lobes) p += l.weight * lobe_phase(l, mu);
  return p;
}

std::vector<PhaseTerm> fitted_terms(const FitResult& r, const Rgb& sigma_s_total) {
  std::vector<PhaseTerm> terms;
  for (const FitLobe& l : r.lobes) {
    PhaseTerm t;
    t.phase = l.type == PhaseType::draine ? PhaseFunction::draine(l.g, l.alpha) : PhaseFunction::henyey_greenstein(l.g);
    t.sigma_s = l.weight * sigma_s_total;
    terms.push_back(t);
  }
  return terms;
}

}  // namespace media
