// SPDX-License-Identifier: Apache-2.0
#include "shadow_edges.h"

#include <algorithm>
#include <cmath>

namespace media::render {

std::vector<char> shadow_edge_mask(const LightSetup& light, const ShadowSet& shadows, const ReferenceView& view,
                                   int radius) {
  const int w = view.width, h = view.height;
  std::vector<LitFace> faces;
  for (const ShadowFace& f : shadows.faces) faces.emplace_back(f, shadows.reversed_z, shadows.bias);
  const glm::dmat4 inv = glm::inverse(glm::dmat4(view.view_proj));
  std::vector<char> lit(std::size_t(w) * std::size_t(h), 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      glm::dvec3 dir;
      double len = 0.0;
      pixel_ray(view, inv, x, y, dir, len);
      const glm::dvec3 p = view.eye + len * dir;
      bool on = std::any_of(faces.begin(), faces.end(), [&](const LitFace& f) { return f.lit(p); });
      if (light.kind != LightKind::directional) {
        const glm::dvec3 d = p - light.position;
        const double r = glm::length(d);
        on = on && r <= light.range;
        if (light.kind == LightKind::spot) on = on && r > 0.0 && glm::dot(d / r, glm::normalize(light.direction)) >= light.cos_outer;
      }
      lit[std::size_t(y) * std::size_t(w) + std::size_t(x)] = on ? 1 : 0;
    }
  }
  std::vector<char> mask(lit.size(), 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const char s = lit[std::size_t(y) * std::size_t(w) + std::size_t(x)];
      bool edge = false;
      for (int dy = -radius; dy <= radius && !edge; ++dy) {
        for (int dx = -radius; dx <= radius && !edge; ++dx) {
          const int u = x + dx, v = y + dy;
          if (u < 0 || v < 0 || u >= w || v >= h) continue;
          edge = lit[std::size_t(v) * std::size_t(w) + std::size_t(u)] != s;
        }
      }
      mask[std::size_t(y) * std::size_t(w) + std::size_t(x)] = edge ? 1 : 0;
    }
  }
  return mask;
}

EdgeError compare_on_mask(const ImageRgb& a, const ImageRgb& reference, const std::vector<char>& mask) {
  EdgeError e;
  ImageRgb pa, pr;  // the masked pixels packed into one row
  double global_peak = 0.0;
  for (float v : reference.rgb) global_peak = std::max(global_peak, double(v));
  for (std::size_t i = 0; i < mask.size() && 3 * i + 2 < reference.rgb.size() && 3 * i + 2 < a.rgb.size(); ++i) {
    if (!mask[i]) continue;
    for (int c = 0; c < 3; ++c) {
      pa.rgb.push_back(a.rgb[3 * i + std::size_t(c)]);
      pr.rgb.push_back(reference.rgb[3 * i + std::size_t(c)]);
    }
  }
  e.pixels = int(pr.rgb.size() / 3);
  if (e.pixels == 0) return e;
  pa.width = pr.width = e.pixels;
  pa.height = pr.height = 1;
  e.error = compare_images(pa, pr);
  // Same MSE, the other peak: PSNR shifts by 20 log10(global / local).
  e.psnr_global_peak_db = e.error.peak > 0.0 ? e.error.psnr_db + 20.0 * std::log10(global_peak / e.error.peak) : e.error.psnr_db;
  return e;
}

nlohmann::json shadow_edge_report(const LightSetup& light, const ShadowSet& shadows, const ReferenceView& view,
                                  const ImageRgb& gpu, const ImageRgb& reference) {
  const EdgeError e = compare_on_mask(gpu, reference, shadow_edge_mask(light, shadows, view, 2));
  auto value = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"pixels", e.pixels},
          {"psnr_db_global_peak", value(e.psnr_global_peak_db)},
          {"relative_rmse", value(e.error.relative_rmse)},
          {"metric", "the in-scatter over the pixels within 2 of a lit/unlit transition of the visible surfaces"}};
}

}  // namespace media::render
