// SPDX-License-Identifier: Apache-2.0
// polyvol.PhaseTerm, polyvol.Medium and the presets (media/phase.h, medium.h, presets.h,
// media/io/medium_json.h).
#include <sstream>

#include "common.h"
#include "media/inscatter.h"
#include "media/medium.h"
#include "media/io/medium_json.h"
#include "media/presets.h"

namespace pv {

namespace {

// (..., 3) array of f(mu) for every μ.
template <class F>
py::array_t<double> rgb_of(const darray& mu, F&& f) {
  py::array_t<double> out(shape_plus(mu, 3));
  double* o = out.mutable_data();
  const double* x = mu.data();
  for (py::ssize_t i = 0; i < mu.size(); ++i) {
    const media::Rgb c = f(x[i]);
    for (int j = 0; j < 3; ++j) o[3 * i + j] = c[j];
  }
  return out;
}

double check_mu(double mu) {
  if (!(mu >= -1.0 && mu <= 1.0)) media::fail("mu", mu, "must lie in [-1, 1]");
  return mu;
}

py::dict term_params(const media::PhaseTerm& t) {
  const media::PhaseTypeInfo& row = media::phase_type_info(t.phase.type);
  py::dict d;
  for (const media::PhaseParam& q : row.params) d[py::str(std::string(q.name))] = t.phase.*q.member;
  if (row.tabulated) {
    const auto& mu = t.phase.table->mu();
    const auto& v = t.phase.table->raw_values();
    d["mu"] = py::array_t<double>(py::ssize_t(mu.size()), mu.data());
    d["value"] = py::array_t<double>(py::ssize_t(v.size()), v.data());
  }
  return d;
}

std::string term_repr(const media::PhaseTerm& t) {
  std::ostringstream s;
  s.precision(6);
  s << "PhaseTerm('" << media::to_string(t.phase.type) << "', sigma_s=(" << t.sigma_s.r << ", " << t.sigma_s.g
    << ", " << t.sigma_s.b << ")";
  for (const media::PhaseParam& q : media::phase_type_info(t.phase.type).params) {
    s << ", " << q.name << "=" << t.phase.*q.member;
  }
  s << ")";
  return s.str();
}

}  // namespace

void bind_medium(py::module_& m) {
  using media::Medium;
  using media::PhaseTerm;

  py::class_<PhaseTerm>(m, "PhaseTerm",
                        "One phase term of a medium: a shape (kind + parameters) and its per-channel scattering "
                        "coefficient σ_s [1/length].\n\n"
                        "PhaseTerm(kind, sigma_s, **params): kind is one of isotropic, rayleigh, henyey_greenstein "
                        "(g), cornette_shanks (g), draine (g, alpha), mie_hazy, mie_murky, jendersie_deon "
                        "(diameter_um), tabulated (mu, value); sigma_s is a number or (r, g, b).")
      .def(py::init([](const std::string& kind, py::object sigma_s, py::kwargs kw) {
             PhaseTerm t;
             t.phase = phase_from_kwargs(kind, kw, "term");
             t.sigma_s = to_rgb(sigma_s, "term.sigma_s");
             static const char* ch[3] = {"r", "g", "b"};
             for (int c = 0; c < 3; ++c) media::require_coefficient(std::string("term.sigma_s.") + ch[c], t.sigma_s[c]);
             return t;
           }),
           py::arg("kind"), py::arg("sigma_s"))
      .def_property_readonly("kind", [](const PhaseTerm& t) { return std::string(media::to_string(t.phase.type)); },
                             "The phase type name.")
      .def_property_readonly("sigma_s", [](const PhaseTerm& t) { return rgb_array(t.sigma_s); },
                             "Per-channel scattering coefficient (3,) [1/length].")
      .def_property_readonly("params", &term_params, "The shape parameters as a dict (g, alpha, diameter_um, mu/value).")
      .def_property_readonly("mean_cosine", [](const PhaseTerm& t) { return t.phase.mean_cosine(); },
                             "∫ μ p dΩ in closed form.")
      .def("phase", [](const PhaseTerm& t, const darray& mu) {
             py::array_t<double> out(std::vector<py::ssize_t>(mu.shape(), mu.shape() + mu.ndim()));
             for (py::ssize_t i = 0; i < mu.size(); ++i) out.mutable_data()[i] = t.phase.evaluate(check_mu(mu.data()[i]));
             return out;
           },
           py::arg("mu"), "The term's normalised phase function p(μ) [1/sr] (same shape as mu).")
      .def("__repr__", &term_repr);

  py::class_<Medium, std::shared_ptr<Medium>>(
      m, "Medium",
      "A homogeneous medium: phase terms plus per-channel absorption σ_a [1/length].\n"
      "σ_s = Σ σ_s,i, σ_t = σ_s + σ_a, p_c(μ) = Σ σ_s,i,c p_i(μ)/σ_s,c (docs/design.md §3).\n\n"
      "Medium(terms, absorption=0, mode='physical', name=''): mode 'gameworks' evaluates the original "
      "library's un-normalised shapes (isotropic, rayleigh, henyey_greenstein, mie_hazy, mie_murky only).")
      .def(py::init([](std::vector<PhaseTerm> terms, py::object absorption, const std::string& mode,
                       const std::string& name) {
             const auto pm = media::phase_mode_from_string(mode);
             if (!pm) media::fail("mode", mode, "must be \"physical\" or \"gameworks\"");
             return std::make_shared<Medium>(std::move(terms), to_rgb(absorption, "absorption"), *pm, name);
           }),
           py::arg("terms"), py::arg("absorption") = 0.0, py::arg("mode") = "physical", py::arg("name") = "")
      .def_static("preset", [](const std::string& name) {
                    auto p = media::presets::by_name(name);
                    if (!p) media::fail("preset", name, "unknown preset (known: " + media::presets::name_list() + ")");
                    return std::make_shared<Medium>(std::move(*p));
                  },
                  py::arg("name"), "A preset medium by name with its default parameters (metres).")
      .def_static("preset_names", &media::presets::names, "The names Medium.preset accepts.")
      .def_static("from_json", [](const std::string& text) { return std::make_shared<Medium>(media::medium_from_json(text)); },
                  py::arg("text"), "Parses a medium JSON document (schema in media/io/medium_json.h); ValidationError names the JSON path.")
      .def_static("load", [](const std::string& path) { return std::make_shared<Medium>(unwrap(media::load_medium(path))); },
                  py::arg("path"), "Reads a medium JSON file (OSError if unreadable, ValueError if invalid).")
      .def("save", [](const Medium& md, const std::string& path) { unwrap(media::save_medium(md, path)); },
           py::arg("path"), "Writes the medium as JSON (atomically: temporary file + rename).")
      .def("to_json", [](const Medium& md) { return media::to_json(md); }, "The medium as JSON text (exact round trip).")
      .def_property_readonly("terms", &Medium::terms, "The phase terms (list of PhaseTerm).")
      .def_property_readonly("absorption", [](const Medium& md) { return rgb_array(md.absorption()); }, "σ_a (3,) [1/length].")
      .def_property_readonly("sigma_s", [](const Medium& md) { return rgb_array(md.sigma_s()); }, "σ_s (3,) [1/length].")
      .def_property_readonly("sigma_t", [](const Medium& md) { return rgb_array(md.sigma_t()); }, "σ_t = σ_s + σ_a (3,) [1/length].")
      .def_property_readonly("albedo", [](const Medium& md) { return rgb_array(md.albedo()); }, "σ_s/σ_t per channel (0 where σ_t = 0).")
      .def_property_readonly("mean_cosine", [](const Medium& md) { return rgb_array(md.mean_cosine()); },
                             "Per-channel mean cosine Σ σ_s,i g_i / σ_s.")
      .def_property_readonly("mode", [](const Medium& md) { return std::string(media::to_string(md.mode())); })
      .def_property_readonly("name", &Medium::name)
      .def("phase", [](const Medium& md, const darray& mu) { return rgb_of(mu, [&](double x) { return md.phase(check_mu(x)); }); },
           py::arg("mu"), "Effective per-channel phase p_c(μ) [1/sr], shape mu.shape + (3,).")
      .def("sigma_s_phase", [](const Medium& md, const darray& mu) {
             return rgb_of(mu, [&](double x) { return md.sigma_s_phase(check_mu(x)); });
           },
           py::arg("mu"), "Σ_i σ_s,i,c p_i(μ) [1/(length·sr)], shape mu.shape + (3,).")
      .def("transmittance", [](const Medium& md, const darray& d) {
             return rgb_of(d, [&](double x) {
               media::require_nonnegative("distance", x);
               return media::transmittance(md, x);
             });
           },
           py::arg("distance"), "T = exp(−σ_t d) per channel, shape d.shape + (3,).")
      .def("__repr__", [](const Medium& md) {
        std::ostringstream s;
        s << "Medium(name='" << md.name() << "', terms=" << md.terms().size() << ", mode='" << media::to_string(md.mode())
          << "')";
        return s.str();
      })
      .def(py::pickle([](const Medium& md) { return media::to_json(md); },
                      [](const std::string& j) { return std::make_shared<Medium>(media::medium_from_json(j)); }));

  py::module_ pr = m.def_submodule("presets", "Preset media with physical provenance (media/presets.h).");
  pr.def("names", &media::presets::names, "Preset names.");
  pr.def("clear_air", [](double density_scale, double length_unit_m) {
           return std::make_shared<Medium>(media::presets::clear_air(density_scale, length_unit_m));
         },
         py::arg("density_scale") = 1.0, py::arg("length_unit_m") = 1.0,
         "Rayleigh air at density_scale × sea level (680/550/440 nm channels).");
  pr.def("haze", [](double v, double d, double lu) { return std::make_shared<Medium>(media::presets::haze(v, d, lu)); },
         py::arg("visibility_m") = 8000.0, py::arg("diameter_um") = 1.0, py::arg("length_unit_m") = 1.0,
         "Haze: Jendersie-d'Eon aerosol from Koschmieder visibility, albedo 0.9, plus Rayleigh air.");
  pr.def("haze_mie_hazy", [](double v, double lu) { return std::make_shared<Medium>(media::presets::haze_mie_hazy(v, lu)); },
         py::arg("visibility_m") = 8000.0, py::arg("length_unit_m") = 1.0, "Haze with the Mie-Hazy shape.");
  pr.def("fog", [](double v, double d, double lu) { return std::make_shared<Medium>(media::presets::fog(v, d, lu)); },
         py::arg("visibility_m") = 250.0, py::arg("diameter_um") = 10.0, py::arg("length_unit_m") = 1.0,
         "Fog: water droplets, Jendersie-d'Eon phase, extinction from visibility, no absorption.");
  pr.def("fog_mie_murky", [](double v, double lu) { return std::make_shared<Medium>(media::presets::fog_mie_murky(v, lu)); },
         py::arg("visibility_m") = 250.0, py::arg("length_unit_m") = 1.0, "Fog with the Mie-Murky shape.");
  pr.def("rayleigh_sea_level_per_m", py::vectorize(&media::presets::rayleigh_sea_level_per_m), py::arg("wavelength_nm"),
         "Rayleigh scattering coefficient of sea-level air, 1.24062e-6 λ[µm]⁻⁴ 1/m (Bruneton 2017).");
}

}  // namespace pv
