// SPDX-License-Identifier: Apache-2.0
// Flat batch entry points behind polyvol.inscatter_directional / inscatter_point / inscatter_spot
// (the Python layer broadcasts the arguments and reshapes the (N, 3) results).
#include <cmath>

#include "common.h"
#include "interrupt.h"
#include "media/inscatter.h"
#include "media/tables/medium_lut.h"
#include "media/spot.h"

namespace pv {

namespace {

std::string at(const char* field, py::ssize_t i) { return std::string(field) + "[" + std::to_string(i) + "]"; }

glm::dvec3 vec3(const double* p) { return {p[0], p[1], p[2]}; }

void check_finite3(const char* field, py::ssize_t i, const glm::dvec3& v) {
  if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z))) {
    media::fail(at(field, i), "(" + media::format_value(v.x) + ", " + media::format_value(v.y) + ", " +
                                  media::format_value(v.z) + ")", "must be finite");
  }
}

// v/|v| with the length scaled (kernels::media_normalize): a direction of length 1e160 or 1e-160
// is the same direction as its unit vector, not an overflowed or underflowed 0.
glm::dvec3 unit(const char* field, py::ssize_t i, const glm::dvec3& v) {
  check_finite3(field, i, v);
  const double l = media::kernels::media_length(v);
  if (!(l > 0.0)) media::fail(at(field, i), l, "must be a non-zero vector (length shown)");
  return media::kernels::media_normalize(v);
}

// 0 ≤ t_a ≤ t_b; t_b = ∞ needs every σ_t > 0.
void check_segment(py::ssize_t i, double ta, double tb, const media::Rgb& st) {
  if (!(ta >= 0.0) || !std::isfinite(ta)) media::fail(at("t_min", i), ta, "must be finite and >= 0");
  if (!(tb >= ta)) media::fail(at("t_max", i), tb, "must be >= t_min = " + media::format_value(ta));
  if (std::isinf(tb) && !(st.r > 0.0 && st.g > 0.0 && st.b > 0.0)) {
    media::fail(at("t_max", i), tb, "may be infinite only when every sigma_t > 0");
  }
}

// The custom-falloff quality knob (SpotLight::nodes, Gauss–Legendre nodes); q < 0 keeps the C++
// default.
inline void set_quality(media::SpotLight& s, int q) {
  if (q >= 0) s.nodes = q;
}

media::Rgb rgb_at(const double* p, py::ssize_t i) { return {p[3 * i], p[3 * i + 1], p[3 * i + 2]}; }

void check_intensity(py::ssize_t i, const media::Rgb& c) {
  for (int j = 0; j < 3; ++j) media::require_nonnegative(at("intensity", i), c[j]);
}

const media::Medium& pick_medium(const media::Medium* m, const media::MediumLut* lut) {
  if (lut) return lut->medium();
  if (!m) throw py::type_error("a medium (or lut=) is required");
  return *m;
}

// The point and spot batches' per-ray arrays: n origins, directions and light positions.
void require_rays(py::ssize_t n, const darray& origin, const darray& dir, const darray& light) {
  require_size(origin, n, 3, "origin");
  require_size(dir, n, 3, "direction");
  require_size(light, n, 3, "light_pos");
}

// The per-ray loop of the point and spot batches (Ctrl-C between rays): checks ray i's origin,
// direction and light position, builds its light with make_light(i, position), checks its segment
// [t_min, t_max] and writes in_scatter(light, origin, direction, t_min, t_max) to row i.
template <class MakeLight, class InScatter>
py::array_t<double> ray_batch(py::ssize_t n, const darray& origin, const darray& dir, const darray& light,
                              const darray& t_a, const darray& t_b, const media::Rgb& st, MakeLight&& make_light,
                              InScatter&& in_scatter) {
  py::array_t<double> out(std::vector<py::ssize_t>{n, 3});
  double* o = out.mutable_data();
  interruptible([&](const media::Cancel& cancel) {
    for (py::ssize_t i = 0; i < n; ++i) {
      cancel.check();
      const glm::dvec3 org = vec3(origin.data() + 3 * i);
      check_finite3("origin", i, org);
      const glm::dvec3 v = unit("direction", i, vec3(dir.data() + 3 * i));
      const glm::dvec3 position = vec3(light.data() + 3 * i);
      check_finite3("light_pos", i, position);
      const auto l = make_light(i, position);
      const double ta = t_a.data()[i], tb = t_b.data()[i];
      check_segment(i, ta, tb, st);
      const media::Rgb c = in_scatter(l, org, v, ta, tb);
      for (int j = 0; j < 3; ++j) o[3 * i + j] = c[j];
    }
    return true;
  });
  return out;
}

}  // namespace

void bind_inscatter(py::module_& m) {
  m.def("_directional_batch",
        [](const media::Medium& md, const darray& mu, const darray& depth, py::object light_travel) {
          const py::ssize_t n = mu.size();
          require_size(depth, n, 1, "depth");
          darray ell;
          const bool ext = !light_travel.is_none();
          if (ext) {
            ell = darray::ensure(light_travel);
            require_size(ell, n, 1, "light_travel");
          }
          py::array_t<double> out(std::vector<py::ssize_t>{n, 3});
          double* o = out.mutable_data();
          const media::Rgb st = md.sigma_t();
          const bool all_pos = st.r > 0.0 && st.g > 0.0 && st.b > 0.0;
          {
            py::gil_scoped_release nogil;
            for (py::ssize_t i = 0; i < n; ++i) {
              const double x = mu.data()[i], d = depth.data()[i];
              if (!(x >= -1.0 && x <= 1.0)) media::fail(at("mu", i), x, "must lie in [-1, 1]");
              if (!(d >= 0.0)) media::fail(at("depth", i), d, "must be >= 0");
              if (std::isinf(d) && !all_pos) media::fail(at("depth", i), d, "may be infinite only when every sigma_t > 0");
              media::Rgb c;
              if (ext) {
                const double l0 = ell.data()[i];
                media::require_nonnegative(at("light_travel", i), l0);
                c = media::inscatter_directional(md, x, d, l0);
              } else {
                c = media::inscatter_directional(md, x, d);
              }
              for (int j = 0; j < 3; ++j) o[3 * i + j] = c[j];
            }
          }
          return out;
        },
        py::arg("medium"), py::arg("mu"), py::arg("depth"), py::arg("light_travel") = py::none(),
        "Flat batch of media::inscatter_directional (use polyvol.inscatter_directional).");

  m.def("_spot_default_quality", [] { return media::SpotLight{}.nodes; });

  m.def("_point_batch",
        [](const media::Medium* md, const media::MediumLut* lut, const darray& origin, const darray& dir,
           const darray& light, const darray& intensity, const darray& t_a, const darray& t_b, double min_distance) {
          const py::ssize_t n = t_b.size();
          require_rays(n, origin, dir, light);
          require_size(intensity, n, 3, "intensity");
          require_size(t_a, n, 1, "t_min");
          media::require_nonnegative("min_distance", min_distance);
          const media::Medium& med = pick_medium(md, lut);
          return ray_batch(
              n, origin, dir, light, t_a, t_b, med.sigma_t(),
              [&](py::ssize_t i, glm::dvec3 position) {
                media::PointLight pl;
                pl.position = position;
                pl.intensity = rgb_at(intensity.data(), i);
                check_intensity(i, pl.intensity);
                pl.min_distance = min_distance;
                return pl;
              },
              [&](const media::PointLight& pl, glm::dvec3 org, glm::dvec3 v, double ta, double tb) {
                return lut ? media::inscatter_point(*lut, pl, org, v, ta, tb)
                           : media::compute_point_inscatter_reference(med, pl, org, v, ta, tb);
              });
        },
        py::arg("medium"), py::arg("lut"), py::arg("origin"), py::arg("direction"), py::arg("light_pos"),
        py::arg("intensity"), py::arg("t_min"), py::arg("t_max"), py::arg("min_distance"),
        "Flat batch of media::inscatter_point (lut given) or compute_point_inscatter_reference (lut None).");

  m.def("_spot_batch",
        [](const media::Medium* md, const media::MediumLut* lut, const darray& origin, const darray& dir,
           const darray& light, const darray& axis, const darray& cos_outer, const darray& cos_inner,
           const std::string& falloff, const darray& power, int quality, const darray& intensity, const darray& t_a,
           const darray& t_b, double min_distance, double range) {
          const py::ssize_t n = t_b.size();
          require_rays(n, origin, dir, light);
          require_size(axis, n, 3, "axis");
          require_size(cos_outer, n, 1, "cos_outer");
          require_size(cos_inner, n, 1, "cos_inner");
          require_size(power, n, 1, "power");
          require_size(intensity, n, 3, "intensity");
          require_size(t_a, n, 1, "t_min");
          media::SpotFalloff fo;
          if (falloff == "none") fo = media::SpotFalloff::none;
          else if (falloff == "fixed") fo = media::SpotFalloff::fixed;
          else if (falloff == "custom") fo = media::SpotFalloff::custom;
          else if (falloff == "smooth") fo = media::SpotFalloff::smooth;
          else media::fail("falloff", falloff, "must be \"none\", \"fixed\", \"custom\" or \"smooth\"");
          // range: glTF's windowed inverse square (the lit region r <= range); +inf: 1/r^2.
          if (!(range > 0.0)) media::fail("range", range, "must be > 0 (inf: unbounded)");
          const bool windowed = std::isfinite(range);
          const media::Attenuation att =
              windowed ? media::Attenuation::windowed_inverse_square(range) : media::Attenuation::inverse_square();
          att.validate("range");

          const media::Medium& med = pick_medium(md, lut);
          if (lut && fo == media::SpotFalloff::fixed && lut->layers() < 3) {
            media::fail("lut.layers", double(lut->layers()), "the fixed spotlight falloff needs a 3-layer table (spot_layers=True)");
          }
          return ray_batch(
              n, origin, dir, light, t_a, t_b, med.sigma_t(),
              [&](py::ssize_t i, glm::dvec3 position) {
                media::SpotLight s;
                s.position = position;
                s.axis = unit("axis", i, vec3(axis.data() + 3 * i));
                s.cos_outer = cos_outer.data()[i];
                s.cos_inner = cos_inner.data()[i];
                s.falloff = fo;
                s.attenuation = att;
                s.range = range;
                s.power = power.data()[i];
                set_quality(s, quality);
                s.intensity = rgb_at(intensity.data(), i);
                s.min_distance = min_distance;
                s.validate();
                return s;
              },
              [&](const media::SpotLight& s, glm::dvec3 org, glm::dvec3 v, double ta, double tb) {
                return lut ? media::inscatter_spot(*lut, s, org, v, ta, tb)
                           : media::compute_spot_inscatter_reference(med, s, org, v, ta, tb);
              });
        },
        py::arg("medium"), py::arg("lut"), py::arg("origin"), py::arg("direction"), py::arg("light_pos"), py::arg("axis"),
        py::arg("cos_outer"), py::arg("cos_inner"), py::arg("falloff"), py::arg("power"), py::arg("quality"),
        py::arg("intensity"), py::arg("t_min"), py::arg("t_max"), py::arg("min_distance"), py::arg("range"),
        "Flat batch of media::inscatter_spot (lut given) or compute_spot_inscatter_reference (lut None).");
}

}  // namespace pv
