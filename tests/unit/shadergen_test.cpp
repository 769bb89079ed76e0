// SPDX-License-Identifier: Apache-2.0
// media::shadergen and polyvol-shadergen: the generated GLSL compiles (glslc + spirv-val, no
// include extension) for every preset and for media that exercise every branch of the generator;
// its constants parse back to exactly float(value); the embedded kernels are the files on disk;
// prefixes isolate media in one shader; the CLI writes whole files or fails with one line.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "media/io/medium_json.h"
#include "media/tables/medium_lut.h"
#include "media/presets.h"
#include "media/shadergen/shadergen.h"

#ifndef POLYVOL_GLSLC
#error "POLYVOL_GLSLC must name glslc (tests/cmake/shadergen.cmake)"
#endif
#ifndef POLYVOL_KERNEL_DIR
#error "POLYVOL_KERNEL_DIR must name include/media/kernels (tests/cmake/shadergen.cmake)"
#endif

namespace fs = std::filesystem;
namespace sg = media::shadergen;
using media::Medium;
using media::PhaseFunction;
using media::Rgb;

namespace {

// ---- helpers --------------------------------------------------------------------------------------

// A fresh scratch folder per test (ctest may run tests in parallel).
fs::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "_" + info->name();
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  const fs::path dir = fs::temp_directory_path() / ("polyvol_shadergen_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Removes its scratch folder unless the test failed (then it is kept for inspection).
struct Scratch {
  fs::path path = scratch_dir();
  ~Scratch() {
    if (!::testing::Test::HasFailure()) {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  }
};

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::string quote(const std::string& s) { return "'" + s + "'"; }

int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t eol = text.find('\n', start);
    if (eol == std::string::npos) eol = text.size();
    out.push_back(text.substr(start, eol - start));
    start = eol + 1;
  }
  return out;
}

// Compiles a compute shader with glslc (Vulkan 1.2, no include directive) and validates the
// SPIR-V with spirv-val.  Returns "" on success, else the tools' output.
std::string compile_compute(const std::string& source, const fs::path& dir, const std::string& tag) {
  const fs::path src = dir / (tag + ".glsl"), spv = dir / (tag + ".spv"), log = dir / (tag + ".log");
  write_text(src, source);
  const std::string glslc = std::string(POLYVOL_GLSLC) + " --target-env=vulkan1.2 -fshader-stage=compute " +
                            quote(src.string()) + " -o " + quote(spv.string()) + " > " + quote(log.string()) + " 2>&1";
  if (run(glslc) != 0) return "glslc failed:\n" + read_text(log);
#ifdef POLYVOL_SPIRV_VAL
  const std::string val = std::string(POLYVOL_SPIRV_VAL) + " --target-env vulkan1.2 " + quote(spv.string()) + " > " +
                          quote(log.string()) + " 2>&1";
  if (run(val) != 0) return "spirv-val failed:\n" + read_text(log);
#endif
  return {};
}

// The medium part of a generated header (after its own guard), where its functions are defined.
std::string medium_section(const std::string& glsl, const std::string& prefix) {
  const std::string guard = "#define POLYVOL_SHADERGEN_" + prefix + "\n";
  const std::size_t at = glsl.find(guard);
  return at == std::string::npos ? std::string{} : glsl.substr(at);
}

// Names of the functions defined in the medium part ("float|vec3|vec4 NAME(" at a line start).
std::set<std::string> defined_functions(const std::string& glsl, const std::string& prefix) {
  std::set<std::string> out;
  for (const std::string& line : lines_of(medium_section(glsl, prefix))) {
    for (const char* type : {"float ", "vec3 ", "vec4 "}) {
      if (line.rfind(std::string(type) + prefix + "_", 0) != 0) continue;
      const std::size_t open = line.find('(');
      if (open == std::string::npos) continue;
      out.insert(line.substr(std::string(type).size(), open - std::string(type).size()));
    }
  }
  return out;
}

// GLSL statements calling every generated function of a header (and using every constant), and
// the set of functions called.
struct Calls {
  std::string code;
  std::set<std::string> functions;
};
Calls call_everything(const std::string& p, const Medium& m, bool lut, int lut_layers) {
  Calls c;
  auto fn = [&](const std::string& name) {
    c.functions.insert(p + "_" + name);
    return p + "_" + name;
  };
  std::string& s = c.code;
  for (std::size_t i = 0; i < m.terms().size(); ++i) s += "  acc += vec3(" + fn("term" + std::to_string(i) + "_phase") + "(mu));\n";
  s += "  acc += " + fn("sigma_s_phase") + "(mu) + " + fn("phase") + "(mu);\n";
  s += "  acc += vec3(" + fn("point_sigma_s_phase") + "(i % 3, mu));\n";
  s += "  acc += " + fn("transmittance") + "(10.0 * mu) + " + fn("optical_segment_integral") + "(10.0 * mu);\n";
  s += "  acc += " + fn("inscatter_directional") + "(vec3(1.0, 0.9, 0.8), mu, 40.0);\n";
  s += "  acc += " + fn("inscatter_directional_t") + "(vec3(1.0), mu, 40.0, " + p + "_transmittance(40.0));\n";
  s += "  acc += " + fn("inscatter_directional_extinct") + "(vec3(2.0), mu, 40.0, 3.0);\n";
  s += "  acc += " + p + "_sigma_s + " + p + "_sigma_a + " + p + "_sigma_t + " + p + "_albedo + vec3(float(" + p +
       "_term_count));\n";
  if (lut) {
    s += "  acc += " + fn("lut_fetch") + "(" + p + "_lut_layer_one, " + p + "_lut_groups - 1, 0.3, 0.5 + 0.5 * mu).rgb;\n";
    s += "  acc += vec3(" + fn("lut_weighted_r") + "(0, i % 3, 0.3, 0.2) + " + fn("lut_x") + "(1.0 + mu) + " +
         fn("lut_z") + "(0.2, 1.5) + " + fn("lut_envelope") + "(0.2, 1.5));\n";
    s += "  acc += vec3(" + fn("lut_tail") + "(" + p + "_lut_layers - 1, 2, 0.5, 1.0 + mu));\n";
    s += "  acc += " + fn("lut_tail3") + "(0, 2.0, 1.5) + vec3(" + p + "_lut_nx + " + p + "_lut_nz + " + p +
         "_lut_peak_width + " + p + "_lut_back_peak_width);\n";
    if (lut_layers == 3) {
      s += "  acc += " + p + "_lut_tail3(" + p + "_lut_layer_sin, 2.0, 1.5) - " + p + "_lut_tail3(" + p +
           "_lut_layer_cos, 2.0, 1.5);\n";
    }
  }
  return c;
}

// A compute shader around `headers` whose main runs `calls`.
std::string shader(const std::string& headers, const std::string& calls, bool with_version = true) {
  return std::string(with_version ? "#version 450\n" : "") + headers +
         "\nlayout(local_size_x = 64) in;\n"
         "layout(std430, set = 7, binding = 7) buffer Data { float v[]; } data;\n"
         "void main() {\n"
         "  int i = int(gl_GlobalInvocationID.x);\n"
         "  float mu = data.v[i];\n"
         "  vec3 acc = vec3(0.0);\n" +
         calls + "  data.v[i] = acc.r + acc.g + acc.b;\n}\n";
}

// Media that exercise the generator: a 3-term medium with HG g = −0.37 and Draine; a 6-term one
// (two RGBA groups in the table); GameWorks mode; a channel without scattering.
Medium three_term() {
  return Medium({{PhaseFunction::henyey_greenstein(-0.37), Rgb(0.013, 0.0171, 0.0229)},
                 {PhaseFunction::draine(0.61, 2.3), Rgb(0.0031, 0.0047, 0.0013)},
                 {PhaseFunction::jendersie_deon(7.3), Rgb(0.0213)}},
                Rgb(0.0021, 0.0017, 0.0013), media::PhaseMode::physical, "three-term");
}
Medium six_term() {
  return Medium({{PhaseFunction::isotropic(), Rgb(0.0011, 0.0013, 0.0017)},
                 {PhaseFunction::rayleigh(), Rgb(0.0019, 0.0023, 0.0029)},
                 {PhaseFunction::henyey_greenstein(0.71), Rgb(0.0031)},
                 {PhaseFunction::cornette_shanks(-0.23), Rgb(0.0037, 0.0041, 0.0043)},
                 {PhaseFunction::mie_hazy(), Rgb(0.0047)},
                 {PhaseFunction::mie_murky(), Rgb(0.0053, 0.0059, 0.0061)}},
                Rgb(0.0007), media::PhaseMode::physical, "six-term");
}
Medium gameworks_medium() {
  return Medium({{PhaseFunction::rayleigh(), Rgb(0.596e-5, 1.324e-5, 3.310e-5)},
                 {PhaseFunction::henyey_greenstein(-0.37), Rgb(0.00023)},
                 {PhaseFunction::mie_murky(), Rgb(0.0011)}},
                Rgb(1.3e-4), media::PhaseMode::gameworks, "gameworks-mode");
}
Medium red_only() {
  return Medium({{PhaseFunction::henyey_greenstein(0.37), Rgb(0.013, 0.0, 0.0)},
                 {PhaseFunction::rayleigh(), Rgb(0.0021, 0.0, 0.0)}},
                Rgb(0.0, 0.0031, 0.0), media::PhaseMode::physical, "red-only");
}

std::vector<Medium> all_test_media() {
  std::vector<Medium> out;
  for (const std::string& n : media::presets::names()) out.push_back(*media::presets::by_name(n));
  out.push_back(three_term());
  out.push_back(six_term());
  out.push_back(gameworks_medium());
  out.push_back(red_only());
  return out;
}

// The literal values of `const TYPE NAME = …;` (a float, a vecN(…) or a vec4[3](…)), or empty.
std::vector<std::string> const_literals(const std::string& glsl, const std::string& name) {
  std::vector<std::string> out;
  for (const std::string& line : lines_of(glsl)) {
    if (line.rfind("const ", 0) != 0) continue;
    const std::size_t sp = line.find(' ', 6);
    if (sp == std::string::npos || (line.compare(sp + 1, name.size() + 1, name + " ") != 0 &&
                                    line.compare(sp + 1, name.size() + 1, name + "[") != 0)) {
      continue;
    }
    std::string rhs = line.substr(line.find('=') + 1);
    rhs = rhs.substr(0, rhs.find(';'));
    std::string tok;
    auto flush = [&] {
      if (!tok.empty() && (std::isdigit(static_cast<unsigned char>(tok[0])) || tok[0] == '-')) out.push_back(tok);
      tok.clear();
    };
    for (std::size_t i = 0; i < rhs.size(); ++i) {
      const char ch = rhs[i];
      if (ch == '(' || ch == ')' || ch == ',' || ch == ' ') {
        flush();
      } else if (ch == '[') {  // skip an array size
        tok.clear();
        i = rhs.find(']', i);
      } else {
        tok += ch;
      }
    }
    flush();
    return out;
  }
  return out;
}

// Parses a GLSL float literal both ways a compiler might (straight to float; via double) and
// checks both give the bits of `want`.
::testing::AssertionResult reads_back_as(const std::string& literal, float want) {
  float f = 0.0f;
  double d = 0.0;
  const char* end = literal.data() + literal.size();
  const auto rf = std::from_chars(literal.data(), end, f);
  const auto rd = std::from_chars(literal.data(), end, d);
  if (rf.ec != std::errc() || rf.ptr != end || rd.ec != std::errc() || rd.ptr != end) {
    return ::testing::AssertionFailure() << "'" << literal << "' is not a number";
  }
  if (std::bit_cast<std::uint32_t>(f) != std::bit_cast<std::uint32_t>(want) ||
      std::bit_cast<std::uint32_t>(float(d)) != std::bit_cast<std::uint32_t>(want)) {
    return ::testing::AssertionFailure() << "'" << literal << "' reads as " << f << " / " << float(d) << ", want "
                                         << want;
  }
  return ::testing::AssertionSuccess();
}

void expect_const(const std::string& glsl, const std::string& name, const std::vector<double>& values) {
  const std::vector<std::string> lits = const_literals(glsl, name);
  ASSERT_EQ(lits.size(), values.size()) << name;
  for (std::size_t i = 0; i < lits.size(); ++i) {
    EXPECT_TRUE(reads_back_as(lits[i], float(values[i]))) << name << "[" << i << "]";
  }
}
std::vector<double> rgb(const Rgb& v) { return {v.r, v.g, v.b}; }

// ---- the embedded kernels -------------------------------------------------------------------------

TEST(ShadergenKernels, EmbeddedTextIsTheFilesOnDisk) {
  std::set<std::string> on_disk;
  for (const auto& e : fs::directory_iterator(POLYVOL_KERNEL_DIR)) {
    if (e.path().extension() == ".h") on_disk.insert(e.path().filename().string());
  }
  std::set<std::string> embedded;
  for (const sg::KernelSource& k : sg::kernel_sources()) {
    embedded.insert(std::string(k.name));
    EXPECT_EQ(std::string(k.text), read_text(fs::path(POLYVOL_KERNEL_DIR) / std::string(k.name)))
        << k.name << " differs from the file: rebuild (the embedding re-runs when a kernel changes)";
  }
  EXPECT_EQ(embedded, on_disk) << "every header of include/media/kernels/ is embedded";
  EXPECT_TRUE(embedded.count("all.h") && embedded.count("prelude.h"));
}

// The flattened block is all.h with each #include "x" line commented and x's lines spliced in
// after it: every reached file's lines appear in order, byte for byte, and nothing else is added.
TEST(ShadergenKernels, FlattenedKernelsAreTheSourcesWithIncludesResolved) {
  const std::string flat = sg::flattened_kernels();
  const fs::path dir(POLYVOL_KERNEL_DIR);
  // Files reached from all.h through quoted includes (the kernels include only kernels).
  std::vector<std::string> reached{"all.h"};
  for (std::size_t i = 0; i < reached.size(); ++i) {
    for (const std::string& line : lines_of(read_text(dir / reached[i]))) {
      const std::size_t q = line.find("#include \"");
      if (q == std::string::npos || line.find_first_not_of(" \t") != q) continue;
      const std::string name = line.substr(q + 10, line.find('"', q + 10) - q - 10);
      if (std::find(reached.begin(), reached.end(), name) == reached.end()) reached.push_back(name);
    }
  }
  const std::vector<std::string> out = lines_of(flat);
  std::size_t total = 0;
  for (const std::string& name : reached) {
    const std::vector<std::string> src = lines_of(read_text(dir / name));
    total += src.size();
    std::size_t at = 0;
    for (const std::string& line : src) {
      const bool include = line.rfind("#include \"", 0) == 0;
      const std::string want = include ? "// " + line + "  (flattened by polyvol-shadergen)" : line;
      while (at < out.size() && out[at] != want) ++at;
      ASSERT_LT(at, out.size()) << name << ": line not found in order: " << line;
      ++at;
    }
  }
  EXPECT_EQ(out.size(), total) << "one output line per source line";
  // Prelude first: its whole text precedes every other kernel's guard.
  const std::string prelude = read_text(dir / "prelude.h");
  const std::size_t p = flat.find(prelude);
  ASSERT_NE(p, std::string::npos) << "prelude.h is emitted contiguously";
  for (const std::string& name : reached) {
    if (name == "all.h" || name == "prelude.h") continue;
    // Its first 40 characters after the licence line (the same line opens every kernel).
    std::string head = read_text(dir / name);
    if (head.rfind("// SPDX-License-Identifier:", 0) == 0) head = head.substr(head.find('\n') + 1);
    const std::size_t g = flat.find(head.substr(0, 40));
    EXPECT_LT(p, g) << name;
  }
  // No include directive is left for the GLSL preprocessor.
  for (const std::string& line : out) {
    const std::size_t h = line.find_first_not_of(" \t");
    if (h == std::string::npos || line[h] != '#') continue;
    EXPECT_EQ(line.find("include \""), std::string::npos) << line;
  }
}

TEST(ShadergenKernels, FlattenedKernelsCompileWithoutTheIncludeExtension) {
  const Scratch scratch;
  const fs::path& dir = scratch.path;
  const std::string body = "  acc += vec3(phase_hg(mu, -0.37) + inscatter_directional(0.01, 0.015, mu));\n";
  EXPECT_EQ(compile_compute(shader(sg::flattened_kernels(), body), dir, "kernels"), "");
}

// ---- literals -------------------------------------------------------------------------------------

TEST(ShadergenLiterals, EveryFloatReadsBackExactly) {
  std::mt19937 rng(20240613u);
  std::uniform_int_distribution<std::uint32_t> bits;
  int tested = 0;
  while (tested < 200000) {
    const float f = std::bit_cast<float>(bits(rng));
    if (!std::isfinite(f)) continue;
    const std::string s = sg::glsl_float(f);
    ASSERT_TRUE(reads_back_as(s, f)) << s;
    ASSERT_NE(s.find_first_of(".e"), std::string::npos) << s << " would be a GLSL int";
    ++tested;
  }
  for (float f : {0.0f, 1.0f, -0.37f, 0.37f, 1e-5f, 3.310e-5f, 2048.0f, 16777216.0f, 1.17549435e-38f,
                  3.40282347e38f, 1.4e-45f}) {
    EXPECT_TRUE(reads_back_as(sg::glsl_float(f), f)) << sg::glsl_float(f);
  }
  EXPECT_EQ(sg::glsl_float(1.0f), "1.0");
  EXPECT_EQ(sg::glsl_float(-0.37f), "-0.37");  // shortest digits where they are safe
  EXPECT_EQ(sg::glsl_float(2048.0f), "2048.0");
  EXPECT_THROW(sg::glsl_float(HUGE_VALF), media::ValidationError);
}

TEST(ShadergenLiterals, ConstantsRoundTripExactly) {
  for (const Medium& m : all_test_media()) {
    SCOPED_TRACE(m.name());
    const std::string g = sg::generate_glsl(m);
    expect_const(g, "medium_sigma_s", rgb(m.sigma_s()));
    expect_const(g, "medium_sigma_a", rgb(m.absorption()));
    expect_const(g, "medium_sigma_t", rgb(m.sigma_t()));
    expect_const(g, "medium_albedo", rgb(m.albedo()));
    for (std::size_t i = 0; i < m.terms().size(); ++i) {
      const media::PhaseTerm& t = m.terms()[i];
      const std::string term = "medium_term" + std::to_string(i);
      expect_const(g, term + "_sigma_s", rgb(t.sigma_s));
      using media::PhaseType;
      if (t.phase.type == PhaseType::henyey_greenstein || t.phase.type == PhaseType::cornette_shanks ||
          t.phase.type == PhaseType::draine) {
        expect_const(g, term + "_g", {t.phase.g});
      }
      if (t.phase.type == PhaseType::draine) expect_const(g, term + "_alpha", {t.phase.alpha});
      if (t.phase.type == PhaseType::jendersie_deon) expect_const(g, term + "_diameter_um", {t.phase.diameter_um});
    }
    expect_const(g, "medium_lut_peak_width", {media::MediumLut::peak_width_for(m)});
    expect_const(g, "medium_lut_back_peak_width", {media::MediumLut::back_peak_width_for(m)});
    expect_const(g, "medium_lut_nx", {384.0});
    expect_const(g, "medium_lut_nz", {168.0});
    // The RGBA fetch weights: σ_s of terms 4k..4k+3 per channel, zero-padded.
    const int nt = int(m.terms().size());
    for (int k = 0; k < sg::lut_groups(nt); ++k) {
      std::vector<double> w;
      for (int c = 0; c < 3; ++c) {
        for (int j = 0; j < 4; ++j) w.push_back(4 * k + j < nt ? m.terms()[std::size_t(4 * k + j)].sigma_s[c] : 0.0);
      }
      expect_const(g, "medium_lut_sigma_s" + std::to_string(k), w);
    }
  }
}

// ---- the generated header -------------------------------------------------------------------------

TEST(ShadergenGlsl, EveryTestMediumCompilesAndEveryFunctionIsCalled) {
  const Scratch scratch;
  const fs::path& dir = scratch.path;
  int n = 0;
  for (const Medium& m : all_test_media()) {
    for (int layers : {3, 1}) {
      SCOPED_TRACE(m.name() + ", " + std::to_string(layers) + " table layers");
      sg::Options o;
      o.set = 1;
      o.binding = 2;
      o.lut = sg::LutInfo::for_medium(m);
      o.lut->layers = layers;
      const std::string header = sg::generate_glsl(m, o);
      const Calls calls = call_everything("medium", m, true, layers);
      EXPECT_EQ(defined_functions(header, "medium"), calls.functions) << "the shader calls every generated function";
      const std::string tag = std::string("m") + std::to_string(n++);
      EXPECT_EQ(compile_compute(shader(header, calls.code), dir, tag), "");
    }
  }
}

TEST(ShadergenGlsl, WithoutTableAndVacuumCompile) {
  const Scratch scratch;
  const fs::path& dir = scratch.path;
  sg::Options o;
  o.include_lut = false;
  for (const Medium& m : {media::presets::fog(), Medium(), red_only()}) {
    SCOPED_TRACE(m.name());
    const std::string header = sg::generate_glsl(m, o);
    EXPECT_EQ(medium_section(header, "medium").find("sampler2DArray"), std::string::npos);
    const Calls calls = call_everything("medium", m, false, 0);
    EXPECT_EQ(defined_functions(header, "medium"), calls.functions);
    EXPECT_EQ(compile_compute(shader(header, calls.code), dir, "nolut_" + std::to_string(m.terms().size())), "");
  }
  EXPECT_THROW(sg::generate_glsl(Medium()), media::ValidationError) << "a table needs a phase term";
}

TEST(ShadergenGlsl, VersionLineMakesACompleteShaderPrologue) {
  const Scratch scratch;
  const fs::path& dir = scratch.path;
  sg::Options o;
  o.emit_version = true;
  const Medium m = three_term();
  const std::string header = sg::generate_glsl(m, o);
  EXPECT_EQ(header.rfind("#version 450\n", 0), 0u);
  EXPECT_EQ(sg::generate_glsl(m).find("#version"), std::string::npos) << "default: a header to include";
  // Also reaches kernels/point_inscatter.h's direct path through the hook this header defines.
  const std::string direct = "  acc += vec3(point_direct_segment(i % 3, 0.3, -1.0, 0.5, 0.9, 8));\n";
  EXPECT_NE(header.find("float media_point_sigma_s_phase(int channel, float mu) { return "
                        "medium_point_sigma_s_phase(channel, mu); }"),
            std::string::npos);
  EXPECT_EQ(compile_compute(shader(header, call_everything("medium", m, true, 3).code + direct, false), dir, "v"), "");
}

TEST(ShadergenGlsl, PrefixesIsolateMediaInOneShader) {
  const Scratch scratch;
  const fs::path& dir = scratch.path;
  const Medium fog = media::presets::fog(), three = three_term(), gw = gameworks_medium();
  sg::Options a, b, c;
  a.prefix = "fog";
  b.prefix = "mix3";
  b.binding = 1;
  c.prefix = "Gw2";
  c.set = 2;
  c.include_kernels = false;  // relies on the kernels of the headers above
  b.define_point_hook = false;  // one medium per shader defines kernels/point_inscatter.h's hook
  c.define_point_hook = false;
  const std::string headers = sg::generate_glsl(fog, a) + sg::generate_glsl(three, b) + sg::generate_glsl(gw, c);
  const std::string calls = call_everything("fog", fog, true, 3).code + call_everything("mix3", three, true, 3).code +
                            call_everything("Gw2", gw, true, 3).code;
  EXPECT_EQ(compile_compute(shader(headers, calls), dir, "three_media"), "");
  // The same header twice (same prefix) is harmless: its guard skips the second copy.
  const std::string twice = sg::generate_glsl(fog, a) + sg::generate_glsl(fog, a);
  // Two media both defining the unprefixed hook do not compile: the option exists for that.
  sg::Options b_hook = b;
  b_hook.define_point_hook = true;
  EXPECT_NE(compile_compute(shader(sg::generate_glsl(fog, a) + sg::generate_glsl(three, b_hook),
                                   call_everything("fog", fog, true, 3).code),
                            dir, "two_hooks"),
            "");
  EXPECT_EQ(compile_compute(shader(twice, call_everything("fog", fog, true, 3).code), dir, "twice"), "");
}

TEST(ShadergenGlsl, KernelsMayComeFromTheCaller) {
  const Scratch scratch;
  const fs::path& dir = scratch.path;
  sg::Options o;
  o.include_kernels = false;
  const Medium m = six_term();
  const std::string header = sg::generate_glsl(m, o);
  EXPECT_EQ(header.find("MEDIA_KERNELS_PRELUDE_H"), std::string::npos);
  EXPECT_EQ(compile_compute(shader(sg::flattened_kernels() + header, call_everything("medium", m, true, 3).code), dir,
                            "caller_kernels"),
            "");
}

TEST(ShadergenGlsl, EvaluationModeSelectsTheKernels) {
  const std::string gw = sg::generate_glsl(gameworks_medium());
  EXPECT_NE(gw.find("float medium_term0_phase(float mu) { return phase_gameworks_rayleigh(mu); }"), std::string::npos);
  EXPECT_NE(gw.find("float medium_term1_phase(float mu) { return phase_gameworks_hg(mu, medium_term1_g); }"),
            std::string::npos);
  EXPECT_NE(gw.find("float medium_term2_phase(float mu) { return phase_gameworks_mie_murky(mu); }"), std::string::npos);
  const std::string phys = sg::generate_glsl(three_term());
  const std::string section = medium_section(phys, "medium");
  EXPECT_EQ(section.find("phase_gameworks"), std::string::npos);
  EXPECT_NE(section.find("return phase_hg(mu, medium_term0_g);"), std::string::npos);
  EXPECT_NE(section.find("return phase_draine(mu, medium_term1_g, medium_term1_alpha);"), std::string::npos);
  EXPECT_NE(section.find("return phase_jendersie_deon(mu, medium_term2_diameter_um);"), std::string::npos);
}

TEST(ShadergenGlsl, CommentBlockCarriesVersionAndMediumJson) {
  const Medium m = three_term();
  sg::Options o;
  o.set = 3;
  o.binding = 5;
  const std::string g = sg::generate_glsl(m, o);
  EXPECT_EQ(g, sg::generate_glsl(m, o)) << "deterministic";
  EXPECT_EQ(g.rfind("// Generated by polyvol-shadergen (polyvol " + std::string(sg::polyvol_version()) + ")", 0), 0u);
  EXPECT_FALSE(sg::polyvol_version().empty());
  for (const std::string& line : lines_of(media::to_json(m))) EXPECT_NE(g.find("//   " + line + "\n"), std::string::npos) << line;
  EXPECT_NE(g.find("layout(set = 3, binding = 5) uniform sampler2DArray medium_lut;"), std::string::npos);
}

TEST(ShadergenGlsl, RejectsWhatItCannotExpress) {
  const Medium fog = media::presets::fog();
  auto field_of = [&](const Medium& m, const sg::Options& o) {
    try {
      sg::generate_glsl(m, o);
    } catch (const media::ValidationError& e) {
      return e.field();
    }
    return std::string("(no error)");
  };
  for (const char* bad : {"", "9lives", "a-b", "a__b", "trailing_", "gl_fog", "fo g"}) {
    sg::Options o;
    o.prefix = bad;
    EXPECT_EQ(field_of(fog, o), "options.prefix") << "'" << bad << "'";
  }
  sg::Options o;
  o.set = -1;
  EXPECT_EQ(field_of(fog, o), "options.set");
  o = {};
  o.binding = -2;
  EXPECT_EQ(field_of(fog, o), "options.binding");
  o = {};
  o.lut = sg::LutInfo{};
  o.lut->nx = 4;
  EXPECT_EQ(field_of(fog, o), "options.lut.nx");
  o.lut = sg::LutInfo{};
  o.lut->layers = 2;
  EXPECT_EQ(field_of(fog, o), "options.lut.layers");
  o.lut = sg::LutInfo{};
  o.lut->peak_width = 0.0;
  EXPECT_EQ(field_of(fog, o), "options.lut.peak_width");
  const auto table = std::make_shared<media::TabulatedPhase>(std::vector<double>{-1.0, 0.0, 1.0},
                                                             std::vector<double>{1.0, 2.0, 5.0});
  const Medium tab({{PhaseFunction::henyey_greenstein(0.3), Rgb(0.01)}, {PhaseFunction::tabulated(table), Rgb(0.02)}},
                   Rgb(0.0));
  EXPECT_EQ(field_of(tab, {}), "terms[1].type");
}

// ---- the table's metadata and GPU layout ----------------------------------------------------------

TEST(ShadergenLut, MetadataMatchesABuiltTable) {
  const Medium m = six_term();
  media::LutOptions lo;
  lo.nx = 9;
  lo.nz = 8;
  lo.spot_layers = false;
  const media::MediumLut lut = media::MediumLut::build(m, lo);
  const sg::LutInfo a = sg::LutInfo::from(lut), b = sg::LutInfo::for_medium(m, lo);
  EXPECT_EQ(a.nx, 9);
  EXPECT_EQ(a.nz, 8);
  EXPECT_EQ(a.layers, 1);
  EXPECT_EQ(a.nx, b.nx);
  EXPECT_EQ(a.nz, b.nz);
  EXPECT_EQ(a.layers, b.layers);
  EXPECT_EQ(a.peak_width, b.peak_width);
  EXPECT_EQ(a.back_peak_width, b.back_peak_width);
  const sg::LutInfo d = sg::LutInfo::for_medium(m), def{};
  EXPECT_EQ(d.nx, media::LutOptions{}.nx);
  EXPECT_EQ(d.nz, media::LutOptions{}.nz);
  EXPECT_EQ(d.layers, 3);
  EXPECT_EQ(def.nx, media::LutOptions{}.nx) << "LutInfo's defaults are MediumLut::build's";
  EXPECT_EQ(def.nz, media::LutOptions{}.nz);

  // Packing: term i of layer l at array layer l·groups + i/4, component i%4, zero padding.
  const std::vector<float> packed = sg::pack_lut_rgba(lut);
  const int nt = lut.channels(), groups = sg::lut_groups(nt);
  ASSERT_EQ(groups, 2);
  ASSERT_EQ(packed.size(), std::size_t(lut.layers() * groups * lut.nz() * lut.nx() * 4));
  for (int al = 0; al < lut.layers() * groups; ++al) {
    for (int iz = 0; iz < lut.nz(); ++iz) {
      for (int ix = 0; ix < lut.nx(); ++ix) {
        for (int k = 0; k < 4; ++k) {
          const int term = (al % groups) * 4 + k;
          const float want = term < nt ? lut.texel(al / groups, ix, iz, term) : 0.0f;
          EXPECT_EQ(packed[((std::size_t(al) * lut.nz() + iz) * lut.nx() + ix) * 4 + k], want);
        }
      }
    }
  }
  EXPECT_EQ(sg::lut_array_layer(2, 5, 6), 5);
}

// ---- the CLI --------------------------------------------------------------------------------------

#ifdef POLYVOL_SHADERGEN_EXE
struct CliResult {
  int rc;
  std::string out, err;
};
CliResult cli(const fs::path& dir, const std::string& args) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const int rc = run(std::string(POLYVOL_SHADERGEN_EXE) + " " + args + " > " + quote(out.string()) + " 2> " +
                     quote(err.string()));
  CliResult r{rc, read_text(out), read_text(err)};
  fs::remove(out);
  fs::remove(err);
  return r;
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> s;
  for (const auto& e : fs::directory_iterator(dir)) s.insert(e.path().filename().string());
  return s;
}

TEST(ShadergenCli, WritesTheHeaderOfAPresetOrAFile) {
  const Scratch scratch;
  const fs::path& dir = scratch.path;
  const fs::path out = dir / "fog.glsl";
  CliResult r = cli(dir, "--medium fog --out " + quote(out.string()) + " --set 1 --binding 4 --prefix fogp");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("wrote"), std::string::npos);
  sg::Options o;
  o.prefix = "fogp";
  o.set = 1;
  o.binding = 4;
  EXPECT_EQ(read_text(out), sg::generate_glsl(media::presets::fog(), o));

  const Medium m = three_term();
  ASSERT_TRUE(media::save_medium(m, (dir / "three.json").string()));
  const fs::path out2 = dir / "three.glsl";
  r = cli(dir, "--medium " + quote((dir / "three.json").string()) + " --out " + quote(out2.string()) +
                   " --no-lut --emit-version");
  ASSERT_EQ(r.rc, 0) << r.err;
  sg::Options o2;
  o2.include_lut = false;
  o2.emit_version = true;
  EXPECT_EQ(read_text(out2), sg::generate_glsl(m, o2));
  EXPECT_EQ(compile_compute(shader(read_text(out2), call_everything("medium", m, false, 0).code, false), dir, "cli"), "");

  const fs::path out3 = dir / "small.glsl";
  r = cli(dir, "--medium haze --out " + quote(out3.string()) + " --lut-size 256x128 --lut-tables point --no-kernels");
  ASSERT_EQ(r.rc, 0) << r.err;
  sg::Options o3;
  o3.include_kernels = false;
  media::LutOptions lo;
  lo.nx = 256;
  lo.nz = 128;
  lo.spot_layers = false;
  o3.lut = sg::LutInfo::for_medium(media::presets::haze(), lo);
  EXPECT_EQ(read_text(out3), sg::generate_glsl(media::presets::haze(), o3));
}

TEST(ShadergenCli, Help) {
  const Scratch scratch;
  const fs::path& dir = scratch.path;
  const CliResult r = cli(dir, "--help");
  EXPECT_EQ(r.rc, 0);
  for (const char* opt : {"--medium", "--out", "--set", "--binding", "--prefix", "--no-lut"}) {
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
  }
}

TEST(ShadergenCli, BadInputFailsWithOneLineAndLeavesNoFile) {
  const Scratch scratch;
  const fs::path& dir = scratch.path;
  write_text(dir / "broken.json", "{ \"polyvol_medium\": 1, \"terms\": [ ");
  write_text(dir / "invalid.json",
             "{\"polyvol_medium\": 1, \"absorption\": [0, 0, 0], \"terms\": [{\"type\": \"henyey_greenstein\", "
             "\"sigma_s\": [0.1, 0.1, 0.1], \"g\": 1.5}]}");
  write_text(dir / "tabulated.json",
             "{\"polyvol_medium\": 1, \"absorption\": [0, 0, 0], \"terms\": [{\"type\": \"tabulated\", "
             "\"sigma_s\": [0.1, 0.1, 0.1], \"mu\": [-1, 1], \"value\": [1, 2]}]}");
  fs::create_directories(dir / "a_directory");
  const std::set<std::string> before = listing(dir);
  const std::string out = quote((dir / "out.glsl").string());
  const std::string cases[] = {
      "--medium no-such-medium --out " + out,                                    // unknown preset
      "--medium " + quote((dir / "missing.json").string()) + " --out " + out,    // unreadable file
      "--medium " + quote((dir / "a_directory").string()) + " --out " + out,     // a directory
      "--medium " + quote((dir / "broken.json").string()) + " --out " + out,     // malformed JSON
      "--medium " + quote((dir / "invalid.json").string()) + " --out " + out,    // g = 1.5
      "--medium " + quote((dir / "tabulated.json").string()) + " --out " + out,  // no GLSL kernel
      "--medium fog --out " + quote((dir / "no" / "such" / "dir.glsl").string()),
      "--medium fog --out " + quote((dir / "a_directory").string()),
      "--medium fog --out " + out + " --prefix 9lives",
      "--medium fog --out " + out + " --set -1",
      "--medium fog --out " + out + " --binding x",
      "--medium fog --out " + out + " --lut-size 100",
      "--medium fog --out " + out + " --lut-tables spot",
      "--medium fog --out " + out + " --no-such-option",
      "--out " + out,
      "--medium fog",
  };
  for (const std::string& args : cases) {
    SCOPED_TRACE(args);
    const CliResult r = cli(dir, args);
    EXPECT_NE(r.rc, 0);
    EXPECT_EQ(r.err.rfind("polyvol-shadergen: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(listing(dir), before) << "no output or temporary file is left";
    EXPECT_TRUE(fs::is_directory(dir / "a_directory"));
  }
}
#endif

}  // namespace
