# SPDX-License-Identifier: Apache-2.0
# The test suite: one folder per kind of test, each with its CMakeLists.txt naming its tests.
#
#   unit/         the libraries' C++ API against independent references (GoogleTest)
#   reliability/  hostile input, the statistical domain sweeps, every entry point's error paths
#   tools/        the CLIs run as processes
#   gpu/          the shared GLSL kernels on a Vulkan device against the C++ kernels (lavapipe)
#   vulkan/       the volume renderer (polyvol::vulkan) on a caller's device
#   render/       the scene renderer and polyvol-render against the CPU reference
#   glsl/         the kernel headers compile as GLSL
#   docs/         the docs' code blocks and links
#   python/       the Python bindings (pytest; registered by python_bindings/)
#   install/      installing, then consuming the package (consumer/, examples/, pip/)
#   support/      the helpers the tests share (headers, the precompiled header, the table baker)
#
# Every test carries its folder's name as a ctest label, and `slow` as well when it takes long on
# a two-core machine (the list below).  `make check` runs what is not `slow` (ctest -LE slow),
# `make test` all of it.  Tests are named one by one in their folder's CMakeLists.txt: a name
# without its file fails the configure.
find_package(GTest CONFIG REQUIRED)
include(GoogleTest)
find_package(OpenEXR CONFIG REQUIRED)
find_program(POLYVOL_PYTHON3 NAMES python3)
set(polyvol_tests_dir ${CMAKE_CURRENT_SOURCE_DIR})
# The kinds: the folders below that hold tests (python: registered by python_bindings/).
set(polyvol_test_kinds unit reliability tools gpu vulkan render glsl docs python install support)

# The slow set, left out of `make check`: each took 20 s or more in `make check` on this two-core
# machine (shared: load average ~12 while measured, 2026-12-22), or needs a fixture that does (the
# default-size test tables: test_tables_bake, below).  The install kind is slow as a whole (it
# configures and builds other CMake projects).  polyvol_slow_tests names ctest tests (the
# GoogleTest executables whose cases are all slow, or the one ctest test of a ONE_PROCESS file),
# polyvol_slow_cases single cases.  A new test is fast until it is measured slow.
set(polyvol_slow_tests
  test_tables_bake point_lut_test spot_test domain_sweep_test  # the default-size tables
  lut_domain_test fit_test python_bindings docs_snippets_python
  gpu_point_test gpu_light_table_test gpu_spot_test
  vulkan_lifecycle_test_leaks vulkan_volume_test vulkan_knobs_test
  render_adaptive_test render_attenuation_test render_bench_test render_cli_test render_prefilter_test
  render_cases_test render_cascades_test render_gpu_test gltf_sponza_reference_test gltf_lights_reference_test)
set(polyvol_slow_cases ShadergenGlsl.EveryTestMediumCompilesAndEveryFunctionIsCalled)
set(polyvol_slow_kinds install)

# The labels of test `name` of kind `kind`: the kind, and `slow` where the list says so.
function(polyvol_test_labels out name kind)
  if(NOT kind IN_LIST polyvol_test_kinds)
    message(FATAL_ERROR "test ${name}: tests/${kind}/ is not one of the kinds (polyvol_test_kinds)")
  endif()
  set(labels ${kind})
  if(name IN_LIST polyvol_slow_tests OR kind IN_LIST polyvol_slow_kinds)
    list(APPEND labels slow)
  endif()
  set(${out} "${labels}" PARENT_SCOPE)
endfunction()

# Label the ctest tests `tests...` (of this folder) with their kind, the folder's name.
function(polyvol_label_tests)
  get_filename_component(kind ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  foreach(t IN LISTS ARGN)
    polyvol_test_labels(labels ${t} ${kind})
    set_tests_properties(${t} PROPERTIES LABELS "${labels}")
  endforeach()
endfunction()

# A test that runs CLIs: polyvol_test_runs_clis(test KEY exe KEY exe …): each exe that is built
# becomes POLYVOL_<KEY>_EXE (its path, defined only then) and a build dependency; POLYVOL_<KEY>_PATH
# is always defined: the path, or nullptr where this build does not make the tool (a test skips it).
function(polyvol_test_runs_clis test)
  list(LENGTH ARGN n)
  math(EXPR last "${n} - 2")
  foreach(i RANGE 0 ${last} 2)
    math(EXPR j "${i} + 1")
    list(GET ARGN ${i} key)
    list(GET ARGN ${j} exe)
    if(TARGET ${exe})
      target_compile_definitions(${test} PRIVATE POLYVOL_${key}_EXE="$<TARGET_FILE:${exe}>")
      target_compile_definitions(${test} PRIVATE POLYVOL_${key}_PATH="$<TARGET_FILE:${exe}>")
      add_dependencies(${test} ${exe})
    else()
      target_compile_definitions(${test} PRIVATE POLYVOL_${key}_PATH=nullptr)
    endif()
  endforeach()
endfunction()

# GCC 12 at -O3 reports -Wrestrict, -Warray-bounds and -Wstringop-overflow inside libstdc++ for
# the string concatenations ("'" + std::string(s) + …) and vector<string> built from arrays of
# the hostile-input and CLI-error tests: false positives of GCC 12's inlining (plain value
# semantics; clang does not warn).  Off for those one-file test targets only, and only for GCC 12
# and older.  The tools' shared quote() (src/tools/cli_parse.h), compiled into every tool, avoids
# the pattern instead.
function(polyvol_gcc12_string_warnings_off target)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict -Wno-array-bounds -Wno-stringop-overflow)
  endif()
endfunction()

# Default-size tables shared by the precision tests (support/test_tables.h): the fixture
# `test_tables` bakes them once per ctest run into POLYVOL_TEST_TABLES_DIR (skipping those already
# there and valid); the tests that need them (polyvol_gtest(... TABLES)) load them.  The sanitizer
# tree points this at the plain tree's directory (scripts/test-sanitizers.sh).
set(POLYVOL_TEST_TABLES_DIR "${PROJECT_BINARY_DIR}/test_tables" CACHE PATH
    "Where the test_tables fixture keeps the shared default-size test tables")
add_executable(bake_test_tables support/bake_test_tables.cpp)
target_include_directories(bake_test_tables PRIVATE ${polyvol_tests_dir}/support)
target_link_libraries(bake_test_tables PRIVATE polyvol::media polyvol::io polyvol::lut polyvol_warnings)
# This tree's own directory: bake afresh every run.  Another tree's (the sanitizer tree pointed at
# the plain tree's by `make test`): reuse what is there when it holds the right media and sizes.
set(polyvol_bake_reuse)
if(NOT POLYVOL_TEST_TABLES_DIR STREQUAL "${PROJECT_BINARY_DIR}/test_tables")
  set(polyvol_bake_reuse --reuse)
endif()
add_test(NAME test_tables_bake COMMAND bake_test_tables ${polyvol_bake_reuse} ${POLYVOL_TEST_TABLES_DIR})
polyvol_test_labels(polyvol_bake_labels test_tables_bake support)
set_tests_properties(test_tables_bake PROPERTIES FIXTURES_SETUP test_tables TIMEOUT 1500 COST 500
                                                 LABELS "${polyvol_bake_labels}")

# ctest -j starts the tests with the highest COST first (then those with cost data from an
# earlier run).  A fresh tree has no cost data, so the executables whose tests run longest say so
# here: started first, they overlap the many short tests instead of forming a serial tail (the
# 100-context lifecycle test alone takes ~30 s, ~100 s in the sanitizer tree).
# The costs are the seconds each took in the sanitizer tree (the slower of the two trees; measured
# 2026-12-15, glslc -O shaders): with the longest started first, the last test to start is a
# short one.  Without them a 64 s test started last and ran alone for a minute.
set(polyvol_test_cost_vulkan_lifecycle_test 1000)
set(polyvol_test_cost_vulkan_volume_test 80)
set(polyvol_test_cost_render_adaptive_test 70)
set(polyvol_test_cost_vulkan_knobs_test 60)
set(polyvol_test_cost_render_bench_test 55)
set(polyvol_test_cost_domain_sweep_test 50)
set(polyvol_test_cost_lut_domain_test 50)  # its near-delta references: ~10-60 s per TEST here (estimate)
set(polyvol_test_cost_render_cli_test 40)
set(polyvol_test_cost_render_prefilter_test 35)
set(polyvol_test_cost_render_cases_test 34)
set(polyvol_test_cost_fit_test 30)
set(polyvol_test_cost_render_cascades_test 30)
set(polyvol_test_cost_render_gpu_test 28)
set(polyvol_test_cost_gpu_point_test 15)
set(polyvol_test_cost_render_attenuation_test 13)
set(polyvol_test_cost_gpu_spot_test 12)
set(polyvol_test_cost_gpu_light_table_test 11)
set(polyvol_test_cost_gltf_sponza_reference_test 30)  # Sponza: 262k triangles, GPU + CPU reference

# One precompiled header for the test executables: GoogleTest and the standard headers the tests
# use are parsed once per tree instead of once per test file (~3 of each test file's 8-20 s
# compile).  Only headers no test configures with a macro of its own (glm and the library's
# headers are not in it: volume_bounds_test.cpp defines GLM_FORCE_DEPTH_ZERO_TO_ONE first).
# Reused by every test target (below the folders), except, with GCC, the few with compile
# definitions of their own (the CLIs' paths): GCC cannot use a header precompiled without them
# (clang can).
add_library(polyvol_test_pch OBJECT support/test_pch.cpp)
target_link_libraries(polyvol_test_pch PRIVATE polyvol::media GTest::gtest polyvol_warnings)
target_precompile_headers(polyvol_test_pch PRIVATE
  <gtest/gtest.h> <algorithm> <array> <atomic> <chrono> <cmath> <complex> <cstdint> <cstdio> <cstdlib>
  <cstring> <filesystem> <fstream> <functional> <limits> <map> <memory> <mutex> <numeric> <optional>
  <random> <set> <sstream> <string> <string_view> <thread> <tuple> <utility> <vector>)

# polyvol_gtest_not_built(<name> <why>): <name>.cpp of the calling folder is known but not built in
# this configuration (a library it needs is off).
function(polyvol_gtest_not_built name why)
  set_property(GLOBAL APPEND PROPERTY POLYVOL_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  message(STATUS "polyvol: ${name} not built: ${why}")
endfunction()

# polyvol_gtest(<name> [TABLES] [ONE_PROCESS | NO_TEST]): the GoogleTest executable <name> from
# <name>.cpp of the calling folder, linked with the core libraries (the folder adds more), with
# support/ and the folder on its include path, labelled with the folder's kind.
#   (default)    every case its own ctest test (gtest_discover_tests);
#   TABLES       …that load the default-size tables (fixture test_tables; links polyvol::lut);
#   ONE_PROCESS  one ctest test for the whole file (the Vulkan kinds, below);
#   NO_TEST      no ctest test: the folder adds its own.
# Timeouts: 600 s per case, 1800 s for a whole file; the COST from the table above.
function(polyvol_gtest name)
  cmake_parse_arguments(arg "TABLES;ONE_PROCESS;NO_TEST" "" "" ${ARGN})
  get_filename_component(kind ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  add_executable(${name} ${name}.cpp)
  set_property(GLOBAL APPEND PROPERTY POLYVOL_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_include_directories(${name} PRIVATE ${polyvol_tests_dir}/support ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE polyvol::media polyvol::io polyvol::lut GTest::gtest_main polyvol_warnings)
  set_property(GLOBAL APPEND PROPERTY POLYVOL_TEST_TARGETS ${name})
  set(cost 0)
  if(DEFINED polyvol_test_cost_${name})
    set(cost ${polyvol_test_cost_${name}})
  endif()
  polyvol_test_labels(labels ${name} ${kind})
  if(arg_NO_TEST)
    return()
  elseif(arg_ONE_PROCESS)
    # The Vulkan tests run as ONE ctest test per executable (every case in one process): a process
    # pays for its Vulkan instance, the validation layer and the pipelines it compiles (lavapipe
    # compiles at creation: ~1 s per context here, 4-7x that under ASan, where every driver
    # allocation goes through the sanitizer's allocator), and the cases of one file share a static
    # device and renderer (support/render_fixture.h) by design.  One process per case paid that
    # once per case — about 45 % of these tests' time measured on this machine.  Cases and
    # failures are still listed one by one in the test's output (--output-on-failure).
    # Timeout: the whole file's cases (30 min; the longest, the lifecycle test, takes ~1 min here
    # and 4-7 min under ASan + UBSan): generous for a slower runner, still a hang detector.
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES TIMEOUT 1800 COST ${cost} LABELS "${labels}")
    return()
  endif()
  set(props TIMEOUT 600 COST ${cost})
  if(arg_TABLES)
    target_link_libraries(${name} PRIVATE polyvol::lut)
    list(APPEND props FIXTURES_REQUIRED test_tables ENVIRONMENT "POLYVOL_TEST_TABLES=${POLYVOL_TEST_TABLES_DIR}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${props})
  # The discovered cases get their labels once discovered: gtest_discover_tests passes its
  # PROPERTIES through as single words, so a list (kind;slow) is set by a ctest include file run
  # after the discovery's (it defines <name>_TESTS, the cases' names).
  set(label_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
  set(label_code "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${labels}\")\n")
  foreach(c IN LISTS polyvol_slow_cases)
    string(APPEND label_code "  list(FIND ${name}_TESTS \"${c}\" i)\n  if(NOT i EQUAL -1)\n"
                             "    set_tests_properties(\"${c}\" PROPERTIES LABELS \"${kind};slow\")\n  endif()\n")
  endforeach()
  file(WRITE ${label_file} "${label_code}endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${label_file})
endfunction()

# The folders this configuration builds: tools/ only with POLYVOL_TOOLS (it runs the CLIs), the
# Vulkan kinds only with POLYVOL_VULKAN.
set(polyvol_configured_kinds unit reliability)
if(POLYVOL_TOOLS)
  list(APPEND polyvol_configured_kinds tools)
endif()
if(POLYVOL_VULKAN)
  list(APPEND polyvol_configured_kinds gpu vulkan)
  if(TARGET polyvol_render_lib)
    list(APPEND polyvol_configured_kinds render)
  endif()
endif()
list(APPEND polyvol_configured_kinds glsl docs install)
foreach(kind IN LISTS polyvol_configured_kinds)
  add_subdirectory(${kind})
endforeach()

# Every GoogleTest file is named by its folder's CMakeLists.txt: a *_test.cpp outside the folders,
# or in a configured folder but not named there, would otherwise never build nor run.
get_property(polyvol_test_sources GLOBAL PROPERTY POLYVOL_TEST_SOURCES)
file(GLOB_RECURSE polyvol_test_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(f IN LISTS polyvol_test_files)
  get_filename_component(dir ${f} DIRECTORY)
  get_filename_component(kind ${dir} NAME)
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${f})
  if(dir STREQUAL CMAKE_CURRENT_SOURCE_DIR)
    message(FATAL_ERROR "${rel}: a test belongs in the folder of its kind (tests/CMakeLists.txt lists them)")
  elseif(kind IN_LIST polyvol_configured_kinds AND NOT f IN_LIST polyvol_test_sources)
    message(FATAL_ERROR "${rel}: not named in tests/${kind}/CMakeLists.txt (polyvol_gtest)")
  endif()
endforeach()

# Every test of the tree carries exactly one kind label (and at most `slow`): a test added without
# one would silently fall out of the selections made by label (support/check_labels.py).
if(POLYVOL_PYTHON3)
  add_test(NAME test_labels COMMAND ${POLYVOL_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/support/check_labels.py
                                    ${CMAKE_CTEST_COMMAND} ${PROJECT_BINARY_DIR} ${polyvol_test_kinds})
  set_tests_properties(test_labels PROPERTIES LABELS support TIMEOUT 60)
endif()

# The shared precompiled header (polyvol_test_pch, above), now that every target has its definitions.
get_property(polyvol_test_targets GLOBAL PROPERTY POLYVOL_TEST_TARGETS)
foreach(name IN LISTS polyvol_test_targets)
  get_target_property(defs ${name} COMPILE_DEFINITIONS)
  if(NOT defs OR CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    target_precompile_headers(${name} REUSE_FROM polyvol_test_pch)
  endif()
endforeach()
