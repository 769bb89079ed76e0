// SPDX-License-Identifier: Apache-2.0
// Shared helpers of the polyvol extension module: array conversion, Rgb ⇄ numpy, error mapping.
//
// Conventions of the bindings (python_bindings/README.md):
//  - every array argument is converted to a C-contiguous float64 array (lists, scalars, float32
//    and 0-d arrays are accepted: pybind11's forcecast); broadcasting between several arrays is
//    done either by py::vectorize (elementwise kernels) or by the Python layer, which hands flat
//    arrays to the *_batch functions here;
//  - media::ValidationError becomes polyvol.ValidationError (a ValueError subclass carrying
//    .field and .value); media::Result errors become OSError (I/O) or ValueError (data).
#ifndef POLYVOL_PYTHON_COMMON_H
#define POLYVOL_PYTHON_COMMON_H

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "media/color.h"
#include "media/errors.h"
#include "media/phase.h"

namespace pv {

namespace py = pybind11;

using darray = py::array_t<double, py::array::c_style | py::array::forcecast>;

void bind_phase(py::module_& m);
void bind_medium(py::module_& m);
void bind_inscatter(py::module_& m);
void bind_lut(py::module_& m);
void bind_mie(py::module_& m);
void bind_fit(py::module_& m);

// A PhaseFunction from a type name and keyword parameters (g, alpha, diameter_um; mu and value for
// "tabulated"), validated with `field` as the error prefix.  Unknown or missing parameters raise
// TypeError; bad values ValidationError.
media::PhaseFunction phase_from_kwargs(const std::string& kind, const py::kwargs& kw, const std::string& field);

// A number or three numbers → Rgb; anything else raises ValidationError naming `field`.
media::Rgb to_rgb(const py::handle& obj, const std::string& field);
py::array_t<double> rgb_array(const media::Rgb& c);

// An uninitialised float64 array of the given shape.
inline py::array_t<double> empty_array(const std::vector<py::ssize_t>& shape) {
  return py::array_t<double>(shape);
}
// shape of `a` with `extra` appended.
inline std::vector<py::ssize_t> shape_plus(const py::array& a, py::ssize_t extra) {
  std::vector<py::ssize_t> s(a.shape(), a.shape() + a.ndim());
  s.push_back(extra);
  return s;
}

// Raises the Python exception matching a media::Error (OSError for I/O, ValueError otherwise).
[[noreturn]] void raise_error(const media::Error& e);

template <class T>
T unwrap(media::Result<T> r) {
  if (!r.ok()) raise_error(r.error());
  return std::move(r).value();
}

// Checks the flat size of a batch argument.
inline void require_size(const py::array& a, py::ssize_t n, py::ssize_t inner, const char* field) {
  const py::ssize_t want = n * inner;
  if (a.size() != want) {
    media::fail(field, double(a.size()), "batch size mismatch (expected " + std::to_string(want) + " values)");
  }
}

}  // namespace pv

#endif  // POLYVOL_PYTHON_COMMON_H
