// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the LUT file loader (media/lut/lut_file.h) on arbitrary bytes.
// Contract checked: load_lut_from_memory never crashes, hangs, leaks or throws, and whatever it
// accepts is a consistent table (sizes within the documented limits, finite texels, one channel
// per phase term); every rejection carries a one-line message naming the input.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "media/lut/lut_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto r = media::load_lut_from_memory(bytes, "fuzz.exr");
  if (!r) {
    const std::string& m = r.error().message;
    if (m.rfind("fuzz.exr: ", 0) != 0 || m.find('\n') != std::string::npos) {
      std::fprintf(stderr, "fuzz_lut_file: message breaks the contract: [%s]\n", m.c_str());
      std::abort();
    }
    return 0;
  }
  const media::MediumLut& lut = r.value().lut;
  if (lut.nx() < 8 || lut.nx() > media::lut_file_max_size || lut.nz() < 8 || lut.nz() > media::lut_file_max_size ||
      (lut.layers() != 1 && lut.layers() != 3) || lut.channels() < 1 || lut.channels() > media::lut_file_max_terms) {
    std::abort();
  }
  if (lut.data().size() != std::size_t(lut.nx()) * std::size_t(lut.nz()) * std::size_t(lut.layers()) *
                               std::size_t(lut.channels())) {
    std::abort();
  }
  for (float v : lut.data()) {
    if (!std::isfinite(v)) std::abort();
  }
  const media::LutFileInfo& info = r.value().info;
  if (!(info.error_bound >= 0.0) || !std::isfinite(info.error_bound) || info.error_samples < 0) std::abort();
  return 0;
}
