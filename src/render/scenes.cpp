// SPDX-License-Identifier: Apache-2.0
// The three demo scenes (see scenes.h).  All geometry is procedural and deterministic.
#include "scenes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "media/vulkan/shadow_faces.h"

namespace media::render {

namespace {

glm::vec3 f3(glm::dvec3 v) { return glm::vec3(v); }

constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }

// A small deterministic generator (SplitMix64), so scenes are identical on every platform.
struct SplitMix {
  std::uint64_t s;
  double next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return double(z >> 11) * (1.0 / 9007199254740992.0);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * next(); }
};

}  // namespace

void TriangleMesh::add_quad(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c, glm::dvec3 d, glm::dvec3 albedo) {
  const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
  const auto base = std::uint32_t(vertices.size());
  for (const glm::dvec3& p : {a, b, c, d}) vertices.push_back({f3(p), f3(n), f3(albedo)});
  for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) indices.push_back(base + i);
}

void TriangleMesh::add_box(glm::dvec3 lo, glm::dvec3 hi, glm::dvec3 albedo) {
  const double x0 = lo.x, y0 = lo.y, z0 = lo.z, x1 = hi.x, y1 = hi.y, z1 = hi.z;
  add_quad({x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}, albedo);  // +z
  add_quad({x1, y0, z0}, {x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, albedo);  // −z
  add_quad({x1, y0, z1}, {x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, albedo);  // +x
  add_quad({x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0}, albedo);  // −x
  add_quad({x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}, {x0, y1, z0}, albedo);  // +y
  add_quad({x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}, albedo);  // −y
}

void TriangleMesh::add_prism(double x, double z, double r, double y0, double y1, int n, glm::dvec3 albedo) {
  auto at = [&](int i, double y) {
    const double a = 2.0 * kPi * i / n;
    return glm::dvec3(x + r * std::cos(a), y, z - r * std::sin(a));
  };
  for (int i = 0; i < n; ++i) add_quad(at(i, y0), at(i + 1, y0), at(i + 1, y1), at(i, y1), albedo);
  // Caps as fans (normals ±y).
  const auto cap = [&](double y, bool top) {
    const auto base = std::uint32_t(vertices.size());
    const glm::dvec3 nrm(0.0, top ? 1.0 : -1.0, 0.0);
    for (int i = 0; i < n; ++i) vertices.push_back({f3(at(i, y)), f3(nrm), f3(albedo)});
    for (int i = 1; i + 1 < n; ++i) {
      const std::uint32_t a = base, b = base + std::uint32_t(i), c = base + std::uint32_t(i + 1);
      if (top) {
        indices.insert(indices.end(), {a, b, c});
      } else {
        indices.insert(indices.end(), {a, c, b});
      }
    }
  };
  cap(y1, true);
  cap(y0, false);
}

void TriangleMesh::bounds(glm::dvec3& lo, glm::dvec3& hi) const {
  lo = glm::dvec3(HUGE_VAL);
  hi = glm::dvec3(-HUGE_VAL);
  for (const Vertex& v : vertices) {
    lo = glm::min(lo, glm::dvec3(v.position));
    hi = glm::max(hi, glm::dvec3(v.position));
  }
}

std::string_view to_string(LightKind k) {
  switch (k) {
    case LightKind::directional: return "directional";
    case LightKind::spot: return "spot";
    case LightKind::omni: return "omni";
  }
  return "unknown";
}

std::optional<LightKind> light_kind_from_string(std::string_view s) {
  if (s == "directional") return LightKind::directional;
  if (s == "spot") return LightKind::spot;
  if (s == "omni") return LightKind::omni;
  return std::nullopt;
}

glm::dmat4 look_at(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up) {
  const glm::dvec3 f = glm::normalize(target - eye);
  glm::dvec3 s = glm::cross(f, up);
  if (glm::length(s) < 1e-9) s = glm::cross(f, std::abs(f.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 0, 1));
  s = glm::normalize(s);
  const glm::dvec3 u = glm::cross(s, f);
  glm::dmat4 m(1.0);
  m[0][0] = s.x; m[1][0] = s.y; m[2][0] = s.z;
  m[0][1] = u.x; m[1][1] = u.y; m[2][1] = u.z;
  m[0][2] = -f.x; m[1][2] = -f.y; m[2][2] = -f.z;
  m[3][0] = -glm::dot(s, eye);
  m[3][1] = -glm::dot(u, eye);
  m[3][2] = glm::dot(f, eye);
  return m;
}

// View space looks down −z; clip y is flipped so that +y view is the top row (Vulkan y down).
// Standard: z_ndc = f(z_v) with n ↦ 0, f ↦ 1; reversed: n ↦ 1, f ↦ 0.
glm::dmat4 perspective(double fov_y, double aspect, double n, double f, bool reversed_z) {
  const double t = 1.0 / std::tan(0.5 * fov_y);
  glm::dmat4 m(0.0);
  m[0][0] = t / aspect;
  m[1][1] = -t;
  m[2][3] = -1.0;
  if (!reversed_z) {
    m[2][2] = f / (n - f);
    m[3][2] = n * f / (n - f);
  } else {
    m[2][2] = n / (f - n);
    m[3][2] = n * f / (f - n);
  }
  return m;
}

glm::dmat4 orthographic(double l, double r, double b, double t, double n, double f, bool reversed_z) {
  glm::dmat4 m(1.0);
  m[0][0] = 2.0 / (r - l);
  m[1][1] = -2.0 / (t - b);
  m[3][0] = -(r + l) / (r - l);
  m[3][1] = (t + b) / (t - b);
  if (!reversed_z) {
    m[2][2] = -1.0 / (f - n);
    m[3][2] = -n / (f - n);
  } else {
    m[2][2] = 1.0 / (f - n);
    m[3][2] = f / (f - n);
  }
  return m;
}

namespace {

// The directional light's view of the whole mesh: a look-at from outside its bounding sphere
// along the light, and the view-space box [lo, hi] of the mesh's bounding-box corners (the one
// shadow map's box is this box widened by `pad` on every side).
struct LightBox {
  static constexpr double pad = 0.25;
  glm::dmat4 view;
  glm::dvec3 lo{HUGE_VAL}, hi{-HUGE_VAL};
};
LightBox light_box(const Scene& scene, const LightSetup& light) {
  glm::dvec3 lo, hi;
  scene.mesh.bounds(lo, hi);
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const double radius = 0.5 * glm::length(hi - lo) + 1.0;
  const glm::dvec3 l = glm::normalize(light.direction);
  const glm::dvec3 up = std::abs(l.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
  LightBox b;
  b.view = look_at(centre - l * (radius + 1.0), centre, up);
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 corner((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
    const glm::dvec3 v = glm::dvec3(b.view * glm::dvec4(corner, 1.0));
    b.lo = glm::min(b.lo, v);
    b.hi = glm::max(b.hi, v);
  }
  return b;
}

// The scenes' camera (near plane 0.05) and lights: a sun, a fixed-falloff spotlight and a bare
// bulb, each with its shadow-map size and depth range.
Camera camera(glm::dvec3 eye, glm::dvec3 target, double fov_y_deg, double far_plane) {
  Camera c;
  c.eye = eye;
  c.target = target;
  c.fov_y = deg(fov_y_deg);
  c.near_plane = 0.05;
  c.far_plane = far_plane;
  return c;
}

LightSetup sun(glm::dvec3 travel, Rgb irradiance) {
  LightSetup l;
  l.kind = LightKind::directional;
  l.direction = travel;
  l.intensity = irradiance;
  l.shadow_size = 256;
  return l;
}

LightSetup fixed_spot(glm::dvec3 position, glm::dvec3 axis, double outer_deg, Rgb intensity, double near_plane,
                      double far_plane) {
  LightSetup l;
  l.kind = LightKind::spot;
  l.position = position;
  l.direction = axis;
  l.cos_outer = std::cos(deg(outer_deg));
  l.intensity = intensity;
  l.falloff = SpotFalloff::fixed;
  l.shadow_size = 256;
  l.near_plane = near_plane;
  l.far_plane = far_plane;
  return l;
}

LightSetup bulb(glm::dvec3 position, Rgb intensity, double far_plane) {
  LightSetup l;
  l.kind = LightKind::omni;
  l.position = position;
  l.intensity = intensity;
  l.shadow_size = 128;
  l.near_plane = 0.1;
  l.far_plane = far_plane;
  return l;
}

Scene dusty_room() {
  Scene s;
  s.name = "dusty-room";
  TriangleMesh& m = s.mesh;
  const glm::dvec3 wall(0.62, 0.55, 0.46), floor_c(0.45, 0.40, 0.34), wood(0.50, 0.33, 0.18), roof(0.40, 0.38, 0.36);
  const double x0 = -5, x1 = 5, y1 = 4, z0 = -12, z1 = 0;
  m.add_quad({x0, 0, z1}, {x1, 0, z1}, {x1, 0, z0}, {x0, 0, z0}, floor_c);      // floor (+y)
  m.add_quad({x0, 0, z0}, {x1, 0, z0}, {x1, y1, z0}, {x0, y1, z0}, wall);      // back wall (+z)
  m.add_quad({x1, 0, z1}, {x0, 0, z1}, {x0, y1, z1}, {x1, y1, z1}, wall);      // front wall (−z)
  m.add_quad({x0, 0, z1}, {x0, 0, z0}, {x0, y1, z0}, {x0, y1, z1}, wall);      // left wall (+x)
  m.add_quad({x1, 0, z0}, {x1, 0, z1}, {x1, y1, z1}, {x1, y1, z0}, wall);      // right wall (−x)
  // Roof (−y) with a hole x ∈ [−1.6, 1.6], z ∈ [−7.5, −4.5], crossed by three beams.
  const double hx0 = -1.6, hx1 = 1.6, hz0 = -7.5, hz1 = -4.5;
  auto roof_quad = [&](double a0, double a1, double b0, double b1) {
    m.add_quad({a0, y1, b0}, {a1, y1, b0}, {a1, y1, b1}, {a0, y1, b1}, roof);
  };
  roof_quad(x0, x1, z0, hz0);
  roof_quad(x0, x1, hz1, z1);
  roof_quad(x0, hx0, hz0, hz1);
  roof_quad(hx1, x1, hz0, hz1);
  for (double bz : {-6.75, -6.0, -5.25}) m.add_box({hx0 - 0.2, y1 - 0.25, bz - 0.09}, {hx1 + 0.2, y1, bz + 0.09}, wood);
  m.add_box({-1.6, y1 - 0.25, hz0}, {1.6, y1, hz0 + 0.05}, wood);  // lintel
  // Furniture: crates, a table, a pillar.
  m.add_box({0.3, 0.0, -7.0}, {1.2, 0.9, -6.1}, wood);
  m.add_box({0.5, 0.9, -6.8}, {1.0, 1.4, -6.3}, wood);
  m.add_box({-3.2, 0.0, -10.2}, {-2.0, 1.2, -9.0}, wood);
  m.add_box({2.6, 0.0, -9.6}, {3.4, 2.2, -8.8}, wall);
  m.add_box({-1.8, 0.75, -3.8}, {-0.4, 0.85, -2.8}, wood);  // table top
  for (double lx : {-1.75, -0.5}) {
    for (double lz : {-3.75, -2.9}) m.add_box({lx, 0.0, lz}, {lx + 0.05, 0.75, lz + 0.05}, wood);
  }

  s.camera = camera({-3.6, 1.6, -0.6}, {0.6, 2.4, -7.0}, 68.0, 40.0);
  s.ambient = Rgb(0.035, 0.033, 0.03);
  s.exposure = 2.0;

  // Sun above and behind the hole, travelling towards the camera (forward scattering).
  s.directional = sun(glm::normalize(glm::dvec3(-0.35, -0.75, 0.6)), Rgb(3.2, 3.0, 2.6));
  // Spotlight above the roof aimed through the hole.
  // Behind the hole as seen from the camera, so the shafts scatter towards it (small angles, the
  // fog's forward peak).
  const glm::dvec3 pos{3.0, 9.5, -11.5};
  const glm::dvec3 through_hole = glm::normalize(glm::dvec3(0.0, 4.0, -6.0) - pos);
  s.spot = fixed_spot(pos, through_hole, 24.0, Rgb(420.0, 400.0, 360.0), 0.5, 30.0);
  // A bare bulb above the hole.
  s.omni = bulb({0.3, 6.0, -6.4}, Rgb(160.0, 140.0, 110.0), 30.0);
  return s;
}

Scene street() {
  Scene s;
  s.name = "street";
  TriangleMesh& m = s.mesh;
  const glm::dvec3 asphalt(0.18, 0.18, 0.19), brick(0.42, 0.24, 0.18), stone(0.50, 0.48, 0.45), iron(0.12, 0.12, 0.13);
  m.add_quad({-9, 0, 4}, {9, 0, 4}, {9, 0, -40}, {-9, 0, -40}, asphalt);
  m.add_box({-9.0, 0.0, -40.0}, {-4.5, 13.0, 4.0}, stone);  // left block
  m.add_box({4.5, 0.0, -40.0}, {9.0, 11.0, -16.0}, brick);  // right block, far
  m.add_box({4.5, 0.0, -16.0}, {9.0, 14.0, 4.0}, brick);    // right block, near (fire escape)
  m.add_box({-9.0, 0.0, -42.0}, {9.0, 16.0, -40.0}, stone); // end of the street
  // Fire escape on the near right block: two gratings of thin bars along z with cross bars,
  // a railing and a ladder.
  for (double y : {4.0, 7.2}) {
    const double gx0 = 2.9, gx1 = 4.5, gz0 = -13.5, gz1 = -7.5;
    for (int i = 0; i < 12; ++i) {
      const double x = gx0 + (gx1 - gx0) * (i + 0.5) / 12.0;
      m.add_box({x - 0.022, y - 0.04, gz0}, {x + 0.022, y, gz1}, iron);
    }
    for (int j = 0; j <= 8; ++j) {
      const double z = gz0 + (gz1 - gz0) * j / 8.0;
      m.add_box({gx0, y - 0.09, z - 0.025}, {gx1, y - 0.04, z + 0.025}, iron);
    }
    m.add_box({gx0, y + 0.95, gz0}, {gx0 + 0.05, y + 1.0, gz1}, iron);  // rail
    for (int j = 0; j <= 6; ++j) {
      const double z = gz0 + (gz1 - gz0) * j / 6.0;
      m.add_box({gx0, y, z - 0.02}, {gx0 + 0.04, y + 0.95, z + 0.02}, iron);
    }
  }
  for (int k = 0; k < 10; ++k) {  // ladder rungs between the gratings
    const double y = 4.3 + 0.3 * k;
    m.add_box({3.1, y, -7.9}, {3.9, y + 0.03, -7.85}, iron);
  }
  // A lamp post and parked boxes (cars) for occluders at street level.
  m.add_box({-4.0, 0.0, -20.2}, {-3.85, 5.5, -20.05}, iron);
  m.add_box({-4.0, 0.0, -26.0}, {-2.2, 1.4, -22.0}, Rgb(0.25, 0.3, 0.4));
  m.add_box({2.0, 0.0, -21.0}, {3.8, 1.3, -17.0}, Rgb(0.4, 0.2, 0.2));

  s.camera = camera({-2.2, 1.7, 3.0}, {2.6, 4.2, -12.0}, 60.0, 80.0);
  s.ambient = Rgb(0.02, 0.022, 0.03);
  s.exposure = 2.0;

  s.directional = sun(glm::normalize(glm::dvec3(-0.45, -0.8, 0.4)), Rgb(1.6, 1.7, 2.0));
  s.spot = fixed_spot({3.9, 10.5, -11.0}, glm::normalize(glm::dvec3(-0.55, -1.0, 0.25)), 32.0,
                      Rgb(500.0, 430.0, 330.0), 0.3, 40.0);
  s.omni = bulb({3.5, 8.6, -10.2}, Rgb(260.0, 200.0, 130.0), 60.0);
  return s;
}

Scene forest() {
  Scene s;
  s.name = "forest";
  TriangleMesh& m = s.mesh;
  const glm::dvec3 ground(0.22, 0.25, 0.14), bark(0.28, 0.22, 0.17);
  m.add_quad({-30, 0, 6}, {30, 0, 6}, {30, 0, -60}, {-30, 0, -60}, ground);
  SplitMix rng{0x5EEDF0E57ull};
  int placed = 0;
  while (placed < 40) {
    const double x = rng.uniform(-18.0, 18.0), z = rng.uniform(-48.0, -2.0);
    const double r = rng.uniform(0.1, 0.28);
    if (std::abs(x) < 1.2 && z > -6.0) continue;  // keep the camera's foreground clear
    m.add_prism(x, z, r, 0.0, rng.uniform(10.0, 16.0), 6, bark);
    if (rng.next() < 0.5) {  // a low branch: a thin slanted box is a plain box here
      const double y = rng.uniform(2.0, 5.0);
      m.add_box({x, y, z - 0.04}, {x + rng.uniform(0.8, 2.0), y + 0.06, z + 0.04}, bark);
    }
    ++placed;
  }
  s.camera = camera({0.0, 1.7, 3.0}, {-2.0, 3.2, -30.0}, 62.0, 120.0);
  s.ambient = Rgb(0.03, 0.035, 0.04);
  s.exposure = 1.5;

  // A low sun (elevation ~11 degrees) ahead of the camera, shining towards it through the trunks.
  s.directional = sun(glm::normalize(glm::dvec3(0.15, -0.2, 1.0)), Rgb(3.0, 2.6, 2.0));
  s.spot = fixed_spot({-4.0, 14.0, -30.0}, glm::normalize(glm::dvec3(0.3, -1.0, 0.75)), 28.0,
                      Rgb(1500.0, 1500.0, 1600.0), 0.5, 60.0);
  s.omni = bulb({-1.5, 1.4, -13.0}, Rgb(120.0, 90.0, 50.0), 80.0);
  return s;
}

}  // namespace

std::vector<double> practical_splits(double n, double f, int count, double lambda) {
  std::vector<double> d(std::size_t(count) + 1);
  d[0] = 0.0;
  for (int i = 1; i < count; ++i) {
    const double r = double(i) / count;
    d[std::size_t(i)] = lambda * n * std::pow(f / n, r) + (1.0 - lambda) * (n + (f - n) * r);
  }
  d[std::size_t(count)] = HUGE_VAL;
  return d;
}

ShadowProjection cascade_projection(const Scene& scene, const LightSetup& light, double aspect, bool reversed_z,
                                    int count, double lambda) {
  ShadowProjection whole = shadow_projection(scene, light, reversed_z);
  if (light.kind != LightKind::directional || count < 1) return whole;
  if (count == 1) {
    whole.splits = {0.0, HUGE_VAL};
    return whole;
  }
  // The one-map box (as in shadow_projection): light view, rectangle, depth range.
  const LightBox box = light_box(scene, light);
  const glm::dmat4& view = box.view;
  const glm::dvec3 &vlo = box.lo, &vhi = box.hi;
  const double pad = LightBox::pad;
  const glm::dvec2 rect_lo(vlo.x - pad, vlo.y - pad), rect_hi(vhi.x + pad, vhi.y + pad);
  const double near_l = -vhi.z - pad, far_l = -vlo.z + pad;
  // The camera frame and the depth range the splits cover.
  const Camera& cam = scene.camera;
  const glm::dvec3 fwd = glm::normalize(cam.target - cam.eye);
  const glm::dmat4 cview = cam.view();
  const glm::dvec3 right(cview[0][0], cview[1][0], cview[2][0]), cup(cview[0][1], cview[1][1], cview[2][1]);
  const double ty = std::tan(0.5 * cam.fov_y), tx = ty * aspect;
  const glm::dmat4 inv_view = glm::inverse(view);
  double box_far = 0.0;  // the farthest view depth of the one-map box
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 c((i & 1) ? rect_hi.x : rect_lo.x, (i & 2) ? rect_hi.y : rect_lo.y, (i & 4) ? -far_l : -near_l);
    box_far = std::max(box_far, glm::dot(fwd, glm::dvec3(inv_view * glm::dvec4(c, 1.0)) - cam.eye));
  }
  const double n = cam.near_plane;
  const double F = std::clamp(box_far, 2.0 * n, cam.far_plane);
  ShadowProjection p;
  p.near_plane = near_l;
  p.far_plane = far_l;
  p.splits = practical_splits(n, F, count, lambda);
  const int tex = std::max(2, light.shadow_size);
  for (int i = 0; i < count; ++i) {
    const double d0 = p.splits[std::size_t(i)], d1 = std::min(p.splits[std::size_t(i) + 1], F);
    glm::dvec2 slo(HUGE_VAL), shi(-HUGE_VAL);
    for (double d : {d0, d1}) {
      for (int k = 0; k < 4; ++k) {
        const glm::dvec3 w = cam.eye + d * (fwd + ((k & 1) ? tx : -tx) * right + ((k & 2) ? ty : -ty) * cup);
        const glm::dvec3 q = glm::dvec3(view * glm::dvec4(w, 1.0));
        slo = glm::min(slo, glm::dvec2(q));
        shi = glm::max(shi, glm::dvec2(q));
      }
    }
    glm::dvec2 blo, bhi;
    for (int a = 0; a < 2; ++a) {
      double a0 = std::max(slo[a], rect_lo[a]), a1 = std::min(shi[a], rect_hi[a]);
      if (!(a1 > a0)) a0 = rect_lo[a], a1 = rect_hi[a];  // the slice misses the box: keep the whole
      // Texel snapping: world texel size quantised up to a power of 2^{1/4}, origin on the grid.
      const double texel = std::exp2(std::ceil(4.0 * std::log2((a1 - a0) / (tex - 1))) / 4.0);
      blo[a] = std::floor(a0 / texel) * texel;
      bhi[a] = blo[a] + tex * texel;
      // Never beyond the one-map rectangle: the lit domain stays the one-map image's (a side
      // clamped there is fixed in the world, the texel size then follows the other side).
      blo[a] = std::max(blo[a], rect_lo[a]);
      bhi[a] = std::min(bhi[a], rect_hi[a]);
    }
    p.faces.push_back(orthographic(blo.x, bhi.x, blo.y, bhi.y, near_l, far_l, reversed_z) * view);
  }
  return p;
}

ShadowProjection shadow_projection(const Scene& scene, const LightSetup& light, bool reversed_z) {
  ShadowProjection p;
  switch (light.kind) {
    case LightKind::directional: {
      const LightBox box = light_box(scene, light);
      const glm::dmat4& view = box.view;
      const glm::dvec3 &vlo = box.lo, &vhi = box.hi;
      const double pad = LightBox::pad;
      p.near_plane = -vhi.z - pad;
      p.far_plane = -vlo.z + pad;
      p.faces.push_back(orthographic(vlo.x - pad, vhi.x + pad, vlo.y - pad, vhi.y + pad, p.near_plane, p.far_plane,
                                     reversed_z) * view);
      return p;
    }
    case LightKind::spot: {
      const glm::dvec3 a = glm::normalize(light.direction);
      const glm::dvec3 up = std::abs(a.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
      const double sin_o = std::sqrt(std::max(0.0, 1.0 - light.cos_outer * light.cos_outer));
      const double half = std::atan(1.05 * sin_o / light.cos_outer);
      p.near_plane = light.near_plane;
      p.far_plane = light.far_plane;
      p.faces.push_back(perspective(2.0 * half, 1.0, light.near_plane, light.far_plane, reversed_z) *
                        look_at(light.position, light.position + a, up));
      return p;
    }
    case LightKind::omni: {
      p.cube = true;
      p.near_plane = light.near_plane;
      p.far_plane = light.far_plane;
      p.light_view = glm::dmat4(1.0);
      p.light_view[3] = glm::dvec4(-light.position, 1.0);
      for (int f = 0; f < 6; ++f) {
        p.faces.push_back(media::vk::cube_face_projection(f, light.near_plane, light.far_plane, reversed_z) * p.light_view);
      }
      return p;
    }
  }
  return p;
}

vk::Light volume_light(const LightSetup& li) {
  vk::Light vl;
  vl.type = li.kind == LightKind::directional ? vk::LightType::directional
                                              : (li.kind == LightKind::spot ? vk::LightType::spot : vk::LightType::omni);
  vl.position = glm::vec3(li.position);
  vl.direction = glm::normalize(glm::vec3(li.direction));
  vl.intensity = glm::vec3(li.intensity);
  vl.cos_outer = float(li.cos_outer);
  vl.falloff = li.falloff;
  vl.cos_inner = float(li.cos_inner);
  vl.power = float(li.power);
  vl.min_distance = float(li.min_distance);
  vl.attenuation = li.attenuation;
  return vl;
}

std::vector<std::string> scene_names() { return {"dusty-room", "street", "forest"}; }

std::vector<LightSetup> spot_grid(const LightSetup& big, int count, bool split_shadow, bool tangent) {
  int k = 1;
  while (k * k < count) ++k;
  if (count < 1 || k * k != count) return {};
  const glm::dvec3 a = glm::normalize(big.direction);
  const glm::dvec3 up = std::abs(a.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
  const glm::dvec3 u = glm::normalize(glm::cross(a, up)), w = glm::cross(u, a);
  const double sin_o = std::sqrt(std::max(0.0, 1.0 - big.cos_outer * big.cos_outer));
  const double T = 1.05 * sin_o / big.cos_outer;  // the shadow frustum's half-side at unit distance
  const double cell = 2.0 * T / k;
  std::vector<LightSetup> out;
  for (int j = 0; j < k; ++j) {
    for (int i = 0; i < k; ++i) {
      const double cx = -T + (i + 0.5) * cell, cy = -T + (j + 0.5) * cell;
      const glm::dvec3 d = glm::normalize(a + cx * u + cy * w);
      double cos_min = 1.0;
      for (int c = 0; c < 4; ++c) {
        const double px = cx + ((c & 1) ? 0.5 : -0.5) * cell, py = cy + ((c & 2) ? 0.5 : -0.5) * cell;
        cos_min = std::min(cos_min, glm::dot(d, glm::normalize(a + px * u + py * w)));
      }
      if (tangent) {  // the largest cone inside the cell: the nearest point of its boundary
        double cos_max = -1.0;
        for (int e = 0; e < 4; ++e) {
          for (int n = 0; n <= 64; ++n) {
            const double f = n / 64.0 - 0.5, side = (e & 1) ? 0.5 : -0.5;
            const double px = cx + (e < 2 ? side : f) * cell, py = cy + (e < 2 ? f : side) * cell;
            cos_max = std::max(cos_max, glm::dot(d, glm::normalize(a + px * u + py * w)));
          }
        }
        cos_min = cos_max;
      }
      LightSetup l = big;
      l.direction = d;
      l.cos_outer = cos_min;
      if (split_shadow) l.shadow_size = std::max(8, big.shadow_size / k);
      out.push_back(l);
    }
  }
  return out;
}

double coverage_ratio(const LightSetup& big, const std::vector<LightSetup>& grid) {
  double sum = 0.0;
  for (const LightSetup& l : grid) sum += 1.0 - l.cos_outer;  // solid angle 2π(1 − cos θ)
  return sum / (1.0 - big.cos_outer);
}

std::optional<Scene> make_scene(std::string_view name) {
  if (name == "dusty-room") return dusty_room();
  if (name == "street") return street();
  if (name == "forest") return forest();
  return std::nullopt;
}

}  // namespace media::render
