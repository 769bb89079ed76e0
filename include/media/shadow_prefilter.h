// SPDX-License-Identifier: Apache-2.0
// The shadow-map pre-filter for dense occluders: its parameters, validation, a parser
// for tools ("none", "max:2", "min:1") and the CPU filter of stored depths.  The per-texel rule is
// kernels/shadow_prefilter.h (shared with the GPU pass); this header only loops over texels.
//
//   max:r  each texel takes the FARTHEST occluder (largest forward depth ζ) of its (2r + 1)²
//          window: the lit volume CONTAINS the exact one (occluders narrower than the window
//          vanish; no shaft is lost; extra light within r texels of shadow edges);
//   min:r  the NEAREST occluder: the lit volume is CONTAINED in the exact one (gaps narrower than
//          the window close; no light is added);
//   none   the map as rendered (the exact mesh; the default).
// r ∈ [1, max_shadow_prefilter_radius].  Windows are clamped to each face (layer) on its own.
#ifndef MEDIA_SHADOW_PREFILTER_H
#define MEDIA_SHADOW_PREFILTER_H

#include <charconv>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "media/errors.h"
#include "media/kernels/shadow_prefilter.h"

namespace media {

enum class ShadowPrefilterKind { none = MEDIA_SHADOW_PREFILTER_NONE, max = MEDIA_SHADOW_PREFILTER_MAX,
                                 min = MEDIA_SHADOW_PREFILTER_MIN };
inline constexpr int max_shadow_prefilter_radius = 8;

struct ShadowPrefilter {
  ShadowPrefilterKind kind = ShadowPrefilterKind::none;
  int radius = 1;  // window (2·radius + 1)² texels; ignored for none
};

inline bool operator==(const ShadowPrefilter& a, const ShadowPrefilter& b) {
  return a.kind == b.kind && (a.kind == ShadowPrefilterKind::none || a.radius == b.radius);
}

// "none", "max:2", "min:1".
inline std::string to_string(const ShadowPrefilter& p) {
  if (p.kind == ShadowPrefilterKind::none) return "none";
  return std::string(p.kind == ShadowPrefilterKind::max ? "max:" : "min:") + std::to_string(p.radius);
}

// The first problem of p as "field: value …" text (field prefix e.g. "volume.prefilter"), or
// empty when p is valid.
inline std::string shadow_prefilter_problem(const ShadowPrefilter& p, std::string_view prefix) {
  const std::string f(prefix);
  const int k = int(p.kind);
  if (k < MEDIA_SHADOW_PREFILTER_NONE || k > MEDIA_SHADOW_PREFILTER_MIN) {
    return f + ".kind: " + std::to_string(k) + " is not none, max or min";
  }
  if (p.kind != ShadowPrefilterKind::none && (p.radius < 1 || p.radius > max_shadow_prefilter_radius)) {
    return f + ".radius: " + std::to_string(p.radius) + " must lie in [1, " +
           std::to_string(max_shadow_prefilter_radius) + "] (window (2r + 1)^2 texels)";
  }
  return {};
}

// Parses "none", "max:R", "min:R" (R an integer in [1, 8]); invalid_data naming the text.
inline Result<ShadowPrefilter> parse_shadow_prefilter(std::string_view text) {
  auto bad = [&](std::string_view why) {
    return Error{ErrorCode::invalid_data, "prefilter: '" + std::string(text) + "' " + std::string(why)};
  };
  if (text == "none") return ShadowPrefilter{};
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos) return bad("must be none, max:R or min:R");
  const std::string_view name = text.substr(0, colon), num = text.substr(colon + 1);
  ShadowPrefilter p;
  if (name == "max") p.kind = ShadowPrefilterKind::max;
  else if (name == "min") p.kind = ShadowPrefilterKind::min;
  else return bad("must be none, max:R or min:R");
  int r = 0;
  const auto [end, ec] = std::from_chars(num.data(), num.data() + num.size(), r);
  if (num.empty() || ec != std::errc{} || end != num.data() + num.size()) return bad("needs an integer radius R");
  p.radius = r;
  if (std::string why = shadow_prefilter_problem(p, "prefilter"); !why.empty()) {
    return Error{ErrorCode::invalid_data, why};
  }
  return p;
}

// Filters `layers` faces of width × height stored depths (row-major, face after face) in place,
// as the GPU pass does (separable: rows, then columns; identical to the 2D window).  Throws
// ValidationError for an invalid filter or mismatched sizes.
inline void prefilter_shadow_depths(std::vector<float>& depth, int width, int height, int layers,
                                    const ShadowPrefilter& p, bool reversed_z) {
  if (std::string why = shadow_prefilter_problem(p, "prefilter"); !why.empty()) {
    throw ValidationError("prefilter", to_string(p), why);
  }
  if (width < 1 || height < 1 || layers < 1 ||
      depth.size() != std::size_t(width) * std::size_t(height) * std::size_t(layers)) {
    fail("prefilter.depth", double(depth.size()), "must hold width*height*layers depths");
  }
  if (p.kind == ShadowPrefilterKind::none) return;
  const bool larger = kernels::shadow_prefilter_keeps_larger(int(p.kind), reversed_z);
  std::vector<float> row(std::size_t(width) * std::size_t(height));
  for (int l = 0; l < layers; ++l) {
    float* face = depth.data() + std::size_t(l) * row.size();
    for (int pass = 0; pass < 2; ++pass) {  // 0: along x into row, 1: along y back into face
      const float* src = pass == 0 ? face : row.data();
      float* dst = pass == 0 ? row.data() : face;
      for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
          int lo, hi;
          kernels::shadow_prefilter_window(pass == 0 ? x : y, p.radius, pass == 0 ? width : height, lo, hi);
          auto at = [&](int k) { return pass == 0 ? src[std::size_t(y) * width + k] : src[std::size_t(k) * width + x]; };
          float acc = at(lo);
          for (int k = lo + 1; k <= hi; ++k) acc = kernels::shadow_prefilter_select(acc, at(k), larger);
          dst[std::size_t(y) * width + x] = acc;
        }
      }
    }
  }
}

}  // namespace media

#endif  // MEDIA_SHADOW_PREFILTER_H
