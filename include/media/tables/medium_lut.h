// SPDX-License-Identifier: Apache-2.0
// The medium-only point/spot-light table (docs/design.md §4.3, §4.6) and the point-light in-scatter
// from two lookups per channel.  Math and parameterisation: kernels/point_light.h; the build
// (MediumLut::build and the tail quadrature below, compiled in polyvol::lut: lut/medium_lut.cpp)
// shares its column geometry, nodes and edges with the device bake through kernels/point_tail.h.
//
// Layers (one per tail weight w): 0 — w = 1 (point lights, spotlights without falloff),
// 1 — w = sin ξ, 2 — w = cos ξ (spotlights with the fixed falloff).  Channels: one per phase
// term of the medium, so one lookup per colour channel fetches every term (on the GPU the
// channels pack into RGBA array layers).  Layout of data(): [layer][iz][ix][term], row-major.
//
// Error model (tests/point_lut_test.cpp measures it over 2e4 random rays, lights and media):
// Catmull–Rom interpolation (the default LutFilter) of the smooth R = T/F is O(Δ³), bilinear
// O(Δ²); the default 384×168 table (lut_defaults.h, 252 KB per term and layer in fp32) is within
// the stated bounds (≤ 1e-4 relative in fp32, ≤ 2e-3 in fp16) of the in-scatter for that test's
// media (HG lobes to |g| = 0.9999 both ways, Draine α = 250, Jendersie–d'Eon fog of 2–20 µm);
// fp16 storage adds ≤ 2^-11 per texel.  Bilinear needs 16× the texels for less (2048×512:
// ~1e-4 on the milder media only).  Mixtures of two near-delta poles and other sizes err more
// (tests/lut_domain_test.cpp sweeps them): what a table honours is the bound its bake measured
// (media/tables/error_model.h), which polyvol-bake stores and --check re-measures.  The
// two-lookup difference E_a T_a − E_b T_b can cancel when the
// segment carries a small part of the tail from its start (a short segment far from the light);
// its exact amplification κ = E_a T_a / (E_a T_a − E_b T_b) is known after the lookups, and
// where κ exceeds 2 the segment — then optically thin across (E_b T_b ≥ E_a T_a / 2), or a long
// segment both of whose tails hold a strongly backward lobe's mass beyond it — is integrated
// directly by composite Gauss–Legendre (8 panels × 8 points, graded towards a pole of ξ that the
// segment nears, kernels/point_inscatter.h) in ξ instead; this keeps the table's relative error
// from being amplified more than 2×.
#ifndef MEDIA_POINT_LUT_H
#define MEDIA_POINT_LUT_H

#include <algorithm>
#include <cmath>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "media/color.h"
#include "media/errors.h"
#include "media/half.h"
#include "media/kernels/point_inscatter.h"
#include "media/kernels/point_light.h"
#include "media/kernels/transmittance.h"
#include "media/light_ray.h"
#include "media/lut_defaults.h"
#include "media/medium.h"
#include "media/memory_limit.h"
#include "media/parallel.h"  // Cancel (LutOptions::cancel)
#include "media/point_light.h"  // PointLight
#include "media/quadrature.h"

namespace media {

enum class LutPrecision { f32, f16 };
inline std::string_view to_string(LutPrecision p) { return p == LutPrecision::f16 ? "f16" : "f32"; }

enum LutLayer : int { lut_layer_one = 0, lut_layer_sin = 1, lut_layer_cos = 2 };

// Limits of a table (the LUT file format, media/lut/lut_file.h, holds the same): nx, nz ∈ [8, lut_max_size],
// 1 … lut_max_terms phase terms.  MediumLut::build also caps the work: nx·nz ≤ lut_max_texels
// (the build takes ≈ 1 µs per texel per core for one term and three layers, so the cap is
// ≈ 20 s on one core) and the memory (4 bytes per layer, texel and term) at
// half the physical memory (media/memory_limit.h).  Every limit is checked before any work.
inline constexpr int lut_max_size = 16384;
inline constexpr int lut_max_terms = 256;
inline constexpr long long lut_max_texels = 1LL << 24;

struct LutOptions {
  int nx = lut_default_nx;      // texels along x (ξ), 8 … lut_max_size (lut_defaults.h)
  int nz = lut_default_nz;      // texels along z (optical scale), 8 … lut_max_size (lut_defaults.h)
  LutPrecision precision = LutPrecision::f32;
  bool spot_layers = true;      // also build the sin ξ and cos ξ layers (spotlight fixed falloff)
  int threads = 0;              // 0: std::thread::hardware_concurrency()
  // Called with the fraction done, on the calling thread, after each column it completes (and with 1
  // at the end).  It may throw: the build then stops its workers, joins them and rethrows.
  std::function<void(double)> progress;
  const Cancel* cancel = nullptr;  // polled once per column; once requested, build throws Cancelled
  LutFilter filter = lut_default_filter;  // how lookup() (and the GPU) filter the table
};

class MediumLut {
 public:
  MediumLut() = default;
  // Builds the table for `medium` (physical or GameWorks phases alike: the table integrates the
  // medium's own p_i; a medium without phase terms gives a table of no channels).  Throws ValidationError for what check_build refuses (before any work), and
  // whatever options.progress throws, or Cancelled.
  static MediumLut build(const Medium& medium, const LutOptions& options = {});
  // The limits above for this medium and these options, without any work: ValidationError naming
  // "lut.nx", "lut.nz", "medium.terms" or "lut.size" (with the memory estimate in the message).
  static void check_build(const Medium& medium, const LutOptions& options);
  // Adopts existing data (e.g. loaded from a file); validates sizes (the limits above but the work
  // caps) and finiteness.
  MediumLut(Medium medium, int nx, int nz, int layers, LutPrecision precision, std::vector<float> data,
            LutFilter filter = LutFilter::catmull_rom);

  int nx() const { return nx_; }
  int nz() const { return nz_; }
  int layers() const { return layers_; }
  int channels() const { return int(medium_.terms().size()); }
  LutPrecision precision() const { return precision_; }
  LutFilter filter() const { return filter_; }
  const Medium& medium() const { return medium_; }
  const std::vector<float>& data() const { return data_; }

  // The GPU layout (one definition for the renderer, the GPU tests and media::shadergen): a
  // sampler2DArray of RGBA texels where four phase terms share a texel — term i of table layer l
  // sits in array layer l·rgba_groups() + i/4, component i%4 (unused components 0); the returned
  // data are [array layer][iz][ix][rgba].  A medium without phase terms (a vacuum, a pure
  // absorber: channels() = 0, data() empty, every in-scatter 0) still packs one zero group per
  // table layer, so that its GPU image has layers.
  int rgba_groups() const { return std::max(1, (channels() + 3) / 4); }
  int rgba_array_layers() const { return layers_ * rgba_groups(); }
  std::vector<float> pack_rgba() const {
    const std::size_t nx = std::size_t(nx_), nz = std::size_t(nz_), groups = std::size_t(rgba_groups());
    std::vector<float> out(std::size_t(rgba_array_layers()) * nz * nx * 4, 0.0f);
    for (int l = 0; l < layers_; ++l) {
      for (std::size_t iz = 0; iz < nz; ++iz) {
        for (std::size_t ix = 0; ix < nx; ++ix) {
          for (int i = 0; i < channels(); ++i) {
            const std::size_t layer = std::size_t(l) * groups + std::size_t(i / 4);
            out[((layer * nz + iz) * nx + ix) * 4 + std::size_t(i % 4)] = texel(l, int(ix), int(iz), i);
          }
        }
      }
    }
    return out;
  }
  float texel(int layer, int ix, int iz, int c) const {
    return data_[((std::size_t(layer) * nz_ + iz) * nx_ + ix) * channels() + c];
  }

  // CPU texture(): bilinear filtering with clamp-to-edge at texture coordinates (s, t) ∈ [0, 1]²,
  // texel centres at (i + 0.5)/n — the GPU's convention.  Writes channels() values.  Any coordinate
  // outside [0, 1], ±∞ included, reads the edge (clamp-to-edge); NaN has no texel and is refused
  // (ValidationError "lut.sample.s" / "lut.sample.t"), as is a layer outside [0, layers()).
  void sample(int layer, double s, double t, double* out) const;
  // R_layer(x, z) at unit-range parameters (x, z) ∈ [0, 1]² through filter(): bilinear as
  // sample() (maps through lut_uv_from_unit), or Catmull–Rom (kernels::lut_cubic_weights per
  // axis at x (nx − 1), z (nz − 1)); the same clamping and refusals ("lut.lookup.x" /
  // "lut.lookup.z", "lut.sample.layer").
  void lookup(int layer, double x, double z, double* out) const {
    if (std::isnan(x)) fail("lut.lookup.x", x, "must not be NaN");
    if (std::isnan(z)) fail("lut.lookup.z", z, "must not be NaN");
    if (filter_ == LutFilter::catmull_rom) {
      lookup_cubic(layer, x, z, out);
      return;
    }
    sample(layer, kernels::lut_uv_from_unit(x, double(nx_)), kernels::lut_uv_from_unit(z, double(nz_)), out);
  }

  // The parameterisation's forward and backward peak widths w, w_b (kernels/point_light.h).
  double peak_width() const { return peak_width_; }
  double back_peak_width() const { return back_peak_width_; }
  // The z axis's and the envelope's scale w_z = kernels::point_lut_depth_width(w, w_b).
  double depth_width() const { return kernels::point_lut_depth_width(peak_width_, back_peak_width_); }
  // w (forward) and w_b (backward) for a medium: the half-widths of its most peaked lobes in the
  // table's q variable, clamped to [1e-5, 1] (|g| ≤ 0.9999 has half-width ≥ 5e-5: every lobe of
  // the documented domain gets its own texels).
  static double peak_width_for(const Medium& m) { return peak_widths(m, true); }
  static double back_peak_width_for(const Medium& m) { return peak_widths(m, false); }
  // y at unit-range x (the inverse of kernels::point_lut_x_from_y, by bisection).
  double y_from_x(double x) const { return y_from_x(x, peak_width_, back_peak_width_); }
  // The same for peak widths w, w_b.
  static double y_from_x(double x, double w, double wb);
  // The column map of an nx-column table of `medium`: y(ix / (nx − 1)), ix < nx − 1, and +∞ for
  // the last column (what both bakes, CPU and device, integrate per column).
  static std::vector<double> column_ys(const Medium& medium, int nx);

  // κ above which the direct Gauss–Legendre path replaces the two lookups.
  double conditioning_limit() const { return MEDIA_POINT_KAPPA_LIMIT; }

 private:
  Medium medium_;
  int nx_ = 0, nz_ = 0, layers_ = 0;
  LutPrecision precision_ = LutPrecision::f32;
  LutFilter filter_ = LutFilter::catmull_rom;
  void lookup_cubic(int layer, double x, double z, double* out) const;
  static double peak_widths(const Medium& m, bool forward);
  double peak_width_ = 1.0, back_peak_width_ = 1.0;
  std::vector<float> data_;
};

// ---- reference integrals in double (independent of the table's substitution) -----------------

// σ_s-phase weighted tail T_w(u, y) of one phase function by adaptive quadrature in ξ.
double compute_point_tail(const PhaseFunction& p, PhaseMode mode, int layer, double u, double y);

// The tails of every layer (1: layer 0 only; 3: the three) of every phase term of `m` at one
// (u, y), at once: out[layer · terms + term] = compute_point_tail(term's phase, m.mode(), layer, u,
// y), to the same tolerance, from one shared adaptive subdivision (quad::gauss_kronrod_n): the
// exponential and each phase value are evaluated once per node for all of them.  What
// MediumLut::build runs per texel.
void compute_point_tails(const Medium& m, int layers, double u, double y, double* out);

// The tails of one table column y at many optical scales at once: out[r · layers · terms + layer ·
// terms + term] = T(us[r], y) to ≈ 1e-9 relative (what compute_point_tails gives; the column's
// geometric Gauss–Legendre panels are described in lut/medium_lut.cpp), for y ≥ 0 finite and us[r] ≥ 0 finite.  w and w_b are the table's peak
// widths (MediumLut::peak_width_for): they set the finest panels.  What MediumLut::build runs per
// column: the phase values are shared by every row, each row costs one exp per node.
void compute_point_column_tails(const Medium& m, int layers, double y, double w, double wb,
                                std::span<const double> us, double* out);

namespace detail {
// ψ(k) = ∫_0^∞ e^{−kq}/(1 + q)² dq (the table's y = ∞ column), by adaptive Gauss–Kronrod to 1e-13.
double psi(double k);
}  // namespace detail

// The point-light in-scatter over [t_a, t_b] by adaptive Gauss–Kronrod in t, in double (arguments
// as inscatter_point's; its integrand underflows to 0 where σ_s/r² does, ~1e154 units away).
// Both entry points validate the light (PointLight::validate) and the ray (validate_ray), and
// refuse an intensity whose product with the in-scatter per unit intensity overflows
// (checked_product, "light.intensity").
// t_a restricts only the lit part of the ray: the transmittance factors e^{−σ_t (t + r)} still
// count from the origin (t = 0), so for an eye outside the medium pass the entry point as the
// origin (o + t_entry v, t measured from there) rather than t_a = t_entry.
Rgb compute_point_inscatter_reference(const Medium& m, const PointLight& light, glm::dvec3 origin,
                                      glm::dvec3 dir, double t_a, double t_b);

// The point-light in-scatter from the table (two lookups per channel, or the direct path where
// the difference is ill-conditioned; see above).  dir must be unit; 0 ≤ t_a ≤ t_b (t_b may be ∞
// if every σ_t > 0).  What check_point_segment refuses throws ValidationError; every other input
// gives a finite result: distances are scaled norms (a light or an origin 1e154 … 1e308 away is no
// overflow), a channel whose transmittance to the segment's start underflows is 0, and an end
// where y = (δ + r)/h exceeds 1e300 (more than 1e300·h past the closest approach) is taken at
// ξ = π/2, where the tail is 0 (its true size there is ≤ 2/y of the tail at the closest approach).
Rgb inscatter_point(const MediumLut& lut, const PointLight& light, glm::dvec3 origin, glm::dvec3 dir,
                    double t_a, double t_b);

// Refuses (ValidationError naming the argument) what no table in-scatter can mean: a non-finite
// origin or light position, a light and an origin farther apart than DBL_MAX, a direction that is
// not unit (|‖dir‖ − 1| ≥ 1e-6; NaN or ∞ included), t_a not finite and ≥ 0, t_b < t_a or NaN, t_b = ∞
// where some σ_t = 0, and a min_distance not finite and > 0.  Shared by inscatter_point and
// inscatter_spot and compute_point_inscatter_reference (the Python batches add the element index).
void check_point_segment(const Medium& m, glm::dvec3 light_position, double min_distance, glm::dvec3 origin,
                         glm::dvec3 dir, double t_a, double t_b);

// ---- implementation -----------------------------------------------------------------------------

inline void check_point_segment(const Medium& m, glm::dvec3 light_position, double min_distance, glm::dvec3 o,
                                glm::dvec3 v, double t_a, double t_b) {
  validate_ray(o, v, t_a, t_b);
  require_finite_vec3("light.position", light_position);
  const glm::dvec3 d = light_position - o;
  require_finite_vec3("light.position - origin", d);
  if (!std::isfinite(kernels::media_length(d))) fail("|light.position - origin|", HUGE_VAL, "must be finite");
  const Rgb st = m.sigma_t();
  if (std::isinf(t_b) && !(st.r > 0.0 && st.g > 0.0 && st.b > 0.0)) {
    fail("t_b", t_b, "may be infinite only when every sigma_t > 0");
  }
  require_nonnegative("light.min_distance", min_distance);
}

inline double MediumLut::peak_widths(const Medium& m, bool forward) {
  // The narrowest lobe's half-width in q over the terms, each type's rule in its phase_types.h row
  // (media::phase_peak_width).
  double w = 1.0;
  for (const PhaseTerm& t : m.terms()) w = std::min(w, phase_peak_width(t.phase, forward));
  return std::clamp(w, 1e-5, 1.0);
}

inline double MediumLut::y_from_x(double x, double w, double wb) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return HUGE_VAL;
  // Solve x(q) = x for q ∈ (0, 1) by bisection on the monotone map (80 halvings: full double).
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double y = mid / (1.0 - mid);
    (kernels::point_lut_x_from_y(y, w, wb) < x ? lo : hi) = mid;
  }
  const double q = 0.5 * (lo + hi);
  return q / (1.0 - q);
}

namespace detail {

// The size limits shared by the builder and the adopting constructor (media/tables/medium_lut.h's header).
inline void check_lut_shape(int nx, int nz, std::size_t terms) {
  const std::string range = "must lie in [8, " + std::to_string(lut_max_size) + "]";
  if (nx < 8 || nx > lut_max_size) fail("lut.nx", double(nx), range);
  if (nz < 8 || nz > lut_max_size) fail("lut.nz", double(nz), range);
  if (terms > std::size_t(lut_max_terms)) {
    fail("medium.terms", double(terms), "a table holds at most " + std::to_string(lut_max_terms) + " phase terms");
  }
}

}  // namespace detail

inline MediumLut::MediumLut(Medium medium, int nx, int nz, int layers, LutPrecision precision,
                            std::vector<float> data, LutFilter filter)
    : medium_(std::move(medium)), nx_(nx), nz_(nz), layers_(layers), precision_(precision), filter_(filter),
      peak_width_(peak_width_for(medium_)), back_peak_width_(back_peak_width_for(medium_)), data_(std::move(data)) {
  detail::check_lut_shape(nx_, nz_, medium_.terms().size());
  if (layers_ != 1 && layers_ != 3) fail("lut.layers", double(layers_), "must be 1 or 3");
  const std::size_t want = std::size_t(layers_) * nz_ * nx_ * medium_.terms().size();
  if (data_.size() != want) {
    fail("lut.data.size", double(data_.size()), "must be layers*nz*nx*terms = " + std::to_string(want));
  }
  for (std::size_t i = 0; i < data_.size(); ++i) {
    if (!std::isfinite(data_[i])) fail("lut.data[" + std::to_string(i) + "]", double(data_[i]), "must be finite");
  }
}

inline void MediumLut::sample(int layer, double s, double t, double* out) const {
  if (layer < 0 || layer >= layers_) fail("lut.sample.layer", double(layer), "must lie in [0, layers() - 1]");
  if (std::isnan(s)) fail("lut.sample.s", s, "must not be NaN");
  if (std::isnan(t)) fail("lut.sample.t", t, "must not be NaN");
  // Texel space: s·n − 0.5, so texel centres sit at integers; clamp-to-edge (±∞ included).
  const double fs = std::clamp(s * nx_ - 0.5, 0.0, double(nx_ - 1));
  const double ft = std::clamp(t * nz_ - 0.5, 0.0, double(nz_ - 1));
  const int i0 = std::min(int(fs), nx_ - 2), j0 = std::min(int(ft), nz_ - 2);
  const double a = fs - i0, b = ft - j0;
  const int nc = channels();
  for (int c = 0; c < nc; ++c) {
    const double v00 = texel(layer, i0, j0, c), v10 = texel(layer, i0 + 1, j0, c);
    const double v01 = texel(layer, i0, j0 + 1, c), v11 = texel(layer, i0 + 1, j0 + 1, c);
    out[c] = (1.0 - b) * ((1.0 - a) * v00 + a * v10) + b * ((1.0 - a) * v01 + a * v11);
  }
}

inline void MediumLut::lookup_cubic(int layer, double x, double z, double* out) const {
  if (layer < 0 || layer >= layers_) fail("lut.sample.layer", double(layer), "must lie in [0, layers() - 1]");
  int fx, fz;
  double wx[4], wz[4];
  kernels::lut_cubic_weights(x * (nx_ - 1), nx_, fx, wx[0], wx[1], wx[2], wx[3]);
  kernels::lut_cubic_weights(z * (nz_ - 1), nz_, fz, wz[0], wz[1], wz[2], wz[3]);
  const int nc = channels();
  for (int c = 0; c < nc; ++c) {
    double sum = 0.0;
    for (int j = 0; j < 4; ++j) {
      double row = 0.0;
      for (int i = 0; i < 4; ++i) row += wx[i] * texel(layer, fx + i, fz + j, c);
      sum += wz[j] * row;
    }
    out[c] = sum;
  }
}

inline Rgb compute_point_inscatter_reference(const Medium& m, const PointLight& light, glm::dvec3 o,
                                             glm::dvec3 v, double t_a, double t_b) {
  light.validate();
  check_point_segment(m, light.position, light.min_distance, o, v, t_a, t_b);
  const Rgb st = m.sigma_t();
  double t0, h;
  kernels::point_light_geometry(o, v, light.position, t0, h);
  h = clamped_light_distance(h, light.position, o, light.min_distance, "light");
  Rgb out(0.0);
  for (int c = 0; c < 3; ++c) {
    // Integrated in units of h (r/h = √(1 + (δ/h)²)): no overflow of r² for any finite h.
    auto f = [&](double t) {
      const double dl = t - t0;
      const double r = kernels::media_hypot(h, dl), rh = r / h;
      const double e = st[c] > 0.0 ? std::exp(-st[c] * (t + r)) : 1.0;
      return m.sigma_s_phase(-dl / r)[c] * e / (rh * rh);
    };
    // Breakpoints around the closest approach on the scale h (where 1/r² and the phase vary).
    std::vector<double> cuts = {t_a};
    for (double k : {-1000.0, -100.0, -10.0, -3.0, -1.0, -0.3, 0.0, 0.3, 1.0, 3.0, 10.0, 100.0, 1000.0}) {
      const double c_t = t0 + k * h;
      if (c_t > t_a && c_t < t_b) cuts.push_back(c_t);
    }
    if (st[c] > 0.0) {
      for (double k : {1.0, 4.0, 16.0, 64.0}) {
        const double c_t = t_a + k / st[c];
        if (c_t > t_a && c_t < t_b) cuts.push_back(c_t);
      }
    }
    cuts.push_back(t_b);
    std::sort(cuts.begin(), cuts.end());
    double sum = 0.0;
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      if (cuts[i + 1] > cuts[i]) sum += quad::gauss_kronrod(f, cuts[i], cuts[i + 1], 1e-12, 1e-300, 4000).value;
    }
    out[c] = checked_product("light.intensity", light.intensity[c], sum / h, h);
  }
  return out;
}

inline Rgb inscatter_point(const MediumLut& lut, const PointLight& light, glm::dvec3 o, glm::dvec3 v,
                           double t_a, double t_b) {
  // The per-channel driver is the shader-shared kernels::point_segment_channel; only the lookups
  // (and the medium's Σσ_s,i p_i for the direct path) are supplied here.
  const Medium& m = lut.medium();
  light.validate();
  check_point_segment(m, light.position, light.min_distance, o, v, t_a, t_b);
  double h, ya, yb, pa, pb, dy;
  kernels::point_segment_geometry(o, v, light.position, light.min_distance, t_a, std::isinf(t_b) ? 0.0 : t_b,
                                  std::isinf(t_b), h, ya, yb, pa, pb, dy);
  if (!(h > 0.0)) clamped_light_distance(h, light.position, o, light.min_distance, "light");  // refuses it
  // Ends beyond y = 1e300 (NaN where δ overflowed) are at ξ = π/2 (see the declaration): a start
  // there leaves nothing, an end there is t_b = ∞'s (the sums y_a + y_b stay finite).
  constexpr double y_max = 1e300;
  if (!(ya <= y_max)) return Rgb(0.0);
  const bool b_inf = std::isinf(t_b) || !(yb <= y_max);
  const double wp = lut.peak_width(), wb = lut.back_peak_width(), wz = lut.depth_width();
  const double xa = kernels::point_lut_x_from_y(ya, wp, wb);
  const double xb = b_inf ? 1.0 : kernels::point_lut_x_from_y(yb, wp, wb);
  const Rgb st = m.sigma_t();
  const int nt = lut.channels();
  // Per-term lookup results: on the stack for up to 16 terms (no allocation per ray).
  double r_s[16];
  std::vector<double> r_h;
  double* r_v = r_s;
  if (nt > 16) {
    r_h.resize(static_cast<std::size_t>(nt));
    r_v = r_h.data();
  }
  auto weighted = [&](int c, double x, double z) {  // the driver's lookup hook
    lut.lookup(lut_layer_one, x, z, r_v);
    double sum = 0.0;
    for (int i = 0; i < nt; ++i) sum += m.terms()[std::size_t(i)].sigma_s[c] * r_v[std::size_t(i)];
    return sum;
  };
  auto sigma_s_phase = [&m](int c, double mu) {
    double sp = 0.0;
    for (const PhaseTerm& t : m.terms()) sp += t.sigma_s[c] * t.phase.evaluate(mu, m.mode());
    return sp;
  };
  Rgb out(0.0);
  for (int c = 0; c < 3; ++c) {
    const double l =
        kernels::point_segment_channel(weighted, sigma_s_phase, c, st[c], h, ya, yb, xa, xb, pa, pb, dy, b_inf, wz);
    out[c] = checked_product("light.intensity", light.intensity[c], l, h);
  }
  return out;
}

}  // namespace media

#endif  // MEDIA_POINT_LUT_H
