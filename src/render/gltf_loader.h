// SPDX-License-Identifier: Apache-2.0
// glTF 2.0 scenes (.gltf with its buffers, or .glb) for polyvol-render: geometry, base colours,
// perspective cameras and KHR_lights_punctual lights, flattened into world space.
//
// What is read:
//   - the scene (`scene`, else scenes[0]) and its node hierarchy, each node's `matrix` or
//     translation · rotation · scale (glTF order T·R·S), children composed parent · child;
//   - mesh primitives of mode TRIANGLES (4, the default), indexed (UNSIGNED_BYTE/SHORT/INT) or not;
//     other modes (points, lines, strips, fans) are skipped and named in GltfScene::notes;
//     POSITION must be FLOAT VEC3; NORMAL (FLOAT VEC3) is optional (missing: the flat face normal);
//     a node with a negative determinant reverses the winding, as the specification says;
//   - each primitive's material `pbrMetallicRoughness.baseColorFactor` (rgb) as the diffuse albedo
//     (no material: the specification's default, 1);
//   - perspective cameras (yfov, znear, zfar; orthographic ones are skipped with a note), placed
//     by their node: eye = M·0, looking along M·(0, 0, −1), up M·(0, 1, 0);
//   - KHR_lights_punctual directional, point and spot lights (colour, intensity, range, inner and
//     outer cone angles), placed by their node (position M·0, direction M·(0, 0, −1));
//   - the medium: the scene's (or the asset's) extras {"polyvol_medium": "file.json"}, a polyvol
//     medium JSON resolved against the glTF file's folder.
//
// Everything else is validated before it is used, so that a broken file fails with one line
// naming the file and the problem (load_gltf's Error, code invalid_data or io) and never
// crashes, hangs or yields garbage: indices, accessor, bufferView, buffer, mesh, material, camera,
// light and node references in range; accessors inside their bufferView and buffer; no sparse
// accessors; every position, normal, transform and light parameter finite, world coordinates
// within 1e7 m and light intensities within 1e10 cd or lux (so nothing overflows the float GPU
// pipeline into inf); no node its own
// ancestor; a bounded total (max_triangles) however often nodes are instanced; required
// extensions we do not implement (e.g. KHR_draco_mesh_compression) refused by name.
#ifndef POLYVOL_SRC_RENDER_GLTF_LOADER_H
#define POLYVOL_SRC_RENDER_GLTF_LOADER_H

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "media/color.h"
#include "media/errors.h"
#include "media/khr_lights.h"
#include "scenes.h"

namespace media::render::gltf {

enum class KhrLightType { directional, point, spot };

// One KHR_lights_punctual light instance in world space, with the extension's own parameters and
// units: directional intensity in lux (lm/m²), point and spot in candela (lm/sr).
struct KhrLight {
  std::string name;              // the light's name (else "light N")
  KhrLightType type = KhrLightType::point;
  glm::dvec3 position{0.0};      // point, spot
  glm::dvec3 direction{0.0, 0.0, -1.0};  // unit, the way the light travels (directional, spot)
  Rgb color{1.0};                // linear, in [0, 1] per the specification (not enforced beyond ≥ 0)
  double intensity = 1.0;        // ≥ 0
  double range = HUGE_VAL;       // > 0; +∞ when the file gives none
  double inner_cone = 0.0;       // spot: radians, 0 ≤ inner < outer ≤ π/2
  double outer_cone = 0.7853981633974483;
};

struct GltfCamera {
  std::string name;  // the camera's name (else "camera N")
  glm::dvec3 eye{0.0}, forward{0.0, 0.0, -1.0}, up{0.0, 1.0, 0.0};  // world; forward, up unit
  double yfov = 1.0;                  // radians, (0, π)
  double znear = 0.05;                // > 0
  double zfar = HUGE_VAL;             // > znear; +∞ for an infinite projection
};

struct GltfScene {
  std::string file;
  TriangleMesh mesh;                  // world space, counter-clockwise front faces
  std::vector<GltfCamera> cameras;    // in node order (depth-first, the scene's root order)
  std::vector<KhrLight> lights;       // in node order
  std::string medium_path;            // the extras' medium file (resolved), or empty
  std::vector<std::string> notes;     // what was skipped, one line each
};

struct LoadOptions {
  // The most triangles (after instancing) a scene may have: beyond it the file is refused
  // (a few small meshes instanced through a deep node graph can otherwise ask for billions).
  // 4 M: ~430 MB of vertices (three per triangle), 15× Sponza.
  std::uint64_t max_triangles = 4'000'000;
};

// Loads FILE (.gltf or .glb, by its extension).  Errors are one line starting with the file name.
Result<GltfScene> load_gltf(const std::string& path, const LoadOptions& options = {});

// The renderer's light for a KHR_lights_punctual light: the one place where the extension's model
// meets polyvol's.  Units: the photometric intensity (lux for directional, candela for point and
// spot) times the colour, divided by 683 lm/W (the luminous efficacy at 555 nm, which defines the
// candela), gives the radiometric irradiance E [W/m²] or intensity I [W/sr] polyvol integrates.
// The light model is the core's (media/khr_lights.h spot_from_gltf, point_from_gltf,
// directional_from_gltf, which also check the values): a spot gets the smooth falloff between its
// inner and outer cones (SpotFalloff::smooth, cos_inner/cos_outer), a `range` the windowed
// inverse square (AttenuationKind::windowed_inverse_square, LightSetup::range = range), no range
// plain inverse square.  Point lights become omni lights.  Shadow-map fields keep LightSetup's
// defaults (gltf_scene.h fits them to the scene).  Throws ValidationError naming the
// KHR_lights_punctual field for values outside the extension's domain.
LightSetup light_from_khr(const KhrLight& light);

}  // namespace media::render::gltf

#endif  // POLYVOL_SRC_RENDER_GLTF_LOADER_H
