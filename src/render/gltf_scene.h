// SPDX-License-Identifier: Apache-2.0
// polyvol-render's scene choice: a built-in procedural scene (scenes.h) or a glTF 2.0 file
// (gltf_loader.h) turned into a render Scene, with the camera, light and sun options:
//   --scene NAME|FILE.gltf|FILE.glb
//   --camera NAME|INDEX|ex,ey,ez,tx,ty,tz,fov   a glTF camera by name or index, or an eye, a target
//                                               and the vertical field of view in degrees
//   --light KIND|INDEX|NAME   a built-in scene: directional | spot | omni; a glTF file: the first
//                             light of that kind (point lights are omni), or a KHR light by index
//                             or name; not given: the file's first light, else a default sun
//   --sun dx,dy,dz[,E]        a directional light travelling along (dx, dy, dz) with irradiance E
//                             [W/m², default 3] instead of the chosen light (any scene)
// The shadow maps are fitted to the scene: a directional light's box is the mesh's bounds
// (scenes.h shadow_projection; --cascades splits it along the camera), a spot's or omni light's
// depth range runs from near the light to the farthest corner of the bounds, and the camera's far
// plane reaches the farthest corner from the eye.
#ifndef POLYVOL_SRC_RENDER_GLTF_SCENE_H
#define POLYVOL_SRC_RENDER_GLTF_SCENE_H

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "gltf_loader.h"
#include "scenes.h"

namespace media::render::gltf {

struct SceneOptions {
  std::string camera;         // --camera (empty: the file's first camera, else one fitted to the bounds)
  std::string sun;            // --sun (empty: none)
  bool light_given = false;   // --light was given
  bool medium_given = false;  // --medium was given (else a file's extras may name the medium)
};

// A bad scene, camera, light or sun option, or a file that does not load: one line.
struct SceneError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct SceneChoice {
  Scene scene;
  std::string light;   // the LightKind name of the light to render (scene.light(kind) holds it)
  std::string medium;  // --medium, or the file's extras medium when --medium was not given
  std::vector<std::string> notes;  // what the loader skipped
};

// Whether NAME is a glTF file name (.gltf or .glb, any case).
bool is_scene_file(std::string_view name);

// The scene named by --scene with --light, --medium and the SceneOptions applied (see above).
// Throws SceneError.
SceneChoice choose_scene(const std::string& scene, const std::string& light, const std::string& medium,
                         const SceneOptions& options);

// A render Scene from a loaded glTF scene: `light` as for --light (empty: the first light, else a
// default sun), `camera` as for --camera.  Throws SceneError.
SceneChoice scene_from_gltf(const GltfScene& g, const std::string& light, const std::string& camera);

// Fits the light's shadow depth range (spot, omni) to the mesh's bounds (see above).
void fit_shadow_range(const TriangleMesh& mesh, LightSetup& light);

// Applies --camera (non-empty) to scene.camera: a name or index of `cameras`, or eye,target,fov.
void apply_camera(Scene& scene, const std::vector<GltfCamera>& cameras, const std::string& camera);

// A sun from --sun's "dx,dy,dz[,E]".
LightSetup parse_sun(const std::string& text);

}  // namespace media::render::gltf

#endif  // POLYVOL_SRC_RENDER_GLTF_SCENE_H
