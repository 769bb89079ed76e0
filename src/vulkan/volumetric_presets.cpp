// media::vk::quality_preset (media/vulkan/volumetric.h): named RenderSettings.
#include <string>

#include "media/vulkan/volumetric.h"

namespace media::vk {

Result<RenderSettings> quality_preset(std::string_view name) {
  RenderSettings s;
  if (name == "low") {
    s.internal_scale = 4;
    s.mesh_divisor = 4;
  } else if (name == "medium") {
    s.internal_scale = 2;
    s.mesh_divisor = 2;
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
