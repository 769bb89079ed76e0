// SPDX-License-Identifier: Apache-2.0
// polyvol::vulkan from an installed polyvol: a quality preset (no device needed to link or run).
#include <media/vulkan/volumetric.h>

#include <cstdio>

int main() {
  const auto settings = media::vk::quality_preset("medium");
  const auto unknown = media::vk::quality_preset("no-such-preset");
  std::printf("preset medium: %s, unknown refused: %s\n", settings ? "ok" : "missing", unknown ? "no" : "yes");
  return (settings && !unknown) ? 0 : 1;
}
