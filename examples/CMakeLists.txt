# SPDX-License-Identifier: Apache-2.0
# polyvol's examples, built as an engine builds against polyvol: only the installed package.
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<polyvol's install prefix>
#   cmake --build build-examples       # also bakes fog.exr with the installed polyvol-bake
#   build-examples/lut_at_startup build-examples/fog.exr
#   build-examples/volumetric_frame build-examples/fog.exr frame.png
# The test examples_build_and_run (tests/install/examples/) does exactly this from a temporary install.
cmake_minimum_required(VERSION 3.22)
project(polyvol_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# The components an engine links: the table file (lut) always, the Vulkan layer where it was built.
find_package(polyvol CONFIG REQUIRED COMPONENTS lut OPTIONAL_COMPONENTS vulkan)

# Bake once: the asset step.  polyvol-bake writes the medium's table and its measured error
# bound; the programs load it at start-up.  POLYVOL_EXAMPLES_TABLE_SIZE: 384x168 is the
# library's default (media/lut_defaults.h; tens of milliseconds to bake); the test uses a small one.
set(POLYVOL_EXAMPLES_TABLE_SIZE 384x168 CACHE STRING "Size NXxNZ of the table the build bakes")
find_program(POLYVOL_BAKE polyvol-bake HINTS ${PACKAGE_PREFIX_DIR}/bin ${polyvol_DIR}/../../../bin REQUIRED)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fog.exr
  COMMAND ${POLYVOL_BAKE} --medium fog --size ${POLYVOL_EXAMPLES_TABLE_SIZE} --quiet
          --out ${CMAKE_CURRENT_BINARY_DIR}/fog.exr
  COMMENT "Baking the fog table (${POLYVOL_EXAMPLES_TABLE_SIZE})" VERBATIM)
add_custom_target(fog_table ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/fog.exr)

# Load at start-up (CPU: the table, its error bound, one lamp's in-scatter).
add_executable(lut_at_startup lut_at_startup.cpp)
target_link_libraries(lut_at_startup PRIVATE polyvol::lut)

# One frame of the Vulkan layer on the example's own device.
if(TARGET polyvol::vulkan)
  find_package(PNG REQUIRED)  # it writes the frame with libpng
  add_executable(volumetric_frame volumetric_frame.cpp)
  target_link_libraries(volumetric_frame PRIVATE polyvol::vulkan polyvol::lut PNG::PNG)
endif()
