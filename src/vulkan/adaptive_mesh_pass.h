// SPDX-License-Identifier: Apache-2.0
// The view-adaptive light-volume mesh of render_volume (RenderSettings::adaptive_mesh_pixels;
// shaders/volume_adaptive_body.glsl): after the vertices pass, three compute passes pick a level
// per tile of the per-texel mesh (levels), move the vertices the coarser levels drop onto their
// coarse cell (refine) and write the triangles of every tile plus the static border (indices)
// into a region of the frame's vertex arena, with one indirect draw command per face.
//
// Resources: the set layout (levels, draws, static border, generated indices, frame block), the
// pipeline layout and pipelines, the border index meshes (by grid), and per frame slot a
// descriptor pool and a host-visible buffer of draw commands (one MEDIA_VOLUME_MAX_FACES block per
// light; mesh_triangles reads them back).  Created on the first adaptive light.
#ifndef POLYVOL_VULKAN_ADAPTIVE_MESH_PASS_H
#define POLYVOL_VULKAN_ADAPTIVE_MESH_PASS_H

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "vk_util.h"

namespace media::vk {

class AdaptiveMeshPass {
 public:
  static Result<std::unique_ptr<AdaptiveMeshPass>> create(VkPhysicalDevice pd, VkDevice dev,
                                                          const VkPhysicalDeviceLimits& limits,
                                                          VkDescriptorSetLayout frame_layout,
                                                          VkDescriptorSetLayout light_layout, uint32_t slots,
                                                          uint32_t max_lights_per_frame);

  // A new frame in `slot` (whose previous frame has completed): its sets and draws start over.
  Result<void> begin_frame(uint32_t slot);

  // One light's adaptive mesh: its passes' set, its draw commands, its generated indices.
  struct Light {
    VkDescriptorSet set = VK_NULL_HANDLE;
    VkBuffer draws = VK_NULL_HANDLE;
    VkDeviceSize draw_off = 0;
    VkDescriptorBufferInfo indices{};  // what the mesh draw reads at binding 3 of the light set
    uint32_t mesh_x = 0, mesh_y = 0, tiles = 0, fixed_count = 0, cap = 0;
    int faces = 1;
  };
  // A region of the frame's vertex arena.
  using Alloc = std::function<Result<VkDescriptorBufferInfo>(VkDeviceSize)>;
  // The light_index-th light of the frame in `slot`: a mesh_x × mesh_y grid, `faces` faces, `cap`
  // indices per face (the full mesh's count bounds every level assignment); `frame_block` is the
  // frame block the passes read.
  Result<Light> prepare(uint32_t slot, uint32_t light_index, uint32_t mesh_x, uint32_t mesh_y, int faces, uint32_t cap,
                        VkDescriptorBufferInfo frame_block, const Alloc& alloc);
  // Records levels → refine → indices (after the vertices pass has been recorded), and the barrier
  // that makes the indices and draw commands visible to the draws and the host.
  void record(VkCommandBuffer cmd, VkDescriptorSet frame_set, VkDescriptorSet light_set, const Light& l, bool layered,
              float target_pixels) const;
  // The indirect draw of face f.
  static void draw(VkCommandBuffer cmd, const Light& l, int face);
  // Triangles of the adaptive draws of the last frame recorded in `slot` (the GPU's own draw
  // commands, read from host-visible memory once that frame has completed).
  uint64_t triangles(uint32_t slot) const;

 private:
  struct Slot {
    OwnedDescriptorPool pool;
    OwnedBuffer draws;
    std::vector<std::pair<VkDeviceSize, int>> used;  // offsets and face counts of the frame's draws
  };
  struct Border {
    OwnedBuffer buffer;
    uint32_t count = 0;
  };
  Result<const Border*> border(uint32_t mesh_x, uint32_t mesh_y);

  VkPhysicalDevice pd_ = VK_NULL_HANDLE;
  VkDevice dev_ = VK_NULL_HANDLE;
  VkDeviceSize draws_stride_ = 0;
  OwnedSetLayout layout_;
  OwnedPipelineLayout pl_;
  OwnedPipeline levels_, refine_, refine_cube_, indices_;
  std::map<std::pair<uint32_t, uint32_t>, Border> borders_;  // volume_mesh_border_indices
  std::vector<Slot> slots_;
};

}  // namespace media::vk

#endif  // POLYVOL_VULKAN_ADAPTIVE_MESH_PASS_H
