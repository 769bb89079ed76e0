// SPDX-License-Identifier: Apache-2.0
// polyvol.lut: media::MediumLut (media/tables/medium_lut.h), its file format (media/lut/lut_file.h) and error model.
#include <cstring>

#include "common.h"
#include "interrupt.h"
#include "media/tables/error_model.h"
#include "media/lut/lut_file.h"
#include "media/io/medium_json.h"
#include "media/tables/medium_lut.h"

namespace pv {

namespace {

media::LutPrecision precision_from(const std::string& s) {
  if (s == "f32") return media::LutPrecision::f32;
  if (s == "f16") return media::LutPrecision::f16;
  media::fail("precision", s, "must be \"f32\" or \"f16\"");
}

template <class F>
py::array_t<double> per_channel(const media::MediumLut& l, const darray& a, const darray& b, F&& f) {
  if (a.size() != b.size()) media::fail("coordinates", double(b.size()), "the two coordinate arrays must have equal size (broadcast first)");
  py::array_t<double> out(shape_plus(a, l.channels()));
  double* o = out.mutable_data();
  for (py::ssize_t i = 0; i < a.size(); ++i) f(a.data()[i], b.data()[i], o + i * l.channels());
  return out;
}

}  // namespace

void bind_lut(py::module_& m) {
  using media::MediumLut;
  py::class_<MediumLut, std::shared_ptr<MediumLut>>(
      m, "MediumLut",
      "The medium-only point/spot-light table (media/tables/medium_lut.h): R = T/F of the tail integral on the "
      "(x, z) ∈ [0, 1]² parameterisation of media/kernels/point_light.h; layers 0 (w = 1), 1 (sin ξ), "
      "2 (cos ξ); one channel per phase term.")
      .def_property_readonly("nx", &MediumLut::nx, "Texels along x (ξ).")
      .def_property_readonly("nz", &MediumLut::nz, "Texels along z (optical scale).")
      .def_property_readonly("layers", &MediumLut::layers, "1 (point lights) or 3 (also spotlight sin/cos layers).")
      .def_property_readonly("channels", &MediumLut::channels, "One per phase term of the medium.")
      .def_property_readonly("precision", [](const MediumLut& l) { return std::string(media::to_string(l.precision())); })
      .def_property_readonly("medium", [](const MediumLut& l) { return std::make_shared<media::Medium>(l.medium()); },
                             "A copy of the table's medium.")
      .def_property_readonly("peak_width", &MediumLut::peak_width, "The map's forward peak width w.")
      .def_property_readonly("back_peak_width", &MediumLut::back_peak_width, "The map's backward peak width w_b.")
      .def_property_readonly(
          "data",
          [](py::object self) {
            const MediumLut& l = self.cast<const MediumLut&>();
            const std::vector<py::ssize_t> shape{l.layers(), l.nz(), l.nx(), l.channels()};
            py::array_t<float> a(shape, l.data().data(), self);  // a view kept alive by the table
            a.attr("setflags")(py::arg("write") = false);
            return a;
          },
          "Read-only float32 view of the texels, shape (layers, nz, nx, channels).")
      .def("sample", [](const MediumLut& l, int layer, const darray& s, const darray& t) {
             return per_channel(l, s, t, [&](double a, double b, double* o) { l.sample(layer, a, b, o); });
           },
           py::arg("layer"), py::arg("s"), py::arg("t"),
           "CPU texture(): bilinear, clamp-to-edge (±inf included), texel centres at (i + 0.5)/n; shape s.shape + "
           "(channels,).  ValidationError for NaN or a layer outside [0, layers).")
      .def("lookup", [](const MediumLut& l, int layer, const darray& x, const darray& z) {
             return per_channel(l, x, z, [&](double a, double b, double* o) { l.lookup(layer, a, b, o); });
           },
           py::arg("layer"), py::arg("x"), py::arg("z"),
           "R_layer at unit-range (x, z); shape x.shape + (channels,); clamped and refused as sample().")
      .def("y_from_x", py::vectorize([](MediumLut& l, double x) { return l.y_from_x(x); }), py::arg("x"),
           "y = tan ξ + sec ξ at unit-range x (inverse of the x map).")
      .def("measure_error", [](const MediumLut& l, int samples, std::uint64_t seed, int threads) {
             py::gil_scoped_release nogil;
             return media::measure_point_lut_error(l, samples, seed, threads);
           },
           py::arg("samples") = 1000, py::arg("seed") = media::lut_error_seed, py::arg("threads") = 0,
           "Max relative error of inscatter_point vs the reference over random rays (media/tables/error_model.h).")
      .def("__repr__", [](const MediumLut& l) {
        return "MediumLut(nx=" + std::to_string(l.nx()) + ", nz=" + std::to_string(l.nz()) + ", layers=" +
               std::to_string(l.layers()) + ", channels=" + std::to_string(l.channels()) + ", precision='" +
               std::string(media::to_string(l.precision())) + "')";
      });

  m.def("build",
        [](const media::Medium& md, int nx, int nz, const std::string& precision, bool spot_layers, int threads,
           py::object progress) {
          media::LutOptions o;
          o.nx = nx;
          o.nz = nz;
          o.precision = precision_from(precision);
          o.spot_layers = spot_layers;
          o.threads = threads;
          if (!progress.is_none()) {
            if (!PyCallable_Check(progress.ptr())) {
              throw py::type_error("progress must be callable or None, not " + py::repr(progress).cast<std::string>());
            }
            o.progress = [progress](double f) {  // on the build's thread (interrupt.h)
              py::gil_scoped_acquire gil;
              progress(f);
            };
          }
          MediumLut::check_build(md, o);  // the limits, before a thread is started
          return interruptible([&](const media::Cancel& cancel) {
            o.cancel = &cancel;
            return std::make_shared<MediumLut>(MediumLut::build(md, o));
          });
        },
        py::arg("medium"), py::arg("nx"), py::arg("nz"), py::arg("precision") = "f32", py::arg("spot_layers") = true,
        py::arg("threads") = 0, py::arg("progress") = py::none(), "media::MediumLut::build (see polyvol.lut.build).");

  m.def("from_arrays",
        [](const media::Medium& md, const py::array_t<float, py::array::c_style | py::array::forcecast>& data,
           const std::string& precision) {
          if (data.ndim() != 4) media::fail("data.ndim", double(data.ndim()), "must be 4: (layers, nz, nx, channels)");
          if (data.shape(3) != py::ssize_t(md.terms().size())) {
            media::fail("data.shape[3]", double(data.shape(3)), "must equal the medium's term count " + std::to_string(md.terms().size()));
          }
          std::vector<float> v(data.data(), data.data() + data.size());
          return std::make_shared<MediumLut>(md, int(data.shape(2)), int(data.shape(1)), int(data.shape(0)),
                                             precision_from(precision), std::move(v));
        },
        py::arg("medium"), py::arg("data"), py::arg("precision") = "f32",
        "Adopts texels of shape (layers, nz, nx, channels) for `medium` (validated).");

  m.def("load", [](const std::string& path) {
          media::LoadedLut l = unwrap(media::load_lut(path));
          py::dict info;
          info["error_bound"] = l.info.error_bound;
          info["error_samples"] = l.info.error_samples;
          return py::make_tuple(std::make_shared<MediumLut>(std::move(l.lut)), info);
        },
        py::arg("path"),
        "Reads a LUT file (OpenEXR, media/lut/lut_file.h) → (MediumLut, {'error_bound', 'error_samples'}).  OSError for "
        "unreadable files, ValueError for invalid ones.");
  m.def("save", [](const MediumLut& l, const std::string& path, double error_bound, int error_samples) {
          media::LutFileInfo info;
          info.error_bound = error_bound;
          info.error_samples = error_samples;
          media::require_nonnegative("error_bound", error_bound);
          if (error_samples < 0) media::fail("error_samples", double(error_samples), "must be >= 0");
          unwrap(media::save_lut(l, path, info));
        },
        py::arg("lut"), py::arg("path"), py::arg("error_bound") = 0.0, py::arg("error_samples") = 0,
        "Writes a LUT file atomically (OSError / ValueError on failure).");
  m.attr("format_version") = media::lut_format_version;
  m.attr("parameterisation") = std::string(media::lut_parameterisation);
  m.attr("error_seed") = media::lut_error_seed;
  m.attr("default_size") = py::make_tuple(media::lut_default_nx, media::lut_default_nz);
}

}  // namespace pv
