# SPDX-License-Identifier: Apache-2.0
# polyvol::lut — the table builds (media/light_table.h: lut/light_table.cpp; media/point_lut.h:
# lut/medium_lut.cpp), the LUT file
# format (OpenEXR; media/lut_file.h), the measured error model
# (media/error_model.h); polyvol-bake (src/tools/) is its CLI.  OpenEXR stays out of the public headers (they
# live under include/media/ with the rest of the API); lut/ keeps the private ones.
find_package(OpenEXR CONFIG REQUIRED)

add_library(polyvol_lut lut_file.cpp error_model.cpp light_table.cpp medium_lut.cpp)
add_library(polyvol::lut ALIAS polyvol_lut)
target_include_directories(polyvol_lut PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(polyvol_lut
  PUBLIC polyvol::media polyvol::io
  PRIVATE OpenEXR::OpenEXR $<BUILD_INTERFACE:polyvol_warnings>)
set_target_properties(polyvol_lut PROPERTIES EXPORT_NAME lut POSITION_INDEPENDENT_CODE ON)

# lut/exr_memory_stream.h (OpenEXR streams over memory), private to the build: shared with the
# renderer's image I/O (src/render/image.cpp) by this target, never installed.
add_library(polyvol_lut_exr INTERFACE)
target_include_directories(polyvol_lut_exr INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(polyvol_lut_exr INTERFACE OpenEXR::OpenEXR)
