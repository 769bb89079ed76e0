// SPDX-License-Identifier: Apache-2.0
// The Vulkan scene renderer of polyvol-render and the render tests: on a
// HeadlessDevice it renders, in one command buffer,
//   1. the light's shadow map(s): depth-only, D32_SFLOAT, sampled (1 face, or the 6 layers of a
//      cube-compatible image for omni lights, faces per media/vulkan/shadow_faces.h);
//   2. the lit scene from the camera into an RGBA16F colour image and a D32_SFLOAT depth
//      (standard or reversed-Z): diffuse shading with the shadow-volume lit test;
//   3. the volume layer: VolumetricContext::begin_accumulation, render_volume, end_accumulation,
//      apply_lighting (in place on the colour image);
//   4. optionally the ray-marching baseline (a compute pass, shaders/raymarch.comp),
//   5. optionally the froxel fog baseline (three compute passes, froxels.h),
// with a timestamp query between passes, and reads back the no-scatter colour, the in-scatter
// accumulation, the composite, the scene depth and the shadow map(s).
#ifndef POLYVOL_SRC_RENDER_SCENE_RENDERER_H
#define POLYVOL_SRC_RENDER_SCENE_RENDERER_H

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "froxels.h"
#include "headless.h"
#include "image.h"
#include "media/tables/medium_lut.h"
#include "media/vulkan/volumetric.h"
#include "reference.h"
#include "scenes.h"

namespace media::render {

struct RenderSettings {
  int width = 640, height = 360;
  LightKind light = LightKind::spot;
  bool reversed_z = false;         // the camera's depth convention
  bool shadow_reversed_z = false;  // the shadow maps' depth convention
  double volume_bias = 0.0;        // VolumeDesc::depth_bias (forward light-depth units)
  int mesh_resolution = 0;         // VolumeDesc::mesh_resolution (0: one vertex per texel)
  ShadowPrefilter prefilter{};     // VolumeDesc::prefilter (also recorded in the read-back ShadowSet)
  double surface_offset = 0.03;    // normal offset of the surfaces' shadow test [world units]
  int raymarch_samples = 0;        // > 0: run the ray-marching baseline with N samples
  FroxelSettings froxels{};        // enabled: run the froxel fog baseline (one light; its history
                                   // persists across frames, reset with reset_history)
  int shadow_size = 0;             // > 0: overrides the light's shadow_size
  // VolumeDesc::inscatter_table = original_per_light for every light (the original library's
  // per-light, per-frame 128 × 512 table, built inside the volume pass: its cost is in the
  // frame's volume time); its first light's table is read back into FrameResult::original_table.
  bool original_table = false;
  bool volume = true;              // false: skip the volume layer (begin/render/end_accumulation,
                                   // apply_lighting); inscatter and final_image stay empty (e.g. a
                                   // ray-march-only run of the equal-error search, bench.h)
  bool reset_history = false;      // FrameOptions::reset_history (the temporal filter's history;
                                   // the previous frame's viewer is passed automatically)
  glm::dvec2 jitter_px{0.0, 0.0};  // sub-pixel camera jitter (pixels, +x right, +y down), applied
                                   // as an NDC translation after the projection; the read-back
                                   // ReferenceView carries the jittered matrix
  // Cascaded shadow maps for directional lights (scenes.h cascade_projection): 1 … 6 cascades of
  // shadow_size² texels each, practical splits with log/uniform blend cascade_lambda.  1 = the
  // one-map path (ShadowMapKind::simple), unless cascaded_api: then one cascade through
  // ShadowMapKind::cascaded (the same box and map, splits {0, +∞}).
  int cascades = 1;
  double cascade_lambda = 0.5;
  bool cascaded_api = false;
  // Test hook: edits each light's ShadowMap / Light just before render_volume (error paths).
  std::function<void(vk::ShadowMap&, vk::Light&)> edit_volume;
};

struct PassTime {
  std::string pass;
  double ms = 0.0;
};

struct FrameResult {
  ImageRgb noscatter;    // the lit scene before apply_lighting
  ImageRgb inscatter;    // the accumulation (L_in, linear)
  ImageRgb final_image;  // after apply_lighting: L_in + C_scene · T
  ImageRgb raymarch;     // the baseline's in-scatter (empty unless raymarch_samples > 0)
  ImageRgb froxels;        // the froxel baseline's in-scatter (empty unless froxels.enabled)
  ImageRgb froxels_final;  // its composite: froxels + noscatter · T_froxel
  // RenderSettings::original_table: the first light's table as stored (fp16 RGBA halves, layer-
  // major, then 512 rows of 128 columns; VolumetricContext::original_table_image), else empty.
  std::vector<std::uint16_t> original_table;
  ReferenceView view;    // camera + read-back scene depth (what the reference needs)
  ShadowSet shadows;     // read-back shadow faces with the matrices used
  LightSetup light;      // the light as rendered (the first one of a multi-light frame)
  std::vector<LightSetup> lights;   // every light as rendered (lights[0] == light)
  std::vector<ShadowSet> light_shadows;  // their shadow faces (light_shadows[0] == shadows)
  std::vector<PassTime> gpu_ms;   // per pass, from timestamp queries (empty if unsupported)
  uint64_t mesh_triangles = 0;    // light-volume mesh triangles drawn (VolumetricContext::mesh_triangles)
  std::vector<PassTime> wall_ms;  // per pass, CPU wall time of its submission (submit to fence):
                                  // on lavapipe, which defers rasterisation past the timestamp
                                  // writes, only these are meaningful per pass
};

class SceneRenderer {
 public:
  // The device must support what VolumetricContext needs (dynamic rendering, synchronization2,
  // dual-source blending).  The table is uploaded once.
  // max_lights: ContextCreateInfo::max_lights_per_frame (the most lights one frame may carry);
  // quality: ContextCreateInfo::settings (the library's quality knobs, media::vk::quality_preset).
  static Result<std::unique_ptr<SceneRenderer>> create(vk::HeadlessDevice& device, const MediumLut& lut,
                                                       VkExtent2D max_extent, uint32_t max_lights = 64,
                                                       const vk::RenderSettings& quality = {});
  // A medium without phase terms (a vacuum, a pure absorber): no table (in-scatter 0, the
  // composite is the scene times T); a medium with terms: invalid_data naming "medium.terms".
  static Result<std::unique_ptr<SceneRenderer>> create(vk::HeadlessDevice& device, const Medium& medium,
                                                       VkExtent2D max_extent, uint32_t max_lights = 64,
                                                       const vk::RenderSettings& quality = {});
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  Result<FrameResult> render(const Scene& scene, const RenderSettings& settings);
  // The same with the light given explicitly (e.g. a test moving the light or the camera).
  Result<FrameResult> render(const Scene& scene, const LightSetup& light, const RenderSettings& settings);
  // Several lights in one frame (the emitter-scaling benchmark): one shadow map per light, then
  // begin_accumulation, render_volume once per light, end_accumulation, apply_lighting.  The lit
  // scene's surface lighting uses lights[0] only (the in-scatter, which is what is measured, has
  // every light).  The ray-marching and froxel baselines need exactly one light.
  Result<FrameResult> render(const Scene& scene, const std::vector<LightSetup>& lights, const RenderSettings& settings);

  struct Impl;

 private:
  explicit SceneRenderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace media::render

#endif  // POLYVOL_SRC_RENDER_SCENE_RENDERER_H
