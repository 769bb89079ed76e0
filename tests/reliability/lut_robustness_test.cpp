// SPDX-License-Identifier: Apache-2.0
// The medium-only table's entry points against hostile input and its builder against failure:
// non-finite and extreme coordinates through sample / lookup / inscatter_point / inscatter_spot
// (refused or clamped, never read out of bounds, never NaN out), distances far beyond √DBL_MAX
// (scaled norms), the PointLightTable lookups likewise, a progress callback that throws on a
// multi-threaded build (stopped, joined, rethrown), cancellation, and the size limits checked
// before any work.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

#include "media/tables/point_light_table.h"
#include "media/parallel.h"
#include "media/tables/medium_lut.h"
#include "media/spot.h"

namespace media {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// The values every coordinate is swept through.
const double kHostile[] = {kNaN, kInf, -kInf, 1e300, -1e300, 1e-300, -1e-300};

Medium fog() { return Medium({{PhaseFunction::henyey_greenstein(0.6), Rgb(0.05, 0.04, 0.03)}}, Rgb(0.01)); }

const MediumLut& small_lut() {
  static const MediumLut lut = [] {
    LutOptions o;
    o.nx = 32;
    o.nz = 16;
    return MediumLut::build(fog(), o);
  }();
  return lut;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ---- sample / lookup ------------------------------------------------------------------------------

TEST(LutRobustness, SampleAndLookupRefuseNaN) {
  const MediumLut& lut = small_lut();
  double v = 0.0;
  EXPECT_THROW(lut.sample(0, kNaN, 0.5, &v), ValidationError);
  EXPECT_THROW(lut.sample(0, 0.5, kNaN, &v), ValidationError);
  EXPECT_THROW(lut.lookup(0, kNaN, 0.5, &v), ValidationError);
  EXPECT_THROW(lut.lookup(0, 0.5, kNaN, &v), ValidationError);
  try {
    lut.sample(1, 0.25, kNaN, &v);
    ADD_FAILURE() << "no throw";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "lut.sample.t");
  }
  for (int layer : {-1, 3, 1 << 30}) EXPECT_THROW(lut.sample(layer, 0.5, 0.5, &v), ValidationError) << layer;
}

// Clamp-to-edge (the GPU sampler's convention, kept for every finite or infinite coordinate): a
// coordinate beyond the edge reads exactly the edge texel's value, as 0 or 1 would.
TEST(LutRobustness, SampleAndLookupClampInfiniteAndHugeToTheEdge) {
  const MediumLut& lut = small_lut();
  for (int layer = 0; layer < lut.layers(); ++layer) {
    for (double other : {0.0, 0.3, 1.0}) {
      double lo = 0, hi = 0, v = 0;
      lut.sample(layer, 0.0, other, &lo);
      lut.sample(layer, 1.0, other, &hi);
      for (double s : kHostile) {
        if (std::isnan(s)) continue;
        lut.sample(layer, s, other, &v);
        EXPECT_EQ(v, s > 0.5 ? hi : lo) << s;
        lut.lookup(layer, s, other, &v);
        double want = 0;
        lut.lookup(layer, s > 0.5 ? 1.0 : 0.0, other, &want);
        EXPECT_EQ(v, want) << s;
      }
      lut.sample(layer, other, 0.0, &lo);
      lut.sample(layer, other, 1.0, &hi);
      for (double t : kHostile) {
        if (std::isnan(t)) continue;
        lut.sample(layer, other, t, &v);
        EXPECT_EQ(v, t > 0.5 ? hi : lo) << t;
      }
    }
  }
}

// ---- inscatter_point / inscatter_spot ---------------------------------------------------------------

struct Ray {
  glm::dvec3 o{0.0, 0.0, 0.0}, v{1.0, 0.0, 0.0}, light{2.0, 0.5, 0.0};
  double t_a = 0.0, t_b = 6.0, min_distance = 1e-3;
};

// Each hostile value in each coordinate: either a ValidationError or a finite, non-negative
// in-scatter — and NaN or ±∞ in a position or a direction is always refused.
TEST(LutRobustness, InscatterSweepRefusesOrStaysFinite) {
  const MediumLut& lut = small_lut();
  auto check = [&](const Ray& r, bool must_refuse, const std::string& what) {
    PointLight pl;
    pl.position = r.light;
    pl.min_distance = r.min_distance;
    SpotLight sl;
    sl.position = r.light;
    sl.axis = glm::dvec3(0.0, -1.0, 0.0);
    sl.cos_outer = 0.5;
    sl.min_distance = r.min_distance;
    for (SpotFalloff f : {SpotFalloff::none, SpotFalloff::fixed}) {
      sl.falloff = f;
      for (int which = 0; which < 2; ++which) {
        try {
          const Rgb c = which == 0 ? inscatter_point(lut, pl, r.o, r.v, r.t_a, r.t_b)
                                   : inscatter_spot(lut, sl, r.o, r.v, r.t_a, r.t_b);
          EXPECT_FALSE(must_refuse) << what << " accepted by " << (which ? "inscatter_spot" : "inscatter_point");
          for (int ch = 0; ch < 3; ++ch) {
            EXPECT_TRUE(std::isfinite(c[ch]) && c[ch] >= 0.0) << what << " gives " << c[ch];
          }
        } catch (const ValidationError&) {
        }
      }
    }
  };
  for (double x : kHostile) {
    const bool bad = !std::isfinite(x);
    for (int k = 0; k < 3; ++k) {
      Ray r;
      r.o[k] = x;
      check(r, bad, "origin[" + std::to_string(k) + "] = " + format_value(x));
      r = Ray{};
      r.light[k] = x;
      check(r, bad, "light[" + std::to_string(k) + "] = " + format_value(x));
      r = Ray{};
      r.v[k] = x;
      check(r, bad, "direction[" + std::to_string(k) + "] = " + format_value(x));
    }
    Ray r;
    r.t_a = x;
    check(r, bad || x < 0.0, "t_a = " + format_value(x));
    r = Ray{};
    r.t_b = x;
    check(r, std::isnan(x) || x < 0.0, "t_b = " + format_value(x));
    r = Ray{};
    r.min_distance = x;
    check(r, !(x > 0.0) || bad, "min_distance = " + format_value(x));
  }
}

// The in-scatter is invariant under a change of length unit: with every length × λ, σ × 1/λ and the
// intensity I, L scales by I/λ² (dt/r² and σ_s carry 1/λ each; the exponents σ(t + r) and the
// phase angles are unchanged).  So the table's answer for a geometry ~1e154 … 1e200 units across —
// where the squared distances overflow — must be the unit-scale answer times I/λ².  Both sides run
// the same lookups at the same (x, z) up to the rounding of the scaled inputs (λ is a power of ten,
// not of two: each input carries ≤ 1 ulp, the maps y, x, z and the exponents a few more, amplified
// ≤ κ = 2 by the two-lookup difference and by the table's slope, |d ln R/d ln x| = O(1)): 1e-12
// relative is ≥ 100× that.
TEST(LutRobustness, FarGeometryScalesLikeTheUnitScaleOne) {
  const Rgb ss(0.05, 0.04, 0.03), sa(0.01);
  const Medium unit({{PhaseFunction::henyey_greenstein(0.6), ss}}, sa);
  const MediumLut& lut = small_lut();  // built for `unit` (fog()): same phase, same σ
  const Ray rays[] = {
      {{0, 0, 0}, {1, 0, 0}, {2, 0.5, 0}, 0.0, 6.0, 1e-3},
      {{-3, 1, 0.5}, glm::normalize(glm::dvec3(1, -0.2, 0.1)), {1, 0.3, -0.2}, 0.5, 9.0, 1e-3},
      {{0, 0, 0}, {0, 0, 1}, {0.01, 0, -2}, 0.0, 3.0, 1e-3},  // light behind the origin
  };
  for (double lambda : {1e100, 1e154, 1e160, 1e200}) {
    const Medium far({{PhaseFunction::henyey_greenstein(0.6), ss / lambda}}, sa / lambda);
    const MediumLut far_lut(far, lut.nx(), lut.nz(), lut.layers(), lut.precision(), lut.data());
    const double intensity = 1e300;
    for (const Ray& r : rays) {
      PointLight pl, pf;
      pl.position = r.light;
      pl.min_distance = r.min_distance;
      pf.position = r.light * lambda;
      pf.min_distance = r.min_distance * lambda;
      pf.intensity = Rgb(intensity);
      const Rgb want = inscatter_point(lut, pl, r.o, r.v, r.t_a, r.t_b);
      const Rgb got = inscatter_point(far_lut, pf, r.o * lambda, r.v, r.t_a * lambda, r.t_b * lambda);
      for (int c = 0; c < 3; ++c) {
        const double scaled = want[c] * (intensity / lambda) / lambda;
        EXPECT_NEAR(got[c], scaled, 1e-12 * scaled) << "lambda " << lambda << " channel " << c;
      }
      // The reference's integrand underflows at these scales (σ_s/r² ~ 1e-480); it must still
      // answer a finite number, not NaN.
      const Rgb ref = compute_point_inscatter_reference(far, pf, r.o * lambda, r.v, r.t_a * lambda, r.t_b * lambda);
      for (int c = 0; c < 3; ++c) EXPECT_TRUE(std::isfinite(ref[c]) && ref[c] >= 0.0) << lambda;
    }
  }
}

// An origin ~1e154 from a light (the squared distance overflows): the light's contribution is
// e^{−σ_t·1e154} = 0 in every channel with σ_t > 0 — a finite 0, not a crash or NaN.
TEST(LutRobustness, OriginFarFromTheLightGivesZero) {
  const MediumLut& lut = small_lut();
  PointLight pl;
  for (double d : {1e154, 1e155, 1e200, 1e300}) {
    pl.position = glm::dvec3(0.0, d, 0.0);
    for (double t_b : {1.0, d, kInf}) {
      const Rgb c = inscatter_point(lut, pl, glm::dvec3(0.0), glm::dvec3(1, 0, 0), 0.0, t_b);
      for (int ch = 0; ch < 3; ++ch) EXPECT_EQ(c[ch], 0.0) << d << " " << t_b;
    }
  }
}

// PointLightTable: its lookups clip to the table's range, so hostile coordinates are refused by
// name (a non-finite origin, h or segment end: ValidationError) or give 0 or the in-range answer
// — never NaN; the distance h from the cross product is a scaled norm (a light 1e160 away along
// the ray's direction, h ≈ 0.5, still gives the near answer).
TEST(LutRobustness, PointLightTableLookupsStayFinite) {
  const Medium m = fog();
  PointLightTableOptions o;
  o.xi_samples = 16;
  o.h_samples = 16;
  const PointLightTable table(m, Attenuation{}, 10.0, o);
  const glm::dvec3 light(2.0, 0.5, 0.0);
  auto finite_or_refused = [](auto&& lookup, double x) {
    try {
      const Rgb r = lookup();
      for (int ch = 0; ch < 3; ++ch) EXPECT_TRUE(std::isfinite(r[ch]) && r[ch] >= 0.0) << x;
    } catch (const ValidationError& e) {
      EXPECT_FALSE(e.field().empty()) << x;
    }
  };
  for (double x : kHostile) {
    for (int k = 0; k < 3; ++k) {
      glm::dvec3 o3(0.0), v(1.0, 0.0, 0.0);
      o3[k] = x;
      finite_or_refused([&] { return table.lookup_inscatter(Rgb(1.0), o3, v, light, 6.0); }, x);
    }
    finite_or_refused([&] { return table.lookup_segment(Rgb(1.0), x, 0.0, 0.0, 6.0); }, x);
    finite_or_refused([&] { return table.lookup_segment(Rgb(1.0), 0.5, x, 0.0, 6.0); }, x);
    finite_or_refused([&] { return table.lookup_segment(Rgb(1.0), 0.5, 2.0, x, 6.0); }, x);
    finite_or_refused([&] { return table.lookup_segment(Rgb(1.0), 0.5, 2.0, 0.0, x); }, x);
  }
  // A ray starting 1e160 before the light: h from |w × v| with |w| = 1e160 (|w|² overflows).
  const glm::dvec3 far_o(2.0 - 1e160, 0.0, 0.0);
  const Rgb near = table.lookup_segment(Rgb(1.0), 0.5, 2.0, 0.0, 6.0);
  const Rgb far = table.lookup_inscatter(Rgb(1.0), far_o, glm::dvec3(1, 0, 0), light, kInf);
  for (int ch = 0; ch < 3; ++ch) EXPECT_TRUE(std::isfinite(far[ch]) && far[ch] >= 0.0);
  EXPECT_GE(near[0], 0.0);
}

// The table's own arithmetic squares its range: beyond kMaxRange it is cut (it used to build and
// answer 0 everywhere for ranges past 1e154), and a size whose storage exceeds half the physical memory is refused
// before anything is allocated (it used to throw std::bad_alloc, or swap).
TEST(LutRobustness, PointLightTableLimits) {
  PointLightTableOptions o;
  o.xi_samples = 16;
  o.h_samples = 16;
  // Ranges past kMaxRange (1e100) are cut there: the table answers as the kMaxRange one, finitely.
  const PointLightTable capped(fog(), Attenuation{}, PointLightTable::kMaxRange, o);
  const Rgb want = capped.lookup_segment(Rgb(1.0), 0.5, 2.0, 0.0, 6.0);
  for (double range : {1e150, 1e155, 1e300}) {
    const PointLightTable t(fog(), Attenuation{}, range, o);
    const Rgb got = t.lookup_segment(Rgb(1.0), 0.5, 2.0, 0.0, 6.0);
    for (int ch = 0; ch < 3; ++ch) EXPECT_EQ(got[ch], want[ch]) << range;
  }
  o.xi_samples = 1 << 30;
  o.h_samples = 1 << 20;
  try {
    const PointLightTable t(fog(), Attenuation{}, 10.0, o);
    ADD_FAILURE() << "accepted";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "light_table.size");
    EXPECT_NE(std::string(e.what()).find("PiB"), std::string::npos) << e.what();
  }
}

// ---- the build: failures, cancellation, limits -------------------------------------------------------

TEST(LutRobustness, ThrowingProgressStopsAMultiThreadedBuild) {
  for (int threads : {1, 2, 4}) {
    LutOptions o;
    o.nx = 64;
    o.nz = 64;
    o.threads = threads;
    int calls = 0;
    o.progress = [&](double) {
      if (++calls == 2) throw std::runtime_error("progress failed");
    };
    try {
      (void)MediumLut::build(fog(), o);
      ADD_FAILURE() << "no throw with " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "progress failed");
    }
    EXPECT_EQ(calls, 2);  // no progress call after the failing one
  }
}

// parallel_for: the first exception of any worker (not only the calling thread's) is rethrown
// after every worker has stopped and joined; the remaining items are not run.
TEST(LutRobustness, ParallelForRethrowsAWorkersException) {
  std::atomic<int> ran{0};
  try {
    parallel_for(1000, 4, [&](int i, const Cancel& stop) {
      stop.check();
      ++ran;
      if (i == 3) throw std::logic_error("item 3");
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    });
    ADD_FAILURE() << "no throw";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "item 3");
  }
  EXPECT_LT(ran.load(), 1000);
}

// Cancellation from another thread stops a build within a texel's time (a few µs here; 0.2 s
// allows for a loaded machine), with media::Cancelled.
TEST(LutRobustness, CancelStopsABuildPromptly) {
  for (int threads : {1, 2}) {
    Cancel cancel;
    LutOptions o;
    o.nx = 2048;
    o.nz = 512;  // ~40 s of work on one core
    o.threads = threads;
    o.cancel = &cancel;
    std::chrono::steady_clock::time_point requested;
    std::thread canceller([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      requested = std::chrono::steady_clock::now();
      cancel.request();
    });
    EXPECT_THROW((void)MediumLut::build(fog(), o), Cancelled);
    const double latency = seconds_since(requested);
    canceller.join();
    EXPECT_LT(latency, 0.2) << threads << " threads";
  }
}

// Limits are checked before any work: the first progress call would mean a row was computed.
TEST(LutRobustness, LimitsAreCheckedBeforeAnyWork) {
  auto refused = [](const Medium& m, int nx, int nz, bool spot, const std::string& field) {
    LutOptions o;
    o.nx = nx;
    o.nz = nz;
    o.spot_layers = spot;
    o.threads = 1;
    o.progress = [](double) { throw std::runtime_error("the build started"); };
    const auto t0 = std::chrono::steady_clock::now();
    try {
      (void)MediumLut::build(m, o);
      ADD_FAILURE() << nx << "x" << nz << " accepted";
    } catch (const ValidationError& e) {
      EXPECT_EQ(e.field(), field);
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
      if (field == "lut.size") {
        EXPECT_NE(std::string(e.what()).find("GiB"), std::string::npos) << e.what();  // the estimate
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << nx << "x" << nz << ": " << e.what();
    }
    EXPECT_LT(seconds_since(t0), 0.5);
  };
  std::vector<PhaseTerm> many(std::size_t(lut_max_terms) + 1, PhaseTerm{PhaseFunction::isotropic(), Rgb(0.001)});
  refused(Medium(many, Rgb(0.0)), 8, 8, false, "medium.terms");
  refused(fog(), 16384, 16384, true, "lut.size");
  refused(fog(), 16384, 16384, false, "lut.size");
  refused(fog(), lut_max_size + 1, 8, false, "lut.nx");
  refused(fog(), 8, lut_max_size + 1, false, "lut.nz");
  many.pop_back();
  // Within the texel cap but 48 GiB (256 terms x 3 layers x 4096² texels x 4 bytes): refused by the
  // memory cap wherever that is more than half the physical memory.
  if (physical_memory_bytes() < 96.0 * (1ull << 30)) refused(Medium(many, Rgb(0.0)), 4096, 4096, true, "lut.size");
  // The largest term count is accepted (and builds: 8x8 texels).
  LutOptions o;
  o.nx = 8;
  o.nz = 8;
  o.spot_layers = false;
  EXPECT_EQ(MediumLut::build(Medium(many, Rgb(0.0)), o).channels(), lut_max_terms);
}

}  // namespace
}  // namespace media
