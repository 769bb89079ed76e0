# SPDX-License-Identifier: Apache-2.0
# The GPU-vs-CPU tests (gpu_*_test.cpp; built only with POLYVOL_VULKAN): the shared GLSL kernels
# in compute shaders on a validated headless device against the C++ kernels, one ctest test per
# file.  Each test gets polyvol::vk_headless, support/gpu_test_util.h, and its compute shaders
# from this folder embedded as SPIR-V (cmake/EmbedSpirv.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/EmbedSpirv.cmake)
foreach(test IN ITEMS gpu_device_test gpu_phase_test gpu_directional_test gpu_cone_test gpu_point_test
                      gpu_light_table_test gpu_spot_test gpu_khr_test)
  polyvol_gtest(${test} ONE_PROCESS)
endforeach()

set(polyvol_gpu_test_shaders
  gpu_phase_test       phase.comp
  gpu_directional_test directional.comp
  gpu_cone_test        cone.comp
  gpu_point_test       point.comp
  gpu_light_table_test light_table.comp
  gpu_device_test      phase.comp)
list(LENGTH polyvol_gpu_test_shaders n)
math(EXPR n "${n} / 2 - 1")
foreach(i RANGE ${n})
  math(EXPR a "2 * ${i}")
  math(EXPR b "2 * ${i} + 1")
  list(GET polyvol_gpu_test_shaders ${a} test)
  list(GET polyvol_gpu_test_shaders ${b} shader)
  if(TARGET ${test})
    polyvol_embed_spirv(${test} ${test}_shaders.h SHADERS ${CMAKE_CURRENT_SOURCE_DIR}/${shader})
  endif()
endforeach()

foreach(test IN ITEMS gpu_device_test gpu_phase_test gpu_directional_test gpu_cone_test gpu_point_test
                      gpu_light_table_test)
  if(TARGET ${test})
    target_link_libraries(${test} PRIVATE polyvol::vk_headless)
  endif()
endforeach()

# KHR_lights_punctual's light model in GLSL (gpu_khr_test.cpp).
polyvol_embed_spirv(gpu_khr_test gpu_khr_test_shaders.h SHADERS ${CMAKE_CURRENT_SOURCE_DIR}/khr.comp)
target_link_libraries(gpu_khr_test PRIVATE polyvol::vk_headless)

# The spotlight custom-falloff GPU test (gpu_spot_test.cpp).
if(TARGET gpu_spot_test)
  polyvol_embed_spirv(gpu_spot_test gpu_spot_test_shaders.h
    SHADERS ${CMAKE_CURRENT_SOURCE_DIR}/spot.comp ${CMAKE_CURRENT_SOURCE_DIR}/spot_fixed.comp
    INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(gpu_spot_test PRIVATE polyvol::vk_headless)
endif()
