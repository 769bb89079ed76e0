// SPDX-License-Identifier: Apache-2.0
// polyvol.fit: phase-function fitting (include/media/fit/fit.h), present when polyvol::fit (Ceres) is
// built; otherwise polyvol.fit.available is False and fit_phase raises NotImplementedError.
#include "common.h"
#include "interrupt.h"

#ifdef POLYVOL_HAVE_FIT
#include "media/fit/fit.h"
#include "media/medium.h"
#endif

namespace pv {

void bind_fit(py::module_& m) {
#ifdef POLYVOL_HAVE_FIT
  m.attr("available") = true;
  py::class_<media::FitLobe>(m, "FitLobe", "One fitted lobe: type (henyey_greenstein | draine), weight, g, alpha.")
      .def_property_readonly("type", [](const media::FitLobe& l) { return std::string(media::to_string(l.type)); })
      .def_readonly("weight", &media::FitLobe::weight)
      .def_readonly("g", &media::FitLobe::g)
      .def_readonly("alpha", &media::FitLobe::alpha)
      .def("__repr__", [](const media::FitLobe& l) {
        return "FitLobe(type='" + std::string(media::to_string(l.type)) + "', weight=" + media::format_value(l.weight) +
               ", g=" + media::format_value(l.g) + ", alpha=" + media::format_value(l.alpha) + ")";
      });
  py::class_<media::FitResult>(m, "FitResult", "The result of fit_phase (media/fit/fit.h documents every field).")
      .def_readonly("lobes", &media::FitResult::lobes, "Fitted lobes (HG by decreasing g; HG + Draine: HG first).")
      .def_readonly("rms_log_error", &media::FitResult::rms_log_error, "sqrt(Σ w Δ² / Σ w), Δ = ln p_fit − ln p_data.")
      .def_readonly("mean_cosine_error", &media::FitResult::mean_cosine_error, "g_fit − g_data.")
      .def_readonly("forward_error", &media::FitResult::forward_error, "Relative error at the largest μ.")
      .def_readonly("backward_error", &media::FitResult::backward_error, "Relative error at the smallest μ.")
      .def_readonly("data_mean_cosine", &media::FitResult::data_mean_cosine, "g of the normalised data (trapezoid).")
      .def_readonly("cost", &media::FitResult::cost, "Final Ceres cost of the winning start.")
      .def_readonly("starts_usable", &media::FitResult::starts_usable, "Starts Ceres reported usable.")
      .def_readonly("medium_json_fragment", &media::FitResult::medium_json_fragment, "The lobes as a JSON terms array.")
      .def("evaluate", py::vectorize([](media::FitResult& r, double mu) {
             if (!(mu >= -1.0 && mu <= 1.0)) media::fail("mu", mu, "must lie in [-1, 1]");
             return media::evaluate_fit(r, mu);
           }),
           py::arg("mu"), "p_fit(μ) [1/sr], normalised.")
      .def("terms", [](const media::FitResult& r, py::object sigma_s_total) {
             return media::fitted_terms(r, to_rgb(sigma_s_total, "sigma_s_total"));
           },
           py::arg("sigma_s_total") = 1.0, "The lobes as PhaseTerms with σ_s,i = weight_i × sigma_s_total.")
      .def("__repr__", [](const media::FitResult& r) {
        return "FitResult(lobes=" + std::to_string(r.lobes.size()) + ", rms_log_error=" + media::format_value(r.rms_log_error) + ")";
      });
  m.def("fit_phase",
        [](const darray& mu, const darray& value, int lobes, bool hg_draine, int starts, bool robust,
           py::object sigma_s_total) {
          if (mu.ndim() != 1 || value.ndim() != 1) media::fail("curve.mu.ndim", double(mu.ndim()), "mu and value must be 1-d");
          media::PhaseCurve c;
          c.mu.assign(mu.data(), mu.data() + mu.size());
          c.value.assign(value.data(), value.data() + value.size());
          media::FitOptions o;
          o.lobes = lobes;
          o.hg_draine = hg_draine;
          o.starts = starts;
          o.robust = robust;
          o.sigma_s_total = to_rgb(sigma_s_total, "options.sigma_s_total");
          return interruptible([&](const media::Cancel& cancel) {
            o.cancel = &cancel;
            return media::fit_phase(c, o);
          });
        },
        py::arg("mu"), py::arg("value"), py::arg("lobes") = 2, py::arg("hg_draine") = false, py::arg("starts") = 8,
        py::arg("robust") = false, py::arg("sigma_s_total") = 1.0,
        "Fits K HG lobes (or HG + Draine) to a curve p(μ) in any normalisation (media/fit/fit.h).");
  m.def("validate_curve", [](const darray& mu, const darray& value) {
          media::PhaseCurve c;
          c.mu.assign(mu.data(), mu.data() + mu.size());
          c.value.assign(value.data(), value.data() + value.size());
          media::validate(c);
        },
        py::arg("mu"), py::arg("value"), "Raises ValidationError if the curve is not fittable.");
#else
  m.attr("available") = false;
  m.def("fit_phase", [](py::args, py::kwargs) -> py::object {
    throw py::value_error("polyvol was built without polyvol::fit (POLYVOL_FIT=OFF or Ceres missing)");
  });
#endif
}

}  // namespace pv
