# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.22)
project(polyvol VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Polygonal light volumes: exact single scattering in homogeneous media")

# Options.  Built as the top-level project (PROJECT_IS_TOP_LEVEL) everything defaults ON.  Added
# to another project with add_subdirectory(polyvol) (docs/cmake.md), the tests, benchmarks, tools
# and Python bindings default OFF, and the libraries that need an optional package (polyvol::fit:
# Ceres; polyvol::vulkan: Vulkan) default ON exactly when that package is found, so they are not
# silently missing; the configure summary lists what is built.  polyvol::media, io, mie, lut and
# shadergen are always built.  BUILD_SHARED_LIBS=ON builds the libraries shared (default: static).
#   option           top level   add_subdirectory
#   POLYVOL_TESTS    ON          OFF
#   POLYVOL_BENCH    ON          OFF
#   POLYVOL_TOOLS    ON          OFF
#   POLYVOL_PYTHON   ON          OFF
#   POLYVOL_FIT      ON          ON if Ceres is found
#   POLYVOL_VULKAN   ON          ON if Vulkan is found
#   POLYVOL_FUZZ     OFF         OFF
set(POLYVOL_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
option(POLYVOL_TESTS  "Build the GoogleTest suite"          ${POLYVOL_TOP_LEVEL})
option(POLYVOL_BENCH  "Build the Google Benchmark suites"   ${POLYVOL_TOP_LEVEL})
option(POLYVOL_TOOLS  "Build the command-line tools"        ${POLYVOL_TOP_LEVEL})
option(POLYVOL_PYTHON "Build the Python bindings"           ${POLYVOL_TOP_LEVEL})
option(POLYVOL_FUZZ   "Build the libFuzzer targets (clang)"  OFF)
set(POLYVOL_SANITIZE "" CACHE STRING "Sanitizers for a checking build, e.g. address,undefined (empty: none)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Sanitizer flags for every target of a checking build tree (cmake/Sanitizers.cmake).
include(cmake/Sanitizers.cmake OPTIONAL)

# A configure prints polyvol's summary (at the end), not the dependencies' discovery: each
# find_package(Ceres) prints ~20 status lines of its SuiteSparse search, and each
# find_package(OpenEXR) reports that Debian 12's Imath exports a PyImath target whose library
# only python3-imath installs (harmless: polyvol links Imath::Imath alone).  Warnings and errors
# still print; `cmake --log-level=STATUS` (it takes precedence over this variable) shows it all.
if(NOT DEFINED CMAKE_MESSAGE_LOG_LEVEL)
  set(CMAKE_MESSAGE_LOG_LEVEL NOTICE)
  set(polyvol_quiet_discovery ON)
endif()

set(polyvol_fit_default ${POLYVOL_TOP_LEVEL})
set(polyvol_vulkan_default ${POLYVOL_TOP_LEVEL})
if(NOT POLYVOL_TOP_LEVEL)
  if(NOT DEFINED POLYVOL_FIT)
    find_package(Ceres CONFIG QUIET)
    set(polyvol_fit_default ${Ceres_FOUND})
  endif()
  if(NOT DEFINED POLYVOL_VULKAN)
    find_package(Vulkan QUIET)
    set(polyvol_vulkan_default ${Vulkan_FOUND})
  endif()
endif()
option(POLYVOL_FIT    "Build the Ceres-based phase fitting" ${polyvol_fit_default})
option(POLYVOL_VULKAN "Build the Vulkan layer"              ${polyvol_vulkan_default})

# Installed executables find polyvol's shared libraries next door (BUILD_SHARED_LIBS=ON).
if(BUILD_SHARED_LIBS AND POLYVOL_TOP_LEVEL AND NOT DEFINED CMAKE_INSTALL_RPATH)
  set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()

find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)

# Warnings as an INTERFACE target: linked PRIVATE by our own targets only, never exported.
add_library(polyvol_warnings INTERFACE)
target_compile_options(polyvol_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>)

# Code-generation flags for polyvol's own binaries (not exported).  -fno-math-errno and
# -fno-trapping-math change no result bits (no reassociation, unlike -ffast-math): they only let
# sqrt inline without an errno branch and let the kernels' branch-free selects vectorise.
# Consumers get correct results without them; the batched fast paths are just slower.
add_library(polyvol_codegen INTERFACE)
target_compile_options(polyvol_codegen INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno -fno-trapping-math>)
target_link_libraries(polyvol_warnings INTERFACE polyvol_codegen)

# polyvol::media — the header-heavy core: kernels (C++/GLSL single source), Medium, presets,
# quadrature, errors. Depends only on GLM.
add_library(polyvol_media INTERFACE)
add_library(polyvol::media ALIAS polyvol_media)
target_include_directories(polyvol_media INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(polyvol_media INTERFACE cxx_std_20)
target_link_libraries(polyvol_media INTERFACE glm::glm)
set_target_properties(polyvol_media PROPERTIES EXPORT_NAME media)

# media/version.h from the project version, generated into the build tree's include/ directory
# (installed with the other headers below).
configure_file(cmake/version.h.in ${PROJECT_BINARY_DIR}/include/media/version.h @ONLY)
target_include_directories(polyvol_media INTERFACE $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)

add_subdirectory(src)
add_subdirectory(lut)

if(POLYVOL_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(POLYVOL_BENCH)
  add_subdirectory(bench)
endif()
if(POLYVOL_PYTHON)
  add_subdirectory(python_bindings)
endif()
if(POLYVOL_FUZZ AND EXISTS ${PROJECT_SOURCE_DIR}/tests/fuzz/CMakeLists.txt)
  add_subdirectory(tests/fuzz)
endif()

# ---- install + export + package config (components, pkg-config files) ------------------------
include(cmake/polyvolInstall.cmake)

# ---- configure summary --------------------------------------------------------------------------
if(polyvol_quiet_discovery)
  unset(CMAKE_MESSAGE_LOG_LEVEL)
endif()
set(polyvol_parts media io mie lut)
foreach(part fit:polyvol_fit shadergen:polyvol_shadergen vulkan:polyvol_vulkan
             render:polyvol_render_lib python:polyvol_python)
  string(REPLACE ":" ";" part ${part})
  list(GET part 1 target)
  if(TARGET ${target})
    list(GET part 0 name)
    list(APPEND polyvol_parts ${name})
  endif()
endforeach()
foreach(opt TOOLS TESTS BENCH FUZZ)
  if(POLYVOL_${opt})
    string(TOLOWER ${opt} opt_name)
    list(APPEND polyvol_parts ${opt_name})
  endif()
endforeach()
if(POLYVOL_SANITIZE)
  list(APPEND polyvol_parts "sanitize=${POLYVOL_SANITIZE}")
endif()
list(JOIN polyvol_parts ", " polyvol_parts)
message(STATUS "polyvol ${PROJECT_VERSION} (${CMAKE_BUILD_TYPE}): ${polyvol_parts}")
