// SPDX-License-Identifier: Apache-2.0
// The kernel headers embedded at build time (embed_kernels.cmake generates the definitions).
#ifndef POLYVOL_SRC_SHADERGEN_EMBEDDED_KERNELS_H
#define POLYVOL_SRC_SHADERGEN_EMBEDDED_KERNELS_H

#include <cstddef>
#include <string_view>

#include "media/shadergen/shadergen.h"

namespace media::shadergen::detail {

extern const KernelSource embedded_kernels[];  // sorted by file name
extern const std::size_t embedded_kernel_count;

}  // namespace media::shadergen::detail

#endif
