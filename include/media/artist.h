// SPDX-License-Identifier: Apache-2.0
// The artist-facing medium: visibility, tint and albedo instead of coefficients, and back.
//
//   σ_t,c = (3.912 / V) · tint_c / lum(tint)      (Koschmieder: V is where contrast falls to 2 %;
//                                                 lum = Rec. 709 luminance, so V is the
//                                                 luminance-weighted visibility)
//   σ_s,c = albedo_c · σ_t,c,   σ_a,c = (1 − albedo_c) σ_t,c
//   term i gets σ_s,i,c = weight_i,c · σ_s,c  (weights normalised per channel)
// The inverse reads V, the luminance-normalised tint, the albedo and per-channel term weights off
// any Medium with σ_t > 0 in every channel, so medium → artist → medium is exact.
#ifndef MEDIA_ARTIST_H
#define MEDIA_ARTIST_H

#include <string>
#include <vector>

#include "medium.h"
#include "presets.h"

namespace media {

struct ArtistLobe {
  PhaseFunction phase;
  Rgb weight{1.0};  // share of the scattering in each channel (normalised across lobes)
};

struct ArtistMedium {
  double visibility = 1000.0;  // [length] Koschmieder visibility, > 0
  Rgb tint{1.0};               // relative extinction per channel, > 0 (normalised to lum 1)
  Rgb albedo{0.9};             // single-scattering albedo per channel, in [0, 1]
  std::vector<ArtistLobe> lobes{{PhaseFunction::henyey_greenstein(0.6), Rgb(1.0)}};
  PhaseMode mode = PhaseMode::physical;
};

// σ_t of visibility V and tint (the first formula above; tint 1 = grey): (3.912 / V) · tint / lum(tint).
inline Rgb extinction_from_visibility(double visibility, const Rgb& tint = Rgb(1.0)) {
  return tint * (presets::koschmieder_constant / visibility / luminance(tint));
}

// Its inverse: the luminance-weighted Koschmieder visibility 3.912 / lum(σ_t) (inf when lum = 0).
inline double visibility_from_extinction(const Rgb& sigma_t) {
  return presets::koschmieder_constant / luminance(sigma_t);
}

inline Medium medium_from_artist(const ArtistMedium& a) {
  static const char* ch[3] = {"r", "g", "b"};
  require_positive("visibility", a.visibility);
  for (int c = 0; c < 3; ++c) {
    require_positive(std::string("tint.") + ch[c], a.tint[c]);
    require_closed_range(std::string("albedo.") + ch[c], a.albedo[c], 0.0, 1.0);
  }
  if (a.lobes.empty()) fail("lobes.size", 0.0, "needs at least one phase lobe");
  Rgb wsum(0.0);
  for (std::size_t i = 0; i < a.lobes.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      require_nonnegative("lobes[" + std::to_string(i) + "].weight." + ch[c], a.lobes[i].weight[c]);
    }
    wsum += a.lobes[i].weight;
  }
  for (int c = 0; c < 3; ++c) {
    if (!(wsum[c] > 0.0)) fail(std::string("lobes.weight.") + ch[c], 0.0, "lobe weights sum to 0");
  }
  const Rgb st = extinction_from_visibility(a.visibility, a.tint);
  // tint/lum(tint) ≤ 1/0.0722, so only a tiny visibility takes σ_t past what a Medium accepts.
  for (int c = 0; c < 3; ++c) {
    if (!(st[c] <= kMaxCoefficient)) {
      fail("visibility", a.visibility, "gives sigma_t." + std::string(ch[c]) + " = " + format_value(st[c]) + ", above 1e+30");
    }
  }
  const Rgb ss = a.albedo * st;
  std::vector<PhaseTerm> terms;
  for (const ArtistLobe& l : a.lobes) terms.push_back({l.phase, ss * l.weight / wsum});
  return Medium(std::move(terms), st - ss, a.mode);
}

inline ArtistMedium artist_from_medium(const Medium& m) {
  static const char* ch[3] = {"r", "g", "b"};
  const Rgb st = m.sigma_t();
  for (int c = 0; c < 3; ++c) {
    if (!(st[c] > 0.0)) fail(std::string("sigma_t.") + ch[c], st[c], "must be > 0 for an artist form");
  }
  ArtistMedium a;
  a.visibility = visibility_from_extinction(st);
  a.tint = st / luminance(st);
  a.albedo = m.sigma_s() / st;
  a.mode = m.mode();
  a.lobes.clear();
  const Rgb ss = m.sigma_s();
  for (const PhaseTerm& t : m.terms()) {
    Rgb w;
    for (int c = 0; c < 3; ++c) w[c] = ss[c] > 0.0 ? t.sigma_s[c] / ss[c] : 1.0;
    a.lobes.push_back({t.phase, w});
  }
  if (a.lobes.empty()) a.lobes.push_back({PhaseFunction::isotropic(), Rgb(1.0)});
  return a;
}

}  // namespace media

#endif  // MEDIA_ARTIST_H
