// SPDX-License-Identifier: Apache-2.0
// Entry-point sweep: NaN, ±Inf, ±1e300 and ±1e-300 through every public entry point of the medium,
// phase, artist, JSON, light and in-scatter APIs (the kernels' own domains are swept in
// tests/domain_sweep_test.cpp, the table lookups in tests/point_lut_test.cpp).
//
// The contract checked (docs/errors: bad input is refused where the object is built or the call is
// made): for every argument slot, each hostile value, every other argument ordinary, the call
// either throws media::ValidationError whose field names that argument (the message's first line
// is the whole message: one line), or returns a finite result.  No NaN or Inf may leave, and no
// other exception type (std::bad_alloc, std::out_of_range, …) may escape.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "media/artist.h"
#include "media/attenuation.h"
#include "media/inscatter.h"
#include "media/tables/point_light_table.h"
#include "media/medium.h"
#include "media/io/medium_json.h"
#include "media/phase_sampler.h"
#include "media/tables/medium_lut.h"
#include "media/spot.h"

namespace media {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();
const double kHostile[] = {kNaN, kInf, -kInf, 1e300, -1e300, 1e-300, -1e-300};

bool finite(double v) { return std::isfinite(v); }
bool finite(const Rgb& c) { return finite(c.r) && finite(c.g) && finite(c.b); }

// Runs `call` (which returns whether its result is finite); records a failure unless it returned
// true or threw a one-line ValidationError whose field contains `field`.
void expect_clean(const std::string& what, const std::string& field, const std::function<bool()>& call) {
  try {
    EXPECT_TRUE(call()) << what << ": a non-finite result";
  } catch (const ValidationError& e) {
    EXPECT_NE(e.field().find(field), std::string::npos) << what << ": the error names '" << e.field()
                                                        << "', not '" << field << "': " << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << what << ": " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": threw a " << typeid(e).name() << ", not a ValidationError: " << e.what();
  }
}

std::string show(double v) { return format_value(v); }

Medium fog() { return Medium({{PhaseFunction::henyey_greenstein(0.7), Rgb(0.05)}}, Rgb(0.01)); }

// Every public query of a medium that was accepted: finite at ordinary arguments.
bool medium_queries_finite(const Medium& m) {
  bool ok = finite(m.sigma_t()) && finite(m.albedo()) && finite(m.mean_cosine());
  for (double mu : {-1.0, 0.0, 1.0}) ok = ok && finite(m.phase(mu)) && finite(m.sigma_s_phase(mu));
  for (double d : {0.0, 1.0, 1e6}) {
    ok = ok && finite(transmittance(m, d));
    for (double mu : {-1.0, 0.3, 1.0}) {
      ok = ok && finite(inscatter_directional(m, mu, d)) && finite(inscatter_directional(m, mu, d, 2.0));
    }
  }
  float out[3];
  DirectionalInscatterF(m).evaluate(0.5f, 10.0f, out);
  return ok && std::isfinite(out[0]) && std::isfinite(out[1]) && std::isfinite(out[2]);
}

TEST(EntryPointSweep, PhaseParametersAndTables) {
  for (double v : kHostile) {
    const std::string s = show(v);
    using T = PhaseType;
    for (T t : {T::henyey_greenstein, T::cornette_shanks, T::draine}) {
      expect_clean(std::string(to_string(t)) + " g = " + s, "terms[0].g", [&] {
        return medium_queries_finite(Medium({{PhaseFunction::make(t, v, 1.0), Rgb(0.1)}}, Rgb(0.0)));
      });
    }
    expect_clean("draine alpha = " + s, "terms[0].alpha", [&] {
      return medium_queries_finite(Medium({{PhaseFunction::draine(0.5, v), Rgb(0.1)}}, Rgb(0.0)));
    });
    expect_clean("jendersie_deon d = " + s, "terms[0].diameter_um", [&] {
      return medium_queries_finite(Medium({{PhaseFunction::jendersie_deon(v), Rgb(0.1)}}, Rgb(0.0)));
    });
    // A tabulated phase with one hostile value (then scaled: every value hostile in magnitude).
    for (int j = 0; j < 3; ++j) {
      expect_clean("tabulated value[" + std::to_string(j) + "] = " + s, "value[" + std::to_string(j) + "]", [&] {
        std::vector<double> val = {1.0, 2.0, 3.0};
        val[std::size_t(j)] = v;
        const auto tab = std::make_shared<TabulatedPhase>(std::vector<double>{-1, 0, 1}, val);
        const PhaseSampler sampler(PhaseFunction::tabulated(tab));
        return medium_queries_finite(Medium({{PhaseFunction::tabulated(tab), Rgb(0.1)}}, Rgb(0.0))) &&
               finite(tab->mean_cosine()) && finite(sampler.sample(0.5)) && finite(sampler.pdf(0.5));
      });
      expect_clean("tabulated all values x " + s, "value", [&] {
        const std::vector<double> val = {v * 1.0, v * 0.5, v * 0.25};
        const auto tab = std::make_shared<TabulatedPhase>(std::vector<double>{-1, 0, 1}, val);
        return medium_queries_finite(Medium({{PhaseFunction::tabulated(tab), Rgb(0.1)}}, Rgb(0.0)));
      });
      expect_clean("tabulated mu[1] = " + s, "mu[1]", [&] {
        const auto tab = std::make_shared<TabulatedPhase>(std::vector<double>{-1, v, 1}, std::vector<double>{1, 1, 1});
        return finite(tab->evaluate(0.0)) && finite(tab->sample(0.5));
      });
    }
    // Evaluation arguments.
    const Medium m = fog();
    expect_clean("phase(mu = " + s + ")", "mu", [&] { return finite(m.phase(v)); });
    expect_clean("sigma_s_phase(mu = " + s + ")", "mu", [&] { return finite(m.sigma_s_phase(v)); });
    expect_clean("PhaseFunction::evaluate(mu = " + s + ")", "mu",
                 [&] { return finite(PhaseFunction::henyey_greenstein(0.5).evaluate(v)); });
    const PhaseSampler hg(PhaseFunction::cornette_shanks(0.5));
    expect_clean("PhaseSampler::sample(u = " + s + ")", "u", [&] { return finite(hg.sample(v)); });
    expect_clean("PhaseSampler::pdf(mu = " + s + ")", "mu", [&] { return finite(hg.pdf(v)); });
  }
}

TEST(EntryPointSweep, MediumCoefficientsAndQueries) {
  static const char* ch[3] = {"r", "g", "b"};
  for (double v : kHostile) {
    const std::string s = show(v);
    for (int c = 0; c < 3; ++c) {
      expect_clean("sigma_s." + std::string(ch[c]) + " = " + s, "terms[0].sigma_s", [&] {
        Rgb ss(0.1);
        ss[c] = v;
        return medium_queries_finite(Medium({{PhaseFunction::henyey_greenstein(0.9999), ss}}, Rgb(0.01)));
      });
      expect_clean("absorption." + std::string(ch[c]) + " = " + s, "absorption", [&] {
        Rgb a(0.01);
        a[c] = v;
        return medium_queries_finite(Medium({{PhaseFunction::henyey_greenstein(-0.9999), Rgb(0.1)}}, a));
      });
    }
    const Medium m = fog();
    expect_clean("transmittance(d = " + s + ")", "distance", [&] { return finite(transmittance(m, v)); });
    expect_clean("inscatter_directional(mu = " + s + ")", "mu", [&] { return finite(inscatter_directional(m, v, 1.0)); });
    expect_clean("inscatter_directional(depth = " + s + ")", "depth",
                 [&] { return finite(inscatter_directional(m, 0.5, v)) && finite(inscatter_directional(m, 0.5, v, 1.0)); });
    expect_clean("inscatter_directional(light_entry = " + s + ")", "light_entry",
                 [&] { return finite(inscatter_directional(m, 0.5, 1.0, v)); });
    const DirectionalInscatterF f(m);
    float out[3], tr[3];
    const float fv = float(v), one = 1.0f, half = 0.5f;
    expect_clean("DirectionalInscatterF mu = " + s, "mu", [&] {
      f.evaluate_batch(1, &fv, &one, out, tr);
      return std::isfinite(out[0]) && std::isfinite(tr[0]);
    });
    expect_clean("DirectionalInscatterF depth = " + s, "depth", [&] {
      f.evaluate(0.5f, fv, out);
      f.evaluate_batch(1, &half, &fv, out, tr);
      return std::isfinite(out[0]) && std::isfinite(tr[0]);
    });
  }
  // A vacuum and a pure absorber are valid media (no phase terms).
  EXPECT_TRUE(medium_queries_finite(Medium({}, Rgb(0.0))));
  EXPECT_TRUE(medium_queries_finite(Medium({}, Rgb(0.3))));
}

TEST(EntryPointSweep, ArtistInterface) {
  static const char* ch[3] = {"r", "g", "b"};
  for (double v : kHostile) {
    const std::string s = show(v);
    expect_clean("visibility = " + s, "visibility", [&] {
      ArtistMedium a;
      a.visibility = v;
      const Medium m = medium_from_artist(a);
      return medium_queries_finite(m) && finite(artist_from_medium(m).visibility);
    });
    for (int c = 0; c < 3; ++c) {
      expect_clean("tint." + std::string(ch[c]) + " = " + s, "tint", [&] {
        ArtistMedium a;
        a.tint[c] = v;
        const Medium m = medium_from_artist(a);
        return medium_queries_finite(m) && finite(artist_from_medium(m).tint);
      });
      expect_clean("albedo." + std::string(ch[c]) + " = " + s, "albedo", [&] {
        ArtistMedium a;
        a.albedo[c] = v;
        return medium_queries_finite(medium_from_artist(a));
      });
      expect_clean("lobes[0].weight." + std::string(ch[c]) + " = " + s, "weight", [&] {
        ArtistMedium a;
        a.lobes.push_back({PhaseFunction::rayleigh(), Rgb(1.0)});
        a.lobes[0].weight[c] = v;
        return medium_queries_finite(medium_from_artist(a));
      });
    }
  }
}

TEST(EntryPointSweep, JsonNumbers) {
  // Each numeric field of a valid document replaced by a hostile number's JSON text (NaN and
  // Infinity are not JSON: a parse error naming the document is clean too).
  const char* doc =
      R"({"polyvol_medium": 1, "absorption": [@A, 0.01, 0.01], "terms": [)"
      R"({"type": "henyey_greenstein", "sigma_s": [0.1, @S, 0.1], "g": @G},)"
      R"({"type": "draine", "sigma_s": [0.1, 0.1, 0.1], "g": 0.3, "alpha": @L},)"
      R"({"type": "jendersie_deon", "sigma_s": [0.1, 0.1, 0.1], "diameter_um": @D},)"
      R"({"type": "tabulated", "sigma_s": [0.1, 0.1, 0.1], "mu": [-1, @M, 1], "value": [1, @V, 1]}]})";
  const std::vector<std::pair<std::string, std::string>> slots = {
      {"@A", "absorption"}, {"@S", "terms[0].sigma_s"}, {"@G", "terms[0].g"}, {"@L", "terms[1].alpha"},
      {"@D", "terms[2].diameter_um"}, {"@M", "terms[3]"}, {"@V", "terms[3]"}};
  const std::pair<std::string, std::string> ordinary[] = {{"@A", "0.01"}, {"@S", "0.1"}, {"@G", "0.5"}, {"@L", "1"},
                                                          {"@D", "10"},   {"@M", "0"},   {"@V", "2"}};
  for (const std::string text : {"1e300", "-1e300", "1e-300", "-1e-300", "1e400", "-1e400", "NaN", "Infinity", "nan"}) {
    // Not a JSON number, or one beyond double: the parse error names the document.
    const bool unparsable = text.find("e400") != std::string::npos || !std::isdigit(text.back());
    for (const auto& [slot, field] : slots) {
      std::string j = doc;
      for (const auto& [k, val] : ordinary) {
        const std::size_t at = j.find(k);
        j.replace(at, k.size(), k == slot ? text : val);
      }
      expect_clean(slot + " = " + text, unparsable ? "json" : field, [&] { return medium_queries_finite(medium_from_json(j)); });
    }
  }
}

// One ordinary ray and light, with one slot replaced (an inverted segment may be named by either
// end: "t_").  Slots: 0–2 origin, 3–5 dir, 6–8 position,
// 9–11 intensity, 12 min_distance, 13 t_a, 14 t_b, 15–17 spot axis, 18 cos_outer, 19 power,
// 20 range.
struct RayCase {
  glm::dvec3 o{0.2, -0.1, 0.0}, v{0.0, 0.0, 1.0}, p{0.3, 0.5, 4.0}, axis{0.0, -0.6, 0.8};
  Rgb intensity{2.0};
  double min_distance = 1e-3, t_a = 0.5, t_b = 12.0, cos_outer = 0.5, power = 2.0, range = 30.0;
  void set(int slot, double x) {
    if (slot < 3) o[slot] = x;
    else if (slot < 6) v[slot - 3] = x;
    else if (slot < 9) p[slot - 6] = x;
    else if (slot < 12) intensity[slot - 9] = x;
    else if (slot == 12) min_distance = x;
    else if (slot == 13) t_a = x;
    else if (slot == 14) t_b = x;
    else if (slot < 18) axis[slot - 15] = x;
    else if (slot == 18) cos_outer = x;
    else if (slot == 19) power = x;
    else range = x;
  }
  PointLight point() const {
    PointLight l;
    l.position = p;
    l.intensity = intensity;
    l.min_distance = min_distance;
    return l;
  }
  SpotLight spot(SpotFalloff f) const {
    SpotLight s;
    s.position = p;
    s.axis = axis;
    s.cos_outer = cos_outer;
    s.intensity = intensity;
    s.min_distance = min_distance;
    s.falloff = f;
    s.power = power;
    return s;
  }
};

const char* slot_field(int slot) {
  static const char* f[] = {"origin", "origin", "origin", "dir", "dir", "dir", "position", "position", "position",
                            "intensity", "intensity", "intensity", "min_distance", "t_", "t_", "axis", "axis",
                            "axis", "cos_outer", "power", "range"};
  return f[slot];
}

TEST(EntryPointSweep, PointAndSpotLights) {
  const Medium m = fog();
  LutOptions lo;
  lo.nx = 32;
  lo.nz = 16;
  lo.threads = 1;
  const MediumLut lut = MediumLut::build(m, lo);
  PointLightTableOptions to;
  to.xi_samples = 16;
  to.h_samples = 16;
  const PointLightTable table(m, Attenuation::inverse_polynomial(1.0, 0.5, 0.1, 0.0), 30.0, to);
  for (double x : kHostile) {
    for (int slot = 0; slot < 21; ++slot) {
      RayCase r;
      r.set(slot, x);
      const std::string what = std::string(slot_field(slot)) + "[" + std::to_string(slot) + "] = " + show(x);
      const std::string field = slot_field(slot);
      if (slot < 15) {
        expect_clean("inscatter_point " + what, field,
                     [&] { return finite(inscatter_point(lut, r.point(), r.o, r.v, r.t_a, r.t_b)); });
        expect_clean("compute_point_inscatter_reference " + what, field, [&] {
          return finite(compute_point_inscatter_reference(m, r.point(), r.o, r.v, r.t_a, r.t_b));
        });
      }
      for (SpotFalloff f : {SpotFalloff::none, SpotFalloff::fixed, SpotFalloff::custom}) {
        const std::string fw = " falloff " + std::to_string(int(f)) + " ";
        SpotLight s = r.spot(f);
        if (slot != 20) {
          expect_clean("inscatter_spot" + fw + what, field,
                       [&] { return finite(inscatter_spot(lut, s, r.o, r.v, r.t_a, r.t_b)); });
          expect_clean("compute_spot_inscatter_reference" + fw + what, field,
                       [&] { return finite(compute_spot_inscatter_reference(m, s, r.o, r.v, r.t_a, r.t_b)); });
        }
        s.attenuation = table.attenuation();
        s.range = r.range;
        expect_clean("inscatter_spot(table)" + fw + what, field,
                     [&] { return finite(inscatter_spot(table, s, r.o, r.v, r.t_a, r.t_b)); });
      }
    }
  }
}

TEST(EntryPointSweep, AttenuationAndLightTables) {
  const Medium m = fog();
  PointLightTableOptions to;
  to.xi_samples = 16;
  to.h_samples = 16;
  for (double x : kHostile) {
    const std::string s = show(x);
    for (int k = 0; k < 4; ++k) {
      const std::string name = std::string("ABCD").substr(std::size_t(k), 1);
      for (AttenuationKind kind : {AttenuationKind::polynomial, AttenuationKind::inverse_polynomial}) {
        double c[4] = {0.5, 0.2, 0.1, 0.0};
        if (kind == AttenuationKind::inverse_polynomial) c[0] = 1.0;
        c[k] = x;
        Attenuation a;
        a.kind = kind;
        a.A = c[0], a.B = c[1], a.C = c[2], a.D = c[3];
        const std::string what = std::string(to_string(kind)) + " " + name + " = " + s;
        expect_clean(what, "attenuation." + name, [&] {
          a.validate();
          bool ok = finite(a.evaluate(0.5)) && finite(a.evaluate(40.0));
          const PointLightTable t(m, a, 30.0, to);
          ok = ok && finite(t.lookup_segment(Rgb(1.0), 0.5, 3.0, 0.0, 10.0));
          return ok && finite(t.lookup_inscatter(Rgb(1.0), {0, 0, 0}, {0, 0, 1}, {0.5, 0, 3}, 10.0));
        });
      }
    }
    expect_clean("evaluate(r = " + s + ")", "r", [&] { return finite(Attenuation::inverse_square().evaluate(x)); });
    expect_clean("PointLightTable range = " + s, "range", [&] {
      const PointLightTable t(m, Attenuation::inverse_polynomial(1, 0.5, 0.1, 0), x, to);
      return finite(t.lookup_segment(Rgb(1.0), 0.5, 3.0, 0.0, 10.0));
    });
    const PointLightTable t(m, Attenuation::inverse_polynomial(1, 0.5, 0.1, 0), 30.0, to);
    for (int slot = 0; slot < 5; ++slot) {
      static const char* f[] = {"intensity", "h", "t0", "t_", "t_"};
      double a[5] = {1.0, 0.5, 3.0, 0.0, 10.0};
      a[slot] = x;
      expect_clean(std::string("lookup_segment ") + f[slot] + " = " + s, f[slot],
                   [&] { return finite(t.lookup_segment(Rgb(a[0]), a[1], a[2], a[3], a[4])); });
    }
  }
}

}  // namespace
}  // namespace media
