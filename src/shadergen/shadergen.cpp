// SPDX-License-Identifier: Apache-2.0
// media::shadergen: the GLSL header of a medium (include/media/shadergen/shadergen.h describes its parts).
#include "media/shadergen/shadergen.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>

#include "embedded_kernels.h"
#include "media/io/medium_json.h"
#include "media/tables/medium_lut.h"

#ifndef POLYVOL_VERSION_STRING
#error "POLYVOL_VERSION_STRING must be defined by the build (the CMake project version)"
#endif

namespace media::shadergen {

// ---- embedded kernels and their flattening ------------------------------------------------------

std::span<const KernelSource> kernel_sources() {
  return {detail::embedded_kernels, detail::embedded_kernel_count};
}

std::string_view polyvol_version() { return POLYVOL_VERSION_STRING; }

namespace {

const KernelSource* find_kernel(std::string_view name) {
  for (const KernelSource& k : kernel_sources()) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

std::string_view trim_left(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  return s;
}

// A preprocessor directive's keyword and the rest of its line (trimmed), or an empty keyword.
struct Directive {
  std::string_view keyword, rest;
};
Directive parse_directive(std::string_view line) {
  line = trim_left(line);
  if (line.empty() || line.front() != '#') return {};
  line = trim_left(line.substr(1));
  std::size_t n = 0;
  while (n < line.size() && (std::isalpha(static_cast<unsigned char>(line[n])) != 0)) ++n;
  std::string_view rest = trim_left(line.substr(n));
  while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\t' || rest.back() == '\r')) rest.remove_suffix(1);
  return {line.substr(0, n), rest};
}

// Tracks the C++-only regions of a kernel file (#ifdef __cplusplus … #else … #endif): includes
// there are C++'s business (<cmath>, …) and stay as they are; only the GLSL path is flattened.
class ConditionalStack {
 public:
  void apply(const Directive& d) {
    if (d.keyword == "ifdef" || d.keyword == "ifndef" || d.keyword == "if") {
      const bool cpp = mentions_cplusplus(d.rest);
      const bool negated = d.keyword == "ifndef" || (d.keyword == "if" && d.rest.find('!') != std::string_view::npos);
      Group g;
      g.kind = !cpp ? Kind::other : (negated ? Kind::glsl_first : Kind::cpp_first);
      g.cpp_only = g.kind == Kind::cpp_first;
      stack_.push_back(g);
    } else if ((d.keyword == "else" || d.keyword == "elif") && !stack_.empty()) {
      Group& g = stack_.back();
      if (g.kind != Kind::other) g.cpp_only = g.kind == Kind::glsl_first;
    } else if (d.keyword == "endif" && !stack_.empty()) {
      stack_.pop_back();
    }
  }
  bool cpp_only() const {
    return std::any_of(stack_.begin(), stack_.end(), [](const Group& g) { return g.cpp_only; });
  }

 private:
  static bool mentions_cplusplus(std::string_view s) { return s.find("__cplusplus") != std::string_view::npos; }
  enum class Kind { other, cpp_first, glsl_first };
  struct Group {
    Kind kind = Kind::other;
    bool cpp_only = false;
  };
  std::vector<Group> stack_;
};

// The quoted name of an #include "…" directive, or empty.
std::string_view quoted_include(const Directive& d) {
  if (d.keyword != "include" || d.rest.size() < 2 || d.rest.front() != '"') return {};
  const std::size_t close = d.rest.find('"', 1);
  if (close == std::string_view::npos) return {};
  return d.rest.substr(1, close - 1);
}

constexpr std::string_view include_marker_suffix = "  (flattened by polyvol-shadergen)";

void flatten(std::string_view name, std::string_view included_from, std::set<std::string, std::less<>>& done,
             std::string& out) {
  const KernelSource* k = find_kernel(name);
  if (!k) {
    throw std::runtime_error("polyvol-shadergen: kernel " + std::string(included_from) + " includes \"" +
                             std::string(name) + "\", which is not in include/media/kernels/ (a kernel may include "
                             "only other kernel headers on its GLSL path)");
  }
  done.emplace(name);
  ConditionalStack cond;
  std::string_view text = k->text;
  while (!text.empty()) {
    const std::size_t eol = text.find('\n');
    const std::string_view line = eol == std::string_view::npos ? text : text.substr(0, eol);
    text.remove_prefix(eol == std::string_view::npos ? text.size() : eol + 1);
    const Directive d = parse_directive(line);
    const std::string_view target = cond.cpp_only() ? std::string_view{} : quoted_include(d);
    cond.apply(d);
    if (target.empty()) {
      out.append(line);
      out.push_back('\n');
      continue;
    }
    // The include line becomes a comment (one line for one: line counts are preserved) and the
    // included file follows it, once per shader thanks to its own include guard — and once per
    // header here (a second include of the same file emits only the comment).
    out.append("// ").append(line).append(include_marker_suffix).push_back('\n');
    if (done.find(target) == done.end()) flatten(target, name, done, out);
  }
}

}  // namespace

std::string flattened_kernels() {
  std::set<std::string, std::less<>> done;
  std::string out;
  flatten("all.h", "(root)", done, out);
  return out;
}

// ---- literals -----------------------------------------------------------------------------------

std::string glsl_float(float f) {
  if (!std::isfinite(f)) fail("glsl_float", double(f), "must be finite (GLSL has no literal for it)");
  const auto reads_back = [f](const std::string& s) {
    float as_float = 0.0f;
    double as_double = 0.0;
    const char* end = s.data() + s.size();
    const auto rf = std::from_chars(s.data(), end, as_float);
    const auto rd = std::from_chars(s.data(), end, as_double);
    return rf.ec == std::errc() && rf.ptr == end && rd.ec == std::errc() && rd.ptr == end &&
           std::bit_cast<unsigned>(as_float) == std::bit_cast<unsigned>(f) &&
           std::bit_cast<unsigned>(static_cast<float>(as_double)) == std::bit_cast<unsigned>(f);
  };
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, f);  // shortest round trip
  std::string s(buf, r.ptr);
  if (!reads_back(s)) {
    r = std::to_chars(buf, buf + sizeof buf, f, std::chars_format::general, 9);
    s.assign(buf, r.ptr);
  }
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

namespace {

std::string lit(double v) { return glsl_float(static_cast<float>(v)); }
std::string vec3_lit(const Rgb& v) { return "vec3(" + lit(v.r) + ", " + lit(v.g) + ", " + lit(v.b) + ")"; }

// ---- options and media the generator accepts ----------------------------------------------------

void validate_prefix(const std::string& p) {
  const auto ident = [](char c, bool first) {
    const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
    return first ? alpha : (alpha || (c >= '0' && c <= '9') || c == '_');
  };
  bool ok = !p.empty();
  for (std::size_t i = 0; ok && i < p.size(); ++i) ok = ident(p[i], i == 0);
  if (!ok) fail("options.prefix", "'" + p + "'", "must be a GLSL identifier: a letter, then letters, digits or '_'");
  if (p.find("__") != std::string::npos || p.back() == '_') {
    fail("options.prefix", "'" + p + "'",
         "must not contain \"__\" or end in '_' (names are prefix + \"_…\"; GLSL reserves \"__\")");
  }
  if (p.rfind("gl_", 0) == 0) fail("options.prefix", "'" + p + "'", "must not begin with \"gl_\" (reserved by GLSL)");
}

void validate_lut(const LutInfo& l) {
  if (l.nx < 8) fail("options.lut.nx", double(l.nx), "must be >= 8");
  if (l.nz < 8) fail("options.lut.nz", double(l.nz), "must be >= 8");
  if (l.layers != 1 && l.layers != 3) fail("options.lut.layers", double(l.layers), "must be 1 or 3");
  if (!(l.peak_width > 0.0 && l.peak_width <= 1.0)) fail("options.lut.peak_width", l.peak_width, "must lie in (0, 1]");
  if (!(l.back_peak_width > 0.0 && l.back_peak_width <= 1.0)) {
    fail("options.lut.back_peak_width", l.back_peak_width, "must lie in (0, 1]");
  }
}

void check_expressible(const Medium& m) {
  for (std::size_t i = 0; i < m.terms().size(); ++i) {
    if (glsl_phase_call(m.terms()[i].phase, m.mode(), "t").empty()) {
      fail("terms[" + std::to_string(i) + "].type", to_string(m.terms()[i].phase.type),
           "has no GLSL kernel (a tabulated curve exists in C++ only; fit it with polyvol-fit first)");
    }
  }
}

// ---- the generated sections ---------------------------------------------------------------------

void comment_block(std::string& o, const Medium& m, const Options& opt, const LutInfo* lut) {
  const std::string& p = opt.prefix;
  o += "// Generated by polyvol-shadergen (polyvol " + std::string(polyvol_version()) +
       "): the GLSL of one homogeneous medium.\n";
  o += "// Do not edit: regenerate it from the medium below (polyvol-shadergen --medium FILE.json --out FILE.glsl).\n";
  o += "//   prefix    " + p + "   (every generated name begins with \"" + p + "_\")\n";
  o += "//   mode      " + std::string(to_string(m.mode())) +
       (m.mode() == PhaseMode::gameworks ? "   (GameWorks-compatible un-normalised phase shapes)\n"
                                         : "   (normalised phase functions)\n");
  o += "//   terms     " + std::to_string(m.terms().size()) + "\n";
  if (lut) {
    o += "//   table     sampler2DArray " + p + "_lut at set = " + std::to_string(opt.set) +
         ", binding = " + std::to_string(opt.binding) + ": " + std::to_string(lut->nx) + " x " +
         std::to_string(lut->nz) + " RGBA texels, " + std::to_string(lut->layers * lut_groups(int(m.terms().size()))) +
         " array layers (" + std::to_string(lut->layers) + " table layer" + (lut->layers == 1 ? "" : "s") + " x " +
         std::to_string(lut_groups(int(m.terms().size()))) + ")\n";
  } else {
    o += "//   table     none\n";
  }
  o += opt.include_kernels ? "//   kernels   include/media/kernels/all.h, flattened (the C++ sources, byte for byte)\n"
                           : "//   kernels   not included: include media/kernels/all.h before this header\n";
  o += "// Constants are float(the C++ double), printed so that they parse back to exactly that float.\n";
  o += "// Medium (polyvol_medium JSON):\n";
  const std::string json = to_json(m);
  std::size_t start = 0;
  while (start < json.size()) {
    std::size_t eol = json.find('\n', start);
    if (eol == std::string::npos) eol = json.size();
    o += "//   " + json.substr(start, eol - start) + "\n";
    start = eol + 1;
  }
  o += "\n";
}

void constants(std::string& o, const Medium& m, const std::string& p) {
  o += "// ---- " + p + ": constants (1/length of the world unit the medium was made for) ----\n";
  o += "const int " + p + "_term_count = " + std::to_string(m.terms().size()) + ";\n";
  o += "const vec3 " + p + "_sigma_s = " + vec3_lit(m.sigma_s()) + ";  // scattering, sum of the terms\n";
  o += "const vec3 " + p + "_sigma_a = " + vec3_lit(m.absorption()) + ";  // absorption\n";
  o += "const vec3 " + p + "_sigma_t = " + vec3_lit(m.sigma_t()) + ";  // extinction sigma_s + sigma_a\n";
  o += "const vec3 " + p + "_albedo = " + vec3_lit(m.albedo()) + ";  // single-scattering albedo sigma_s / sigma_t\n";
  for (std::size_t i = 0; i < m.terms().size(); ++i) {
    const PhaseTerm& t = m.terms()[i];
    const std::string term = p + "_term" + std::to_string(i);
    o += "// term " + std::to_string(i) + ": " + std::string(to_string(t.phase.type)) + "\n";
    o += "const vec3 " + term + "_sigma_s = " + vec3_lit(t.sigma_s) + ";\n";
    for (const PhaseParam& q : phase_type_info(t.phase.type).params) {
      o += "const float " + term + "_" + std::string(q.name) + " = " + lit(t.phase.*q.member) + ";\n";
    }
  }
  o += "\n";
}

// vec3(f(r), f(g), f(b)) for a per-channel kernel call written with "#" for the channel suffix.
std::string per_channel(const std::string& call) {
  std::string out = "vec3(";
  for (const char* c : {"r", "g", "b"}) {
    std::string one = call;
    for (std::size_t at = one.find('#'); at != std::string::npos; at = one.find('#', at)) one.replace(at, 1, c);
    out += one + (c[0] == 'b' ? ")" : ", ");
  }
  return out;
}

void functions(std::string& o, const Medium& m, const std::string& p) {
  const std::size_t n = m.terms().size();
  o += "// ---- " + p + ": medium functions (kernel calls only) ----\n";
  o += "// mu = cos(theta) between the direction the light travels and the direction to the eye (+1 forward).\n";
  for (std::size_t i = 0; i < n; ++i) {
    const std::string term = p + "_term" + std::to_string(i);
    o += "// p_" + std::to_string(i) + "(mu) [1/sr]\n";
    o += "float " + term + "_phase(float mu) { return " + glsl_phase_call(m.terms()[i].phase, m.mode(), term) + "; }\n";
  }
  o += "// sum_i sigma_s,i p_i(mu) per channel [1/(length sr)]: what the in-scatter integrals multiply.\n";
  o += "vec3 " + p + "_sigma_s_phase(float mu) {\n  vec3 s = vec3(0.0);\n";
  for (std::size_t i = 0; i < n; ++i) {
    const std::string term = p + "_term" + std::to_string(i);
    o += "  s += " + term + "_sigma_s * " + term + "_phase(mu);\n";
  }
  o += "  return s;\n}\n";

  // The effective phase: channels without scattering get the equal-weight average of the shapes
  // (as Medium::phase), decided here from the folded constants.
  o += "// The effective phase per channel, sum_i sigma_s,i p_i(mu) / sigma_s [1/sr].\n";
  o += "vec3 " + p + "_phase(float mu) {\n";
  const float sr[3] = {float(m.sigma_s().r), float(m.sigma_s().g), float(m.sigma_s().b)};
  const bool any_zero = sr[0] == 0.0f || sr[1] == 0.0f || sr[2] == 0.0f;
  const bool any_nonzero = sr[0] != 0.0f || sr[1] != 0.0f || sr[2] != 0.0f;
  if (any_nonzero) o += "  vec3 s = " + p + "_sigma_s_phase(mu);\n";
  if (any_zero) {
    if (n == 0) {
      o += "  float avg = float(MEDIA_INV_4PI);\n";
    } else {
      o += "  float avg = (";
      for (std::size_t i = 0; i < n; ++i) o += (i ? " + " : "") + p + "_term" + std::to_string(i) + "_phase(mu)";
      o += ") / " + lit(double(n)) + ";\n";
    }
  }
  o += "  return vec3(";
  const char* ch[3] = {"r", "g", "b"};
  for (int c = 0; c < 3; ++c) {
    o += sr[c] != 0.0f ? "s." + std::string(ch[c]) + " / " + p + "_sigma_s." + ch[c] : std::string("avg");
    o += c < 2 ? ", " : ");\n}\n";
  }

  o += "// sum_i sigma_s,i,c p_i(mu) of one channel (0 r, 1 g, 2 b): the point/spot direct path's integrand.\n";
  o += "float " + p + "_point_sigma_s_phase(int channel, float mu) { return " + p + "_sigma_s_phase(mu)[channel]; }\n";
  o += "// Transmittance exp(-sigma_t d) per channel.\n";
  o += "vec3 " + p + "_transmittance(float d) { return " + per_channel("transmittance(" + p + "_sigma_t.#, d)") + "; }\n";
  o += "// (1 - exp(-sigma_t d)) / sigma_t per channel [length], exact as sigma_t -> 0.\n";
  o += "vec3 " + p + "_optical_segment_integral(float d) {\n  return " +
       per_channel("optical_segment_integral(" + p + "_sigma_t.#, d)") + ";\n}\n";
  o += "// Directional light of irradiance E over the view segment [0, depth]: radiance (kernel inscatter_directional).\n";
  o += "vec3 " + p + "_inscatter_directional(vec3 E, float mu, float depth) {\n  vec3 sp = " + p +
       "_sigma_s_phase(mu);\n  return E * " + per_channel("inscatter_directional(sp.#, " + p + "_sigma_t.#, depth)") +
       ";\n}\n";
  o += "// The same with the segment transmittance T = " + p + "_transmittance(depth) supplied (shared with compositing).\n";
  o += "vec3 " + p + "_inscatter_directional_t(vec3 E, float mu, float depth, vec3 T) {\n  vec3 sp = " + p +
       "_sigma_s_phase(mu);\n  return E * " +
       per_channel("inscatter_directional_t(sp.#, " + p + "_sigma_t.#, depth, T.#)") + ";\n}\n";
  o += "// With light-path extinction from the light's entry plane, ell0 = the light's path at the eye.\n";
  o += "vec3 " + p + "_inscatter_directional_extinct(vec3 E, float mu, float depth, float ell0) {\n  vec3 sp = " + p +
       "_sigma_s_phase(mu);\n  return E * " +
       per_channel("inscatter_directional_extinct(sp.#, " + p + "_sigma_t.#, depth, mu, ell0)") + ";\n}\n\n";
}

// kernels/point_inscatter.h declares this hook (GLSL has no callables) for its direct path.
void point_hook(std::string& o, const std::string& p) {
  o += "// The medium of kernels/point_inscatter.h's direct path (point_direct_segment) in this shader.\n";
  o += "float media_point_sigma_s_phase(int channel, float mu) { return " + p + "_point_sigma_s_phase(channel, mu); }\n\n";
}

void lut_section(std::string& o, const Medium& m, const std::string& p, const Options& opt, const LutInfo& l) {
  const int nt = int(m.terms().size());
  const int groups = lut_groups(nt);
  o += "// ---- " + p + ": the medium-only point/spot table (media/tables/medium_lut.h; kernels/point_light.h) ----\n";
  o += "// Term i of table layer L is component i % 4 of array layer L * " + p + "_lut_groups + i / 4;\n";
  o += "// sampler: linear filtering, clamp to edge, one mip level (media::shadergen::pack_lut_rgba).\n";
  o += "layout(set = " + std::to_string(opt.set) + ", binding = " + std::to_string(opt.binding) +
       ") uniform sampler2DArray " + p + "_lut;\n";
  o += "const float " + p + "_lut_nx = " + lit(double(l.nx)) + ";  // texels along x (xi)\n";
  o += "const float " + p + "_lut_nz = " + lit(double(l.nz)) + ";  // texels along z (optical scale)\n";
  o += "const int " + p + "_lut_layers = " + std::to_string(l.layers) + ";  // table layers\n";
  o += "const int " + p + "_lut_groups = " + std::to_string(groups) + ";  // array layers per table layer\n";
  o += "const int " + p + "_lut_layer_one = 0;  // tail weight 1: point lights, spotlights without falloff\n";
  if (l.layers == 3) {
    o += "const int " + p + "_lut_layer_sin = 1;  // tail weight sin(xi): spotlight fixed falloff\n";
    o += "const int " + p + "_lut_layer_cos = 2;  // tail weight cos(xi): spotlight fixed falloff\n";
  }
  o += "const float " + p + "_lut_peak_width = " + lit(l.peak_width) + ";  // w\n";
  o += "const float " + p + "_lut_back_peak_width = " + lit(l.back_peak_width) + ";  // w_b\n";
  o += "// sigma_s of terms 4g .. 4g + 3 for the channels r, g, b (the weights of one RGBA fetch).\n";
  for (int g = 0; g < groups; ++g) {
    o += "const vec4 " + p + "_lut_sigma_s" + std::to_string(g) + "[3] = vec4[3](";
    for (int c = 0; c < 3; ++c) {
      o += "vec4(";
      for (int k = 0; k < 4; ++k) {
        const int i = 4 * g + k;
        o += (i < nt ? lit(m.terms()[std::size_t(i)].sigma_s[c]) : std::string("0.0")) + (k < 3 ? ", " : ")");
      }
      o += c < 2 ? ", " : ");\n";
    }
  }
  o += "// Table coordinates (kernels/point_light.h): x from y = tan(xi) + sec(xi), z from u = sigma_t h.\n";
  o += "float " + p + "_lut_x(float y) { return point_lut_x_from_y(y, " + p + "_lut_peak_width, " + p +
       "_lut_back_peak_width); }\n";
  o += "float " + p + "_lut_z(float u, float y) { return point_lut_z_from_uy(u, y, point_lut_depth_width(" + p +
       "_lut_peak_width, " + p + "_lut_back_peak_width)); }\n";
  o += "float " + p + "_lut_envelope(float u, float y) { return point_lut_envelope(u, y, point_lut_depth_width(" + p +
       "_lut_peak_width, " + p + "_lut_back_peak_width)); }\n";
  o += "// R = T / F of terms 4 group .. 4 group + 3 at unit-range (x, z) of one table layer.\n";
  o += "vec4 " + p + "_lut_fetch(int table_layer, int group, float x, float z) {\n";
  if (l.filter == LutFilter::catmull_rom) {  // the table's filter: 4x4 texelFetch, kernels::lut_cubic_weights
    o += "  int layer = table_layer * " + p + "_lut_groups + group, fx, fz;\n  vec4 wx, wz, sum = vec4(0.0);\n";
    o += "  lut_cubic_weights(x * (" + p + "_lut_nx - 1.0), int(" + p + "_lut_nx), fx, wx.x, wx.y, wx.z, wx.w);\n";
    o += "  lut_cubic_weights(z * (" + p + "_lut_nz - 1.0), int(" + p + "_lut_nz), fz, wz.x, wz.y, wz.z, wz.w);\n";
    o += "  for (int j = 0; j < 4; ++j) {\n    vec4 row = vec4(0.0);\n";
    o += "    for (int i = 0; i < 4; ++i) row += wx[i] * texelFetch(" + p + "_lut, ivec3(fx + i, fz + j, layer), 0);\n";
    o += "    sum += wz[j] * row;\n  }\n  return sum;\n}\n";
  } else {
    o += "  vec3 c = vec3(lut_uv_from_unit(x, " + p + "_lut_nx), lut_uv_from_unit(z, " + p + "_lut_nz), float(table_layer * " +
         p + "_lut_groups + group));\n";
    o += "  return textureLod(" + p + "_lut, c, 0.0);\n}\n";
  }
  o += "// sum_i sigma_s,i,c R_i(x, z) for channel c (0 r, 1 g, 2 b).\n";
  o += "float " + p + "_lut_weighted_r(int table_layer, int channel, float x, float z) {\n  float s = 0.0;\n";
  for (int g = 0; g < groups; ++g) {
    o += "  s += dot(" + p + "_lut_fetch(table_layer, " + std::to_string(g) + ", x, z), " + p + "_lut_sigma_s" +
         std::to_string(g) + "[channel]);\n";
  }
  o += "  return s;\n}\n";
  o += "// sum_i sigma_s,i,c T_i(u, y): the tail of channel c at u = sigma_t,c h, finite y (y = inf: the tail is 0).\n";
  o += "float " + p + "_lut_tail(int table_layer, int channel, float u, float y) {\n";
  o += "  return " + p + "_lut_envelope(u, y) * " + p + "_lut_weighted_r(table_layer, channel, " + p + "_lut_x(y), " + p +
       "_lut_z(u, y));\n}\n";
  o += "// The tails of the three channels for a light at distance h from the ray.\n";
  o += "vec3 " + p + "_lut_tail3(int table_layer, float h, float y) {\n  return vec3(" + p + "_lut_tail(table_layer, 0, " +
       p + "_sigma_t.r * h, y), " + p + "_lut_tail(table_layer, 1, " + p + "_sigma_t.g * h, y),\n              " + p +
       "_lut_tail(table_layer, 2, " + p + "_sigma_t.b * h, y));\n}\n\n";
}

}  // namespace

// ---- public entry points ------------------------------------------------------------------------

LutInfo LutInfo::from(const MediumLut& lut) {
  LutInfo l;
  l.nx = lut.nx();
  l.nz = lut.nz();
  l.layers = lut.layers();
  l.peak_width = lut.peak_width();
  l.back_peak_width = lut.back_peak_width();
  l.filter = lut.filter();
  return l;
}

LutInfo LutInfo::for_medium(const Medium& medium) { return for_medium(medium, LutOptions{}); }

LutInfo LutInfo::for_medium(const Medium& medium, const LutOptions& options) {
  LutInfo l;
  l.nx = options.nx;
  l.nz = options.nz;
  l.layers = options.spot_layers ? 3 : 1;
  l.peak_width = MediumLut::peak_width_for(medium);
  l.back_peak_width = MediumLut::back_peak_width_for(medium);
  l.filter = options.filter;
  return l;
}

std::string generate_glsl(const Medium& medium, const Options& options) {
  validate_prefix(options.prefix);
  if (options.set < 0) fail("options.set", double(options.set), "must be >= 0");
  if (options.binding < 0) fail("options.binding", double(options.binding), "must be >= 0");
  check_expressible(medium);
  std::optional<LutInfo> lut;
  if (options.include_lut) {
    if (medium.terms().empty()) {
      fail("medium.terms", 0.0, "a table binding needs at least one phase term (set include_lut = false)");
    }
    lut = options.lut ? *options.lut : LutInfo::for_medium(medium);
    validate_lut(*lut);
  }
  const std::string& p = options.prefix;
  std::string o;
  if (options.emit_version) o += "#version 450\n";
  comment_block(o, medium, options, lut ? &*lut : nullptr);
  if (options.include_kernels) {
    o += flattened_kernels();
    o += "\n";
  }
  o += "#ifndef POLYVOL_SHADERGEN_" + p + "\n#define POLYVOL_SHADERGEN_" + p + "\n\n";
  constants(o, medium, p);
  functions(o, medium, p);
  if (options.define_point_hook) point_hook(o, p);
  if (lut) lut_section(o, medium, p, options, *lut);
  o += "#endif  // POLYVOL_SHADERGEN_" + p + "\n";
  return o;
}

std::vector<float> pack_lut_rgba(const MediumLut& lut) { return lut.pack_rgba(); }

}  // namespace media::shadergen
