// SPDX-License-Identifier: Apache-2.0
// Procedural demo scenes for polyvol-render: triangle meshes with a diffuse albedo per
// vertex, a camera and one default light per light type, in the spirit of the GDC 2016 GameWorks
// Volumetric Lighting talk (Fallout 4): light shafts through a hole in a roof, a fire-escape
// grating in front of a street lamp, a low sun through a forest of thin trunks.
//
// Units are metres (the media presets' unit); y is up.  Every scene is closed under its shadow
// projections: the directional light's orthographic box contains the whole mesh, the spotlight's
// perspective frustum contains its cone, the omni light's six cube faces cover every direction.
// Triangle counts stay in the hundreds (lavapipe rasterises ~70 ns per triangle; the light
// volume mesh, not the scene, dominates).
#ifndef POLYVOL_SRC_RENDER_SCENES_H
#define POLYVOL_SRC_RENDER_SCENES_H

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "media/attenuation.h"
#include "media/color.h"
#include "media/spot.h"
#include "media/vulkan/light.h"

namespace media::render {

// GPU vertex layout (three vec3 attributes, tightly packed).
struct Vertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec3 albedo;
};
static_assert(sizeof(Vertex) == 36, "Vertex is three packed vec3");

struct TriangleMesh {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;  // counter-clockwise seen from the normal's side

  std::size_t triangle_count() const { return indices.size() / 3; }
  // A planar quad a, b, c, d (counter-clockwise seen from the front), flat normal.
  void add_quad(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c, glm::dvec3 d, glm::dvec3 albedo);
  // An axis-aligned box [lo, hi] (12 triangles, outward normals).
  void add_box(glm::dvec3 lo, glm::dvec3 hi, glm::dvec3 albedo);
  // A vertical n-sided prism of radius r from y0 to y1 around (x, z) (2n side triangles + caps).
  void add_prism(double x, double z, double r, double y0, double y1, int n, glm::dvec3 albedo);
  // World-space bounds of the vertices.
  void bounds(glm::dvec3& lo, glm::dvec3& hi) const;
};

enum class LightKind { directional, spot, omni };
std::string_view to_string(LightKind k);
std::optional<LightKind> light_kind_from_string(std::string_view s);

// Projection conventions (Vulkan): clip z/w ∈ [0, 1] (reversed: the near plane at 1), framebuffer
// y down (NDC y = −1 is the top row), right-handed view space looking down −z.
glm::dmat4 look_at(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up);
glm::dmat4 perspective(double fov_y, double aspect, double near_plane, double far_plane, bool reversed_z);
glm::dmat4 orthographic(double left, double right, double bottom, double top, double near_plane,
                        double far_plane, bool reversed_z);

struct Camera {
  glm::dvec3 eye{0.0};
  glm::dvec3 target{0.0, 0.0, -1.0};
  glm::dvec3 up{0.0, 1.0, 0.0};
  double fov_y = 1.0;  // radians
  double near_plane = 0.05, far_plane = 200.0;

  glm::dmat4 view() const { return look_at(eye, target, up); }
  glm::dmat4 view_proj(double aspect, bool reversed_z) const {
    return perspective(fov_y, aspect, near_plane, far_plane, reversed_z) * view();
  }
};

// One light with what its shadow map needs.  directional: `direction` is the direction light
// travels, `intensity` the irradiance E; spot: `direction` is the unit axis, `intensity` the
// intensity I; omni: `intensity` the intensity I.  Spot and omni use the inverse-square law unless
// `attenuation` says otherwise (then the scene renderer builds the light's PointLightTable, of
// `range`, and the reference integrates A(r) over the same range).
struct LightSetup {
  LightKind kind = LightKind::spot;
  glm::dvec3 position{0.0};
  glm::dvec3 direction{0.0, -1.0, 0.0};
  Rgb intensity{1.0};
  double cos_outer = 0.9;                      // spot
  SpotFalloff falloff = SpotFalloff::fixed;    // spot
  double cos_inner = 1.0;                      // spot, smooth falloff: cos θ_i in [cos_outer, 1]
                                               // (media::SpotLight::cos_inner)
  double power = 1.0;                          // spot, custom falloff
  int shadow_size = 256;                       // texels per side (per cube face for omni)
  double near_plane = 0.1, far_plane = 100.0;  // spot / omni shadow depth range
  // spot, omni: the absolute floor of the ray–light distance clamp, ≥ 0 (media::vk::Light::
  // min_distance); 0, the core's default: the relative clamp only (kernels::light_distance_clamp),
  // the same picture at every scene scale.
  double min_distance = 0.0;
  // spot, omni: A(r) (media/attenuation.h).  Anything but inverse_square, or a finite range,
  // renders through a PointLightTable (media::vk::Light::attenuation_table).
  Attenuation attenuation = Attenuation::inverse_square();
  // spot, omni: the lit region r ≤ range.  +∞ with another attenuation: the scene renderer takes
  // the shadow map's reach (omni far·√3, spot the far corner of its frustum) and writes the
  // table's range() back into the FrameResult's lights (what the reference then uses).
  double range = HUGE_VAL;
  // Whether the light takes the inverse-square medium-only path (no table).
  bool plain_attenuation() const {
    return kind == LightKind::directional ||
           (attenuation.kind == AttenuationKind::inverse_square && !(range < HUGE_VAL));
  }
};

// The light as the volume renderer takes it (media::vk::Light: float members; the scene renderer
// adds the attenuation table): the one conversion of a LightSetup's light.  The CPU reference
// takes its core form, media::vk::core_light(volume_light(l)) (reference.h to_spot / to_point),
// so the reference and the GPU see the same light, checked by the same rules.
vk::Light volume_light(const LightSetup& l);

struct Scene {
  std::string name;
  TriangleMesh mesh;
  Camera camera;
  Rgb ambient{0.02};  // ambient irradiance/π scale: radiance = albedo · ambient where unlit
  LightSetup directional, spot, omni;
  double exposure = 1.0;  // a good default exposure for the scene's tonemapped images

  const LightSetup& light(LightKind k) const {
    return k == LightKind::directional ? directional : (k == LightKind::spot ? spot : omni);
  }
  LightSetup& light(LightKind k) {
    return k == LightKind::directional ? directional : (k == LightKind::spot ? spot : omni);
  }
};

// The light's shadow projection(s), world → light clip (Vulkan depth, y-down texel rows):
//   directional  one orthographic box around the whole mesh, looking along the light;
//   spot         one square perspective frustum around the cone (half-angle atan(1.05 tan θ_o)),
//                near/far from the LightSetup;
//   omni         six 90° cube faces in the Vulkan cube-map convention (layer order +X −X +Y −Y
//                +Z −Z; face coordinates (s_c, t_c, m_a) of the spec's cube-map face selection
//                table, NDC x = s_c/m_a, y = t_c/m_a), around light_view = translation by
//                −position (axes aligned with the world); the stored depth is the perspective
//                depth of the face-axis distance m_a with near/far:
//                standard z = f (m_a − n)/((f − n) m_a), reversed 1 − z.
struct ShadowProjection {
  bool cube = false;
  std::vector<glm::dmat4> faces;  // world → light clip, 1 or 6 (cascaded: one per cascade)
  glm::dmat4 light_view{1.0};     // cube: world → light view (light at the origin)
  double near_plane = 0.0, far_plane = 1.0;
  // Cascaded directional maps (media::vk::ShadowMapKind::cascaded): faces.size() + 1 view-depth
  // splits (the camera's w_clip − w_clip(eye)), splits[0] = 0, the last +∞; empty otherwise.
  std::vector<double> splits;
};
// (The cube faces are media::vk::cube_face_view_proj, include/media/vulkan/shadow_faces.h: one
// definition shared with the volume renderer.)
ShadowProjection shadow_projection(const Scene& scene, const LightSetup& light, bool reversed_z);

// Cascaded shadow maps of a directional light for the scene's camera at `aspect`:
// `count` cascades (1 … media::vk::max_cascades) over the view-depth range [n, F], n the camera's
// near plane, F = min(camera far, the farthest view depth of shadow_projection's box — beyond it
// nothing is lit), with the practical split scheme (Zhang et al. 2006)
//   d_i = λ n (F/n)^{i/N} + (1 − λ)(n + (F − n) i/N),   i = 1 … N − 1,
// λ ∈ [0, 1] the log/uniform blend (default 0.5); d_0 = 0 (the eye: the in-scatter starts there,
// not at the near plane) and d_N = +∞.  Cascade i's orthographic box shares the light view and the
// depth range of shadow_projection's box (every occluder of the scene) and covers, across the
// light, the light-space bounds of the frustum slice [d_i, min(d_{i+1}, F)] intersected with that
// box's rectangle (outside it nothing is lit in the one-map image either), texel-snapped: the
// world texel size is the next power of 2^{1/4} above extent/(n_tex − 1) and the box origin a
// whole number of texels, so a translating camera moves the maps by whole texels (no shimmer)
// and the box still contains the slice; then clipped to that rectangle, so the lit domain is
// the one-map image's (a clipped side is fixed in the world; there the texel size follows the
// other side and sub-texel shifts remain).  count = 1 returns shadow_projection's box with the
// splits {0, +∞} (the cascaded path reproducing the one-map image).
ShadowProjection cascade_projection(const Scene& scene, const LightSetup& light, double aspect, bool reversed_z,
                                    int count, double lambda);
// The practical split scheme above: count + 1 splits, d_0 = 0, d_count = +∞.
std::vector<double> practical_splits(double near_plane, double far_plane, int count, double lambda);

std::vector<std::string> scene_names();  // dusty-room, street, forest

// Emitter-scaling variants: `count` = k² narrow spotlights that together cover what the
// scene's one spotlight `big` covers.  All sit at big's position; the big light's shadow frustum
// square (half-side tan θ_s = 1.05 tan θ_o in the plane at unit distance along the axis, which
// circumscribes its cone) is cut into k × k cells, and light (i, j) is aimed at cell (i, j)'s
// centre with the smallest cone containing the cell (half-angle = the largest angle to its four
// corners).  So the union of the narrow volumes is the big frustum's square pyramid (⊇ the big
// cone) and the screen pixels they cover are those of the big light, up to the overlap of the
// circular cones on the square cells (`coverage_ratio` below).  Same intensity, falloff, near/far.
// split_shadow: each light gets max(8, big.shadow_size / k) texels per side (the same texel
// density on the floor as the big light, i.e. the same total light-volume mesh size); otherwise
// each keeps big.shadow_size (k² times the mesh).  `count` must be a perfect square >= 1.
// tangent: each cone is instead the largest INSIDE its cell (half-angle = the smallest angle to
// the midpoints of its four edges): neighbouring cones touch without overlapping, so seen along
// the axis each pixel is lit by at most one narrow light, and their total solid angle is
// 1.05² × the big cone's (the k² inscribed circles fill the square as the big circle fills it,
// π/4, up to the 1.05 margin) — k² lights that light as many pixels as the one, not more.
std::vector<LightSetup> spot_grid(const LightSetup& big, int count, bool split_shadow, bool tangent = false);
// Σ solid angle of the narrow cones / solid angle of the big cone (≥ 1: the overlap factor).
double coverage_ratio(const LightSetup& big, const std::vector<LightSetup>& grid);
std::optional<Scene> make_scene(std::string_view name);

}  // namespace media::render

#endif  // POLYVOL_SRC_RENDER_SCENES_H
