# SPDX-License-Identifier: Apache-2.0
# polyvol::vk_headless — headless Vulkan device and RAII compute helpers for tests, benchmarks
# and tools (not exported or installed: an engine brings its own device).
find_package(Vulkan REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/EmbedSpirv.cmake)

add_library(polyvol_vk_headless STATIC headless.cpp compute.cpp)
add_library(polyvol::vk_headless ALIAS polyvol_vk_headless)
target_include_directories(polyvol_vk_headless PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
# The Vulkan toolkit (vk_util.h) is compiled into polyvol::vulkan.
target_link_libraries(polyvol_vk_headless PUBLIC Vulkan::Vulkan polyvol::media polyvol::vulkan ${CMAKE_DL_LIBS}
                      PRIVATE $<BUILD_INTERFACE:polyvol_warnings>)
set_target_properties(polyvol_vk_headless PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The volume renderer lives next door.
include(${CMAKE_CURRENT_SOURCE_DIR}/renderer.cmake OPTIONAL)
