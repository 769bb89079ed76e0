// SPDX-License-Identifier: Apache-2.0
// Headless Vulkan device for tests, benchmarks and tools (not part of the engine-facing API:
// an engine brings its own device; see include/media/vulkan/).
//
// create_headless_device() makes an instance and a device on any Vulkan 1.3 implementation
// (a real GPU when present, Mesa's lavapipe otherwise), with one queue family that supports
// graphics + compute.  With validation on, VK_LAYER_KHRONOS_validation is enabled (a missing
// layer is an error, never a silent skip) and a debug messenger counts and records every
// validation message of severity warning or error: tests assert validation_messages() is empty.
// maintenance4 is enabled when the device offers it (glslc --target-env=vulkan1.3 SPIR-V needs
// it); polyvol's embedded SPIR-V targets Vulkan 1.2 so it runs either way.
#ifndef POLYVOL_VULKAN_HEADLESS_H
#define POLYVOL_VULKAN_HEADLESS_H

#include <vulkan/vulkan.h>

#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "media/errors.h"
#include "vk_util.h"  // to_string(VkResult), vulkan_error

namespace media::vk {

// Marks every Vulkan driver (ICD) and layer library loaded into the process RTLD_NODELETE, so
// the loader's dlclose() at vkDestroyInstance no longer unmaps them.  Lets LeakSanitizer name
// the driver's own leftovers (lavapipe and its LLVM JIT keep allocations to process exit; the
// sanitizer tree suppresses those by library, scripts/sanitizers/lsan-mesa.supp) instead of
// reporting them from an "<unknown module>"; also spares a process that makes many devices the
// driver reload.  Loads nothing (RTLD_NOLOAD).  HeadlessDevice::create calls it; callers with
// their own instance (tests/vulkan_caller.h) call it after vkCreateDevice.  Returns how many
// libraries it pinned.
int keep_vulkan_libraries_resident();

struct HeadlessOptions {
  bool validation = true;           // enable VK_LAYER_KHRONOS_validation + debug messenger
  bool prefer_discrete_gpu = true;  // pick a discrete/integrated GPU over a CPU device
  std::string device_name;          // if non-empty: pick the first device whose name contains it
  // The POLYVOL_VK_DEVICE environment variable, when set, overrides device_name.
};

// Owns the instance, the messenger and the device; destroyed in the right order by the destructor.
// Move-only.  All members are plain handles for the caller's use.
class HeadlessDevice {
 public:
  static Result<std::unique_ptr<HeadlessDevice>> create(const HeadlessOptions& options = {});
  ~HeadlessDevice();
  HeadlessDevice(const HeadlessDevice&) = delete;
  HeadlessDevice& operator=(const HeadlessDevice&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physical_device() const { return physical_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t queue_family() const { return queue_family_; }
  const VkPhysicalDeviceProperties& properties() const { return props_; }
  bool maintenance4_enabled() const { return maintenance4_; }
  // The feature chain the device was created with (VkPhysicalDeviceFeatures2 → Vulkan13Features):
  // depthClamp, dualSrcBlend, independentBlend, dynamicRendering, synchronization2 and
  // maintenance4 are enabled whenever the device offers them.  Pass it to
  // media::vk::ContextCreateInfo::enabled_features.
  const VkPhysicalDeviceFeatures2& enabled_features() const { return enabled2_; }
  std::string device_name() const { return props_.deviceName; }
  // VkPhysicalDeviceLimits::subTexelPrecisionBits: the fixed-point bits of sub-texel position
  // the device's bilinear filter weights are guaranteed (≥ 4 by the spec; docs/gpu.md).
  uint32_t subtexel_precision_bits() const { return props_.limits.subTexelPrecisionBits; }
  // Every physical device's name and Vulkan version, as seen by the instance (for messages).
  const std::vector<std::string>& available_devices() const { return available_; }

  // Validation messages (warning or error severity) received so far; thread-safe.
  std::vector<std::string> validation_messages() const;
  void clear_validation_messages();

  // Convenience: record with `record`, submit to queue(), wait for completion (fence).
  // Returns an Error on any Vulkan failure.
  template <class F>
  Result<void> submit_and_wait(F&& record);

  // Memory-type index for the given type bits and property flags, or UINT32_MAX.
  uint32_t find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags flags) const;

 private:
  HeadlessDevice() = default;
  Result<void> submit_and_wait_impl(void (*fn)(VkCommandBuffer, void*), void* ctx);

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties props_{};
  bool maintenance4_ = false;
  VkPhysicalDeviceFeatures2 enabled2_{};
  VkPhysicalDeviceVulkan13Features enabled13_{};
  std::vector<std::string> available_;
  struct Log;
  std::unique_ptr<Log> log_;
};

template <class F>
Result<void> HeadlessDevice::submit_and_wait(F&& record) {
  auto thunk = [](VkCommandBuffer cb, void* ctx) { (*static_cast<std::remove_reference_t<F>*>(ctx))(cb); };
  return submit_and_wait_impl(thunk, &record);
}

}  // namespace media::vk

#endif  // POLYVOL_VULKAN_HEADLESS_H
