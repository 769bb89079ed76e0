// SPDX-License-Identifier: Apache-2.0
// The scene renderer's pipelines, made once per renderer (see scene_renderer.h): the sampler, the
// shadow and scene pipeline layouts, the shadow and scene pipelines of each depth convention, the
// read-back and ray-marching compute passes.
#ifndef POLYVOL_RENDER_SCENE_PIPELINES_H
#define POLYVOL_RENDER_SCENE_PIPELINES_H

#include <vulkan/vulkan.h>

#include "compute.h"
#include "vk_util.h"

namespace media::render {

// What every frame draws with, made once: the sampler, the layouts, the shadow and scene pipelines
// of each depth convention (made on first use), the read-back and ray-marching passes (their
// descriptors are rewritten each frame).  Destroyed with the renderer.
struct FramePipelines {
  VkDevice device = VK_NULL_HANDLE;
  VkSampler sampler = VK_NULL_HANDLE;
  VkPipelineLayout shadow_layout = VK_NULL_HANDLE, scene_layout = VK_NULL_HANDLE;
  VkDescriptorSetLayout scene_set_layout = VK_NULL_HANDLE;
  VkPipeline shadow[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE}, scene[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
  vk::ComputePipeline readback, raymarch;

  FramePipelines() = default;
  FramePipelines(const FramePipelines&) = delete;
  FramePipelines& operator=(const FramePipelines&) = delete;
  ~FramePipelines();
  // Makes what `shadow_reversed_z`, `reversed_z` and `march` need and does not have yet.
  Result<void> ensure(vk::HeadlessDevice& dev, bool shadow_reversed_z, bool reversed_z, bool march);
  Result<void> create_layouts(VkDevice d);
};

using vk::write_sampler;  // a combined image sampler into one binding (vk_util.h)

}  // namespace media::render

#endif  // POLYVOL_RENDER_SCENE_PIPELINES_H
