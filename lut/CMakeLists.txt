# SPDX-License-Identifier: Apache-2.0
# Two libraries, one folder:
#   polyvol::tables — the table builds: MediumLut (media/tables/medium_lut.h: medium_lut.cpp), the
#     point-light table (media/tables/point_light_table.h: light_table.cpp) and the measured error model
#     (media/tables/error_model.h).  It needs nothing but the core, so the Vulkan layer (which bakes and
#     uploads tables) brings no image library with it.
#   polyvol::lut — the LUT file format (OpenEXR; media/lut/lut_file.h) over those tables;
#     polyvol-bake (src/tools/) is its CLI.
# OpenEXR stays out of the public headers (they live under include/media/ with the rest of the
# API); lut/ keeps the private ones.
find_package(OpenEXR CONFIG REQUIRED)

add_library(polyvol_tables error_model.cpp light_table.cpp medium_lut.cpp)
add_library(polyvol::tables ALIAS polyvol_tables)
target_link_libraries(polyvol_tables PUBLIC polyvol::media PRIVATE $<BUILD_INTERFACE:polyvol_warnings>)
set_target_properties(polyvol_tables PROPERTIES EXPORT_NAME tables POSITION_INDEPENDENT_CODE ON)

add_library(polyvol_lut lut_file.cpp)
add_library(polyvol::lut ALIAS polyvol_lut)
target_include_directories(polyvol_lut PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(polyvol_lut
  PUBLIC polyvol::tables polyvol::io
  PRIVATE OpenEXR::OpenEXR $<BUILD_INTERFACE:polyvol_warnings>)
set_target_properties(polyvol_lut PROPERTIES EXPORT_NAME lut POSITION_INDEPENDENT_CODE ON)

# lut/exr_memory_stream.h (OpenEXR streams over memory), private to the build: shared with the
# renderer's image I/O (src/render/image.cpp) by this target, never installed.
add_library(polyvol_lut_exr INTERFACE)
target_include_directories(polyvol_lut_exr INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(polyvol_lut_exr INTERFACE OpenEXR::OpenEXR)
