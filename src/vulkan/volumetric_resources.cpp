// SPDX-License-Identifier: Apache-2.0
// VolumetricContext's handles (media: uploaded through uploads.h or baked by medium_bake_pass.h,
// and swapped by update_medium; light tables: uploaded) and per-frame
// allocation: index meshes, descriptor sets, the vertex arena (see volumetric_impl.h).
#include "volumetric_impl.h"

#include <cstring>

#include "media/gpu_medium.h"
#include "media/tables/point_light_table.h"  // PointLightTable (create_light_table)
#include "media/tables/medium_lut.h"    // MediumLut (create_medium)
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

// The medium-without-terms form: its constants and one zero texel, ready at once (no bake).
Result<std::unique_ptr<MediumBake>> absorber_form(VolumetricContext::Impl& m, const Medium& medium) {
  // The neutral table shape: one zero texel keeps the frame's descriptor set complete
  // (render_volume draws nothing for this medium, so no shader reads it).
  const Result<gpu::GpuMedium> gm = gpu_medium_from(medium, GpuTableShape{}, MEDIA_GPU_LUT_MANUAL_BILINEAR, "medium");
  if (!gm) return gm.error();
  auto b = std::make_unique<MediumBake>();
  b->medium = medium;
  Result<OwnedBuffer> ub = medium_ubo(m.info.physical_device, m.dev(), gm.value());
  if (!ub) return ub.error();
  b->ubo = std::move(ub).value();
  Result<OwnedImage> im = m.uploads.rgba32f_array(1, 1, 1, std::vector<float>(4, 0.0f), "LUT upload");
  if (!im) return im.error();
  b->table = std::move(im).value();
  return b;
}

// The medium's device form: absorber_form, or the bake submitted (not waited for).
Result<std::unique_ptr<MediumBake>> device_form(VolumetricContext::Impl& m, const Medium& medium,
                                                const LutOptions& options) {
  if (!m.info.upload_queue) return invalid("info.upload_queue", "is VK_NULL_HANDLE (create_medium needs it)");
  if (medium.terms().empty()) return absorber_form(m, medium);
  if (!m.bake) {
    Result<std::unique_ptr<MediumBakePass>> p =
        MediumBakePass::create(m.info.physical_device, m.dev(), m.info.queue_family, m.info.upload_queue);
    if (!p) return p.error();
    m.bake = std::move(p).value();
  }
  return m.bake->submit(medium, options);
}

// Moves a finished bake's table and constants into `dm` (its old ones, if any, to `old`).
void adopt(DeviceMedium& dm, MediumBake& b, RetiredMedium* old) {
  if (old) {
    old->lut = std::move(dm.lut);
    old->ubo = std::move(dm.ubo);
  }
  dm.medium = b.medium;
  dm.table_layers = b.table_layers;
  dm.lut = std::move(b.table);
  dm.ubo = std::move(b.ubo);
}

}  // namespace

Result<std::shared_ptr<DeviceMedium>> VolumetricContext::create_medium(const Medium& medium) {
  return create_medium(medium, LutOptions{});
}

Result<std::shared_ptr<DeviceMedium>> VolumetricContext::create_medium(const Medium& medium,
                                                                       const LutOptions& options) {
  Impl& m = *impl_;
  Result<std::unique_ptr<MediumBake>> b = device_form(m, medium, options);
  if (!b) return b.error();
  if (Result<void> w = b.value()->wait(); !w) return w.error();  // a creation path: it may wait
  auto dm = std::make_shared<DeviceMedium>();
  dm->context = &m;
  adopt(*dm, *b.value(), nullptr);
  m.media.add(dm);
  return dm;
}

Result<void> VolumetricContext::update_medium(const std::shared_ptr<DeviceMedium>& handle, const Medium& medium) {
  return update_medium(handle, medium, LutOptions{});
}

Result<void> VolumetricContext::update_medium(const std::shared_ptr<DeviceMedium>& handle, const Medium& medium,
                                              const LutOptions& options) {
  Impl& m = *impl_;
  if (!handle) return invalid("handle", "is null");
  if (!handle->context) return invalid("handle", "was released: the VolumetricContext that created it has been destroyed");
  if (handle->context != &m) return invalid("handle", "was created by another VolumetricContext");
  Result<std::unique_ptr<MediumBake>> b = device_form(m, medium, options);
  if (!b) return b.error();
  if (handle->pending) {  // superseded: freed once its fence signals (no wait here)
    RetiredMedium r;
    r.free_at = m.frame_counter;
    r.bake = std::move(handle->pending);
    m.retired.push_back(std::move(r));
  }
  handle->pending = std::move(b).value();
  return {};
}

Result<void> VolumetricContext::Impl::swap_ready_medium(DeviceMedium& dm) {
  // Frame F = frame_counter is beginning: frame F − frames_in_flight has completed (its slot
  // comes round now), so every retired entry with free_at ≤ F may go, once its bake is done.
  for (std::size_t i = 0; i < retired.size();) {
    bool done = retired[i].free_at <= frame_counter;
    if (done && retired[i].bake) {
      Result<bool> d = retired[i].bake->done();
      if (!d) return d.error();
      done = d.value();
    }
    if (done) {
      retired.erase(retired.begin() + std::ptrdiff_t(i));
    } else {
      ++i;
    }
  }
  if (!dm.pending) return {};
  Result<bool> d = dm.pending->done();
  if (!d) return d.error();
  if (!d.value()) return {};  // still baking: this frame keeps the current table
  // The frames before this one (the last is F − 1) may read the old table until F − 1 has
  // completed, which the frame F − 1 + frames_in_flight's begin knows.
  RetiredMedium old;
  old.free_at = frame_counter + info.frames_in_flight - 1;
  adopt(dm, *dm.pending, &old);
  dm.pending.reset();  // done: nothing to wait for
  retired.push_back(std::move(old));
  return {};
}

Result<std::shared_ptr<DeviceMedium>> VolumetricContext::create_medium(const MediumLut& lut) {
  Impl& m = *impl_;
  if (!m.info.upload_queue) return invalid("info.upload_queue", "is VK_NULL_HANDLE (create_medium needs it)");
  const Medium& med = lut.medium();
  if (med.terms().empty()) return create_medium(med);
  const Result<gpu::GpuMedium> gm =
      gpu_medium_from(med, gpu_table_shape(lut), MEDIA_GPU_LUT_MANUAL_BILINEAR, "lut.medium");
  if (!gm) return gm.error();
  auto dm = std::make_shared<DeviceMedium>();
  dm->context = &m;
  dm->medium = med;
  dm->table_layers = lut.layers();
  Result<OwnedBuffer> ub = medium_ubo(m.info.physical_device, m.dev(), gm.value());
  if (!ub) return ub.error();
  dm->ubo = std::move(ub).value();

  // The table as RGBA32F array layers (MediumLut::pack_rgba: layer L·groups + i/4, component i%4).
  Result<OwnedImage> im = m.uploads.rgba32f_array(uint32_t(lut.nx()), uint32_t(lut.nz()),
                                                  uint32_t(lut.rgba_array_layers()), lut.pack_rgba(), "LUT upload");
  if (!im) return im.error();
  dm->lut = std::move(im).value();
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
