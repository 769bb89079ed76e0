// SPDX-License-Identifier: Apache-2.0
#include "gltf_cli.h"

namespace media::render::gltf {

void add_scene_options(media::cli::App& app, SceneOptions& o) {
  app.option("--camera", o.camera,
             "camera: a glTF camera's NAME or INDEX, or ex,ey,ez,tx,ty,tz,fov (eye, target, vertical fov in "
             "degrees); default: the scene's");
  app.option("--sun", o.sun,
             "a sun instead of the scene's light: dx,dy,dz[,E] (the direction the light travels, irradiance E "
             "W/m^2, default 3)");
}

void note_given(const media::cli::App& app, SceneOptions& o) {
  o.light_given = app.count("--light") > 0;
  o.medium_given = app.count("--medium") > 0;
}

}  // namespace media::render::gltf
