// SPDX-License-Identifier: Apache-2.0
// polyvol's Vulkan layer: polygonal light volumes recorded into the caller's command buffers
// (docs/design.md §5).  This is the only public header family that includes Vulkan.
//
// An engine keeps its device, queues, memory and frame graph.  A VolumetricContext is created on
// the caller's device and owns only its own pipelines, LUT images and internal buffers (the
// accumulation target, its depth-stencil, the light-volume vertex/index buffers).  No global
// state: several contexts may coexist, on one device or several.
//
// Per frame, on one command buffer the caller has begun (outside any render pass):
//   ctx.begin_accumulation(cmd, scene_depth, viewer, medium);
//   for each light: ctx.render_volume(cmd, shadow_map, light, volume);
//   ctx.end_accumulation(cmd);
//   ctx.apply_lighting(cmd, target, post);        // C = L_in + C_scene · T (dual-source blend)
// The caller's images stay in the layouts it declares (SceneDepth::layout, ShadowMap::layout,
// ColorTarget::layout); the context inserts the barriers its own passes need against
// VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT on the caller's images and returns them in the declared
// layout.
//
// Light-volume accounting: each fragment of a light's volume mesh adds (back face) or subtracts
// (front face) L_s(eye → fragment); fragments behind the scene surface instead count in the
// stencil (back +1, front −1, a signed 8-bit count), and a full-screen resolve adds
// c·L_s(eye → scene) for the pixel's count c — +1 where the scene point is inside the lit volume;
// depth rounding at the scene surface (a face within rounding of it, the shared walls of a cube
// map's faces) leaves other counts (−1, ±2, …), and every count up to ±8 is resolved, so each
// pixel's sum is the integral over its lit segments whatever the rounding (larger counts would
// need more than 8 faces of one sign within depth rounding of one scene point).  A camera inside a volume needs
// no special case.  Directional lights close their volume with a far-plane pass.
// No negative radiance leaves the context: the ± sums cancel in fp32 (a lit pixel's terms are
// up to ~1e3 × its value near a light, leaving ≲ 1e-3 of the largest term, of either sign), so
// end_accumulation clamps the final accumulation to ≥ 0 (one pass, after every light and any
// resolve/upsample): accumulation_view() and apply_lighting see only values ≥ 0.
// internal_image(), the knobs' intermediate target, is not clamped.
//
// How the accounting is made exact.  Every L_s(eye → t) is the CUMULATIVE in-scatter from the
// eye along the pixel's ray (directional: the closed form; omni: the medium-only table's tail
// lookups, or the light's attenuation table's (Light::attenuation_table); spot: the ray clipped
// exactly to the cone first), so a closed volume crossed at
// t_1 < t_2 < … sums to the integral over the lit segments.  The mesh is rasterised with DEPTH
// CLAMP (VkPhysicalDeviceFeatures::depthClamp, required): triangles are then not clipped at the
// viewer's near or far plane (only at w = 0 and the side planes), so the mesh stays closed on
// screen — a camera inside a volume, and volumes reaching past the far plane, need no special
// case.  t is taken from the interpolated eye-relative position (not from the clamped depth).
// Directional lights: the original's far-plane pass closed volumes cut open by the far plane;
// with depth clamp nothing is cut open, and a volume face beyond the far plane gets the clamped
// depth 1 (0 reversed), fails the strict depth test against the scene (the far plane itself for
// sky pixels) and is counted in the stencil, whose pass adds L_s(eye → scene) — the far-plane
// pass IS the stencil pass.  So every light type takes the same path.
// The scene depth is treated as a surface everywhere (sky = the far plane): T and L_in both
// stop there.
//
// Conventions: a perspective viewer (eye at a finite point); Vulkan depth [0, 1], standard or
// reversed-Z viewers and shadow maps; framebuffer y down; shadow maps per kernels/shadow_volume.h
// (the lit region's exact definition, shared with the CPU reference), cube faces per
// media/vulkan/shadow_faces.h.
//
// Frames in flight: the context keeps frames_in_flight sets of per-frame uniforms and
// descriptor sets; begin_accumulation reuses those of the frame frames_in_flight calls earlier,
// so the caller must have waited for that frame's work (the usual per-frame fence).
//
// Lifetimes and release order.  The caller owns the VkDevice and outlives everything here:
//   1. wait for the GPU work that uses the context (vkDeviceWaitIdle or the frames' fences);
//   2. destroy the VolumetricContext — it frees its own resources AND those of every handle it
//      returned that is still held (DeviceMedium, DeviceLightTable);
//   3. destroy the device.
// Handles may be dropped in any order relative to the context and the device: one dropped
// before the context frees its resources then (a frame in flight keeps it alive until its slot
// comes round again), one dropped after the context frees nothing.  A handle whose context is
// gone is empty: begin_accumulation refuses such a medium (invalid_data "medium: was released
// …") and render_volume such a table ("light.attenuation_table").  Destroying the device before
// the context is the one order that cannot be checked (the context's destructor needs the
// device).
//
// Errors: creation and the per-frame calls return Result (Result<void> where there is no value;
// ErrorCode::vulkan / invalid_data / unsupported) naming the failing call or field — a failed
// Vulkan call's VkResult is in Error::vk_result; nothing is thrown across this boundary.
#ifndef MEDIA_VULKAN_VOLUMETRIC_H
#define MEDIA_VULKAN_VOLUMETRIC_H

#include <vulkan/vulkan.h>

#include <glm/glm.hpp>
#include <array>
#include <memory>
#include <string_view>

#include "media/attenuation.h"       // Attenuation (a Light member)
#include "media/errors.h"            // Result
#include "media/shadow_prefilter.h"  // ShadowPrefilter (a VolumeDesc member)
#include "media/vulkan/light.h"       // Light
#include "media/vulkan/shadow_faces.h"

namespace media {
// Taken by reference only: a caller that builds or reads one includes its header
// (media/medium.h, media/tables/medium_lut.h, media/tables/point_light_table.h).
class Medium;
class MediumLut;
struct LutOptions;
class PointLightTable;
}  // namespace media

namespace media::vk {

// ---- Quality knobs ----------------------------------------------------------------------------
//
// The volume passes (depth copy, meshes, stencil resolve) run at an INTERNAL resolution
// ceil(W/s) × ceil(H/s), s = internal_scale, optionally with MSAA; end_accumulation then resolves
// the samples, upsamples (and, with `temporal`, filters over frames) into the full-resolution
// accumulation image, so accumulation_image() and apply_lighting are unchanged.  The defaults
// (s = 1, 1 sample, no temporal, full mesh) take the original path bit for bit.
//
// Depth downsampling (which scene depth a low-resolution pixel is tested against).  The
// accumulation of a pixel is a sum of ±L(eye → t) terms whose depth test and whose stencil
// resolve L(eye → scene) use the SAME stored depth on the SAME ray, so any single depth value
// keeps the ± accounting closed; the question is only which surface the low-res sample
// represents.  An AVERAGE of the sub-pixel depths is a surface that exists nowhere (at a
// silhouette it floats between foreground and background, giving an in-scatter length right for
// neither), so only real sub-pixel depths are offered:
//   nearest      the sub-pixel under the (jittered) sample point — exact for that sub-pixel;
//                the temporal filter always uses it (each frame samples a different sub-pixel);
//   closest/farthest  the nearest / farthest surface of the s × s block;
//   checkerboard closest and farthest alternating in a checkerboard (the DEFAULT): every 2 × 2
//                low-res neighbourhood then holds both the foreground and the background depth
//                of a silhouette, so the bilateral upsampler finds, for every full-res pixel, a
//                sample whose depth matches its own (closest-only or farthest-only loses one
//                side of every silhouette; nearest loses thin features at random).
// Upsampling: point (the block's sample), bilinear (the 4 nearest low-res samples), bilateral
// (bilinear weights × a depth weight exp(−(Δd/(σ d))²) between the full-res pixel's view depth d
// and each sample's, σ = bilateral_sigma; falls back to the best-matching sample when every
// weight vanishes).  Works with or without the temporal filter.
enum class DepthDownsample { nearest, closest, farthest, checkerboard };
enum class Upsample { point, bilinear, bilateral };

struct RenderSettings {
  int internal_scale = 1;       // 1 full, 2 half, 4 quarter resolution (per axis)
  DepthDownsample depth_downsample = DepthDownsample::checkerboard;
  Upsample upsample = Upsample::bilateral;
  float bilateral_sigma = 0.02f;  // relative view-depth tolerance of the bilateral weights
  // MSAA of the internal target: 1 or a count the device offers for RGBA32F colour and the
  // depth-stencil format (lavapipe: 1, 4).  Samples are averaged before compositing (custom
  // resolve); each sample is tested against the full-res scene depth under it.
  int msaa_samples = 1;
  // Temporal filter (full-resolution history fed by jittered low-res samples): each frame the
  // low-res pass is jittered to one of the s × s sub-pixel centres (their order: a Halton(2, 3)
  // sequence quantised to the grid, first visits only; period s²), so its samples ARE full-res
  // pixels; the history is reprojected with the unjittered viewers (FrameOptions::previous),
  // clipped to the current 3 × 3 low-res neighbourhood's min/max, rejected where the previous
  // frame's depth disagrees (relative view depth > temporal_depth_tolerance) or where it or the
  // new sample is not finite; a pixel hit by this frame's sample takes
  // mix(history, sample, temporal_blend).  Static scene: exact after s² frames (blend 1).
  bool temporal = false;
  float temporal_blend = 1.0f;
  float temporal_depth_tolerance = 0.01f;
  // The clip box is the neighbourhood's [min, max] widened by margin × (max − min) per channel:
  // a sub-pixel feature (a shaft narrower than a low-res pixel) lies outside the box of the
  // samples around it, and a margin-0 clip would erase what the jittered samples accumulated.
  float temporal_clip_margin = 1.0f;
  // Mesh density when VolumeDesc::mesh_resolution == 0: one vertex per `mesh_divisor` texels
  // (1 = one per texel, the exact mesh).
  int mesh_divisor = 1;
  // View-adaptive mesh (media/kernels/adaptive_mesh.h): 0 = off (the static per-texel mesh, bit
  // for bit); > 0 = the target size, in volume-pass pixels, of a mesh cell on screen.  The
  // per-texel grid is split into tiles of 8 × 8 texel cells, each meshed every 2^ℓ texels
  // (ℓ ∈ [0, 3], the coarsest whose cells' projected size stays ≤ the target: coarse where the
  // volume's surface is small on screen — far, or seen at a grazing angle — fine where it is
  // large; tiles that cannot cover a pixel are culled to the coarsest), stitched without
  // T-junctions; vertices of coarse tiles carry the max forward depth of their footprint, so the
  // visible lit volume CONTAINS the exact one (as mesh_divisor; the error is extra light within
  // one coarse cell of shadow edges).  Computed per light and face on the GPU each render_volume
  // (three compute passes) and drawn with vkCmdDrawIndirect; the triangle order (atomics) may
  // vary between runs, so results may differ from run to run in the last fp32 bits.  Needs
  // mesh_divisor = 1; render_volume returns unsupported for VolumeDesc::mesh_resolution ≠ 0.
  // Errors (invalid_data): "settings.adaptive_mesh_pixels" when negative or not finite, or with
  // mesh_divisor ≠ 1.  docs/renderer.md ("Adaptive mesh") has the measurements.
  float adaptive_mesh_pixels = 0.0f;
};

// Named presets (docs/renderer.md has the measured errors):
//   low    quarter resolution, bilateral, checkerboard depth, full mesh, no MSAA, no temporal
//   medium half resolution, bilateral, checkerboard depth, full mesh
//   high   half resolution + temporal (bilateral fallback), full mesh
//   ultra  full resolution, 4× MSAA (create() returns unsupported where 4 is not offered), full mesh
// Unknown names: Error{ErrorCode::invalid_data, "preset: …"}.
Result<RenderSettings> quality_preset(std::string_view name);

struct ContextCreateInfo {
  VkPhysicalDevice physical_device = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  uint32_t queue_family = 0;
  VkQueue upload_queue = VK_NULL_HANDLE;  // used only by create_medium() for LUT uploads
  VkExtent2D max_extent{0, 0};            // largest viewport the context will render
  // The features the caller enabled at vkCreateDevice: a VkPhysicalDeviceFeatures2 whose pNext
  // chain holds (at least) VkPhysicalDeviceVulkan13Features.  Required: depthClamp, dualSrcBlend
  // (apply_lighting), Vulkan 1.3 dynamicRendering and synchronization2.  create() checks each and
  // names the missing one (e.g. "enabled_features.depthClamp"); a device cannot be queried for
  // its enabled features, hence this pointer (read during create() only).
  const VkPhysicalDeviceFeatures2* enabled_features = nullptr;
  uint32_t frames_in_flight = 2;          // see "Frames in flight" above; >= 1
  uint32_t max_lights_per_frame = 16;     // render_volume calls between begin/end; >= 1
  RenderSettings settings{};              // quality knobs (above); validated by create()
};


// The viewer of a frame (perspective).  Depth is Vulkan's [0, 1]; with reversed_z the near plane
// maps to 1.  extent must equal the scene depth's size and be within max_extent.
struct Viewer {
  glm::mat4 view_proj{1.0f};  // world → clip, as used for the scene depth
  glm::vec3 eye{0.0f};        // world-space eye position
  VkExtent2D extent{0, 0};    // viewport size in pixels (the scene depth's size)
  bool reversed_z = false;
};

// Optional per-frame input of begin_accumulation.
struct FrameOptions {
  // The previous frame's (unjittered) viewer, for the temporal filter's reprojection; null (or
  // reset_history) discards the history.  Ignored without RenderSettings::temporal.
  const Viewer* previous = nullptr;
  bool reset_history = false;
};

// The caller's scene depth (sampled: VK_IMAGE_USAGE_SAMPLED_BIT, depth aspect).
struct SceneDepth {
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;  // depth aspect, 2D
  VkImageLayout layout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  VkFormat format = VK_FORMAT_D32_SFLOAT;
  // The usage the image was created with (a VkImage cannot be queried for it, so the caller
  // declares it, as it declares the layout).  begin_accumulation checks it holds
  // VK_IMAGE_USAGE_SAMPLED_BIT and returns invalid_data "scene_depth.usage" otherwise, instead
  // of recording a read the device may fault on.  The default is that bit.
  VkImageUsageFlags usage = VK_IMAGE_USAGE_SAMPLED_BIT;
};

// A light's shadow map (depth, sampled).
enum class ShadowMapKind { simple, cube, cascaded };

// Cascaded shadow maps of a DIRECTIONAL light (ShadowMapKind::cascaded; docs/renderer.md
// "Cascaded shadow maps").  Cascade i covers the view-depth slice [splits[i], splits[i+1]) of
// the viewer, d = w_clip(X) − w_clip(eye) of Viewer::view_proj (the distance along the view
// axis for a standard perspective matrix); on each pixel ray the slice is the ray interval
// [t_i, t_{i+1}], t_i = splits[i] / (f·v) with f the clip-w row of view_proj and v the ray.
// Cascade i's volume mesh (from layer i of the map, light_view_proj[i]) is accounted with the
// in-scatter restricted to that interval, G_i(t) = L(t_i → clamp(t, t_i, t_{i+1})), in its
// faces and its own stencil resolve, so the cascades sum to the in-scatter over the lit part of
// the whole ray with each slice taken from its own (finer) map; a camera inside a lit region
// still needs nothing special (G_i(0) = 0).  The caller fits each orthographic box so that it
// contains its slice of the view frustum (what lies outside box i within slice i is unlit).
// Requirements (ErrorCode::invalid_data naming the field and value): 1 ≤ count ≤ max_cascades;
// splits[0] ≥ 0, strictly increasing, finite except splits[count] which may be +∞ (covers
// everything behind the last split); each light_view_proj finite and non-singular; a
// perspective viewer (non-zero clip-w row).  ShadowMap::view: a 2D-ARRAY view of (at least)
// `count` layers, layer i = cascade i; ShadowMap::extent per layer.  light_view_proj and
// near/far_plane of ShadowMap are not used.
// max_cascades = 6: the cascades reuse the per-light block's six face matrices (the cube map's),
// so neither the uniform block nor the shaders' face indexing grow; each cascade costs one full
// mesh (a compute dispatch's vertices, one draw, one stencil resolve), and with the practical
// split scheme the texel-density gain near the eye grows only slowly past 3–4 cascades.
inline constexpr uint32_t max_cascades = 6;
struct ShadowCascades {
  uint32_t count = 0;
  std::array<glm::mat4, max_cascades> light_view_proj{};  // world → light clip (orthographic) per cascade
  std::array<float, max_cascades + 1> splits{};           // view depths, count + 1 used
};

struct ShadowMap {
  ShadowMapKind kind = ShadowMapKind::simple;
  VkImage image = VK_NULL_HANDLE;
  // simple: a 2D view; cube: a 2D-ARRAY view of the 6 faces (layer f = face f of
  // shadow_faces.h; not a CUBE view: the mesh fetches texels by index); cascaded: a 2D-ARRAY
  // view, layer k = cascade k.  Depth aspect only.
  // render_volume records a compute dispatch (outside any render pass) before its draws.
  VkImageView view = VK_NULL_HANDLE;
  // A layout a compute shader may sample in (the mesh vertices are built by a compute pass):
  // SHADER_READ_ONLY_OPTIMAL,
  // DEPTH_STENCIL_READ_ONLY_OPTIMAL, DEPTH_READ_ONLY_OPTIMAL, READ_ONLY_OPTIMAL or GENERAL.
  VkImageLayout layout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  // Declared creation usage (see SceneDepth::usage): must hold SAMPLED_BIT.
  VkImageUsageFlags usage = VK_IMAGE_USAGE_SAMPLED_BIT;
  VkExtent2D extent{0, 0};            // texels per face, >= 2 per axis
  // simple: world → light clip space (orthographic for directional, perspective for spot).
  // cube: world → light view (the light at the origin); the faces are
  // cube_face_view_proj(f, light_view_proj, near_plane, far_plane, reversed_z).
  glm::mat4 light_view_proj{1.0f};
  float near_plane = 0.1f, far_plane = 100.0f;  // cube only
  bool reversed_z = false;
  ShadowCascades cascades{};  // cascaded only (see above)
};

// The light (Light, LightType, DeviceLightTable) and its rules: media/vulkan/light.h.

// Which in-scatter L_s(eye → t) the volume's faces and its stencil resolve read (VolumeDesc::
// inscatter_table).
//   medium              polyvol's: the medium-only table's tails, or the light's attenuation table
//                       (the accounting above), exact up to the table's interpolation.
//   original_per_light  the original GameWorks library's path, as a baseline: per light and per
//                       frame a compute pass (inside render_volume, so inside the frame's GPU time)
//                       builds a 128 (distance) × 512 (angle) RGBA16F table; row y holds the ray at
//                       angle θ_y = π (y + 0.5)/512 to the eye→light direction, its span
//                       [t_a, t_a + Δ] inside the light's range sphere, and column k the cumulative
//                       LEFT Riemann sum  Σ_{j<k} f(t_j) Δ/N,  t_j = t_a + j Δ/(N − 1), N = 128, of
//                       the single-scattering integrand f = Σ_i σ_s,i p_i(μ) e^{−σ_t (t + r)} I/r²
//                       (r the distance to the light, h clamped as kernels::light_distance_clamp).
//                       Each face reads it once at (θ/π, (t − t_a)/Δ) with bilinear filtering.
//     range sphere: radius R = the largest distance from the light to a corner of its shadow
//                   frusta (omni: far·√3; spot: the far corners of its perspective map) — the
//                   volume cannot reach beyond it; a frustum without finite corners (an infinite
//                   far plane) is refused (unsupported).
//     omni: one layer, one read.  spot: the ray is clipped to the cone exactly (as the medium
//     path), and the table read at both clipped ends (two reads per layer where the eye is
//     outside the cone); falloff none takes layer 0; the fixed falloff W = (cos φ − cos θ_o)/
//     (1 − cos θ_o) is linear in cos φ = (a·v) δ/r + (a·ŵ) h/r (δ = t − t0, ŵ the unit vector from
//     the light to the ray's closest point), so two more layers Σ f δ/r and Σ f h/r carry it
//     exactly (as the original's extra spot tables did).  The custom and smooth falloffs are not
//     linear in cos φ and a table angular about the eye–light axis cannot carry them: refused
//     (unsupported "volume.inscatter_table: …").  Lights with an attenuation table (any model
//     other than inverse_square) are refused likewise.
//     directional lights: unchanged (the closed form — the original had no table for them).
//   Its error is the rectangle rule's O(Δ/N) plus fp16 rounding (tests/render/
//   render_original_test.cpp derives both bounds).  mesh_triangles and every knob are unchanged.
enum class InscatterTable { medium, original_per_light };

struct VolumeDesc {
  // Vertices per shadow-map side (x; y in proportion), 2 … the map's width; 0 = the context's
  // RenderSettings::mesh_divisor (default one vertex per texel, the exact mesh).  A coarser grid
  // takes at each vertex the MAXIMUM forward depth (the farthest occluder) of every texel that
  // influences the exact interpolant in the coarse cells around it, so the coarse lit volume
  // CONTAINS the exact one: it never loses lit space (thin shafts through gaps survive); the
  // error is extra light within one coarse cell of shadow edges.
  int mesh_resolution = 0;
  // Added to the FORWARD shadow depth ζ (kernels/shadow_volume.h: z, or 1 − z for reversed-Z)
  // before the mesh is built: > 0 moves occluders away from the light.
  float depth_bias = 0.0f;
  // Pre-filter of the shadow map before meshing, for dense occluders (foliage; media/
  // shadow_prefilter.h, kernels/shadow_prefilter.h): max:r (farthest occluder of each
  // (2r + 1)² window: the lit volume CONTAINS the exact one — occluders narrower than the window
  // vanish, no shaft is lost) or min:r (nearest: CONTAINED in it — narrow gaps close, no light is
  // added), r ∈ [1, 8], each face on its own.  render_volume then records two compute dispatches
  // (along x, along y) into a context-owned R32_SFLOAT image per light (per frame slot, cached by
  // extent and layers) that its vertices pass samples instead of the map.  The coarse grid of
  // mesh_resolution applies on top (to the filtered map).  none (the default) is the original
  // path bit for bit.  Errors: invalid_data "volume.prefilter.radius: 9 must lie in [1, 8] …"
  // (or ".kind").  docs/renderer.md "Pre-filtered shadow maps" has the measured bias and cost.
  ShadowPrefilter prefilter{};
  // The in-scatter the faces read (InscatterTable above); the default is polyvol's own.
  InscatterTable inscatter_table = InscatterTable::medium;
};

// The caller's colour target: composited in place with C = L_in + C_scene · T.
struct ColorTarget {
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
  VkImageLayout layout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  VkFormat format = VK_FORMAT_R16G16B16A16_SFLOAT;
  // Declared creation usage (see SceneDepth::usage): must hold COLOR_ATTACHMENT_BIT.
  VkImageUsageFlags usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
};
struct PostDesc {
  float exposure = 1.0f;  // multiplies L_in before compositing
};
// ColorTarget::layout: COLOR_ATTACHMENT_OPTIMAL, ATTACHMENT_OPTIMAL or GENERAL (not changed).

// A medium on the device: its table as a sampled image (uploaded from a MediumLut, or baked on the
// device) plus constants; update_medium may replace both between frames.
class DeviceMedium;

class VolumetricContext {
 public:
  static Result<std::unique_ptr<VolumetricContext>> create(const ContextCreateInfo& info);
  ~VolumetricContext();

  // Uploads `lut` (and its medium's constants) once; the handle holds its device resources until
  // it is dropped or this context is destroyed, whichever comes first ("Lifetimes" above).
  Result<std::shared_ptr<DeviceMedium>> create_medium(const MediumLut& lut);
  // A medium WITH phase terms: its table is baked on the device (no CPU table): one compute
  // dispatch (kernels/point_tail.h, fp32, within kernels::point_tail_fp32_bound of the exact
  // texel — MediumLut::build's double bake is within 1e-8) into an image of create_medium(lut)'s
  // format and layout, with the table shape MediumLut::build(medium, options) would have
  // (options.threads, progress and cancel do not apply; f16 rounds through packHalf2x16).  It is
  // submitted to info.upload_queue and waited for before this returns.  Errors: what
  // MediumLut::check_build refuses (invalid_data "lut.nx: …", "lut.size: …"), and unsupported
  // "medium.terms[i].phase: tabulated has no GPU form" for a phase type the GPU cannot evaluate
  // (tabulated terms, Lorenz–Mie ones included: bake those with MediumLut::build, then
  // create_medium(lut)).
  // A medium WITHOUT phase terms (a vacuum, a pure absorber: σ_s = 0) needs no table: its
  // constants only.  render_volume validates each light and draws nothing for it (L_in = 0
  // exactly); apply_lighting applies T = e^{−σ_t s}.  create_medium(lut) of such a medium's table
  // takes this path too.
  Result<std::shared_ptr<DeviceMedium>> create_medium(const Medium& medium);  // the default LutOptions
  Result<std::shared_ptr<DeviceMedium>> create_medium(const Medium& medium, const LutOptions& options);
  // Replaces `handle`'s medium and table between frames without a stall: the new table is baked
  // (as create_medium(medium, options) would) into a NEW image on info.upload_queue, and this
  // returns once it is submitted (nothing waits: no vkQueueWaitIdle, no fence wait).  Every
  // begin_accumulation with the handle checks the bake's fence (vkGetFenceStatus): the first one
  // that finds it signalled swaps the new table and constants in for that frame and the ones
  // after; frames before it (and one begun while the bake still runs) keep the old medium, so a
  // frame never mixes the two.  The old image and constants are retired then and freed by the
  // begin_accumulation that reuses the last old frame's slot ("Frames in flight": its work has
  // completed).  A second update before the first was swapped in supersedes it (the superseded
  // bake is freed once its fence signals).  To have the very next frame use the new medium, wait
  // for info.upload_queue's work first (e.g. vkQueueWaitIdle(upload_queue) off the render path).
  // Errors (the handle unchanged): invalid_data "handle: is null" / "was released …" / "was
  // created by another VolumetricContext", and create_medium(medium, options)'s.  A medium without
  // terms is swapped the same way (its constants uploaded at once).  The handle's resources,
  // pending bake included, go with it or with the context ("Lifetimes" above; a pending bake is
  // waited for when its handle or the context is destroyed).
  Result<void> update_medium(const std::shared_ptr<DeviceMedium>& handle, const Medium& medium);
  Result<void> update_medium(const std::shared_ptr<DeviceMedium>& handle, const Medium& medium,
                             const LutOptions& options);

  // Uploads a point-light table (any attenuation model; media/tables/point_light_table.h) once into a storage
  // buffer (PointLightTable::pack_gpu: fp32, 1 MB at the default 128 × 160) through
  // info.upload_queue; Light::attenuation_table takes the handle.  It remembers the table's
  // attenuation, range and medium for render_volume's checks, and is kept alive by the frames
  // that use it.
  Result<std::shared_ptr<DeviceLightTable>> create_light_table(const PointLightTable& table);

  // Copies the scene depth into the context's depth attachment, clears the accumulation target
  // and the stencil, writes the frame's constants.  The scene depth must stay valid (and in its
  // layout) until apply_lighting has been recorded and executed.
  Result<void> begin_accumulation(VkCommandBuffer cmd, const SceneDepth& depth, const Viewer& viewer,
                                  const std::shared_ptr<DeviceMedium>& medium, const FrameOptions& options = {});
  Result<void> render_volume(VkCommandBuffer cmd, const ShadowMap& shadow, const Light& light,
                             const VolumeDesc& volume = {});
  Result<void> end_accumulation(VkCommandBuffer cmd);
  Result<void> apply_lighting(VkCommandBuffer cmd, const ColorTarget& target, const PostDesc& post = {});

  // The accumulated in-scatter (RGBA32F, linear, every value ≥ 0: clamped by end_accumulation;
  // alpha unused) after end_accumulation, in SHADER_READ_ONLY_OPTIMAL: for read-back in tests
  // and tools.
  VkImage accumulation_image() const;
  VkImageView accumulation_view() const;
  // The knobs' internal (resolved, low-resolution, 1-sample) target of the last frame, RGBA32F in
  // SHADER_READ_ONLY_OPTIMAL after end_accumulation, and its extent; the accumulation image
  // itself when the defaults take the original path.
  VkImage internal_image() const;
  VkExtent2D internal_extent() const;
  const RenderSettings& settings() const;
  // Changes the knobs the passes read per frame, between frames (not between begin_accumulation
  // and end_accumulation): depth_downsample, upsample, bilateral_sigma, temporal_blend,
  // temporal_depth_tolerance, temporal_clip_margin, mesh_divisor, adaptive_mesh_pixels — no
  // pipeline or image is rebuilt (an options menu can switch them live).  internal_scale,
  // msaa_samples and temporal size the context's targets and pipelines: a different value returns
  // invalid_data naming the field ("settings.internal_scale: 4 differs from the context's 2 …");
  // so does any value create() would refuse.  On error the settings are unchanged.
  Result<void> update_settings(const RenderSettings& settings);
  // Triangles of the light-volume meshes drawn by the most recent begin/end_accumulation frame,
  // summed over its lights and faces (statistics).  With the adaptive mesh the counts are the
  // GPU's own draw commands, read from host-visible memory: call once that frame's command
  // buffer has completed and before the next frame that reuses its slot is recorded.
  uint64_t mesh_triangles() const;
  // The original_per_light table that render_volume call `light` (0-based, in call order) of the
  // most recent frame built: RGBA16F, 128 × 512, 3 layers (layer 0 Σ f, 1 Σ f δ/r, 2 Σ f h/r; the
  // layers a light does not need are stale), in VK_IMAGE_LAYOUT_GENERAL, readable once that
  // frame has completed (for read-back in tests and tools); VK_NULL_HANDLE when that light took
  // InscatterTable::medium or there was no such light.
  VkImage original_table_image(uint32_t light) const;

  class Impl;

 private:
  explicit VolumetricContext(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace media::vk

#endif  // MEDIA_VULKAN_VOLUMETRIC_H
