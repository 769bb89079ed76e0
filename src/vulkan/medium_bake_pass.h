// SPDX-License-Identifier: Apache-2.0
// The device bake of a medium-only table (VolumetricContext::create_medium / update_medium of a
// Medium): one compute dispatch of shaders/medium_bake.comp (kernels/point_tail.h, one texel per
// invocation) into a new RGBA32F 2D-array image of create_medium(MediumLut)'s layout
// (MediumLut::pack_rgba), submitted to the context's upload queue with a fence of its own.
//
// Resources: the pass owns the pipeline and its layouts; each MediumBake owns what its bake
// reads and writes (the table image, the medium's constants, the column map, a descriptor pool,
// a command pool and the fence) and, once done(), hands the table and the constants over.  A
// MediumBake destroyed before its fence signalled waits for it first (the device must not write
// freed memory); the pass must outlive its bakes (the pipeline runs with them): the context
// destroys its bakes (through its handles' release) before its passes.
#ifndef POLYVOL_VULKAN_MEDIUM_BAKE_PASS_H
#define POLYVOL_VULKAN_MEDIUM_BAKE_PASS_H

#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>

#include "media/errors.h"
#include "media/gpu_structs.h"
#include "media/tables/medium_lut.h"
#include "vk_util.h"

namespace media::vk {

namespace destroy {
inline void fence(VkDevice d, VkFence h) { vkDestroyFence(d, h, nullptr); }
}  // namespace destroy
using OwnedFence = DeviceHandle<VkFence, destroy::fence>;

// One bake in flight or done.
class MediumBake {
 public:
  ~MediumBake();
  MediumBake() = default;
  MediumBake(const MediumBake&) = delete;
  MediumBake& operator=(const MediumBake&) = delete;

  // Whether the device has finished (vkGetFenceStatus: no wait; true without a fence, for a form
  // made on the host).  An error (device lost) is returned as such.
  Result<bool> done() const;
  // Waits for the bake (creation paths only: create_medium).
  Result<void> wait() const;

  Medium medium;           // what was baked
  int table_layers = 1;    // 1 or 3
  OwnedImage table;        // SHADER_READ_ONLY_OPTIMAL once done()
  OwnedBuffer ubo;         // the GpuMedium of the frames (host-visible)
  // The bake's own inputs and recording state (freed with it).
  OwnedBuffer columns;
  OwnedDescriptorPool pool;
  OwnedCommandPool commands;
  OwnedFence fence;        // null: nothing was submitted
};

// A medium's constants as the frames read them: a host-visible uniform buffer holding `g`.
Result<OwnedBuffer> medium_ubo(VkPhysicalDevice pd, VkDevice dev, const gpu::GpuMedium& g);

class MediumBakePass {
 public:
  static Result<std::unique_ptr<MediumBakePass>> create(VkPhysicalDevice pd, VkDevice dev, uint32_t queue_family,
                                                        VkQueue queue);
  ~MediumBakePass();
  MediumBakePass(const MediumBakePass&) = delete;
  MediumBakePass& operator=(const MediumBakePass&) = delete;

  // Checks the medium and options (MediumLut::check_build's limits: invalid_data naming
  // "lut.nx", "lut.size", …; gpu_medium_from's: unsupported naming "medium.terms[i].phase" for a
  // type without a GPU form, or more than MEDIA_GPU_MAX_TERMS terms) and submits the bake; it
  // returns at once (MediumBake::done() tells when the table is written).  `medium` has terms.
  Result<std::unique_ptr<MediumBake>> submit(const Medium& medium, const LutOptions& options);

  struct Impl;

 private:
  explicit MediumBakePass(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace media::vk

#endif  // POLYVOL_VULKAN_MEDIUM_BAKE_PASS_H
