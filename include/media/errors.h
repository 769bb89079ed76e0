// SPDX-License-Identifier: Apache-2.0
// polyvol's error policy, written once (docs/style.md practice 7).
//
//  1. Contract violations inside kernels and internal code: MEDIA_ASSERT (debug builds only;
//     compiled out in release and absent from shaders).
//  2. Bad user parameters (NaN, negative coefficients, |g| ≥ 1, empty or unsorted tables,
//     degenerate cones, mismatched sizes): rejected where the object is built by throwing
//     media::ValidationError, whose message names the field and the offending value.
//  3. I/O and Vulkan failures: functions return media::Result<T>, a value or an Error
//     {code, message, vk_result}, and Result<void> where there is no value; nothing is thrown
//     across that boundary and no partial file is left behind.
#ifndef MEDIA_ERRORS_H
#define MEDIA_ERRORS_H

#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

#define MEDIA_ASSERT(cond) assert(cond)

namespace media {

// Thrown for invalid user parameters.  field() is a path like "terms[1].g".
class ValidationError : public std::invalid_argument {
 public:
  ValidationError(std::string field, std::string value, std::string_view reason)
      : std::invalid_argument(field + " = " + value + ": " + std::string(reason)),
        field_(std::move(field)),
        value_(std::move(value)) {}
  const std::string& field() const noexcept { return field_; }
  const std::string& value() const noexcept { return value_; }

 private:
  std::string field_;
  std::string value_;
};

inline std::string format_value(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

[[noreturn]] inline void fail(std::string_view field, double value, std::string_view reason) {
  throw ValidationError(std::string(field), format_value(value), reason);
}
[[noreturn]] inline void fail(std::string_view field, std::string_view value, std::string_view reason) {
  throw ValidationError(std::string(field), std::string(value), reason);
}

inline void require_finite(std::string_view field, double v) {
  if (!std::isfinite(v)) fail(field, v, "must be finite");
}
inline void require_nonnegative(std::string_view field, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) fail(field, v, "must be finite and >= 0");
}
inline void require_positive(std::string_view field, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) fail(field, v, "must be finite and > 0");
}
// The largest coefficient a medium accepts (σ_s and σ_a in 1/length, Draine's α): 1e30 spans
// every physical medium in any length unit (water's strongest absorption is ~1e7 per metre, 1e23
// per light year), and keeps what the fp32 paths (the GPU, DirectionalInscatterF, the table's
// float texels) form from it finite: σ_s,i · p with p ≤ 1.6e7 sr⁻¹ for |g| ≤ 0.9999, Σ σ over
// 256 terms, both far below FLT_MAX ≈ 3.4e38.
inline constexpr double kMaxCoefficient = 1e30;
inline void require_coefficient(std::string_view field, double v) {
  if (!(v >= 0.0 && v <= kMaxCoefficient)) {
    fail(field, v, "must lie in [0, 1e+30] (finite, >= 0, within the range the fp32 paths hold)");
  }
}
// factor · value, refused (naming `field`, the factor's input) where the product overflows: the
// check of a result where it is formed, e.g. a light's intensity times its in-scatter per unit
// intensity.
inline double checked_product(std::string_view field, double factor, double value, double divisor = 1.0) {
  // factor · value / divisor associated so that no intermediate leaves the range needlessly: the
  // quotient first (value/divisor is what a result per unit intensity is), unless it falls below
  // the normal range — a geometry 1e160 units across gives ~1e-330 per unit intensity, whose
  // product with a large intensity is still an ordinary number — then the product first.
  const double q = value / divisor;
  double r = factor * q;
  if (std::abs(q) < std::numeric_limits<double>::min() && value != 0.0) {
    const double p = (factor * value) / divisor;
    if (std::isfinite(p)) r = p;
  }
  if (!std::isfinite(r)) {
    fail(field, factor, "times the result per unit (" + format_value(q) + ") overflows a double");
  }
  return r;
}
// μ as the phase evaluations accept it: refused (ValidationError naming `field`) when NaN or
// outside [−1, 1] by more than 1e-12 — the rounding a cosine formed from unit vectors can carry —
// and clamped to [−1, 1] within that band (the shapes' formulas are defined on [−1, 1] only:
// HG's 1 + g² − 2gμ turns negative just above μ = 1 for g → 1).
inline double checked_mu(double mu, std::string_view field = "mu") {
  if (!(mu >= -1.0 - 1e-12 && mu <= 1.0 + 1e-12)) fail(field, mu, "must lie in [-1, 1]");
  return mu < -1.0 ? -1.0 : (mu > 1.0 ? 1.0 : mu);
}

// A 3-vector (any type with x, y, z) with every component finite.
[[noreturn]] inline void fail_vec3(std::string_view field, double x, double y, double z, std::string_view reason) {
  std::string v = "(";
  v += format_value(x);
  v += ", ";
  v += format_value(y);
  v += ", ";
  v += format_value(z);
  v += ")";
  fail(field, v, reason);
}
template <class V>
void require_finite_vec3(std::string_view field, const V& v) {
  if (!(std::isfinite(double(v.x)) && std::isfinite(double(v.y)) && std::isfinite(double(v.z)))) {
    fail_vec3(field, double(v.x), double(v.y), double(v.z), "must be finite");
  }
}
// lo < v < hi (open interval), e.g. |g| < 1.
inline void require_open_range(std::string_view field, double v, double lo, double hi) {
  if (!(v > lo && v < hi)) {
    fail(field, v, "must lie in (" + format_value(lo) + ", " + format_value(hi) + ")");
  }
}
// lo <= v <= hi.
inline void require_closed_range(std::string_view field, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) {
    fail(field, v, "must lie in [" + format_value(lo) + ", " + format_value(hi) + "]");
  }
}

enum class ErrorCode {
  io_open,       // a file could not be opened or created
  io_read,       // reading failed or the data ended early
  io_write,      // writing or the final rename failed
  parse,         // malformed text (JSON, CSV, …)
  invalid_data,  // well-formed but fails validation (carries the ValidationError message)
  unsupported,   // a valid request this build or device cannot serve
  vulkan,        // a Vulkan call failed
};

struct Error {
  ErrorCode code;
  std::string message;
  // ErrorCode::vulkan: the failed call's VkResult (an int32 enumeration; compare it with the
  // VK_ERROR_* constants, e.g. vk_result == VK_ERROR_OUT_OF_DEVICE_MEMORY); 0 (VK_SUCCESS) for
  // every other code.
  std::int32_t vk_result = 0;
};

// A value or an Error, in the spirit of vk-bootstrap's Result and std::expected:
//   if (!r) return r.error();      // ok() / has_value() / explicit bool
//   use(*r); r->member();          // operator* / operator-> / value()
// Reading the value of an error (value(), *, ->) throws std::runtime_error with its message.
// Result<void> is the form of a call that returns nothing but may fail: `return {};` is success.
template <class T>
class Result {
 public:
  using value_type = T;
  Result(T value) : v_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Result(Error error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)
  bool ok() const noexcept { return std::holds_alternative<T>(v_); }
  bool has_value() const noexcept { return ok(); }
  explicit operator bool() const noexcept { return ok(); }
  T& value() & {
    check();
    return std::get<T>(v_);
  }
  const T& value() const& {
    check();
    return std::get<T>(v_);
  }
  T&& value() && {
    check();
    return std::get<T>(std::move(v_));
  }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T&& operator*() && { return std::move(*this).value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  const Error& error() const& { return std::get<Error>(v_); }

 private:
  void check() const {
    if (!ok()) throw std::runtime_error(error().message);
  }
  std::variant<T, Error> v_;
};

template <>
class Result<void> {
 public:
  using value_type = void;
  Result() = default;  // success
  Result(Error error) : e_(std::move(error)) {}  // NOLINT(google-explicit-constructor)
  bool ok() const noexcept { return !e_.has_value(); }
  bool has_value() const noexcept { return ok(); }
  explicit operator bool() const noexcept { return ok(); }
  void value() const {
    if (!ok()) throw std::runtime_error(e_->message);
  }
  const Error& error() const& { return *e_; }

 private:
  std::optional<Error> e_;
};

}  // namespace media

#endif  // MEDIA_ERRORS_H
