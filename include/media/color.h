// SPDX-License-Identifier: Apache-2.0
// Linear RGB triples.  Every coefficient in polyvol is per channel (docs/design.md §3).
#ifndef MEDIA_COLOR_H
#define MEDIA_COLOR_H

#include <glm/vec3.hpp>

namespace media {
// Linear RGB in double; .r .g .b (or [0..2]).  GPU-facing code converts to float at the edge.
using Rgb = glm::dvec3;
// Rec. 709 / sRGB-primaries luminance weights (ITU-R BT.709).
inline double luminance(const Rgb& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }
}  // namespace media

#endif  // MEDIA_COLOR_H
