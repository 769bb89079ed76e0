// SPDX-License-Identifier: Apache-2.0
// VolumetricContext creation (the pipelines, the targets, the per-frame resources, the quality
// knobs' post pass) and its settings (see volumetric_impl.h).
#include "volumetric_impl.h"

#include <algorithm>
#include <cstring>

namespace media::vk {

VolumetricContext::Impl::~Impl() {
  if (!dev()) return;
  // The handles still held by the caller first: their resources go with the context (a handle
  // dropped later, even after the device, then frees nothing).  The rest is owned by the members.
  media.release_all();
  light_tables.release_all();
}

Result<void> VolumetricContext::Impl::init() {
  VkDevice d = dev();
  vkGetPhysicalDeviceProperties(info.physical_device, &props);
  for (VkFormat f : {VK_FORMAT_D32_SFLOAT_S8_UINT, VK_FORMAT_D24_UNORM_S8_UINT}) {
    VkFormatProperties fp;
    vkGetPhysicalDeviceFormatProperties(info.physical_device, f, &fp);
    if (fp.optimalTilingFeatures & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT) {
      ds_format = f;
      break;
    }
  }
  if (ds_format == VK_FORMAT_UNDEFINED) return unsupported("depth-stencil format", "neither D32S8 nor D24S8 is offered");
  if (samples != VK_SAMPLE_COUNT_1_BIT) {
    VkImageFormatProperties ip{};
    VkResult r = vkGetPhysicalDeviceImageFormatProperties(info.physical_device, ds_format, VK_IMAGE_TYPE_2D,
                                                          VK_IMAGE_TILING_OPTIMAL,
                                                          VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, 0, &ip);
    if (r != VK_SUCCESS || !(ip.sampleCounts & VkSampleCountFlags(samples))) {
      return unsupported("settings.msaa_samples", "not offered for the depth-stencil format");
    }
    if (!(props.limits.standardSampleLocations) && samples == VK_SAMPLE_COUNT_4_BIT) {
      return unsupported("settings.msaa_samples", "the device has no standard sample locations");
    }
    if (samples != VK_SAMPLE_COUNT_4_BIT) {
      return unsupported("settings.msaa_samples", "only 4 samples (standard locations) are implemented besides 1");
    }
  }
  Result<VolumePipelines> p = VolumePipelines::create(d, ds_format, samples);
  if (!p) return p.error();
  pipes = std::move(p).value();

  // Accumulation target and depth-stencil at max_extent.
  {
    Result<OwnedImage> a = make_image(info.physical_device, d, accum_format, info.max_extent, 1,
                                    VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                                        VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                                    VK_IMAGE_ASPECT_COLOR_BIT);
    if (!a) return a.error();
    accum = std::move(a).value();
    Result<OwnedImage> z = make_image(info.physical_device, d, ds_format, info.max_extent, 1,
                                    VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                                    VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT);
    if (!z) return z.error();
    ds = std::move(z).value();
  }
  // Per-frame uniforms and descriptor pools.
  const VkDeviceSize al_ubo = std::max<VkDeviceSize>(props.limits.minUniformBufferOffsetAlignment, 16);
  frame_stride = align_up(sizeof(gpu::VolumeFrameBlock), al_ubo);
  light_stride = align_up(sizeof(gpu::VolumeLightBlock), al_ubo);
  slot_stride = 2 * frame_stride + light_stride * info.max_lights_per_frame;  // full-res + internal block
  {
    Result<OwnedBuffer> b = OwnedBuffer::host(info.physical_device, d, slot_stride * info.frames_in_flight,
                                           VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    if (!b) return b.error();
    ubo = std::move(b).value();
  }
  slots.resize(info.frames_in_flight);
  for (uint32_t i = 0; i < info.frames_in_flight; ++i) {
    const uint32_t n = info.max_lights_per_frame;
    const VkDescriptorPoolSize sizes[3] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 4 + n},
                                           {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, n + 20},
                                           {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 3 * n}};
    Result<OwnedDescriptorPool> pool = create_descriptor_pool(d, n + 8, sizes);
    if (!pool) return pool.error();
    slots[i].pool = std::move(pool).value();
    slots[i].ubo_offset = slot_stride * i;
  }
  Result<Uploads> up = Uploads::create(info.physical_device, d, info.queue_family, info.upload_queue);
  if (!up) return up.error();
  uploads = std::move(up).value();
  {
    Result<OwnedBuffer> b = OwnedBuffer::host(info.physical_device, d, sizeof(gpu::GpuLightTable) + 16,
                                           VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    if (!b) return b.error();
    dummy_table = std::move(b).value();
    std::memset(dummy_table.mapped, 0, sizeof(gpu::GpuLightTable) + 16);
  }
  if (internal) {
    Result<std::unique_ptr<PostPass>> pp = PostPass::create(info.physical_device, pipes, info.max_extent, settings, samples);
    if (!pp) return pp.error();
    post = std::move(pp).value();
  }
  return {};
}

// The checks of RenderSettings shared by create() and update_settings(): the first problem, as
// invalid_data naming the field and value.
static std::optional<Error> settings_problem(const RenderSettings& rs) {
  auto check = [&]() -> Result<void> {
    if (rs.internal_scale != 1 && rs.internal_scale != 2 && rs.internal_scale != 4) {
      return invalid("settings.internal_scale", std::to_string(rs.internal_scale) + " (1, 2 or 4)");
    }
    if (int(rs.depth_downsample) < 0 || int(rs.depth_downsample) > 3) return invalid("settings.depth_downsample", "unknown");
    if (int(rs.upsample) < 0 || int(rs.upsample) > 2) return invalid("settings.upsample", "unknown");
    if (!(rs.bilateral_sigma > 0.0f) || !std::isfinite(rs.bilateral_sigma)) {
      return invalid("settings.bilateral_sigma", "must be finite and > 0");
    }
    if (!(rs.temporal_blend > 0.0f && rs.temporal_blend <= 1.0f)) return invalid("settings.temporal_blend", "must lie in (0, 1]");
    if (!(rs.temporal_depth_tolerance > 0.0f) || !std::isfinite(rs.temporal_depth_tolerance)) {
      return invalid("settings.temporal_depth_tolerance", "must be finite and > 0");
    }
    if (rs.mesh_divisor < 1) return invalid("settings.mesh_divisor", "must be >= 1");
    if (!(rs.adaptive_mesh_pixels >= 0.0f) || !std::isfinite(rs.adaptive_mesh_pixels)) {
      return invalid("settings.adaptive_mesh_pixels", std::to_string(rs.adaptive_mesh_pixels) +
                                                          " must be finite and >= 0 (0 = off)");
    }
    if (rs.adaptive_mesh_pixels > 0.0f && rs.mesh_divisor != 1) {
      return invalid("settings.adaptive_mesh_pixels", std::to_string(rs.adaptive_mesh_pixels) +
                                                          " needs mesh_divisor = 1 (it refines the per-texel mesh), not " +
                                                          std::to_string(rs.mesh_divisor));
    }
    if (!(rs.temporal_clip_margin >= 0.0f) || !std::isfinite(rs.temporal_clip_margin)) {
      return invalid("settings.temporal_clip_margin", "must be finite and >= 0");
    }
    if (rs.msaa_samples != 1 && rs.msaa_samples != 2 && rs.msaa_samples != 4 && rs.msaa_samples != 8) {
      return invalid("settings.msaa_samples", std::to_string(rs.msaa_samples) + " (1, 2, 4 or 8)");
    }
    return {};
  };
  Result<void> r = check();
  if (!r) return r.error();
  return std::nullopt;
}

Result<void> VolumetricContext::update_settings(const RenderSettings& next) {
  Impl& m = *impl_;
  if (m.in_frame) return invalid("update_settings", "called between begin_accumulation and end_accumulation");
  if (std::optional<Error> e = settings_problem(next)) return *e;
  const RenderSettings& cur = m.settings;
  auto fixed = [&](const char* field, auto a, auto b) -> std::optional<Error> {
    if (a == b) return std::nullopt;
    return Error{ErrorCode::invalid_data, std::string("settings.") + field + ": " + std::to_string((long long)b) +
                                              " differs from the context's " + std::to_string((long long)a) +
                                              " (it sizes the context's targets and pipelines: create a new context)"};
  };
  if (auto e = fixed("internal_scale", cur.internal_scale, next.internal_scale)) return *e;
  if (auto e = fixed("msaa_samples", cur.msaa_samples, next.msaa_samples)) return *e;
  if (auto e = fixed("temporal", int(cur.temporal), int(next.temporal))) return *e;
  m.settings = next;
  return {};
}

Result<std::unique_ptr<VolumetricContext>> VolumetricContext::create(const ContextCreateInfo& info) {
  if (!info.physical_device) return invalid("info.physical_device", "is VK_NULL_HANDLE");
  if (!info.device) return invalid("info.device", "is VK_NULL_HANDLE");
  if (info.max_extent.width == 0 || info.max_extent.height == 0) return invalid("info.max_extent", "must be non-zero");
  if (info.frames_in_flight < 1) return invalid("info.frames_in_flight", "must be >= 1");
  if (info.max_lights_per_frame < 1) return invalid("info.max_lights_per_frame", "must be >= 1");
  if (!info.enabled_features) {
    return invalid("info.enabled_features", "must point to the VkPhysicalDeviceFeatures2 chain used at vkCreateDevice");
  }
  if (!info.enabled_features->features.depthClamp) {
    return unsupported("enabled_features.depthClamp", "must be enabled (the volume mesh relies on depth clamp)");
  }
  if (!info.enabled_features->features.dualSrcBlend) {
    return unsupported("enabled_features.dualSrcBlend", "must be enabled (apply_lighting)");
  }
  const VkPhysicalDeviceVulkan13Features* f13 = nullptr;
  for (auto* p = static_cast<const VkBaseInStructure*>(info.enabled_features->pNext); p; p = p->pNext) {
    if (p->sType == VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES) {
      f13 = reinterpret_cast<const VkPhysicalDeviceVulkan13Features*>(p);
    }
  }
  if (!f13) return invalid("info.enabled_features.pNext", "must hold VkPhysicalDeviceVulkan13Features");
  if (!f13->dynamicRendering) return unsupported("enabled_features.dynamicRendering", "must be enabled");
  if (!f13->synchronization2) return unsupported("enabled_features.synchronization2", "must be enabled");
  const RenderSettings& rs = info.settings;
  if (std::optional<Error> e = settings_problem(rs)) return *e;
  auto impl = std::make_unique<Impl>();
  impl->info = info;
  impl->info.enabled_features = nullptr;
  impl->settings = rs;
  impl->internal = rs.internal_scale > 1 || rs.msaa_samples > 1 || rs.temporal;
  impl->samples = VkSampleCountFlagBits(rs.msaa_samples);
  if (rs.msaa_samples > 1) {
    // The device must offer the count for RGBA32F (attachment + sampled: the custom resolve
    // reads it) and for the depth-stencil format (checked in init once that format is chosen).
    VkImageFormatProperties ip{};
    VkResult r = vkGetPhysicalDeviceImageFormatProperties(
        info.physical_device, accum_format, VK_IMAGE_TYPE_2D, VK_IMAGE_TILING_OPTIMAL,
        VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT, 0, &ip);
    if (r != VK_SUCCESS || !(ip.sampleCounts & VkSampleCountFlags(rs.msaa_samples))) {
      return unsupported("settings.msaa_samples", std::to_string(rs.msaa_samples) + " samples not offered for RGBA32F");
    }
  }
  if (Result<void> r = impl->init(); !r) return r.error();
  return std::unique_ptr<VolumetricContext>(new VolumetricContext(std::move(impl)));
}

}  // namespace media::vk
