# SPDX-License-Identifier: Apache-2.0
# Compiled parts of polyvol.  Each subfolder owns one job (docs/design.md §2).

# polyvol::io — medium JSON (nlohmann-json stays out of the public headers; header-only, so it is
# a build-tree dependency only and consumers of an installed polyvol::io never need it).
add_library(polyvol_io io/medium_json.cpp io/atomic_write.cpp io/output_set.cpp io/phase_curve_csv.cpp)
add_library(polyvol::io ALIAS polyvol_io)
target_link_libraries(polyvol_io PUBLIC polyvol::media PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:polyvol_warnings>)
set_target_properties(polyvol_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
# Its file layer (atomic_write.h, output_set.h, printable.h) serves polyvol's own libraries, tools
# and tests: included by name ("atomic_write.h") by whoever links polyvol::io in this build tree,
# never installed.
target_include_directories(polyvol_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/io>)

# polyvol_png — the PNG writer (io/png_write.h) of polyvol-preview and polyvol-render: not
# installed, so polyvol::io needs no libpng.
if(POLYVOL_TOOLS OR POLYVOL_TESTS OR POLYVOL_BENCH OR POLYVOL_FUZZ)  # the fuzz tree: fuzz_cli_values
  find_package(PNG REQUIRED)
  add_library(polyvol_png STATIC io/png_write.cpp)
  target_link_libraries(polyvol_png PUBLIC polyvol::io PRIVATE PNG::PNG polyvol_warnings)
  set_target_properties(polyvol_png PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

# polyvol_cli — the command-line front end of every polyvol CLI (tools/cli_app.h, cli_parse.h,
# cli_common.h): CLI11 (header-only
# in Debian) is compiled once here instead of in each tool's main.
if(POLYVOL_TOOLS OR POLYVOL_TESTS OR POLYVOL_BENCH OR POLYVOL_FUZZ)  # the fuzz tree: fuzz_cli_values
  find_package(CLI11 CONFIG REQUIRED)
  add_library(polyvol_cli STATIC tools/cli_app.cpp)
  target_include_directories(polyvol_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools)
  target_link_libraries(polyvol_cli PUBLIC polyvol::io PRIVATE CLI11::CLI11 polyvol_warnings)
endif()

add_subdirectory(mie)
if(POLYVOL_FIT)
  add_subdirectory(fit)
endif()

# Each area below owns its folder (and its CMakeLists.txt); an area not yet present is skipped.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/shadergen/CMakeLists.txt)
  add_subdirectory(shadergen)   # media::shadergen + polyvol-shadergen
endif()
if(POLYVOL_VULKAN AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vulkan/CMakeLists.txt)
  add_subdirectory(vulkan)      # headless context, embedded SPIR-V, the volume renderer
endif()
# The renderer's scenes and CLI serve the tools, tests and benchmarks (an add_subdirectory user
# gets the libraries alone).
if(POLYVOL_VULKAN AND (POLYVOL_TOOLS OR POLYVOL_TESTS OR POLYVOL_BENCH)
   AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)      # demo scenes, CPU reference renderer, polyvol-render
endif()

if(POLYVOL_TOOLS)
  add_subdirectory(tools)
endif()
