# SPDX-License-Identifier: Apache-2.0
# Link setup of the GPU benchmarks (bench/gpu_*_bench.cpp; built only with POLYVOL_VULKAN).
if(NOT TARGET gpu_kernels_bench)
  return()
endif()
if(NOT TARGET polyvol::vk_headless)
  # Without the Vulkan layer the GPU benchmark cannot build: drop it from the default build.
  set_target_properties(gpu_kernels_bench PROPERTIES EXCLUDE_FROM_ALL ON)
  return()
endif()
include(${PROJECT_SOURCE_DIR}/cmake/EmbedSpirv.cmake)
polyvol_embed_spirv(gpu_kernels_bench gpu_kernels_bench_shaders.h
                    SHADERS ${PROJECT_SOURCE_DIR}/tests/gpu/bench_kernels.comp ${PROJECT_SOURCE_DIR}/tests/gpu/point.comp)
target_link_libraries(gpu_kernels_bench PRIVATE polyvol::vk_headless)
