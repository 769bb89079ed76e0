// SPDX-License-Identifier: Apache-2.0
// The context's upload path (create_medium, create_light_table): staging buffers copied into
// device images and buffers by one-time command buffers of the context's transient pool, submitted
// to ContextCreateInfo::upload_queue and waited for.
#ifndef POLYVOL_VULKAN_UPLOADS_H
#define POLYVOL_VULKAN_UPLOADS_H

#include <vector>

#include "vk_util.h"

namespace media::vk {

class Uploads {
 public:
  // `queue` may be VK_NULL_HANDLE (then nothing may be uploaded: the callers check first).
  static Result<Uploads> create(VkPhysicalDevice pd, VkDevice dev, uint32_t queue_family, VkQueue queue);

  // An RGBA32F 2D-array image of `layers` nx × nz layers holding `texels`, sampled-read-only
  // (SHADER_READ_ONLY_OPTIMAL) when this returns.
  Result<OwnedImage> rgba32f_array(uint32_t nx, uint32_t nz, uint32_t layers, const std::vector<float>& texels,
                                   const char* what);
  // A device-local storage buffer holding `head` then `tail`, readable by any shader stage
  // (`buffer_what` names it in an out-of-memory message, `what` names the upload).
  Result<OwnedBuffer> storage_buffer(const void* head, VkDeviceSize head_bytes, const void* tail,
                                     VkDeviceSize tail_bytes, const char* buffer_what, const char* what);

 private:
  // A host-visible transfer source holding `bytes`.
  Result<OwnedBuffer> staging(VkDeviceSize bytes);
  // Records `record` into a one-time command buffer, submits it, waits, and frees it (whatever
  // happens; the caller's staging buffer outlives it).
  template <class Record>
  Result<void> submit(const char* what, Record&& record);

  VkPhysicalDevice pd_ = VK_NULL_HANDLE;
  VkDevice dev_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  OwnedCommandPool pool_;
};

}  // namespace media::vk

#endif  // POLYVOL_VULKAN_UPLOADS_H
