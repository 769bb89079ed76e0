// Resource hygiene of the Vulkan layer (issue 9): creating and destroying a VolumetricContext (with
// an uploaded medium) 100 times on one device leaks nothing.
//
// How a leak would show: every context owns device memory (the accumulation target, its
// depth-stencil, uniform and vertex buffers, the LUT image: ≥ 0.5 MB here); on lavapipe device
// memory is host memory, so a context that fails to free it grows the process's resident set
// by ≥ 50 MB over 100 cycles.  The bar, 8 MB, leaves room for allocator caches and the
// validation layer's bookkeeping: measured growth after the warm-up is +3.5 MB (~35 KB per
// cycle, an order of magnitude below one context's device memory; whether it is the layer's or
// the driver's caches is not yet pinned down).  Host-side leaks of the library are
// LeakSanitizer's job in `make sanitize`.  Validation must stay silent
// (object lifetimes, destroy order).
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "headless.h"
#include "media/point_lut.h"
#include "media/vulkan/volumetric.h"

namespace media {
namespace {

long resident_kib() {
  std::ifstream f("/proc/self/status");
  std::string key;
  while (f >> key) {
    if (key == "VmRSS:") {
      long v = 0;
      f >> v;
      return v;
    }
    std::getline(f, key);
  }
  return -1;
}

TEST(VulkanLifecycle, HundredContextsLeakNothing) {
  auto dev_r = vk::HeadlessDevice::create();
  ASSERT_TRUE(dev_r.ok()) << dev_r.error().message;
  std::unique_ptr<vk::HeadlessDevice> dev = std::move(dev_r).value();
  LutOptions o;
  o.nx = 64;
  o.nz = 16;
  o.spot_layers = false;
  const MediumLut lut = MediumLut::build(Medium({{PhaseFunction::henyey_greenstein(0.37), Rgb(0.01, 0.02, 0.03)}},
                                                Rgb(0.001)),
                                         o);
  vk::ContextCreateInfo ci;
  ci.physical_device = dev->physical_device();
  ci.device = dev->device();
  ci.queue_family = dev->queue_family();
  ci.upload_queue = dev->queue();
  ci.max_extent = VkExtent2D{128, 72};
  ci.enabled_features = &dev->enabled_features();
  auto cycle = [&]() {
    auto ctx = vk::VolumetricContext::create(ci);
    ASSERT_TRUE(ctx.ok()) << ctx.error().message;
    auto dm = ctx.value()->create_medium(lut);
    ASSERT_TRUE(dm.ok()) << dm.error().message;
  };
  for (int i = 0; i < 5; ++i) cycle();  // warm-up: driver and allocator caches
  vkDeviceWaitIdle(dev->device());
  const long before = resident_kib();
  for (int i = 0; i < 100; ++i) cycle();
  vkDeviceWaitIdle(dev->device());
  const long after = resident_kib();
  std::printf("[vulkan] 100 context create/destroy cycles: resident set %ld -> %ld KiB (%+ld KiB)\n", before, after,
              after - before);
  ASSERT_GT(before, 0);
  EXPECT_LT(after - before, 8 * 1024);
  const std::vector<std::string> msgs = dev->validation_messages();
  EXPECT_TRUE(msgs.empty()) << msgs.size() << " validation message(s), first: " << (msgs.empty() ? "" : msgs.front());
}

}  // namespace
}  // namespace media
