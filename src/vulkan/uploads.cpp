// SPDX-License-Identifier: Apache-2.0
// The context's upload path (uploads.h).
#include "uploads.h"

#include <cstring>
#include <string>

namespace media::vk {

Result<Uploads> Uploads::create(VkPhysicalDevice pd, VkDevice dev, uint32_t queue_family, VkQueue queue) {
  Uploads u;
  u.pd_ = pd;
  u.dev_ = dev;
  u.queue_ = queue;
  auto cpi = vk_struct<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
  cpi.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  cpi.queueFamilyIndex = queue_family;
  VkCommandPool pool = VK_NULL_HANDLE;
  POLYVOL_VK_CHECK(vkCreateCommandPool(dev, &cpi, nullptr, &pool));
  u.pool_ = OwnedCommandPool(dev, pool);
  return u;
}

template <class Record>
Result<void> Uploads::submit(const char* what, Record&& record) {
  Result<VkCommandBuffer> allocated = allocate_command_buffer(dev_, pool_.get());
  if (!allocated) return allocated.error();
  const VkCommandBuffer cmd = allocated.value();
  auto bi = vk_struct<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  vkBeginCommandBuffer(cmd, &bi);
  record(cmd);
  vkEndCommandBuffer(cmd);
  auto fi = vk_struct<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
  VkFence fence;
  vkCreateFence(dev_, &fi, nullptr, &fence);
  auto sub = vk_struct<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO);
  sub.commandBufferCount = 1;
  sub.pCommandBuffers = &cmd;
  VkResult r = vkQueueSubmit(queue_, 1, &sub, fence);
  if (r == VK_SUCCESS) r = vkWaitForFences(dev_, 1, &fence, VK_TRUE, UINT64_MAX);
  vkDestroyFence(dev_, fence, nullptr);
  vkFreeCommandBuffers(dev_, pool_.get(), 1, &cmd);
  if (r != VK_SUCCESS) return vulkan_error(std::string("vkQueueSubmit/vkWaitForFences (") + what + ")", r);
  return {};
}

Result<OwnedBuffer> Uploads::staging(VkDeviceSize bytes) {
  return OwnedBuffer::host(pd_, dev_, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
}

Result<OwnedImage> Uploads::rgba32f_array(uint32_t nx, uint32_t nz, uint32_t layers, const std::vector<float>& texels,
                                          const char* what) {
  ImageSpec spec;
  spec.format = VK_FORMAT_R32G32B32A32_SFLOAT;
  spec.extent = {nx, nz};
  spec.layers = layers;
  spec.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  spec.view_type = VK_IMAGE_VIEW_TYPE_2D_ARRAY;  // even for one layer (the shader's sampler2DArray)
  Result<OwnedImage> im = OwnedImage::create(pd_, dev_, spec);
  if (!im) return im.error();
  OwnedImage image = std::move(im).value();
  Result<OwnedBuffer> staged = staging(texels.size() * sizeof(float));
  if (!staged) return staged.error();
  const OwnedBuffer sb = std::move(staged).value();
  std::memcpy(sb.mapped, texels.data(), texels.size() * sizeof(float));
  Result<void> up = submit(what, [&](VkCommandBuffer cmd) {
    image_barrier(cmd, image.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_COPY_BIT,
                  VK_ACCESS_2_TRANSFER_WRITE_BIT);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, layers};
    region.imageExtent = {nx, nz, 1};
    vkCmdCopyBufferToImage(cmd, sb.buffer, image.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    image_barrier(cmd, image.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  });
  if (!up) return up.error();
  return image;
}

Result<OwnedBuffer> Uploads::storage_buffer(const void* head, VkDeviceSize head_bytes, const void* tail,
                                            VkDeviceSize tail_bytes, const char* buffer_what,
                                            const char* what) {
  const VkDeviceSize bytes = head_bytes + tail_bytes;
  Result<OwnedBuffer> b = OwnedBuffer::device_local(
      pd_, dev_, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, buffer_what);
  if (!b) return b.error();
  OwnedBuffer buffer = std::move(b).value();
  Result<OwnedBuffer> staged = staging(bytes);
  if (!staged) return staged.error();
  const OwnedBuffer sb = std::move(staged).value();
  std::memcpy(sb.mapped, head, head_bytes);
  std::memcpy(static_cast<char*>(sb.mapped) + head_bytes, tail, tail_bytes);
  Result<void> up = submit(what, [&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, 0, bytes};
    vkCmdCopyBuffer(cmd, sb.buffer, buffer.buffer, 1, &region);
    buffer_barrier(cmd, buffer.buffer, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
  });
  if (!up) return up.error();
  return buffer;
}

}  // namespace media::vk
