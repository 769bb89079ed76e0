// SPDX-License-Identifier: Apache-2.0
// CPU reference renderer (method in reference.h).
#include "reference.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "media/inscatter.h"
#include "media/kernels/shadow_volume.h"
#include "media/kernels/transmittance.h"
#include "media/tables/medium_lut.h"
#include "media/spot.h"

namespace media::render {

namespace k = media::kernels;

LitFace::LitFace(const ShadowFace& face, bool reversed_z, double bias)
    : p_(glm::dmat4(face.view_proj)), nx_(face.width), ny_(face.height), reversed_(reversed_z) {
  if (nx_ < 2 || ny_ < 2 || face.depth.size() != std::size_t(nx_) * std::size_t(ny_)) {
    fail("shadow_face.size", double(face.depth.size()), "must be width*height with width, height >= 2");
  }
  zeta_.resize(face.depth.size());
  for (std::size_t i = 0; i < zeta_.size(); ++i) {
    zeta_[i] = k::shadow_volume_texel_depth<double>(double(face.depth[i]), bias, reversed_z);
  }
}

double LitFace::zeta_hat(double fx, double fy) const {
  // The kernel's cell/triangle split, driven from texel-space positions f = s n − 0.5.
  int i0 = 0, j0 = 0, di = 0, dj = 0;
  double a = 0, b = 0, w0 = 0, w1 = 0, w2 = 0;
  k::shadow_volume_cell<double>((fx + 0.5) / nx_, double(nx_), i0, a);
  k::shadow_volume_cell<double>((fy + 0.5) / ny_, double(ny_), j0, b);
  k::shadow_volume_triangle<double>(a, b, di, dj, w0, w1, w2);
  auto z = [&](int i, int j) { return zeta_[std::size_t(j) * std::size_t(nx_) + std::size_t(i)]; };
  return k::shadow_volume_depth<double>(z(i0, j0), z(i0 + di, j0 + dj), z(i0 + 1, j0 + 1), w0, w1, w2);
}

bool LitFace::lit(glm::dvec3 x) const {
  const glm::dvec4 c = p_ * glm::dvec4(x, 1.0);
  if (!k::shadow_volume_in_square<double>(c.x, c.y, c.w)) return false;
  const double zeta = k::shadow_volume_forward_depth<double>(c.z / c.w, reversed_);
  const double s = k::shadow_volume_uv_from_ndc<double>(c.x / c.w);
  const double t = k::shadow_volume_uv_from_ndc<double>(c.y / c.w);
  return k::shadow_volume_below<double>(zeta, zeta_hat(s * nx_ - 0.5, t * ny_ - 0.5));
}

void LitFace::lit_intervals(glm::dvec3 o, glm::dvec3 v, double t0, double t1,
                            std::vector<std::pair<double, double>>& out) const {
  const glm::dvec4 c0 = p_ * glm::dvec4(o, 1.0), c1 = p_ * glm::dvec4(v, 0.0);
  // The frustum square: A + B t ≥ 0 for w ± x, w ± y (these imply w ≥ 0).
  double ta = t0, tb = t1;
  auto clip = [&](double a, double b) {
    if (b == 0.0) {
      if (a < 0.0) tb = -HUGE_VAL;
      return;
    }
    const double r = -a / b;
    if (b > 0.0) ta = std::max(ta, r);
    else tb = std::min(tb, r);
  };
  clip(c0.w + c0.x, c1.w + c1.x);
  clip(c0.w - c0.x, c1.w - c1.x);
  clip(c0.w + c0.y, c1.w + c1.y);
  clip(c0.w - c0.y, c1.w - c1.y);
  if (!(tb > ta)) return;
  const double span = tb - ta;
  auto clip_at = [&](double t) { return c0 + t * c1; };
  // Keep w > 0 at both ends (a ray through the light itself touches w = 0).
  if (clip_at(ta).w <= 0.0) ta += 1e-12 * span;
  if (clip_at(tb).w <= 0.0) tb -= 1e-12 * span;
  if (!(tb > ta)) return;
  const glm::dvec4 ca = clip_at(ta), cb = clip_at(tb);
  const glm::dvec3 na = glm::dvec3(ca) / ca.w, nb = glm::dvec3(cb) / cb.w;
  // Affine in λ along the NDC line: texel-space f and forward depth ζ.
  const double fxa = 0.5 * (na.x + 1.0) * nx_ - 0.5, fxb = 0.5 * (nb.x + 1.0) * nx_ - 0.5;
  const double fya = 0.5 * (na.y + 1.0) * ny_ - 0.5, fyb = 0.5 * (nb.y + 1.0) * ny_ - 0.5;
  const double za = k::shadow_volume_forward_depth<double>(na.z, reversed_);
  const double zb = k::shadow_volume_forward_depth<double>(nb.z, reversed_);
  auto t_of = [&](double lam) {  // the projective map λ → t
    const double tau = lam * ca.w / ((1.0 - lam) * cb.w + lam * ca.w);
    return ta + span * tau;
  };
  // Breakpoints.
  std::vector<double> lam = {0.0, 1.0};
  auto crossings = [&](double a, double b, double lo, double hi) {
    if (a == b) return;
    const double mn = std::max(std::min(a, b), lo), mx = std::min(std::max(a, b), hi);
    for (double q = std::ceil(mn); q <= mx; q += 1.0) {
      const double l = (q - a) / (b - a);
      if (l > 0.0 && l < 1.0) lam.push_back(l);
    }
  };
  crossings(fxa, fxb, 0.0, double(nx_ - 1));
  crossings(fya, fyb, 0.0, double(ny_ - 1));
  crossings(fxa - fya, fxb - fyb, -double(ny_ - 1), double(nx_ - 1));
  if ((za < 0.0) != (zb < 0.0)) lam.push_back(za / (za - zb));
  std::sort(lam.begin(), lam.end());
  auto g_of = [&](double l) {
    const double zeta = za + (zb - za) * l;
    return zeta - zeta_hat(fxa + (fxb - fxa) * l, fya + (fyb - fya) * l);
  };
  auto lit_t = [&](double t) { return lit(o + t * v); };
  const double tol = 1e-10 * std::max(t1 - t0, 1e-30);
  bool open = false;
  double start = 0.0;
  double g_prev = g_of(0.0);
  for (std::size_t i = 0; i + 1 < lam.size(); ++i) {
    const double l0 = lam[i], l1 = lam[i + 1];
    if (!(l1 > l0)) continue;
    const double g1 = g_of(l1);
    const double zmid = za + (zb - za) * 0.5 * (l0 + l1);
    const double g0 = g_prev;
    g_prev = g1;
    const bool near_ok = zmid >= 0.0;
    const bool lit0 = near_ok && g0 <= 0.0, lit1 = near_ok && g1 <= 0.0;
    const double tl0 = t_of(l0), tl1 = t_of(l1);
    if (lit0 && !open) {
      open = true;
      start = tl0;
    } else if (!lit0 && open) {
      out.emplace_back(start, tl0);
      open = false;
    }
    if (lit0 != lit1) {
      // One transition inside (g affine): bracket it with the linear root, then bisect the lit
      // predicate itself to tol (fall back to the root where rounding makes the ends agree).
      const double lr = l0 + (l1 - l0) * g0 / (g0 - g1);
      double tr = t_of(std::clamp(lr, l0, l1));
      double lo = tl0, hi = tl1;
      if (lit_t(lo) == lit0 && lit_t(hi) == lit1) {
        // The linear root is good to rounding, so first try a bracket of 64 tol around it: ~6
        // halvings instead of ~33 from the whole piece (same tolerance, same predicate; the wide
        // bracket stays the fallback where rounding puts the predicate's transition elsewhere).
        const double a = std::max(lo, tr - 64.0 * tol), b = std::min(hi, tr + 64.0 * tol);
        if ((a == lo || lit_t(a) == lit0) && (b == hi || lit_t(b) == lit1)) {
          lo = a;
          hi = b;
        }
        while (hi - lo > tol) {
          const double mid = 0.5 * (lo + hi);
          (lit_t(mid) == lit0 ? lo : hi) = mid;
        }
        tr = 0.5 * (lo + hi);
      }
      if (lit0) {
        out.emplace_back(start, tr);
        open = false;
      } else {
        open = true;
        start = tr;
      }
    }
  }
  if (open) out.emplace_back(start, tb);
}

namespace {
// Sorts raw and appends its non-empty intervals to merged, joining those that overlap.
void merge_into(std::vector<std::pair<double, double>>& raw, std::vector<std::pair<double, double>>& merged) {
  std::sort(raw.begin(), raw.end());
  for (const auto& iv : raw) {
    if (!(iv.second > iv.first)) continue;
    if (!merged.empty() && iv.first <= merged.back().second) {
      merged.back().second = std::max(merged.back().second, iv.second);
    } else {
      merged.push_back(iv);
    }
  }
}
}  // namespace

std::vector<std::pair<double, double>> lit_intervals(const std::vector<LitFace>& faces, glm::dvec3 o,
                                                     glm::dvec3 v, double t0, double t1) {
  std::vector<std::pair<double, double>> raw;
  for (const LitFace& f : faces) f.lit_intervals(o, v, t0, t1, raw);
  std::vector<std::pair<double, double>> merged;
  merge_into(raw, merged);
  return merged;
}

double cascade_ray_distance(const glm::dmat4& view_proj, glm::dvec3 v, double d) {
  const double fv = view_proj[0][3] * v.x + view_proj[1][3] * v.y + view_proj[2][3] * v.z;
  if (!(d > 0.0)) return 0.0;
  return fv > 0.0 ? d / fv : HUGE_VAL;
}

std::vector<std::pair<double, double>> cascade_lit_intervals(const std::vector<LitFace>& faces,
                                                             const std::vector<double>& splits,
                                                             const glm::dmat4& view_proj, glm::dvec3 o, glm::dvec3 v,
                                                             double t0, double t1) {
  std::vector<std::pair<double, double>> raw, merged;
  for (std::size_t k = 0; k < faces.size() && k + 1 < splits.size(); ++k) {
    const double a = std::max(t0, cascade_ray_distance(view_proj, v, splits[k]));
    const double b = std::min(t1, cascade_ray_distance(view_proj, v, splits[k + 1]));
    if (b > a) faces[k].lit_intervals(o, v, a, b, raw);
  }
  merge_into(raw, merged);
  return merged;
}

// The light as the GPU renders it (volume_light), read as a spot / point light whatever its kind.
SpotLight to_spot(const LightSetup& l) {
  vk::Light vl = volume_light(l);
  vl.type = vk::LightType::spot;
  SpotLight s = vk::core_light(vl).spot;
  s.range = l.range;
  return s;
}

PointLight to_point(const LightSetup& l) {
  vk::Light vl = volume_light(l);
  vl.type = vk::LightType::omni;
  return vk::core_light(vl).point;
}

Rgb reference_segment(const Medium& m, const LightSetup& light, glm::dvec3 o, glm::dvec3 v, double a, double b) {
  if (!(b > a)) return Rgb(0.0);
  switch (light.kind) {
    case LightKind::directional: {
      const glm::dvec3 l = glm::normalize(glm::dvec3(glm::vec3(light.direction)));
      const double mu = -glm::dot(v, l);
      const Rgb sp = m.sigma_s_phase(mu), st = m.sigma_t();
      const Rgb e(glm::vec3(light.intensity));
      Rgb out;
      for (int c = 0; c < 3; ++c) {
        out[c] = e[c] * sp[c] * std::exp(-st[c] * a) * k::optical_segment_integral<double>(st[c], b - a);
      }
      return out;
    }
    case LightKind::spot: return compute_spot_inscatter_reference(m, to_spot(light), o, v, a, b);
    case LightKind::omni: {
      if (light.plain_attenuation()) return compute_point_inscatter_reference(m, to_point(light), o, v, a, b);
      // Any attenuation over r ≤ range (media/tables/point_light_table.h's reference, in ξ with its kinks
      // split): it integrates from its origin, so start at o + a v and restore e^{−σ_t a}.
      const PointLight p = to_point(light);
      const Rgb l = compute_point_inscatter_reference(m, light.attenuation, p.intensity, o + a * v, v, p.position, b - a,
                                                      light.range);
      const Rgb st = m.sigma_t();
      Rgb out;
      for (int c = 0; c < 3; ++c) out[c] = l[c] * std::exp(-st[c] * a);
      return out;
    }
  }
  return Rgb(0.0);
}

void pixel_ray(const ReferenceView& view, const glm::dmat4& inv, int x, int y, glm::dvec3& dir, double& length) {
  const double d = double(view.depth[std::size_t(y) * std::size_t(view.width) + std::size_t(x)]);
  const glm::dvec4 ndc(2.0 * (x + 0.5) / view.width - 1.0, 2.0 * (y + 0.5) / view.height - 1.0, d, 1.0);
  const glm::dvec4 h = inv * ndc;
  const glm::dvec3 p = glm::dvec3(h) / h.w;
  const glm::dvec3 eye = glm::dvec3(glm::vec3(view.eye));
  length = glm::length(p - eye);
  dir = length > 0.0 ? (p - eye) / length : glm::dvec3(0.0, 0.0, -1.0);
}

ImageRgb render_reference(const Medium& m, const LightSetup& light, const ShadowSet& shadows,
                          const ReferenceView& view, int threads, ReferenceStats* stats, double view_depth_limit,
                          const std::function<void(double)>& progress, const Cancel* cancel) {
  const auto start = std::chrono::steady_clock::now();
  if (view.width <= 0 || view.height <= 0 || view.depth.size() != std::size_t(view.width) * std::size_t(view.height)) {
    fail("reference.view.depth", double(view.depth.size()), "must hold width*height depths");
  }
  std::vector<LitFace> faces;
  for (const ShadowFace& f : shadows.faces) {
    if (shadows.prefilter.kind == ShadowPrefilterKind::none) {
      faces.emplace_back(f, shadows.reversed_z, shadows.bias);
    } else {
      ShadowFace g = f;
      prefilter_shadow_depths(g.depth, g.width, g.height, 1, shadows.prefilter, shadows.reversed_z);
      faces.emplace_back(g, shadows.reversed_z, shadows.bias);
    }
  }
  const glm::dmat4 vp(view.view_proj);
  const glm::dmat4 inv = glm::inverse(vp);
  const glm::dvec3 eye = glm::dvec3(glm::vec3(view.eye));
  if (!shadows.cascade_splits.empty() && shadows.cascade_splits.size() != faces.size() + 1) {
    fail("reference.shadows.cascade_splits", double(shadows.cascade_splits.size()), "must hold faces + 1 splits");
  }
  ImageRgb img(view.width, view.height);
  std::atomic<int> next{0}, rows_done{0};
  std::atomic<std::uint64_t> intervals{0};
  auto worker = [&](bool caller) {
    std::uint64_t count = 0;
    for (int y = next++; y < view.height; y = next++, ++rows_done) {
      if (cancel && cancel->requested()) break;
      if (caller && progress) progress(double(rows_done.load()) / double(view.height));
      for (int x = 0; x < view.width; ++x) {
        glm::dvec3 v;
        double len;
        pixel_ray(view, inv, x, y, v, len);
        if (view_depth_limit < HUGE_VAL) len = std::min(len, cascade_ray_distance(vp, v, view_depth_limit));
        Rgb sum(0.0);
        const auto ivs = shadows.cascade_splits.empty()
                             ? lit_intervals(faces, eye, v, 0.0, len)
                             : cascade_lit_intervals(faces, shadows.cascade_splits, vp, eye, v, 0.0, len);
        for (const auto& iv : ivs) {
          sum += reference_segment(m, light, eye, v, iv.first, iv.second);
          ++count;
        }
        for (int c = 0; c < 3; ++c) img.at(x, y, c) = float(sum[c]);
      }
    }
    intervals += count;
  };
  int n = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
  n = std::min(n, view.height);
  std::vector<std::thread> pool;
  for (int i = 1; i < n; ++i) pool.emplace_back(worker, false);
  worker(true);
  for (std::thread& t : pool) t.join();
  if (cancel) cancel->check();
  if (progress) progress(1.0);
  if (stats) {
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stats->lit_intervals = intervals.load();
    stats->threads = n;
  }
  return img;
}

}  // namespace media::render
