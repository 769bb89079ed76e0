// SPDX-License-Identifier: Apache-2.0
// polyvol.phase: the phase kernels of include/media/kernels/phase.h and phase_sampling.h,
// vectorised with py::vectorize (numpy broadcasting, float64 results), and media::PhaseSampler.
#include <cmath>
#include <set>

#include "common.h"
#include "media/kernels/phase_sampling.h"
#include "media/phase_sampler.h"

namespace pv {

namespace k = media::kernels;

namespace {

// Argument checks: cheap tests inline, the C++ message only on failure.
inline double check_mu(double mu) {
  if (!(mu >= -1.0 && mu <= 1.0)) media::fail("mu", mu, "must lie in [-1, 1]");
  return mu;
}
inline double check_u(double u, const char* field = "u") {
  if (!(u >= 0.0 && u <= 1.0)) media::fail(field, u, "must lie in [0, 1]");
  return u;
}
inline void check_phase(media::PhaseType t, const char* name, double g, double alpha, double d) {
  const bool ok_g = g > -1.0 && g < 1.0;
  const bool ok = t == media::PhaseType::draine ? ok_g && alpha >= 0.0 && alpha <= media::kMaxCoefficient
                  : t == media::PhaseType::jendersie_deon ? d > 0.0 && d <= 50.0
                                                           : ok_g;
  if (!ok) media::PhaseFunction::make(t, g, alpha, d).validate(name);
}

}  // namespace

media::PhaseFunction phase_from_kwargs(const std::string& kind, const py::kwargs& kw, const std::string& field) {
  const auto type = media::phase_type_from_string(kind);
  if (!type) {
    std::string names;
    for (const media::PhaseTypeInfo& r : media::phase_types()) names += (names.empty() ? "" : ", ") + std::string(r.name);
    media::fail(field + ".type", kind, "unknown phase type (" + names + ")");
  }
  // The keywords of this type's row: its scalar parameters, or the table's "mu" and "value".
  const media::PhaseTypeInfo& row = media::phase_type_info(*type);
  std::set<std::string> allowed;
  for (const media::PhaseParam& q : row.params) allowed.emplace(q.name);
  if (row.tabulated) allowed.insert({"mu", "value"});
  for (auto item : kw) {
    const std::string key = py::str(item.first);
    if (!allowed.count(key)) {
      throw py::type_error("phase type '" + kind + "' takes no parameter '" + key + "'");
    }
  }
  for (const std::string& key : allowed) {
    if (!kw.contains(key.c_str())) throw py::type_error("phase type '" + kind + "' needs the parameter '" + key + "'");
  }
  media::PhaseFunction p = media::PhaseFunction::make(*type);
  for (const media::PhaseParam& q : row.params) p.*q.member = kw[std::string(q.name).c_str()].cast<double>();
  if (row.tabulated) {
    darray mu = darray::ensure(kw["mu"]), val = darray::ensure(kw["value"]);
    if (!mu || !val || mu.ndim() != 1 || val.ndim() != 1) {
      throw py::type_error("tabulated: mu and value must be 1-d arrays of numbers");
    }
    std::vector<double> vm(mu.data(), mu.data() + mu.size()), vv(val.data(), val.data() + val.size());
    p.table = std::make_shared<media::TabulatedPhase>(vm, vv, field + ".table");
  }
  p.validate(field);
  return p;
}

void bind_phase(py::module_& m) {
  using media::PhaseType;
  // ---- values ---------------------------------------------------------------------------------
  m.def("isotropic", py::vectorize([](double mu) { return k::phase_isotropic(check_mu(mu)); }), py::arg("mu"),
        "Isotropic phase function p = 1/(4π) [1/sr].");
  m.def("rayleigh", py::vectorize([](double mu) { return k::phase_rayleigh(check_mu(mu)); }), py::arg("mu"),
        "Rayleigh phase function p = 3(1 + μ²)/(16π) [1/sr].");
  m.def("henyey_greenstein", py::vectorize([](double mu, double g) {
          check_phase(PhaseType::henyey_greenstein, "henyey_greenstein", g, 0, 0);
          return k::phase_hg(check_mu(mu), g);
        }),
        py::arg("mu"), py::arg("g"), "Henyey-Greenstein 1941: p = (1 − g²)/(4π(1 + g² − 2gμ)^{3/2}), |g| < 1.");
  m.def("cornette_shanks", py::vectorize([](double mu, double g) {
          check_phase(PhaseType::cornette_shanks, "cornette_shanks", g, 0, 0);
          return k::phase_cornette_shanks(check_mu(mu), g);
        }),
        py::arg("mu"), py::arg("g"),
        "Cornette & Shanks 1992: p = 3(1 − g²)(1 + μ²)/(8π(2 + g²)(1 + g² − 2gμ)^{3/2}), |g| < 1.");
  m.def("draine", py::vectorize([](double mu, double g, double alpha) {
          check_phase(PhaseType::draine, "draine", g, alpha, 0);
          return k::phase_draine(check_mu(mu), g, alpha);
        }),
        py::arg("mu"), py::arg("g"), py::arg("alpha"),
        "Draine 2003: p = HG(μ; g)(1 + αμ²)/(1 + α(1 + 2g²)/3), |g| < 1, α ≥ 0.");
  m.def("mie_hazy", py::vectorize([](double mu) { return k::phase_mie_hazy(check_mu(mu)); }), py::arg("mu"),
        "Mie-Hazy (Nishita et al. 1993, normalised): p = (1 + 9x⁸)/(8π), x = (1 + μ)/2.");
  m.def("mie_murky", py::vectorize([](double mu) { return k::phase_mie_murky(check_mu(mu)); }), py::arg("mu"),
        "Mie-Murky (normalised): p = (1 + 33x³²)/(8π), x = (1 + μ)/2.");
  m.def("jendersie_deon", py::vectorize([](double mu, double d) {
          check_phase(PhaseType::jendersie_deon, "jendersie_deon", 0, 0, d);
          return k::phase_jendersie_deon(check_mu(mu), d);
        }),
        py::arg("mu"), py::arg("diameter_um"),
        "Jendersie & d'Eon 2023 fog/cloud phase: (1 − w_D) HG(g_HG) + w_D Draine(g_D, α), parameters "
        "fitted to Lorenz-Mie water droplets of the given diameter, 0 < d ≤ 50 µm.");
  m.def("jendersie_deon_params", [](double d) {
          check_phase(PhaseType::jendersie_deon, "jendersie_deon", 0, 0, d);
          double ghg, gd, a, w;
          k::jendersie_deon_params(d, ghg, gd, a, w);
          return py::dict(py::arg("g_hg") = ghg, py::arg("g_d") = gd, py::arg("alpha") = a, py::arg("w_d") = w);
        },
        py::arg("diameter_um"), "The four fitted parameters {g_hg, g_d, alpha, w_d} of Jendersie-d'Eon 2023.");

  // ---- closed-form samplers (kernels/phase_sampling.h) ----------------------------------------
  m.def("sample_isotropic", py::vectorize([](double u) { return k::sample_isotropic(check_u(u)); }), py::arg("u"),
        "μ = 2u − 1 for u ∈ [0, 1] (density 2π p(μ) in μ).");
  m.def("sample_rayleigh", py::vectorize([](double u) { return k::sample_rayleigh(check_u(u)); }), py::arg("u"),
        "Inverse Rayleigh CDF (Cardano), u ∈ [0, 1] → μ.");
  m.def("sample_hg", py::vectorize([](double u, double g) {
          check_phase(PhaseType::henyey_greenstein, "sample_hg", g, 0, 0);
          return k::sample_hg(check_u(u), g);
        }),
        py::arg("u"), py::arg("g"), "Inverse HG CDF in the cancellation-free form (exact at g = 0).");
  m.def("cdf_hg", py::vectorize([](double mu, double g) {
          check_phase(PhaseType::henyey_greenstein, "cdf_hg", g, 0, 0);
          return k::cdf_hg(check_mu(mu), g);
        }),
        py::arg("mu"), py::arg("g"), "HG CDF in μ: 2π ∫_{-1}^{μ} p_HG dμ'.");
  m.def("sample_mie_hazy", py::vectorize([](double u) { return k::sample_mie_hazy(check_u(u)); }), py::arg("u"),
        "Inverse Mie-Hazy CDF (monotone Newton), u ∈ [0, 1] → μ.");
  m.def("sample_mie_murky", py::vectorize([](double u) { return k::sample_mie_murky(check_u(u)); }), py::arg("u"),
        "Inverse Mie-Murky CDF (monotone Newton), u ∈ [0, 1] → μ.");
  m.def("pdf_isotropic", py::vectorize([](double mu) { return k::pdf_isotropic(check_mu(mu)); }), py::arg("mu"),
        "Solid-angle pdf of sample_isotropic (= the phase function).");
  m.def("pdf_rayleigh", py::vectorize([](double mu) { return k::pdf_rayleigh(check_mu(mu)); }), py::arg("mu"),
        "Solid-angle pdf of sample_rayleigh (= the phase function).");
  m.def("pdf_hg", py::vectorize([](double mu, double g) {
          check_phase(PhaseType::henyey_greenstein, "pdf_hg", g, 0, 0);
          return k::pdf_hg(check_mu(mu), g);
        }),
        py::arg("mu"), py::arg("g"), "Solid-angle pdf of sample_hg (= the phase function).");
  m.def("pdf_mie_hazy", py::vectorize([](double mu) { return k::pdf_mie_hazy(check_mu(mu)); }), py::arg("mu"),
        "Solid-angle pdf of sample_mie_hazy (= the phase function).");
  m.def("pdf_mie_murky", py::vectorize([](double mu) { return k::pdf_mie_murky(check_mu(mu)); }), py::arg("mu"),
        "Solid-angle pdf of sample_mie_murky (= the phase function).");

  // ---- PhaseSampler (every type) --------------------------------------------------------------
  py::class_<media::PhaseSampler>(m, "PhaseSampler",
                                  "Importance sampler for any phase type (media/phase_sampler.h): closed forms for "
                                  "isotropic, Rayleigh, HG, Mie-Hazy/Murky and tabulated; a tabulated inverse in an "
                                  "HG-warped variable (`cells` cells, error O(cells⁻²)) for Cornette-Shanks, Draine "
                                  "and Jendersie-d'Eon.  pdf() is the density of the sampler's own distribution.")
      .def(py::init([](const std::string& kind, int cells, py::kwargs kw) {
             return media::PhaseSampler(phase_from_kwargs(kind, kw, "phase"), cells);
           }),
           py::arg("kind"), py::arg("cells") = 8192,
           "PhaseSampler(kind, cells=8192, **params): params as for PhaseTerm (g, alpha, diameter_um, mu/value).")
      .def("sample", py::vectorize([](media::PhaseSampler& s, double u, double u2) {
             return s.sample(check_u(u), check_u(u2, "u2"));
           }),
           py::arg("u"), py::arg("u2") = 0.5,
           "μ for uniforms u ∈ [0, 1]; jendersie_deon picks its component with u2 (others ignore it).")
      .def("pdf", py::vectorize([](media::PhaseSampler& s, double mu) { return s.pdf(check_mu(mu)); }),
           py::arg("mu"), "The sampler's density in solid angle [1/sr].")
      .def_property_readonly("kind", [](const media::PhaseSampler& s) { return std::string(media::to_string(s.phase().type)); });
}

}  // namespace pv
