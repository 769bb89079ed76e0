// SPDX-License-Identifier: Apache-2.0
// The froxel volumetric-fog baseline (the technique engines ship: Hillaire, "Physically Based and
// Unified Volumetric Rendering in Frostbite", SIGGRAPH 2015; Unreal's volumetric fog, HDRP,
// Godot 4), three compute passes on a view-frustum grid of X × Y cells × N depth slices:
//   1. inject (shaders/froxel_inject.comp): per cell, the single-scattering integrand of the
//      light (the medium's σ_s and phase terms, the light's falloff, e^{−σ_t r}/r²) times the
//      shadow-map lit test, averaged over `taps` points stratified in depth along the column's
//      centre ray; with temporal on, blended with the previous frame's reprojected result;
//   2. integrate (froxel_integrate.comp): front to back along each column, S constant per slice
//      and the extinction integrated exactly: L_in and T at every slice boundary;
//   3. apply (froxel_apply.comp): per pixel at the scene depth, bilinear across columns and
//      linear between boundaries: the in-scatter L_in and the transmittance T; the composite is
//      L_in + C_scene · T (the volume layer's and the ray-march baseline's).
// Slices: boundary 0 at the eye, 1 at `near`, then N − 1 slices to `far`, exponential (equal
// depth ratios) or linear; the eye's slice [0, near] does not shrink as N grows (the uniform
// refinement is linear slices with near = far/N).  Error in a smooth, unshadowed medium: O(h²) in the cell size h (the
// midpoint rule per slice, linear/bilinear reconstruction); O(h) at every lit/unlit transition,
// the edges froxels blur.  Temporal: the taps are offset by the jitter j_n (n-th element of the
// base-2 van der Corput sequence, from 1/2; n counts frames since the history was reset, so
// runs are repeatable) and blended with weight w = max(blend, 1/(n + 1)): the first 1/blend
// frames are their plain mean, later frames an exponential average.
// Memory: the cells, the history, the integrated boundaries and the per-pixel result live in
// device-local buffers (kFroxelMemoryCapMiB bounds the grid's); the result is copied to a
// host-visible buffer after the timed passes, for read().
#ifndef POLYVOL_SRC_RENDER_FROXELS_H
#define POLYVOL_SRC_RENDER_FROXELS_H

#include <memory>
#include <string>

#include <glm/glm.hpp>

#include "compute.h"
#include "headless.h"
#include "image.h"

namespace media::render {

struct FroxelSettings {
  bool enabled = false;
  int x = 160, y = 90, slices = 64;  // cells across, down, depth slices (≥ 2)
  bool exponential = true;           // slice distribution (false: linear)
  double near = 0.5;                 // view depth of boundary 1 (the eye's slice ends there)
  double far = 0.0;                  // view depth of boundary N; 0: the camera's far plane
  int taps = 4;                      // integrand samples per cell, stratified in depth (engines: 1)
  bool shadowed = true;              // false: no lit test (an unshadowed light)
  bool temporal = false;             // jittered taps blended with the reprojected history
  double blend = 0.05;               // temporal: the new frame's weight floor, in (0, 1]
};

// "XxYxN[:exponential|:uniform]" (e.g. "160x90x64", "160x90x64:uniform") as an enabled
// FroxelSettings with that grid and slice distribution (default exponential; the other knobs at
// their defaults); anything else is an invalid_data error naming the text.  The ranges are
// validate_froxels'.
Result<FroxelSettings> parse_froxel_grid(const std::string& text);

// The most device memory the grid may take (cells, history and the integrated boundaries).
inline constexpr double kFroxelMemoryCapMiB = 512.0;
// The grid's device memory in bytes (what kFroxelMemoryCapMiB bounds).
double froxel_grid_bytes(const FroxelSettings& s);
// One-line invalid_data errors naming the field and the value: x, y ∈ [1, 4096], slices ∈
// [2, 1024], taps ∈ [1, 64], 0 < near < far (far = 0 takes camera_far), blend ∈ (0, 1], and the
// memory cap.
Result<void> validate_froxels(const FroxelSettings& s, double camera_far);

// What one frame's froxel passes read: the first light's block and shadow faces (as the
// ray-march baseline reads them), the medium, the scene depth and the camera.
struct FroxelInputs {
  VkSampler sampler = VK_NULL_HANDLE;   // nearest, clamp (texelFetch only)
  VkImageView shadow_faces = VK_NULL_HANDLE, scene_depth = VK_NULL_HANDLE;  // SHADER_READ_ONLY_OPTIMAL
  const vk::Buffer* light_block = nullptr;   // gpu::RenderLight
  const gpu::GpuMedium* medium = nullptr;
  glm::mat4 view_proj{1.0f};
  glm::vec3 eye{0.0f};
  uint32_t width = 0, height = 0;
  double camera_far = 0.0;
};

// The passes, their buffers and the history (kept across frames while the grid is unchanged).
class FroxelPass {
 public:
  static Result<std::unique_ptr<FroxelPass>> create(vk::HeadlessDevice& device);
  ~FroxelPass();
  FroxelPass(const FroxelPass&) = delete;
  FroxelPass& operator=(const FroxelPass&) = delete;

  // Validates, (re)allocates the grid, uploads the frame's constants and binds.  reset_history:
  // start the temporal sequence over (also implied by a changed grid or temporal off).
  Result<void> prepare(const FroxelSettings& s, const FroxelInputs& in, bool reset_history);
  // The three dispatches with timestamps around them, then the result's copy into the host-visible
  // read-back buffer and a transfer → host barrier.
  void record(VkCommandBuffer cb) const;
  // After the submission has completed: the in-scatter, the composite L_in + noscatter · T and
  // the passes' GPU time (ms; 0 without timestamps).  Advances the temporal sequence.
  Result<void> read(const ImageRgb& noscatter, ImageRgb& inscatter, ImageRgb& composite, double& gpu_ms);

 private:
  FroxelPass() = default;
  struct State;
  std::unique_ptr<State> st_;
};

}  // namespace media::render

#endif  // POLYVOL_SRC_RENDER_FROXELS_H
