// SPDX-License-Identifier: Apache-2.0
// media::vk::quality_preset (media/vulkan/volumetric.h): named RenderSettings.
#include <string>

#include "media/vulkan/volumetric.h"

namespace media::vk {

Result<RenderSettings> quality_preset(std::string_view name) {
  RenderSettings s;
  // No preset coarsens the mesh: mesh_divisor takes the farthest occluder under each coarse vertex,
  // which widens openings by up to mesh_divisor texels — measured on dusty-room (128 × 72, 256²
  // shadow map): low with mesh ÷ 4 15.4 dB, ÷ 2 19.0 dB; medium with ÷ 2 41.1 dB, ÷ 1 46.4 dB.
  // It stays a knob for large shadow maps.
  if (name == "low") {
    s.internal_scale = 4;
  } else if (name == "medium") {
    s.internal_scale = 2;
  } else if (name == "high") {
    s.internal_scale = 2;
    s.temporal = true;
  } else if (name == "ultra") {
    s.msaa_samples = 4;
  } else {
    return Error{ErrorCode::invalid_data,
                 "preset: unknown quality preset '" + std::string(name) + "' (low, medium, high, ultra)"};
  }
  return s;
}

}  // namespace media::vk
