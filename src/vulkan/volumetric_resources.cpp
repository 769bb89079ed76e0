// SPDX-License-Identifier: Apache-2.0
// VolumetricContext uploads and per-frame allocation: media, light tables, index meshes, descriptor
// sets, the vertex arena (see volumetric_impl.h).
#include "volumetric_impl.h"

#include <cstring>

#include "media/kernels/phase.h"
#include "volume_mesh.h"

namespace media::vk {

namespace {

int gpu_phase_type(const PhaseFunction& p, PhaseMode mode, glm::vec4& params, bool& ok) {
  params = glm::vec4(0.0f);
  ok = true;
  const bool gw = mode == PhaseMode::gameworks;
  switch (p.type) {
    case PhaseType::isotropic: return gw ? MEDIA_GPU_PHASE_GAMEWORKS_ISOTROPIC : MEDIA_GPU_PHASE_ISOTROPIC;
    case PhaseType::rayleigh: return gw ? MEDIA_GPU_PHASE_GAMEWORKS_RAYLEIGH : MEDIA_GPU_PHASE_RAYLEIGH;
    case PhaseType::henyey_greenstein:
      params.x = float(p.g);
      return gw ? MEDIA_GPU_PHASE_GAMEWORKS_HG : MEDIA_GPU_PHASE_HG;
    case PhaseType::mie_hazy: return gw ? MEDIA_GPU_PHASE_GAMEWORKS_MIE_HAZY : MEDIA_GPU_PHASE_MIE_HAZY;
    case PhaseType::mie_murky: return gw ? MEDIA_GPU_PHASE_GAMEWORKS_MIE_MURKY : MEDIA_GPU_PHASE_MIE_MURKY;
    case PhaseType::cornette_shanks: params.x = float(p.g); return MEDIA_GPU_PHASE_CORNETTE_SHANKS;
    case PhaseType::draine:
      params.x = float(p.g);
      params.y = float(p.alpha);
      return MEDIA_GPU_PHASE_DRAINE;
    case PhaseType::jendersie_deon: {
      double ghg, gd, a, wd;
      kernels::jendersie_deon_params(p.diameter_um, ghg, gd, a, wd);
      params = glm::vec4(float(ghg), float(gd), float(a), float(wd));
      return MEDIA_GPU_PHASE_HG_DRAINE_MIX;
    }
    default: ok = false; return 0;
  }
}

}  // namespace

Result<VkDescriptorSet> VolumetricContext::Impl::alloc_set(VkDescriptorSetLayout layout) {
  auto ai = vk_struct<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
  ai.descriptorPool = slots[slot].pool;
  ai.descriptorSetCount = 1;
  ai.pSetLayouts = &layout;
  VkDescriptorSet s = VK_NULL_HANDLE;
  POLYVOL_VK_CHECK(vkAllocateDescriptorSets(dev(), &ai, &s));
  return s;
}

// A region of the frame's vertex arena, aligned for a storage-buffer descriptor.
Result<VkDescriptorBufferInfo> VolumetricContext::Impl::alloc_vertices(VkDeviceSize size) {
  VertexArena& a = slots[slot].vertices;
  const VkDeviceSize al = std::max<VkDeviceSize>(props.limits.minStorageBufferOffsetAlignment, 16);
  while (a.chunk < a.chunks.size() && align_up(a.used, al) + size > a.chunks[a.chunk].size) {
    ++a.chunk;
    a.used = 0;
  }
  if (a.chunk == a.chunks.size()) {
    const VkDeviceSize chunk_size = std::max<VkDeviceSize>(size, VkDeviceSize(4) << 20);
    Result<OwnedBuffer> b = OwnedBuffer::device_local(info.physical_device, dev(), chunk_size,
                                                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "light-volume vertices");
    if (!b) return b.error();
    a.chunks.push_back(std::move(b).value());
    a.used = 0;
  }
  const VkDeviceSize off = align_up(a.used, al);
  a.used = off + size;
  return VkDescriptorBufferInfo{a.chunks[a.chunk].buffer, off, size};
}

Result<IndexMesh*> VolumetricContext::Impl::mesh(uint32_t nx, uint32_t ny) {
  auto key = std::make_pair(nx, ny);
  auto it = meshes.find(key);
  if (it != meshes.end()) return &it->second;
  std::vector<uint32_t> idx = volume_mesh_indices(nx, ny);
  Result<OwnedBuffer> b = OwnedBuffer::host(info.physical_device, dev(), idx.size() * sizeof(uint32_t),
                                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  if (!b) return b.error();
  IndexMesh m;
  m.buffer = std::move(b).value();
  m.count = uint32_t(idx.size());
  std::memcpy(m.buffer.mapped, idx.data(), idx.size() * sizeof(uint32_t));
  return &(meshes[key] = std::move(m));
}

// Records `record` into a one-time command buffer of the context's upload pool, submits it to
// info.upload_queue, waits, and frees it (whatever happens; the caller's staging buffer outlives it).
template <class Record>
static Result<bool> submit_upload(VolumetricContext::Impl& m, const char* what, Record&& record) {
  auto cai = vk_struct<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
  cai.commandPool = m.upload_pool;
  cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  cai.commandBufferCount = 1;
  VkCommandBuffer cmd;
  POLYVOL_VK_CHECK(vkAllocateCommandBuffers(m.dev(), &cai, &cmd));
  auto bi = vk_struct<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  vkBeginCommandBuffer(cmd, &bi);
  record(cmd);
  vkEndCommandBuffer(cmd);
  auto fi = vk_struct<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
  VkFence fence;
  vkCreateFence(m.dev(), &fi, nullptr, &fence);
  auto sub = vk_struct<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO);
  sub.commandBufferCount = 1;
  sub.pCommandBuffers = &cmd;
  VkResult r = vkQueueSubmit(m.info.upload_queue, 1, &sub, fence);
  if (r == VK_SUCCESS) r = vkWaitForFences(m.dev(), 1, &fence, VK_TRUE, UINT64_MAX);
  vkDestroyFence(m.dev(), fence, nullptr);
  vkFreeCommandBuffers(m.dev(), m.upload_pool, 1, &cmd);
  if (r != VK_SUCCESS) return vulkan_error(std::string("vkQueueSubmit/vkWaitForFences (") + what + ")", r);
  return true;
}

namespace {

// A DeviceMedium's table image (RGBA32F, `layers` 2D-array layers of nx × nz) uploaded through
// info.upload_queue.
Result<bool> upload_medium_table(VolumetricContext::Impl& m, DeviceMedium& dm, uint32_t nx, uint32_t nz,
                                 uint32_t layers, const std::vector<float>& texels) {
  Result<OwnedImage> im = make_image(m.info.physical_device, m.dev(), VK_FORMAT_R32G32B32A32_SFLOAT, {nx, nz}, layers,
                                   VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, VK_IMAGE_ASPECT_COLOR_BIT);
  if (!im) return im.error();
  dm.lut = std::move(im).value();
  if (layers == 1) {  // a 2D-array view even for one layer (the shader's sampler2DArray)
    vkDestroyImageView(m.dev(), dm.lut.view, nullptr);
    auto vi = vk_struct<VkImageViewCreateInfo>(VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO);
    vi.image = dm.lut.image;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
    vi.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    POLYVOL_VK_CHECK(vkCreateImageView(m.dev(), &vi, nullptr, &dm.lut.view));
  }
  Result<OwnedBuffer> staging = OwnedBuffer::host(m.info.physical_device, m.dev(), texels.size() * sizeof(float),
                                               VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  if (!staging) return staging.error();
  OwnedBuffer sb = std::move(staging).value();
  std::memcpy(sb.mapped, texels.data(), texels.size() * sizeof(float));
  return submit_upload(m, "LUT upload", [&](VkCommandBuffer cmd) {
    image_barrier(cmd, dm.lut.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_COPY_BIT,
                  VK_ACCESS_2_TRANSFER_WRITE_BIT);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, layers};
    region.imageExtent = {nx, nz, 1};
    vkCmdCopyBufferToImage(cmd, sb.buffer, dm.lut.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    image_barrier(cmd, dm.lut.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  });
}

}  // namespace

Result<std::shared_ptr<DeviceMedium>> VolumetricContext::create_medium(const Medium& medium) {
  Impl& m = *impl_;
  if (!m.info.upload_queue) return invalid("info.upload_queue", "is VK_NULL_HANDLE (create_medium needs it)");
  if (!medium.terms().empty()) {
    return invalid("medium.terms", std::to_string(medium.terms().size()) +
                                       " phase terms: a scattering medium needs its table (create_medium(MediumLut))");
  }
  auto dm = std::make_shared<DeviceMedium>();
  dm->medium = medium;
  gpu::GpuMedium g{};
  const Rgb st = medium.sigma_t();
  g.sigma_t = glm::vec4(float(st[0]), float(st[1]), float(st[2]), 0.0f);
  g.lut_shape = glm::vec4(1.0f, 1.0f, 1.0f, 1.0f);
  g.lut_layout = glm::ivec4(0, 1, 0, MEDIA_GPU_LUT_MANUAL_BILINEAR);
  Result<OwnedBuffer> ub = OwnedBuffer::host(m.info.physical_device, m.dev(), sizeof(g), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  if (!ub) return ub.error();
  dm->ubo = std::move(ub).value();
  std::memcpy(dm->ubo.mapped, &g, sizeof(g));
  // No table: one zero texel keeps the frame's descriptor set complete (render_volume draws
  // nothing for this medium, so no shader reads it).
  if (Result<bool> up = upload_medium_table(m, *dm, 1, 1, 1, std::vector<float>(4, 0.0f)); !up) return up.error();
  return dm;
}

Result<std::shared_ptr<DeviceMedium>> VolumetricContext::create_medium(const MediumLut& lut) {
  Impl& m = *impl_;
  if (!m.info.upload_queue) return invalid("info.upload_queue", "is VK_NULL_HANDLE (create_medium needs it)");
  const Medium& med = lut.medium();
  if (med.terms().empty()) return create_medium(med);
  const int nt = lut.channels();
  if (nt > MEDIA_GPU_MAX_TERMS) {
    return unsupported("lut.medium.terms", std::to_string(nt) + " terms (at most " +
                                               std::to_string(MEDIA_GPU_MAX_TERMS) + " on the GPU)");
  }
  auto dm = std::make_shared<DeviceMedium>();
  dm->medium = med;
  dm->table_layers = lut.layers();
  gpu::GpuMedium g{};
  const Rgb st = med.sigma_t();
  g.sigma_t = glm::vec4(float(st[0]), float(st[1]), float(st[2]), 0.0f);
  g.lut_shape = glm::vec4(float(lut.peak_width()), float(lut.back_peak_width()), float(lut.nx()), float(lut.nz()));
  g.lut_layout = glm::ivec4(nt, lut.layers(), lut.rgba_groups(),
                           MEDIA_GPU_LUT_MANUAL_BILINEAR |
                               (lut.filter() == LutFilter::catmull_rom ? MEDIA_GPU_LUT_CATMULL_ROM : 0));
  for (int i = 0; i < nt; ++i) {
    const PhaseTerm& t = med.terms()[std::size_t(i)];
    glm::vec4 params;
    bool ok;
    const int type = gpu_phase_type(t.phase, med.mode(), params, ok);
    if (!ok) return unsupported("lut.medium.terms[" + std::to_string(i) + "].phase", "this phase type has no GPU form");
    g.term_sigma_s[i] = glm::vec4(float(t.sigma_s[0]), float(t.sigma_s[1]), float(t.sigma_s[2]), float(type));
    g.term_params[i] = params;
  }
  Result<OwnedBuffer> ub = OwnedBuffer::host(m.info.physical_device, m.dev(), sizeof(g), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  if (!ub) return ub.error();
  dm->ubo = std::move(ub).value();
  std::memcpy(dm->ubo.mapped, &g, sizeof(g));

  // The table as RGBA32F array layers (MediumLut::pack_rgba: layer L·groups + i/4, component i%4).
  const Result<bool> up = upload_medium_table(m, *dm, uint32_t(lut.nx()), uint32_t(lut.nz()),
                                              uint32_t(lut.rgba_array_layers()), lut.pack_rgba());
  if (!up) return up.error();
  return dm;
}

Result<std::shared_ptr<DeviceLightTable>> VolumetricContext::create_light_table(const PointLightTable& table) {
  Impl& m = *impl_;
  if (!m.info.upload_queue) return invalid("info.upload_queue", "is VK_NULL_HANDLE (create_light_table needs it)");
  const PointLightTable::GpuPacked packed = table.pack_gpu();
  const VkDeviceSize bytes = packed.bytes();
  auto dt = std::make_shared<DeviceLightTable>();
  dt->context = &m;
  dt->attenuation = table.attenuation();
  dt->range = table.range();
  dt->medium = table.medium();
  // Device-local storage buffer, filled from a staging buffer.
  {
    Result<OwnedBuffer> b = OwnedBuffer::device_local(m.info.physical_device, m.dev(), bytes,
                                                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                                      "a light table");
    if (!b) return b.error();
    dt->buffer = std::move(b).value();
  }
  Result<OwnedBuffer> staging = OwnedBuffer::host(m.info.physical_device, m.dev(), bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  if (!staging) return staging.error();
  OwnedBuffer sb = std::move(staging).value();
  std::memcpy(sb.mapped, &packed.header, sizeof(packed.header));
  std::memcpy(static_cast<char*>(sb.mapped) + sizeof(packed.header), packed.data.data(),
              packed.data.size() * sizeof(float));
  const Result<bool> up = submit_upload(m, "light table upload", [&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, 0, bytes};
    vkCmdCopyBuffer(cmd, sb.buffer, dt->buffer.buffer, 1, &region);
    auto bb = vk_struct<VkBufferMemoryBarrier2>(VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2);
    bb.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
    bb.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
    bb.dstStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    bb.dstAccessMask = VK_ACCESS_2_SHADER_STORAGE_READ_BIT;
    bb.srcQueueFamilyIndex = bb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    bb.buffer = dt->buffer.buffer;
    bb.offset = 0;
    bb.size = VK_WHOLE_SIZE;
    auto di = vk_struct<VkDependencyInfo>(VK_STRUCTURE_TYPE_DEPENDENCY_INFO);
    di.bufferMemoryBarrierCount = 1;
    di.pBufferMemoryBarriers = &bb;
    vkCmdPipelineBarrier2(cmd, &di);
  });
  if (!up) return up.error();
  return dt;
}

}  // namespace media::vk
