// SPDX-License-Identifier: Apache-2.0
// polyvol-render's --camera and --sun options (gltf_scene.h describes them).
#ifndef POLYVOL_SRC_RENDER_GLTF_CLI_H
#define POLYVOL_SRC_RENDER_GLTF_CLI_H

#include "cli_app.h"
#include "gltf_scene.h"

namespace media::render::gltf {

// Registers --camera and --sun on the app, bound to `o`.
void add_scene_options(media::cli::App& app, SceneOptions& o);
// After parse: records whether --light and --medium were given.
void note_given(const media::cli::App& app, SceneOptions& o);

}  // namespace media::render::gltf

#endif  // POLYVOL_SRC_RENDER_GLTF_CLI_H
