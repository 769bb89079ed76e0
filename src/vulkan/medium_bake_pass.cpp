// SPDX-License-Identifier: Apache-2.0
// See medium_bake_pass.h.
#include "medium_bake_pass.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "media/gpu_medium.h"
#include "polyvol_volume_shaders.h"

namespace media::vk {

MediumBake::~MediumBake() {
  // The device may still write the table or read the inputs: wait before they are freed.
  if (fence) vkWaitForFences(fence.device, 1, &fence.handle, VK_TRUE, UINT64_MAX);
}

Result<bool> MediumBake::done() const {
  if (!fence) return true;  // nothing submitted (a medium without terms)
  const VkResult r = vkGetFenceStatus(fence.device, fence.get());
  if (r == VK_SUCCESS) return true;
  if (r == VK_NOT_READY) return false;
  return vulkan_error("vkGetFenceStatus (medium bake)", r);
}

Result<void> MediumBake::wait() const {
  if (!fence) return {};
  POLYVOL_VK_CHECK(vkWaitForFences(fence.device, 1, &fence.handle, VK_TRUE, UINT64_MAX));
  return {};
}

struct MediumBakePass::Impl {
  VkPhysicalDevice pd = VK_NULL_HANDLE;
  VkDevice dev = VK_NULL_HANDLE;
  uint32_t queue_family = 0;
  VkQueue queue = VK_NULL_HANDLE;
  OwnedSetLayout set_layout;
  OwnedPipelineLayout layout;
  OwnedPipeline pipe;

  Result<void> record(MediumBake& b, const LutOptions& o, int groups, VkDescriptorSet set);
};

MediumBakePass::MediumBakePass(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MediumBakePass::~MediumBakePass() = default;

Result<std::unique_ptr<MediumBakePass>> MediumBakePass::create(VkPhysicalDevice pd, VkDevice dev,
                                                               uint32_t queue_family, VkQueue queue) {
  auto m = std::make_unique<Impl>();
  m->pd = pd;
  m->dev = dev;
  m->queue_family = queue_family;
  m->queue = queue;
  const VkDescriptorType types[3] = {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                     VK_DESCRIPTOR_TYPE_STORAGE_IMAGE};
  Result<ComputeLayouts> layouts = create_compute_layouts(dev, types, 32);
  if (!layouts) return layouts.error();
  m->set_layout = std::move(layouts.value().set);
  m->layout = std::move(layouts.value().pipeline);
  Result<OwnedPipeline> p = owned(dev, create_compute_pipeline(dev, medium_bake_comp_spirv, m->layout.get()));
  if (!p) return p.error();
  m->pipe = std::move(p).value();
  return std::unique_ptr<MediumBakePass>(new MediumBakePass(std::move(m)));
}

namespace {

// MediumLut::check_build's limits (it throws) as a Result.
Result<void> check_options(const Medium& medium, const LutOptions& o) {
  try {
    MediumLut::check_build(medium, o);
  } catch (const ValidationError& e) {
    return Error{ErrorCode::invalid_data, e.what()};
  }
  return {};
}

// The column map y(x_ix), ix < nx − 1, in double on the host (MediumLut::column_ys, the CPU
// bake's), rounded to float once.
std::vector<float> column_map(const Medium& medium, int nx) {
  const std::vector<double> y = MediumLut::column_ys(medium, nx);
  return std::vector<float>(y.begin(), y.end() - 1);
}

}  // namespace

Result<void> MediumBakePass::Impl::record(MediumBake& b, const LutOptions& o, int groups, VkDescriptorSet set) {
  auto cai = vk_struct<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
  cai.commandPool = b.commands.get();
  cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  cai.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  POLYVOL_VK_CHECK(vkAllocateCommandBuffers(dev, &cai, &cmd));  // freed with b.commands
  auto bi = vk_struct<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  POLYVOL_VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
  image_barrier(cmd, b.table.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipe.get());
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout.get(), 0, 1, &set, 0, nullptr);
  const int push[8] = {o.nx, o.nz, b.table_layers, groups, o.precision == LutPrecision::f16 ? 1 : 0, 0, 0, 0};
  vkCmdPushConstants(cmd, layout.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, push);
  vkCmdDispatch(cmd, (uint32_t(o.nx) + 7u) / 8u, (uint32_t(o.nz) + 7u) / 8u, 1);
  // The frames sample it (any stage; they are submitted after done(): the fence orders them).
  image_barrier(cmd, b.table.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_GENERAL,
                VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  POLYVOL_VK_CHECK(vkEndCommandBuffer(cmd));
  auto fi = vk_struct<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
  VkFence fence = VK_NULL_HANDLE;
  POLYVOL_VK_CHECK(vkCreateFence(dev, &fi, nullptr, &fence));
  b.fence = OwnedFence(dev, fence);
  auto sub = vk_struct<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO);
  sub.commandBufferCount = 1;
  sub.pCommandBuffers = &cmd;
  const VkResult r = vkQueueSubmit(queue, 1, &sub, fence);
  if (r != VK_SUCCESS) {
    b.fence.reset();  // never submitted: nothing to wait for
    return vulkan_error("vkQueueSubmit (medium bake)", r);
  }
  return {};
}

Result<OwnedBuffer> medium_ubo(VkPhysicalDevice pd, VkDevice dev, const gpu::GpuMedium& g) {
  Result<OwnedBuffer> ub = OwnedBuffer::host(pd, dev, sizeof g, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  if (ub) std::memcpy(ub.value().mapped, &g, sizeof g);
  return ub;
}

Result<std::unique_ptr<MediumBake>> MediumBakePass::submit(const Medium& medium, const LutOptions& o) {
  Impl& m = *impl_;
  if (Result<void> c = check_options(medium, o); !c) return c.error();
  auto b = std::make_unique<MediumBake>();
  b->medium = medium;
  b->table_layers = o.spot_layers ? 3 : 1;
  // What MediumLut::build(medium, o) would hold (gpu_table_shape of it).
  const GpuTableShape ts{MediumLut::peak_width_for(medium), MediumLut::back_peak_width_for(medium), o.nx, o.nz,
                         b->table_layers, o.filter == LutFilter::catmull_rom};
  const Result<gpu::GpuMedium> gm = gpu_medium_from(medium, ts, MEDIA_GPU_LUT_MANUAL_BILINEAR, "medium");
  if (!gm) return gm.error();
  const int groups = std::max(1, (int(medium.terms().size()) + 3) / 4);  // MediumLut::rgba_groups

  Result<OwnedBuffer> ub = medium_ubo(m.pd, m.dev, gm.value());
  if (!ub) return ub.error();
  b->ubo = std::move(ub).value();
  const std::vector<float> ys = column_map(medium, o.nx);
  Result<OwnedBuffer> cb = OwnedBuffer::host(m.pd, m.dev, ys.size() * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  if (!cb) return cb.error();
  b->columns = std::move(cb).value();
  std::memcpy(b->columns.mapped, ys.data(), ys.size() * sizeof(float));
  ImageSpec spec;
  spec.format = VK_FORMAT_R32G32B32A32_SFLOAT;  // create_medium(MediumLut)'s
  spec.extent = {uint32_t(o.nx), uint32_t(o.nz)};
  spec.layers = uint32_t(b->table_layers * groups);
  spec.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;  // read-back
  spec.view_type = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
  Result<OwnedImage> im = OwnedImage::create(m.pd, m.dev, spec);
  if (!im) return im.error();
  b->table = std::move(im).value();

  const VkDescriptorPoolSize sizes[3] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1},
                                         {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1},
                                         {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1}};
  Result<OwnedDescriptorPool> pool = create_descriptor_pool(m.dev, 1, sizes);
  if (!pool) return pool.error();
  b->pool = std::move(pool).value();
  Result<VkDescriptorSet> set = allocate_set(m.dev, b->pool.get(), m.set_layout.get());
  if (!set) return set.error();
  const DescriptorWrite w[3] = {
      {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, {b->ubo.buffer, 0, sizeof(gpu::GpuMedium)}, {}},
      {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, {b->columns.buffer, 0, VK_WHOLE_SIZE}, {}},
      {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, {}, {VK_NULL_HANDLE, b->table.view, VK_IMAGE_LAYOUT_GENERAL}}};
  write_set(m.dev, set.value(), w);

  auto cpi = vk_struct<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
  cpi.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  cpi.queueFamilyIndex = m.queue_family;
  VkCommandPool cp = VK_NULL_HANDLE;
  POLYVOL_VK_CHECK(vkCreateCommandPool(m.dev, &cpi, nullptr, &cp));
  b->commands = OwnedCommandPool(m.dev, cp);
  if (Result<void> r = m.record(*b, o, groups, set.value()); !r) return r.error();
  return b;
}

}  // namespace media::vk
