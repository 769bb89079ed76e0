// SPDX-License-Identifier: Apache-2.0
// VolumetricContext's handles (media, light tables: uploaded through uploads.h) and per-frame
// allocation: index meshes, descriptor sets, the vertex arena (see volumetric_impl.h).
#include "volumetric_impl.h"

#include <cstring>

#include "media/gpu_medium.h"
#include "media/light_table.h"  // PointLightTable (create_light_table)
#include "media/point_lut.h"    // MediumLut (create_medium)
#include "volume_mesh.h"

namespace media::vk {

Result<VkDescriptorSet> VolumetricContext::Impl::alloc_set(VkDescriptorSetLayout layout) {
  return allocate_set(dev(), slots[slot].pool.get(), layout);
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

namespace {

// A DeviceMedium's table image (RGBA32F, `layers` 2D-array layers of nx × nz) uploaded through
// info.upload_queue.
Result<void> upload_medium_table(VolumetricContext::Impl& m, DeviceMedium& dm, uint32_t nx, uint32_t nz,
                                 uint32_t layers, const std::vector<float>& texels) {
  Result<OwnedImage> im = m.uploads.rgba32f_array(nx, nz, layers, texels, "LUT upload");
  if (!im) return im.error();
  dm.lut = std::move(im).value();
  return {};
}

}  // namespace

Result<std::shared_ptr<DeviceMedium>> VolumetricContext::create_medium(const Medium& medium) {
  Impl& m = *impl_;
  if (!m.info.upload_queue) return invalid("info.upload_queue", "is VK_NULL_HANDLE (create_medium needs it)");
  if (!medium.terms().empty()) {
    return invalid("medium.terms", std::to_string(medium.terms().size()) +
                                       " phase terms: a scattering medium needs its table (create_medium(MediumLut))");
  }
  // The neutral table shape: one zero texel is uploaded below.
  const Result<gpu::GpuMedium> gm = gpu_medium_from(medium, GpuTableShape{}, MEDIA_GPU_LUT_MANUAL_BILINEAR, "medium");
  if (!gm) return gm.error();
  const gpu::GpuMedium& g = gm.value();
  auto dm = std::make_shared<DeviceMedium>();
  dm->context = &m;
  dm->medium = medium;
  Result<OwnedBuffer> ub = OwnedBuffer::host(m.info.physical_device, m.dev(), sizeof(g), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  if (!ub) return ub.error();
  dm->ubo = std::move(ub).value();
  std::memcpy(dm->ubo.mapped, &g, sizeof(g));
  // No table: one zero texel keeps the frame's descriptor set complete (render_volume draws
  // nothing for this medium, so no shader reads it).
  if (Result<void> up = upload_medium_table(m, *dm, 1, 1, 1, std::vector<float>(4, 0.0f)); !up) return up.error();
  m.media.add(dm);
  return dm;
}

Result<std::shared_ptr<DeviceMedium>> VolumetricContext::create_medium(const MediumLut& lut) {
  Impl& m = *impl_;
  if (!m.info.upload_queue) return invalid("info.upload_queue", "is VK_NULL_HANDLE (create_medium needs it)");
  const Medium& med = lut.medium();
  if (med.terms().empty()) return create_medium(med);
  const Result<gpu::GpuMedium> gm =
      gpu_medium_from(med, gpu_table_shape(lut), MEDIA_GPU_LUT_MANUAL_BILINEAR, "lut.medium");
  if (!gm) return gm.error();
  const gpu::GpuMedium& g = gm.value();
  auto dm = std::make_shared<DeviceMedium>();
  dm->context = &m;
  dm->medium = med;
  dm->table_layers = lut.layers();
  Result<OwnedBuffer> ub = OwnedBuffer::host(m.info.physical_device, m.dev(), sizeof(g), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  if (!ub) return ub.error();
  dm->ubo = std::move(ub).value();
  std::memcpy(dm->ubo.mapped, &g, sizeof(g));

  // The table as RGBA32F array layers (MediumLut::pack_rgba: layer L·groups + i/4, component i%4).
  const Result<void> up = upload_medium_table(m, *dm, uint32_t(lut.nx()), uint32_t(lut.nz()),
                                              uint32_t(lut.rgba_array_layers()), lut.pack_rgba());
  if (!up) return up.error();
  m.media.add(dm);
  return dm;
}

Result<std::shared_ptr<DeviceLightTable>> VolumetricContext::create_light_table(const PointLightTable& table) {
  Impl& m = *impl_;
  if (!m.info.upload_queue) return invalid("info.upload_queue", "is VK_NULL_HANDLE (create_light_table needs it)");
  const PointLightTable::GpuPacked packed = table.pack_gpu();
  auto dt = std::make_shared<DeviceLightTable>();
  dt->context = &m;
  dt->attenuation = table.attenuation();
  dt->range = table.range();
  dt->medium = table.medium();
  // Device-local storage buffer, filled from a staging buffer.
  Result<OwnedBuffer> b = m.uploads.storage_buffer(&packed.header, sizeof(packed.header), packed.data.data(),
                                                   packed.data.size() * sizeof(float), "a light table",
                                                   "light table upload");
  if (!b) return b.error();
  dt->buffer = std::move(b).value();
  m.light_tables.add(dt);
  return dt;
}

}  // namespace media::vk
