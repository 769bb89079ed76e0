// SPDX-License-Identifier: Apache-2.0
// polyvol.mie: the Lorenz–Mie solver, size distributions, polydisperse and RGB media, water index
// (include/media/mie/mie.h).  Refractive indices are passed as n, k (m = n − i k, k ≥ 0 absorbing).
#include <complex>

#include "common.h"
#include "media/mie/mie.h"

namespace pv {

namespace mie = media::mie;

namespace {

std::vector<double> vec_of(const darray& a) { return {a.data(), a.data() + a.size()}; }

py::array_t<double> arr(const std::vector<double>& v) { return py::array_t<double>(py::ssize_t(v.size()), v.data()); }
py::array_t<std::complex<double>> carr(const std::vector<std::complex<double>>& v) {
  return py::array_t<std::complex<double>>(py::ssize_t(v.size()), v.data());
}

mie::RgbBands bands_from(py::object b) {
  if (py::isinstance<py::str>(b)) {
    const std::string s = b.cast<std::string>();
    if (s == "default") return mie::default_rgb_bands();
    if (s == "single") return mie::single_wavelength_bands();
    media::fail("bands", s, "must be \"default\", \"single\" or three (wavelengths_um, weights) pairs");
  }
  const auto seq = b.cast<std::vector<py::object>>();
  if (seq.size() != 3) media::fail("bands", double(seq.size()), "needs exactly three channels (R, G, B)");
  mie::RgbBands out;
  for (std::size_t c = 0; c < 3; ++c) {
    const auto pair = seq[c].cast<std::vector<py::object>>();
    if (pair.size() != 2) media::fail("bands[" + std::to_string(c) + "]", double(pair.size()), "must be (wavelengths_um, weights)");
    out.channels[c].wavelengths_um = vec_of(darray::ensure(pair[0]));
    out.channels[c].weights = vec_of(darray::ensure(pair[1]));
  }
  return out;
}

}  // namespace

void bind_mie(py::module_& m) {
  m.attr("max_size_parameter") = mie::kMaxSizeParameter;
  m.attr("min_size_parameter") = mie::kMinSizeParameter;

  py::class_<mie::RefractiveIndex>(m, "RefractiveIndex", "m = n − i k relative to the surrounding medium (k ≥ 0 absorbs).")
      .def(py::init([](double n, double k) { return mie::RefractiveIndex{n, k}; }), py::arg("n"), py::arg("k") = 0.0)
      .def_readwrite("n", &mie::RefractiveIndex::n)
      .def_readwrite("k", &mie::RefractiveIndex::k)
      .def_property_readonly("value", &mie::RefractiveIndex::value, "The complex index n − i k.")
      .def("__repr__", [](const mie::RefractiveIndex& r) {
        return "RefractiveIndex(n=" + media::format_value(r.n) + ", k=" + media::format_value(r.k) + ")";
      });

  m.def("series_terms", py::vectorize([](double x) { return double(mie::series_terms(x)); }), py::arg("x"),
        "The series term count N = floor(x + 7 x^(1/3) + 5) for size parameter x (media/mie/mie.h).");
  m.def("_efficiencies_batch", [](const darray& x, const darray& n, const darray& k) {
          const py::ssize_t N = x.size();
          require_size(n, N, 1, "n");
          require_size(k, N, 1, "k");
          py::array_t<double> out(std::vector<py::ssize_t>{N, 6});
          double* o = out.mutable_data();
          py::gil_scoped_release nogil;
          for (py::ssize_t i = 0; i < N; ++i) {
            const mie::Efficiencies e = mie::compute_efficiencies({n.data()[i], k.data()[i]}, x.data()[i]);
            const double v[6] = {e.q_ext, e.q_sca, e.q_abs, e.q_back, e.g, double(e.n_terms)};
            for (int j = 0; j < 6; ++j) o[6 * i + j] = v[j];
          }
          return out;
        },
        py::arg("x"), py::arg("n"), py::arg("k"), "Flat batch of compute_efficiencies → (N, 6): q_ext, q_sca, q_abs, q_back, g, n_terms.");
  m.def("coefficients", [](double x, double n, double k, std::size_t n_terms) {
          const mie::Coefficients c = mie::compute_coefficients({n, k}, x, n_terms);
          return py::make_tuple(carr(c.a), carr(c.b), arr(c.absorption));
        },
        py::arg("x"), py::arg("n"), py::arg("k") = 0.0, py::arg("n_terms") = 0,
        "Mie coefficients (a_n, b_n, absorption_n), n = 1…N at index n − 1, in the n − ik convention.");
  m.def("sphere", [](double x, double n, double k, const darray& mu) {
          mie::SphereScattering s;
          {
            const std::vector<double> v = vec_of(mu);
            py::gil_scoped_release nogil;
            s = mie::compute_sphere({n, k}, x, v);
          }
          py::dict d;
          d["q_ext"] = s.q.q_ext;
          d["q_sca"] = s.q.q_sca;
          d["q_abs"] = s.q.q_abs;
          d["q_back"] = s.q.q_back;
          d["g"] = s.q.g;
          d["n_terms"] = s.q.n_terms;
          d["mu"] = arr(s.mu);
          d["s1"] = carr(s.s1);
          d["s2"] = carr(s.s2);
          d["s11"] = arr(s.s11);
          d["phase"] = arr(s.phase);
          return d;
        },
        py::arg("x"), py::arg("n"), py::arg("k"), py::arg("mu"),
        "One sphere: efficiencies, g, amplitudes S1, S2, S11 and the normalised phase p(μ) [1/sr] at 1-d mu.");

  py::class_<mie::LogNormal>(m, "LogNormal",
                             "Log-normal number distribution: median radius r_g (µm) > 0, geometric std σ_g > 1.")
      .def(py::init([](double r, double s) { return mie::LogNormal{r, s}; }), py::arg("median_radius_um") = 1.0,
           py::arg("geometric_std_dev") = 1.5)
      .def_readwrite("median_radius_um", &mie::LogNormal::median_radius_um)
      .def_readwrite("geometric_std_dev", &mie::LogNormal::geometric_std_dev)
      .def("__repr__", [](const mie::LogNormal& d) {
        return "LogNormal(median_radius_um=" + media::format_value(d.median_radius_um) +
               ", geometric_std_dev=" + media::format_value(d.geometric_std_dev) + ")";
      });
  py::class_<mie::Gamma>(m, "Gamma",
                         "Gamma distribution (Hansen & Travis 1974): r_eff (µm) > 0, v_eff ∈ (0, 0.5).")
      .def(py::init([](double a, double b) { return mie::Gamma{a, b}; }), py::arg("effective_radius_um") = 10.0,
           py::arg("effective_variance") = 0.1)
      .def_readwrite("effective_radius_um", &mie::Gamma::effective_radius_um)
      .def_readwrite("effective_variance", &mie::Gamma::effective_variance)
      .def("__repr__", [](const mie::Gamma& d) {
        return "Gamma(effective_radius_um=" + media::format_value(d.effective_radius_um) +
               ", effective_variance=" + media::format_value(d.effective_variance) + ")";
      });

  py::class_<mie::QuadratureOptions>(m, "QuadratureOptions", "Radius quadrature options (see media/mie/mie.h).")
      .def(py::init([](double tail_mass, double max_dx, double resolve_threshold, std::size_t max_nodes) {
             return mie::QuadratureOptions{tail_mass, max_dx, resolve_threshold, max_nodes};
           }),
           py::arg("tail_mass") = 1e-12, py::arg("max_dx") = 0.1, py::arg("resolve_threshold") = 1e-6,
           py::arg("max_nodes") = 200000)
      .def_readwrite("tail_mass", &mie::QuadratureOptions::tail_mass)
      .def_readwrite("max_dx", &mie::QuadratureOptions::max_dx)
      .def_readwrite("resolve_threshold", &mie::QuadratureOptions::resolve_threshold)
      .def_readwrite("max_nodes", &mie::QuadratureOptions::max_nodes);

  m.def("number_density_pdf", py::vectorize([](mie::SizeDistribution& d, double r) { return mie::number_density_pdf(d, r); }),
        py::arg("distribution"), py::arg("radius_um"), "n(r) [1/µm], ∫ n dr = 1.");
  m.def("effective_radius", &mie::effective_radius, py::arg("distribution"), "r_eff = <r³>/<r²> [µm] (closed form).");
  m.def("effective_variance", &mie::effective_variance, py::arg("distribution"), "v_eff (closed form).");
  m.def("radius_quadrature", [](const mie::SizeDistribution& d, double wl, const mie::QuadratureOptions& o) {
          const auto nodes = mie::radius_quadrature(d, wl, o);
          py::array_t<double> r(py::ssize_t(nodes.size())), w(py::ssize_t(nodes.size()));
          for (std::size_t i = 0; i < nodes.size(); ++i) {
            r.mutable_data()[i] = nodes[i].radius_um;
            w.mutable_data()[i] = nodes[i].weight;
          }
          return py::make_tuple(r, w);
        },
        py::arg("distribution"), py::arg("wavelength_um"), py::arg("options") = mie::QuadratureOptions{},
        "Nodes and weights (radius_um, weight) with ∫ f n dr ≈ Σ w f(r).");
  m.def("polydisperse", [](const mie::SizeDistribution& d, double n, double k, double wl, double number_density,
                           const darray& mu, const mie::QuadratureOptions& o) {
          mie::BulkScattering b;
          {
            const std::vector<double> v = vec_of(mu);
            py::gil_scoped_release nogil;
            b = mie::compute_polydisperse(d, {n, k}, wl, number_density, v, o);
          }
          py::dict r;
          r["wavelength_um"] = b.wavelength_um;
          r["c_ext_um2"] = b.c_ext_um2;
          r["c_sca_um2"] = b.c_sca_um2;
          r["c_abs_um2"] = b.c_abs_um2;
          r["sigma_s"] = b.sigma_s;
          r["sigma_a"] = b.sigma_a;
          r["sigma_t"] = b.sigma_t;
          r["g"] = b.g;
          r["mu"] = arr(b.mu);
          r["phase"] = arr(b.phase);
          r["n_nodes"] = b.n_nodes;
          return r;
        },
        py::arg("distribution"), py::arg("n"), py::arg("k"), py::arg("wavelength_um"), py::arg("number_density_per_m3"),
        py::arg("mu"), py::arg("options") = mie::QuadratureOptions{},
        "Size-averaged cross sections [µm²], coefficients [1/m], g and phase p(μ) [1/sr] at one wavelength.");
  m.def("rgb", [](const mie::SizeDistribution& d, py::object index, double number_density, const darray& mu,
                  py::object bands, const mie::QuadratureOptions& o) {
          std::function<mie::RefractiveIndex(double)> f;
          if (index.is_none()) {
            f = &mie::water_refractive_index;
          } else if (py::isinstance<mie::RefractiveIndex>(index)) {
            const auto r = index.cast<mie::RefractiveIndex>();
            f = [r](double) { return r; };
          } else if (PyCallable_Check(index.ptr())) {
            f = [index](double wl) {
              py::object r = index(wl);
              if (py::isinstance<mie::RefractiveIndex>(r)) return r.cast<mie::RefractiveIndex>();
              const std::complex<double> c = r.cast<std::complex<double>>();
              return mie::RefractiveIndex{c.real(), -c.imag()};
            };
          } else {
            const std::complex<double> c = index.cast<std::complex<double>>();
            f = [c](double) { return mie::RefractiveIndex{c.real(), -c.imag()}; };
          }
          const mie::RgbScattering s = mie::compute_rgb(d, f, number_density, vec_of(mu), bands_from(bands), o);
          py::dict r;
          r["sigma_s"] = arr({s.sigma_s.begin(), s.sigma_s.end()});
          r["sigma_a"] = arr({s.sigma_a.begin(), s.sigma_a.end()});
          r["g"] = arr({s.g.begin(), s.g.end()});
          r["mu"] = arr(s.mu);
          py::array_t<double> ph(std::vector<py::ssize_t>{3, py::ssize_t(s.mu.size())});
          for (std::size_t c = 0; c < 3; ++c) {
            std::copy(s.phase[c].begin(), s.phase[c].end(), ph.mutable_data() + c * s.mu.size());
          }
          r["phase"] = ph;
          return r;
        },
        py::arg("distribution"), py::arg("index") = py::none(), py::arg("number_density_per_m3") = 1e8,
        py::arg("mu") = std::vector<double>{-1.0, 0.0, 1.0}, py::arg("bands") = "default",
        py::arg("options") = mie::QuadratureOptions{}, "Internal: media::mie::compute_rgb (see polyvol.mie.rgb).");
  m.def("water_refractive_index", py::vectorize([](double wl) {
          const mie::RefractiveIndex r = mie::water_refractive_index(wl);
          return std::complex<double>(r.n, -r.k);
        }),
        py::arg("wavelength_um"), "Water relative to air at λ (µm, 0.25–1.0) as n − i k.");
}

}  // namespace pv
