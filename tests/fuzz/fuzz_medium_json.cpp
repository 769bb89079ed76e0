// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the medium JSON reader (include/media/io/medium_json.h) on arbitrary text.
// Contract checked: medium_from_json either returns a Medium or throws media::ValidationError
// (any other exception escapes and fails the run); an accepted medium writes back to JSON that
// reads to the same medium (to_json ∘ medium_from_json is the identity on its own output).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "media/io/medium_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  media::Medium m;
  try {
    m = media::medium_from_json(text);
  } catch (const media::ValidationError& e) {
    if (std::string_view(e.what()).empty()) std::abort();
    return 0;
  }
  const std::string once = media::to_json(m);
  media::Medium again;
  try {
    again = media::medium_from_json(once);
  } catch (const media::ValidationError&) {
    std::abort();  // our own output must read back
  }
  if (media::to_json(again) != once) std::abort();
  return 0;
}
