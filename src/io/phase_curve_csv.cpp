// SPDX-License-Identifier: Apache-2.0
// Phase-curve CSV parser (format in include/media/io/phase_curve_csv.h).  Moved out of polyvol-fit so
// that it can be fuzzed (tests/fuzz/fuzz_phase_curve_csv.cpp) and tested without Ceres.
#include "media/io/phase_curve_csv.h"

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "atomic_write.h"
#include "media/kernels/prelude.h"

namespace media {
namespace {

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// Fields between commas, trimmed.  As with std::getline(…, ','), which the first reader used, a
// single trailing comma ends the last field instead of opening an empty one.
std::vector<std::string> split(std::string_view line) {
  const bool trailing_comma = !line.empty() && line.back() == ',';
  std::vector<std::string> out;
  for (;;) {
    const auto comma = line.find(',');
    out.emplace_back(trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  if (trailing_comma) out.pop_back();
  return out;
}

// Strict: the whole field must be a number (strtod stops at an embedded NUL, which then fails).
bool parse_number(const std::string& s, const std::string& where, double& v, std::string& error) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) {
    error = where + ": not a number: '" + s + "'";
    return false;
  }
  if (!std::isfinite(v)) {
    error = where + ": non-finite value '" + s + "'";
    return false;
  }
  return true;
}

// Messages quote user text: keep them on one line.
std::string one_line(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r' || c == '\0') c = ' ';
  }
  return s;
}

Error parse_error(const std::string& message) { return Error{ErrorCode::parse, one_line(message)}; }

}  // namespace

Result<PhaseCurve> parse_phase_curve_csv(std::string_view text, const std::string& source) {
  int line_no = 0;
  bool header = false;
  bool theta = false;
  std::vector<double> x, v;
  std::string error;
  while (!text.empty()) {
    const auto nl = text.find('\n');
    const std::string_view line = text.substr(0, nl);
    text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
    ++line_no;
    const std::string_view t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> f = split(t);
    const std::string where = source + ":" + std::to_string(line_no);
    if (!header) {
      if (f.size() != 2 || (f[0] != "theta_deg" && f[0] != "mu") || f[1] != "value") {
        return parse_error(where + ": header must be 'theta_deg,value' or 'mu,value'");
      }
      theta = f[0] == "theta_deg";
      header = true;
      continue;
    }
    if (f.size() != 2) return parse_error(where + ": expected 2 columns, got " + std::to_string(f.size()));
    double a = 0.0, b = 0.0;
    if (!parse_number(f[0], where, a, error) || !parse_number(f[1], where, b, error)) return parse_error(error);
    if (b < 0.0) return parse_error(where + ": negative value " + f[1]);
    if (theta && (a < 0.0 || a > 180.0)) return parse_error(where + ": theta_deg " + f[0] + " outside [0, 180]");
    if (!x.empty() && !(a > x.back())) {
      return parse_error(where + ": " + (theta ? "theta_deg" : "mu") + " not strictly increasing (" + f[0] + ")");
    }
    x.push_back(a);
    v.push_back(b);
  }
  if (!header) return parse_error(source + ": empty file (no header)");
  if (x.size() < 8) return parse_error(source + ": too few samples (" + std::to_string(x.size()) + ", need >= 8)");
  PhaseCurve c;
  if (theta) {  // θ increasing → μ decreasing: reverse
    c.mu.reserve(x.size());
    c.value.reserve(x.size());
    for (std::size_t i = x.size(); i-- > 0;) {
      c.mu.push_back(std::cos(x[i] * MEDIA_PI / 180.0));
      c.value.push_back(v[i]);
    }
    // cos rounds: keep the ends exact and the order strict.
    if (x.back() == 180.0) c.mu.front() = -1.0;
    if (x.front() == 0.0) c.mu.back() = 1.0;
  } else {
    c.mu = std::move(x);
    c.value = std::move(v);
  }
  return c;
}

Result<PhaseCurve> load_phase_curve_csv(const std::string& path) {
  auto text = io::read_file(path, phase_curve_csv_max_bytes, "a phase-curve CSV file");
  if (!text) return text.error();
  return parse_phase_curve_csv(text.value(), path);
}

}  // namespace media
