// SPDX-License-Identifier: Apache-2.0
// polyvol-fit: fit a mixture of Henyey–Greenstein lobes (or HG + Draine) to a phase curve and write
// it as a polyvol medium.  The curve comes from a CSV file (theta_deg,value or mu,value; any
// normalisation) or from Lorenz–Mie theory for water droplets at 550 nm (media/mie/mie.h).

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_app.h"
#include "cli_common.h"
#include "atomic_write.h"
#include "cli_parse.h"
#include "media/artist.h"
#include "media/fit/fit.h"
#include "media/io/medium_json.h"
#include "media/mie/mie.h"
#include "media/io/phase_curve_csv.h"

namespace {

// Reads "theta_deg,value" or "mu,value" (header line first; blank lines and '#' comments skipped;
// the format, its checks and the file-size cap are media/io/phase_curve_csv.h's).
media::PhaseCurve read_csv(const std::string& path) {
  auto curve = media::load_phase_curve_csv(path);
  if (!curve) throw std::runtime_error(curve.error().message);
  return std::move(curve).value();
}

// Fails early (before a long fit) if `path` cannot be written (media::io::check_writable: a
// directory, a missing or read-only folder).  Leaves nothing behind.
void preflight_output(const std::string& option, const std::string& path) {
  if (path.empty()) return;
  if (auto w = media::io::check_writable(path); !w) throw std::runtime_error(option + ": " + w.error().message);
}

struct MieSpec {
  double diameter_um = 0.0;
  std::string distribution = "lognormal";  // lognormal | gamma
  double sigma_g = 1.0;                     // log-normal geometric std dev (1 = monodisperse)
  double v_eff = 0.1;                       // gamma effective variance
  double lambda_um = 0.55;
  std::vector<double> index;                // {n, k}; empty = water at lambda
};

// Droplets on a grid uniform in θ (which resolves the forward peak far better than a grid
// uniform in μ): monodisperse (log-normal with sigma_g == 1), a log-normal of median diameter d
// and geometric standard deviation sigma_g, or a gamma distribution of effective radius d/2 and
// effective variance v_eff (Hansen & Travis 1974); refractive index m = n − ik (default: water).
media::PhaseCurve mie_curve(const MieSpec& s, int angles) {
  const double diameter_um = s.diameter_um, sigma_g = s.sigma_g, lambda_um = s.lambda_um;
  if (!(diameter_um > 0.0) || !std::isfinite(diameter_um)) throw std::runtime_error("--mie-diameter must be > 0");
  if (!(sigma_g >= 1.0)) throw std::runtime_error("--mie-sigma-g must be >= 1");
  if (!(lambda_um > 0.0) || !std::isfinite(lambda_um)) throw std::runtime_error("--mie-wavelength must be > 0");
  if (s.distribution != "lognormal" && s.distribution != "gamma") {
    throw std::runtime_error("--mie-distribution must be lognormal or gamma, not '" + s.distribution + "'");
  }
  if (s.distribution == "gamma" && !(s.v_eff > 0.0 && s.v_eff < 0.5)) {
    throw std::runtime_error("--mie-veff must lie in (0, 0.5)");
  }
  media::mie::RefractiveIndex m = media::mie::water_refractive_index(lambda_um);
  if (!s.index.empty()) m = media::mie::RefractiveIndex{s.index[0], s.index[1]};
  media::PhaseCurve c;
  for (int i = 0; i < angles; ++i) {
    const double th = MEDIA_PI * double(angles - 1 - i) / double(angles - 1);
    c.mu.push_back(i == 0 ? -1.0 : (i == angles - 1 ? 1.0 : std::cos(th)));
  }
  if (s.distribution == "gamma") {
    const media::mie::Gamma d{0.5 * diameter_um, s.v_eff};
    c.value = media::mie::compute_polydisperse(d, m, lambda_um, 0.0, c.mu).phase;
  } else if (sigma_g == 1.0) {
    const double x = 2.0 * MEDIA_PI * (0.5 * diameter_um) / lambda_um;
    c.value = media::mie::compute_sphere(m, x, c.mu).phase;
  } else {
    const media::mie::LogNormal d{0.5 * diameter_um, sigma_g};
    c.value = media::mie::compute_polydisperse(d, m, lambda_um, 0.0, c.mu).phase;
  }
  return c;
}

// HG + Draine (--model hg-draine or --hg-draine) or K HG lobes; refuses a contradiction and a lobe
// count with HG + Draine (exactly one HG and one Draine term: the count would be ignored).
bool hg_draine_model(const std::string& model, bool draine_flag, bool model_given, bool lobes_given, int lobes) {
  if (model != "hg" && model != "hg-draine") throw std::runtime_error("--model must be hg or hg-draine, not '" + model + "'");
  if (draine_flag && model_given && model == "hg") throw std::runtime_error("--hg-draine contradicts --model hg");
  const bool hg_draine = draine_flag || model == "hg-draine";
  if (hg_draine && lobes_given) {
    throw std::runtime_error("--lobes " + std::to_string(lobes) +
                             " applies to --model hg only (hg-draine fits one HG and one Draine term)");
  }
  return hg_draine;
}

// σ_s of the written medium: --sigma-s as given (finite, ≥ 0, not all 0), else grey from the
// visibility, σ_s = 3.912 / V (media/artist.h; σ_a = 0, so σ_t = σ_s).
media::Rgb written_sigma_s(double visibility, const std::vector<double>& sigma_s) {
  if (sigma_s.empty()) return media::extinction_from_visibility(visibility);
  for (int c = 0; c < 3; ++c) {
    if (!(std::isfinite(sigma_s[std::size_t(c)]) && sigma_s[std::size_t(c)] >= 0.0)) {
      char v[64];
      std::snprintf(v, sizeof v, "%.17g", sigma_s[std::size_t(c)]);
      throw std::runtime_error(std::string("--sigma-s ") + "rgb"[c] + " = " + v + ": must be finite and >= 0");
    }
  }
  const media::Rgb s(sigma_s[0], sigma_s[1], sigma_s[2]);
  if (!(media::luminance(s) > 0.0)) throw std::runtime_error("--sigma-s: all channels are 0 (no medium)");
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  media::cli::App app{
      "polyvol-fit: fit K Henyey-Greenstein lobes (or HG + Draine) to a phase curve by least squares "
      "on log p weighted by solid angle (Ceres), and write the lobes as a polyvol medium. Input: a CSV "
      "with header 'theta_deg,value' or 'mu,value' (any normalisation), or Lorenz-Mie water droplets "
      "at 550 nm."};
  std::string csv, out, curve_out;
  MieSpec mie;
  std::string model = "hg";
  int angles = 721;
  int lobes = 2;
  int starts = 8;
  bool draine = false;
  bool robust = false;
  // The written medium's density: grey and non-absorbing, σ_s = σ_t = 3.912 / V (Koschmieder,
  // media/artist.h).  250 world units (250 m at metre units) is a light fog: a scene of tens of
  // units shows the medium and stays lit (σ_s = 1 per unit, V = 3.9, would hide it).
  constexpr double kDefaultVisibility = 250.0;
  double visibility = kDefaultVisibility;
  std::vector<double> sigma_s;
  auto& o_csv = app.option("--csv", csv, "phase curve CSV (theta_deg,value or mu,value)");
  auto& o_mie = app.option("--mie-diameter", mie.diameter_um,
                               "droplet diameter in um (Lorenz-Mie; median for lognormal, 2 r_eff for gamma)");
  app.option("--mie-distribution", mie.distribution, "size distribution: lognormal (default) or gamma");
  app.option("--mie-veff", mie.v_eff, "gamma effective variance (default 0.1)");
  app.option("--mie-wavelength", mie.lambda_um, "wavelength in um (default 0.55)");
  app.option("--mie-index", mie.index, "refractive index n k (m = n - ik; default water)").expected(2);
  app.option("--model", model, "hg (K lobes, default) or hg-draine");
  o_csv.excludes(o_mie);
  app.option("--mie-sigma-g", mie.sigma_g, "log-normal geometric std dev of the diameter (1 = monodisperse)");
  app.option("--mie-angles", angles, "Mie samples, uniform in theta").range(8, 100000);
  app.option("--lobes", lobes, "number of HG lobes K (1-4, default 2; --model hg only)").range(1, 4);
  app.flag("--hg-draine", draine, "fit (1-w) HG + w Draine instead of K HG lobes (= --model hg-draine)");
  app.option("--starts", starts, "multi-start count").range(1, 1000);
  app.flag("--robust", robust, "Cauchy loss (down-weights outliers such as Mie ripples)");
  auto& o_vis = app.option("--visibility", visibility,
                           "Koschmieder visibility of the written medium in world units (default 250): "
                           "sigma_s = 3.912/V per unit in every channel, no absorption")
                    .check(media::cli::positive_finite_error, "POSITIVE");
  auto& o_sigma = app.option("--sigma-s", sigma_s,
                             "total scattering coefficient r g b of the written medium, per world unit "
                             "(instead of --visibility; default 3.912/250 = 0.015648)")
                      .expected(3);
  o_vis.excludes(o_sigma);
  app.option("--out", out, "write the fitted medium JSON here");
  app.option("--curve-out", curve_out, "write mu,data,fit CSV here (data normalised)");
  if (const media::cli::ParseOutcome p = app.parse(argc, argv); p.kind != media::cli::ParseOutcome::Kind::run) {
    if (p.kind == media::cli::ParseOutcome::Kind::help) return p.exit_code;
    std::fprintf(stderr, "polyvol-fit: %s\n", media::cli::one_line(p.message).c_str());
    return 2;
  }
  try {
    if (csv.empty() && app.count("--mie-diameter") == 0) throw std::runtime_error("need --csv FILE or --mie-diameter UM");
    media::cli::refuse_same_file("--out", out, "--csv", csv);
    media::cli::refuse_same_file("--curve-out", curve_out, "--csv", csv);
    media::cli::refuse_same_file("--out", out, "--curve-out", curve_out);
    const bool hg_draine = hg_draine_model(model, draine, app.count("--model") != 0, app.count("--lobes") != 0, lobes);
    const media::Rgb sigma_s_total = written_sigma_s(visibility, sigma_s);
    preflight_output("--out", out);
    preflight_output("--curve-out", curve_out);
    const media::PhaseCurve curve = csv.empty() ? mie_curve(mie, angles) : read_csv(csv);
    media::FitOptions opt;
    opt.lobes = lobes;
    opt.hg_draine = hg_draine;
    opt.starts = starts;
    opt.robust = robust;
    opt.sigma_s_total = sigma_s_total;
    const media::FitResult r = media::fit_phase(curve, opt);

    std::printf("polyvol-fit: %zu samples, %s, data mean cosine %.6f\n", curve.mu.size(),
                csv.empty() ? "Lorenz-Mie droplets" : csv.c_str(), r.data_mean_cosine);
    std::printf("%-18s %12s %12s %12s\n", "term", "weight", "g", "alpha");
    for (const media::FitLobe& l : r.lobes) {
      std::printf("%-18s %12.6f %12.6f %12.6g\n", std::string(media::to_string(l.type)).c_str(), l.weight, l.g,
                  l.alpha);
    }
    std::printf("rms log error      %.6g\n", r.rms_log_error);
    std::printf("mean cosine error  %+.6g\n", r.mean_cosine_error);
    std::printf("forward error      %+.6g  (mu = %.6g)\n", r.forward_error, curve.mu.back());
    std::printf("backward error     %+.6g  (mu = %.6g)\n", r.backward_error, curve.mu.front());
    std::printf("usable starts      %d / %d\n", r.starts_usable, starts);
    std::printf("visibility         %.6g  (world units; sigma_s = %.6g %.6g %.6g per unit, no absorption)\n",
                media::visibility_from_extinction(sigma_s_total), sigma_s_total[0], sigma_s_total[1],
                sigma_s_total[2]);

    if (!out.empty()) {
      const media::Medium m(media::fitted_terms(r, opt.sigma_s_total), media::Rgb(0.0),
                            media::PhaseMode::physical, "fit");
      auto w = media::save_medium(m, out);
      if (!w) throw std::runtime_error(w.error().message);
      std::printf("wrote %s\n", out.c_str());
    }
    if (!curve_out.empty()) {
      std::ostringstream f;
      double integral = 0.0;
      for (std::size_t i = 0; i + 1 < curve.mu.size(); ++i) {
        integral += 0.5 * (curve.mu[i + 1] - curve.mu[i]) * (curve.value[i] + curve.value[i + 1]);
      }
      integral *= 2.0 * MEDIA_PI;
      f << "mu,data,fit\n";
      f.precision(17);
      for (std::size_t i = 0; i < curve.mu.size(); ++i) {
        f << curve.mu[i] << ',' << curve.value[i] / integral << ',' << media::evaluate_fit(r, curve.mu[i]) << '\n';
      }
      auto w = media::io::write_file_atomic(curve_out, f.str());  // whole or not at all
      if (!w) throw std::runtime_error(w.error().message);
      std::printf("wrote %s\n", curve_out.c_str());
    }
  } catch (const media::cli::Failure& f) {
    return media::cli::report("polyvol-fit", f);
  } catch (const std::exception& e) {
    return media::cli::report("polyvol-fit", {e.what()});
  }
  return 0;
}
