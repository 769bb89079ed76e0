// SPDX-License-Identifier: Apache-2.0
// The view-adaptive light-volume mesh (adaptive_mesh_pass.h).
#include "adaptive_mesh_pass.h"

#include <algorithm>
#include <cstring>

#include <glm/glm.hpp>

#include "media/kernels/adaptive_mesh.h"
#include "media/vulkan/volume_structs.h"
#include "polyvol_volume_shaders.h"
#include "volume_mesh.h"

namespace media::vk {

Result<std::unique_ptr<AdaptiveMeshPass>> AdaptiveMeshPass::create(VkPhysicalDevice pd, VkDevice dev,
                                                                   const VkPhysicalDeviceLimits& limits,
                                                                   VkDescriptorSetLayout frame_layout,
                                                                   VkDescriptorSetLayout light_layout, uint32_t slots,
                                                                   uint32_t max_lights) {
  auto p = std::unique_ptr<AdaptiveMeshPass>(new AdaptiveMeshPass());
  p->pd_ = pd;
  p->dev_ = dev;
  const VkDescriptorType ssbo_t = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  const VkDescriptorType types[5] = {ssbo_t, ssbo_t, ssbo_t, ssbo_t, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER};
  Result<OwnedSetLayout> layout = create_set_layout(dev, types, VK_SHADER_STAGE_COMPUTE_BIT);
  if (!layout) return layout.error();
  p->layout_ = std::move(layout).value();
  const VkDescriptorSetLayout sl[3] = {frame_layout, light_layout, p->layout_.get()};
  Result<OwnedPipelineLayout> pl = create_pipeline_layout(dev, sl, VK_SHADER_STAGE_COMPUTE_BIT, 32);
  if (!pl) return pl.error();
  p->pl_ = std::move(pl).value();
  const VkDeviceSize al = std::max<VkDeviceSize>(limits.minStorageBufferOffsetAlignment, 16);
  p->draws_stride_ = (sizeof(VkDrawIndirectCommand) * MEDIA_VOLUME_MAX_FACES + al - 1) / al * al;
  p->slots_.resize(slots);
  for (Slot& s : p->slots_) {
    const VkDescriptorPoolSize sizes[2] = {{ssbo_t, 4 * max_lights}, {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, max_lights}};
    Result<OwnedDescriptorPool> pool = create_descriptor_pool(dev, max_lights, sizes);
    if (!pool) return pool.error();
    s.pool = std::move(pool).value();
    Result<OwnedBuffer> b = OwnedBuffer::host(pd, dev, p->draws_stride_ * max_lights,
                                              VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
    if (!b) return b.error();
    s.draws = std::move(b).value();
  }
  for (auto [cs, out] : {std::pair{std::span<const uint32_t>(volume_adaptive_levels_comp_spirv), &p->levels_},
                         std::pair{std::span<const uint32_t>(volume_adaptive_refine_comp_spirv), &p->refine_},
                         std::pair{std::span<const uint32_t>(volume_adaptive_refine_cube_comp_spirv), &p->refine_cube_},
                         std::pair{std::span<const uint32_t>(volume_adaptive_indices_comp_spirv), &p->indices_}}) {
    Result<OwnedPipeline> pipe = owned(dev, create_compute_pipeline(dev, cs, p->pl_.get()));
    if (!pipe) return pipe.error();
    *out = std::move(pipe).value();
  }
  return p;
}

Result<void> AdaptiveMeshPass::begin_frame(uint32_t slot) {
  Slot& s = slots_[slot];
  POLYVOL_VK_CHECK(vkResetDescriptorPool(dev_, s.pool.get(), 0));
  s.used.clear();
  return {};
}

Result<const AdaptiveMeshPass::Border*> AdaptiveMeshPass::border(uint32_t mesh_x, uint32_t mesh_y) {
  const auto key = std::make_pair(mesh_x, mesh_y);
  auto it = borders_.find(key);
  if (it == borders_.end()) {
    std::vector<uint32_t> idx = volume_mesh_border_indices(mesh_x, mesh_y);
    Result<OwnedBuffer> b =
        OwnedBuffer::host(pd_, dev_, idx.size() * sizeof(uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    if (!b) return b.error();
    Border bm;
    bm.buffer = std::move(b).value();
    bm.count = uint32_t(idx.size());
    std::memcpy(bm.buffer.mapped, idx.data(), idx.size() * sizeof(uint32_t));
    it = borders_.emplace(key, std::move(bm)).first;
  }
  return &it->second;
}

Result<AdaptiveMeshPass::Light> AdaptiveMeshPass::prepare(uint32_t slot, uint32_t light_index, uint32_t mesh_x,
                                                          uint32_t mesh_y, int faces, uint32_t cap,
                                                          VkDescriptorBufferInfo frame_block, const Alloc& alloc) {
  Slot& s = slots_[slot];
  Result<const Border*> b = border(mesh_x, mesh_y);
  if (!b) return b.error();
  Light l;
  l.mesh_x = mesh_x;
  l.mesh_y = mesh_y;
  l.faces = faces;
  l.cap = cap;
  l.fixed_count = (*b)->count;
  l.tiles = uint32_t(kernels::adaptive_tiles(int(mesh_x)) * kernels::adaptive_tiles(int(mesh_y)));
  Result<VkDescriptorBufferInfo> lev = alloc(VkDeviceSize(faces) * l.tiles * 4u);
  if (!lev) return lev.error();
  Result<VkDescriptorBufferInfo> gen = alloc(VkDeviceSize(faces) * cap * 4u);
  if (!gen) return gen.error();
  l.indices = *gen;
  l.draws = s.draws.buffer;
  l.draw_off = draws_stride_ * light_index;
  auto ai = vk_struct<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
  ai.descriptorPool = s.pool.get();
  ai.descriptorSetCount = 1;
  const VkDescriptorSetLayout layout = layout_.get();
  ai.pSetLayouts = &layout;
  POLYVOL_VK_CHECK(vkAllocateDescriptorSets(dev_, &ai, &l.set));
  const VkDescriptorBufferInfo ab[5] = {
      *lev,
      {s.draws.buffer, l.draw_off, sizeof(VkDrawIndirectCommand) * uint32_t(faces)},
      {(*b)->buffer.buffer, 0, VkDeviceSize(l.fixed_count) * sizeof(uint32_t)},
      *gen,
      frame_block};
  VkWriteDescriptorSet aw[5]{};
  for (uint32_t i = 0; i < 5; ++i) {
    aw[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    aw[i].dstSet = l.set;
    aw[i].dstBinding = i;
    aw[i].descriptorCount = 1;
    aw[i].descriptorType = i == 4 ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    aw[i].pBufferInfo = &ab[i];
  }
  vkUpdateDescriptorSets(dev_, 5, aw, 0, nullptr);
  s.used.emplace_back(l.draw_off, faces);
  return l;
}

void AdaptiveMeshPass::record(VkCommandBuffer cmd, VkDescriptorSet frame_set, VkDescriptorSet light_set,
                              const Light& l, bool layered, float target_pixels) const {
  // Each compute step reads and writes what the previous one wrote.
  const auto compute_to_compute = [cmd] {
    memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                   VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  };
  struct {
    glm::ivec4 n;
    glm::vec4 f;
  } push{glm::ivec4(int(l.fixed_count), int(l.cap), 0, 0), glm::vec4(target_pixels, 0.0f, 0.0f, 0.0f)};
  const VkDescriptorSet sets[3] = {frame_set, light_set, l.set};
  const uint32_t faces = uint32_t(l.faces);
  compute_to_compute();
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, levels_.get());
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pl_.get(), 0, 3, sets, 0, nullptr);
  vkCmdPushConstants(cmd, pl_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
  vkCmdDispatch(cmd, (faces * l.tiles + 63u) / 64u, 1, 1);
  compute_to_compute();
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layered ? refine_cube_.get() : refine_.get());
  vkCmdDispatch(cmd, (faces * l.mesh_x * l.mesh_y + 63u) / 64u, 1, 1);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, indices_.get());
  vkCmdDispatch(cmd, (faces * (l.tiles + l.fixed_count / 3u) + 63u) / 64u, 1, 1);
  // (and the host: mesh_triangles reads the draw commands once the frame has completed)
  memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                 VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT |
                     VK_PIPELINE_STAGE_2_HOST_BIT,
                 VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_2_HOST_READ_BIT);
}

void AdaptiveMeshPass::draw(VkCommandBuffer cmd, const Light& l, int face) {
  vkCmdDrawIndirect(cmd, l.draws, l.draw_off + sizeof(VkDrawIndirectCommand) * uint32_t(face), 1,
                    sizeof(VkDrawIndirectCommand));
}

uint64_t AdaptiveMeshPass::triangles(uint32_t slot) const {
  const Slot& s = slots_[slot];
  uint64_t n = 0;
  for (const auto& [off, faces] : s.used) {
    const auto* cmd = reinterpret_cast<const VkDrawIndirectCommand*>(static_cast<const char*>(s.draws.mapped) + off);
    for (int f = 0; f < faces; ++f) n += cmd[f].vertexCount / 3;
  }
  return n;
}

}  // namespace media::vk
