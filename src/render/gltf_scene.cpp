// SPDX-License-Identifier: Apache-2.0
// polyvol-render's scene choice (see gltf_scene.h).
#include "gltf_scene.h"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace media::render::gltf {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDefaultSunIrradiance = 3.0;  // W/m², the built-in scenes' sun scale
// The widest spot cone whose one perspective shadow map stays usable (its half-angle
// atan(1.05 tan θ_o) must stay below 90°, and near it the texels stretch without bound).
constexpr double kMaxSpotOuterDeg = 80.0;
// The range of --camera coordinates and --sun irradiances (the loader's bounds for files).
constexpr double kMaxCoordinate = 1e7;   // m
constexpr double kMaxIrradiance = 1e7;   // W/m²

std::vector<double> numbers(const std::string& text, const std::string& flag) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string part = text.substr(start, comma - start);
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(part, &used);
    } catch (...) {
      used = 0;
    }
    if (part.empty() || used != part.size() || !std::isfinite(v)) {
      throw SceneError(flag + " '" + text + "': '" + part + "' is not a finite number");
    }
    out.push_back(v);
    start = comma + 1;
  }
  return out;
}

bool all_digits(const std::string& s) {
  return !s.empty() && s.size() < 9 && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

std::string light_list(const std::vector<KhrLight>& lights) {
  if (lights.empty()) return "the file has no lights";
  std::string s = "lights:";
  for (std::size_t i = 0; i < lights.size(); ++i) s += (i ? ", " : " ") + std::to_string(i) + " '" + lights[i].name + "'";
  return s;
}

LightSetup default_sun() {
  LightSetup l;
  l.kind = LightKind::directional;
  l.direction = glm::normalize(glm::dvec3(0.3, -1.0, 0.2));
  l.intensity = Rgb(kDefaultSunIrradiance);
  return l;
}

// The light --light names in the file (empty: the first light, else a default sun).
LightSetup pick_light(const GltfScene& g, const std::string& light) {
  if (light.empty()) return g.lights.empty() ? default_sun() : light_from_khr(g.lights[0]);
  if (const auto kind = light_kind_from_string(light)) {
    for (const KhrLight& k : g.lights) {
      const LightSetup l = light_from_khr(k);
      if (l.kind == *kind) return l;
    }
    if (*kind == LightKind::directional) return default_sun();
    throw SceneError("--light " + light + ": " + g.file + " has no " + light + " light (" + light_list(g.lights) + ")");
  }
  if (all_digits(light)) {
    const std::size_t i = std::stoul(light);
    if (i >= g.lights.size()) throw SceneError("--light " + light + ": no light of that index in " + g.file + " (" + light_list(g.lights) + ")");
    return light_from_khr(g.lights[i]);
  }
  for (const KhrLight& k : g.lights) {
    if (k.name == light) return light_from_khr(k);
  }
  throw SceneError("--light '" + light + "': no light of that name in " + g.file + " (" + light_list(g.lights) + ")");
}

// Bounds of the mesh, and the farthest corner's distance from p.
double farthest_corner(const TriangleMesh& mesh, glm::dvec3 p) {
  glm::dvec3 lo, hi;
  mesh.bounds(lo, hi);
  double far = 0.0;
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 c((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
    far = std::max(far, glm::length(c - p));
  }
  return far;
}

void fit_camera_far(Scene& s) {
  const double far = 1.05 * farthest_corner(s.mesh, s.camera.eye) + 1.0;
  s.camera.far_plane = std::max(far, 2.0 * s.camera.near_plane);
}

}  // namespace

bool is_scene_file(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return lower.ends_with(".gltf") || lower.ends_with(".glb");
}

void fit_shadow_range(const TriangleMesh& mesh, LightSetup& l) {
  if (l.kind == LightKind::directional) {  // shadow_projection boxes the whole mesh
    l.shadow_size = 512;
    return;
  }
  const double far = 1.01 * farthest_corner(mesh, l.position) + 0.1;
  l.far_plane = far;
  // Near: small against the scene (occluders nearer than it cast no shadow), large enough for
  // the float depth's resolution at the far end.
  l.near_plane = std::clamp(1e-3 * far, 0.01, 0.1);
  l.shadow_size = l.kind == LightKind::omni ? 256 : 512;
}

LightSetup parse_sun(const std::string& text) {
  const std::vector<double> v = numbers(text, "--sun");
  if (v.size() != 3 && v.size() != 4) throw SceneError("--sun '" + text + "': expected dx,dy,dz or dx,dy,dz,E");
  const glm::dvec3 d(v[0], v[1], v[2]);
  if (!(glm::length(d) > 1e-9)) throw SceneError("--sun '" + text + "': the direction is zero");
  const double e = v.size() == 4 ? v[3] : kDefaultSunIrradiance;
  if (!(e >= 0.0 && e <= kMaxIrradiance)) {
    throw SceneError("--sun '" + text + "': the irradiance " + std::to_string(e) + " is not in [0, 1e7] W/m^2");
  }
  LightSetup l = default_sun();
  l.direction = glm::normalize(d);
  l.intensity = Rgb(e);
  return l;
}

void apply_camera(Scene& scene, const std::vector<GltfCamera>& cameras, const std::string& camera) {
  const GltfCamera* pick = nullptr;
  if (all_digits(camera)) {
    const std::size_t i = std::stoul(camera);
    if (i >= cameras.size()) {
      throw SceneError("--camera " + camera + ": the scene has " + std::to_string(cameras.size()) + " cameras");
    }
    pick = &cameras[i];
  }
  for (const GltfCamera& c : cameras) {
    if (!pick && c.name == camera) pick = &c;
  }
  Camera& cam = scene.camera;
  if (pick) {
    cam.eye = pick->eye;
    cam.target = pick->eye + pick->forward;
    cam.up = pick->up;
    cam.fov_y = pick->yfov;
    cam.near_plane = pick->znear;
    fit_camera_far(scene);
    if (std::isfinite(pick->zfar)) cam.far_plane = pick->zfar;
    return;
  }
  if (camera.find(',') == std::string::npos) {
    std::string names;
    for (const GltfCamera& c : cameras) names += (names.empty() ? "" : ", ") + ("'" + c.name + "'");
    throw SceneError("--camera '" + camera + "': no camera of that name (cameras: " + (names.empty() ? "none" : names) +
                     "; or give ex,ey,ez,tx,ty,tz,fov)");
  }
  const std::vector<double> v = numbers(camera, "--camera");
  if (v.size() != 7) throw SceneError("--camera '" + camera + "': expected ex,ey,ez,tx,ty,tz,fov (fov in degrees)");
  for (int i = 0; i < 6; ++i) {
    if (std::abs(v[std::size_t(i)]) > kMaxCoordinate) throw SceneError("--camera '" + camera + "': coordinates beyond 1e7 m");
  }
  const glm::dvec3 eye(v[0], v[1], v[2]), target(v[3], v[4], v[5]);
  if (!(glm::length(target - eye) > 1e-9)) throw SceneError("--camera '" + camera + "': the target is the eye");
  if (!(v[6] > 0.0 && v[6] < 180.0)) throw SceneError("--camera '" + camera + "': fov " + std::to_string(v[6]) + " is not in (0, 180) degrees");
  cam.eye = eye;
  cam.target = target;
  cam.up = glm::dvec3(0.0, 1.0, 0.0);
  cam.fov_y = v[6] * kPi / 180.0;
  fit_camera_far(scene);
}

SceneChoice scene_from_gltf(const GltfScene& g, const std::string& light, const std::string& camera) {
  SceneChoice c;
  Scene& s = c.scene;
  s.name = g.file;
  s.mesh = g.mesh;
  // A sky's fill light in the shadows (radiance = albedo · ambient there) and the PNG exposure:
  // chosen on Sponza under the default 3 W/m² sun, so that the sunlit floor does not clip and the
  // shadowed vaults stay readable.
  s.ambient = Rgb(0.06);
  s.exposure = 1.5;
  // The camera: the file's first, else one looking at the bounds' centre from above a corner.
  glm::dvec3 lo, hi;
  s.mesh.bounds(lo, hi);
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const double radius = 0.5 * glm::length(hi - lo);
  s.camera.eye = centre + radius * glm::dvec3(0.9, 0.5, 1.1);
  s.camera.target = centre;
  s.camera.fov_y = 50.0 * kPi / 180.0;
  s.camera.near_plane = std::clamp(1e-3 * radius, 1e-3, 0.05);
  fit_camera_far(s);
  if (!camera.empty()) {
    apply_camera(s, g.cameras, camera);
  } else if (!g.cameras.empty()) {
    apply_camera(s, g.cameras, "0");
  }
  LightSetup l = pick_light(g, light);
  if (l.kind == LightKind::spot && l.cos_outer < std::cos(kMaxSpotOuterDeg * kPi / 180.0)) {
    throw SceneError(g.file + ": a spot's outer cone above " + std::to_string(int(kMaxSpotOuterDeg)) +
                     " degrees is not supported (one perspective shadow map)");
  }
  fit_shadow_range(s.mesh, l);
  c.light = std::string(to_string(l.kind));
  s.light(l.kind) = l;
  c.notes = g.notes;
  return c;
}

SceneChoice choose_scene(const std::string& scene, const std::string& light, const std::string& medium,
                         const SceneOptions& o) {
  SceneChoice c;
  if (is_scene_file(scene)) {
    Result<GltfScene> g = load_gltf(scene);
    if (!g) throw SceneError(g.error().message);
    c = scene_from_gltf(g.value(), o.light_given ? light : std::string(), o.camera);
    c.medium = o.medium_given || g.value().medium_path.empty() ? medium : g.value().medium_path;
  } else {
    auto s = make_scene(scene);
    if (!s) throw SceneError("unknown scene '" + scene + "' (one of: dusty-room, street, forest; or a .gltf/.glb file)");
    c.scene = std::move(*s);
    c.light = light;
    c.medium = medium;
    if (!o.camera.empty()) apply_camera(c.scene, {}, o.camera);
  }
  if (!o.sun.empty()) {
    if (o.light_given) throw SceneError("--sun and --light both choose the light: give one");
    LightSetup sun = parse_sun(o.sun);
    if (is_scene_file(scene)) {
      fit_shadow_range(c.scene.mesh, sun);
    } else {
      sun.shadow_size = c.scene.directional.shadow_size;
    }
    c.scene.directional = sun;
    c.light = "directional";
  }
  return c;
}

}  // namespace media::render::gltf
