// SPDX-License-Identifier: Apache-2.0
// polyvol._polyvol: the compiled half of `import polyvol` (the Python package wraps it).
#include <memory>
#include <string_view>

#include "common.h"
#include "media/version.h"

namespace pv {

#ifdef POLYVOL_HAVE_RENDER
void bind_render(py::module_& m);  // bind_render.cpp (built with the Vulkan scene renderer)
#endif

namespace {
PyObject* g_validation_error = nullptr;  // polyvol.ValidationError (owned by the module)
}

media::Rgb to_rgb(const py::handle& obj, const std::string& field) {
  if (py::isinstance<py::float_>(obj) || py::isinstance<py::int_>(obj)) {
    return media::Rgb(obj.cast<double>());
  }
  darray a;
  try {
    a = darray::ensure(obj);
  } catch (const py::error_already_set&) {
    a = darray();
  }
  if (!a) media::fail(field, std::string(py::str(py::type::of(obj).attr("__name__"))), "must be a number or 3 numbers");
  if (a.ndim() == 0) return media::Rgb(*a.data());
  if (a.ndim() != 1 || a.size() != 3) {
    media::fail(field, std::to_string(a.size()) + " values", "must be a number or 3 numbers (r, g, b)");
  }
  return {a.data()[0], a.data()[1], a.data()[2]};
}

py::array_t<double> rgb_array(const media::Rgb& c) {
  py::array_t<double> a(3);
  double* p = a.mutable_data();
  for (int i = 0; i < 3; ++i) p[i] = c[i];
  return a;
}

void raise_error(const media::Error& e) {
  switch (e.code) {
    case media::ErrorCode::io_open:
    case media::ErrorCode::io_read:
    case media::ErrorCode::io_write: PyErr_SetString(PyExc_OSError, e.message.c_str()); break;
    case media::ErrorCode::unsupported: PyErr_SetString(PyExc_NotImplementedError, e.message.c_str()); break;
    case media::ErrorCode::vulkan: PyErr_SetString(PyExc_RuntimeError, e.message.c_str()); break;
    default: PyErr_SetString(PyExc_ValueError, e.message.c_str()); break;
  }
  throw py::error_already_set();
}

}  // namespace pv

PYBIND11_MODULE(_polyvol, m) {
  namespace py = pybind11;
  m.doc() = "polyvol's compiled core (use the `polyvol` package, which wraps and documents it).";
  m.attr("__version__") = POLYVOL_VERSION_STRING;  // the CMake project's version (media/version.h)

  pv::g_validation_error = PyErr_NewExceptionWithDoc(
      "polyvol.ValidationError",
      "An invalid parameter (media::ValidationError): a ValueError whose message names the field and\n"
      "the value; .field and .value hold them separately.",
      PyExc_ValueError, nullptr);
  m.add_object("ValidationError", py::handle(pv::g_validation_error));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const media::ValidationError& e) {
      py::object exc = py::reinterpret_steal<py::object>(
          PyObject_CallFunction(pv::g_validation_error, "s", e.what()));
      if (!exc) return;  // the call set an error already
      exc.attr("field") = py::str(e.field());
      exc.attr("value") = py::str(e.value());
      PyErr_SetObject(pv::g_validation_error, exc.ptr());
    } catch (const std::runtime_error& e) {
      // py::vectorize reports non-broadcastable shapes as runtime_error; numpy says ValueError.
      if (std::string_view(e.what()).rfind("pybind11::vectorize", 0) == 0) {
        PyErr_SetString(PyExc_ValueError, (std::string("shape mismatch: ") + e.what()).c_str());
        return;
      }
      throw;
    }
  });

  py::module_ phase = m.def_submodule("phase", "Phase functions, samplers and pdfs.");
  pv::bind_phase(phase);
  pv::bind_medium(m);
  pv::bind_inscatter(m);
  py::module_ lut = m.def_submodule("lut", "The medium-only point/spot-light table.");
  pv::bind_lut(lut);
  py::module_ mie = m.def_submodule("mie", "Lorenz-Mie scattering (include/media/mie/mie.h).");
  pv::bind_mie(mie);
  py::module_ fit = m.def_submodule("fit", "Phase-function fitting (include/media/fit/fit.h).");
  pv::bind_fit(fit);
#ifdef POLYVOL_HAVE_RENDER
  pv::bind_render(m);
#endif
}
