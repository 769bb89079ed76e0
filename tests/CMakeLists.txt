# SPDX-License-Identifier: Apache-2.0
find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# A test that runs CLIs: polyvol_test_runs_clis(test KEY exe KEY exe …): each exe that is built
# becomes POLYVOL_<KEY>_EXE (its path) and a build dependency.
function(polyvol_test_runs_clis test)
  list(LENGTH ARGN n)
  math(EXPR last "${n} - 2")
  foreach(i RANGE 0 ${last} 2)
    math(EXPR j "${i} + 1")
    list(GET ARGN ${i} key)
    list(GET ARGN ${j} exe)
    if(TARGET ${exe})
      target_compile_definitions(${test} PRIVATE POLYVOL_${key}_EXE="$<TARGET_FILE:${exe}>")
      add_dependencies(${test} ${exe})
    endif()
  endforeach()
endfunction()

# Every tests/<name>_test.cpp is its own GoogleTest executable (one job per file), linked with
# the core libraries.  Tests needing more (Ceres, Vulkan, …) add their libraries below.
file(GLOB polyvol_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# Default-size tables shared by the precision tests (tests/test_tables.h): the fixture
# `test_tables` bakes them once per ctest run into POLYVOL_TEST_TABLES_DIR (skipping those already
# there and valid); the tests that need them load them.  The sanitizer tree points this at the
# plain tree's directory (scripts/test-sanitizers.sh).
set(POLYVOL_TEST_TABLES_DIR "${PROJECT_BINARY_DIR}/test_tables" CACHE PATH
    "Where the test_tables fixture keeps the shared default-size test tables")
set(polyvol_table_tests point_lut_test spot_test domain_sweep_test)
find_package(OpenEXR CONFIG REQUIRED)
add_executable(bake_test_tables bake_test_tables.cpp)
target_include_directories(bake_test_tables PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bake_test_tables PRIVATE polyvol::media polyvol::io polyvol::lut polyvol_warnings)
# This tree's own directory: bake afresh every run.  Another tree's (the sanitizer tree pointed at
# the plain tree's by `make test`): reuse what is there when it holds the right media and sizes.
set(polyvol_bake_reuse)
if(NOT POLYVOL_TEST_TABLES_DIR STREQUAL "${PROJECT_BINARY_DIR}/test_tables")
  set(polyvol_bake_reuse --reuse)
endif()
add_test(NAME test_tables_bake COMMAND bake_test_tables ${polyvol_bake_reuse} ${POLYVOL_TEST_TABLES_DIR})
set_tests_properties(test_tables_bake PROPERTIES FIXTURES_SETUP test_tables TIMEOUT 1500 COST 500)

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
# Per-test timeout of the other tests: 600 s.

# One precompiled header for the test executables: GoogleTest and the standard headers the tests
# use are parsed once per tree instead of once per test file (~3 of each test file's 8-20 s
# compile).  Only headers no test configures with a macro of its own (glm and the library's
# headers are not in it: volume_bounds_test.cpp defines GLM_FORCE_DEPTH_ZERO_TO_ONE first).
# Reused by every test target below, except, with GCC, the few with compile definitions of their
# own (the CLIs' paths): GCC cannot use a header precompiled without them (clang can).
add_library(polyvol_test_pch OBJECT test_pch.cpp)
target_link_libraries(polyvol_test_pch PRIVATE polyvol::media GTest::gtest polyvol_warnings)
target_precompile_headers(polyvol_test_pch PRIVATE
  <gtest/gtest.h> <algorithm> <array> <atomic> <chrono> <cmath> <complex> <cstdint> <cstdio> <cstdlib>
  <cstring> <filesystem> <fstream> <functional> <limits> <map> <memory> <mutex> <numeric> <optional>
  <random> <set> <sstream> <string> <string_view> <thread> <tuple> <utility> <vector>)

foreach(src IN LISTS polyvol_test_sources)
  get_filename_component(name ${src} NAME_WE)
  if(name STREQUAL "fit_test" AND NOT TARGET polyvol::fit)
    continue()  # built only with POLYVOL_FIT (Ceres)
  endif()
  if(name STREQUAL "cli_errors_test" AND NOT POLYVOL_TOOLS)
    continue()  # runs the CLIs, built only with POLYVOL_TOOLS
  endif()
  if(name MATCHES "^(gpu|vulkan|render)_" AND NOT POLYVOL_VULKAN)
    continue()  # built only with POLYVOL_VULKAN
  endif()
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE polyvol::media polyvol::io polyvol::lut GTest::gtest_main polyvol_warnings)
  list(APPEND polyvol_test_targets ${name})
  set(cost 0)
  if(DEFINED polyvol_test_cost_${name})
    set(cost ${polyvol_test_cost_${name}})
  endif()
  set(timeout 600)
  if(DEFINED polyvol_test_timeout_${name})
    set(timeout ${polyvol_test_timeout_${name}})
  endif()
  if(name MATCHES "^(gpu|vulkan|render)_")
    # The Vulkan tests run as ONE ctest test per executable (every case in one process): a process
    # pays for its Vulkan instance, the validation layer and the pipelines it compiles (lavapipe
    # compiles at creation: ~1 s per context here, 4-7x that under ASan, where every driver
    # allocation goes through the sanitizer's allocator), and the cases of one file share a static
    # device and renderer (src/render/render_fixture.h) by design.  One process per case paid that
    # once per case — about 45 % of these tests' time measured on this machine.  Cases and
    # failures are still listed one by one in the test's output (--output-on-failure).
    # Timeout: the whole file's cases (30 min; the longest, the lifecycle test, takes ~1 min here
    # and 4-7 min under ASan + UBSan): generous for a slower runner, still a hang detector.
    if(name STREQUAL "vulkan_lifecycle_test")
      # The 100-context leak test in a process of its own: under ASan it is a LeakSanitizer test,
      # and there it runs with heap poisoning and the quarantine off (ENVIRONMENT_MODIFICATION
      # appends to the sanitizer script's ASAN_OPTIONS; LSan, UBSan and the stack/global checks
      # stay on).  Poisoning and recycling the shadow of the driver's ~0.6 MB shader-compiler
      # buffers was ~45 % of its time (2.1 → 1.2 s per context measured), and the heap checks
      # it turns off run on the same context creation in every other Vulkan test of that tree,
      # this file's other cases included (the first ctest test below).
      add_test(NAME ${name} COMMAND ${name} --gtest_filter=-*HundredContexts*)
      add_test(NAME ${name}_leaks COMMAND ${name} --gtest_filter=*HundredContexts*)
      set_tests_properties(${name} PROPERTIES TIMEOUT 1800 COST 20)
      set_tests_properties(${name}_leaks PROPERTIES TIMEOUT 1800 COST ${cost})
      if(POLYVOL_SANITIZE MATCHES "address")
        set_tests_properties(${name}_leaks PROPERTIES
                             ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::poison_heap=0:quarantine_size_mb=0")
      endif()
      continue()
    endif()
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES TIMEOUT 1800 COST ${cost})
  elseif(name IN_LIST polyvol_table_tests)
    target_link_libraries(${name} PRIVATE polyvol::lut)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT ${timeout} COST ${cost} FIXTURES_REQUIRED test_tables
                                    ENVIRONMENT "POLYVOL_TEST_TABLES=${POLYVOL_TEST_TABLES_DIR}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout} COST ${cost})
  endif()
endforeach()

# Per-area link setup for the tests of each area (tests/cmake/<area>.cmake, owned by that area).
foreach(area shadergen vulkan render render_lib reliability gltf)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/${area}.cmake OPTIONAL)
endforeach()

if(TARGET ceres_jet_test)
  find_package(Ceres CONFIG REQUIRED)
  target_link_libraries(ceres_jet_test PRIVATE Ceres::ceres)
endif()
if(TARGET lut_file_test)
  find_package(OpenEXR CONFIG REQUIRED)
  target_link_libraries(lut_file_test PRIVATE polyvol::lut OpenEXR::OpenEXR)
  if(TARGET polyvol-bake)
    target_compile_definitions(lut_file_test PRIVATE POLYVOL_BAKE_EXE="$<TARGET_FILE:polyvol-bake>")
    add_dependencies(lut_file_test polyvol-bake)
  endif()
endif()
if(TARGET lut_defaults_test)
  polyvol_test_runs_clis(lut_defaults_test BAKE polyvol-bake SHADERGEN polyvol-shadergen PREVIEW polyvol-preview
                         RENDER polyvol-render)
  target_link_libraries(lut_defaults_test PRIVATE polyvol::shadergen)
endif()
if(TARGET lut_domain_test)
  target_link_libraries(lut_domain_test PRIVATE polyvol::lut)
endif()
if(TARGET fit_test)
  target_link_libraries(fit_test PRIVATE polyvol::fit polyvol::mie)
endif()
if(TARGET mie_test)
  target_link_libraries(mie_test PRIVATE polyvol::mie)
endif()
if(TARGET version_test)  # media/version.h against the project version and CITATION.cff
  target_compile_definitions(version_test PRIVATE POLYVOL_PROJECT_VERSION="${PROJECT_VERSION}"
                             POLYVOL_CITATION_FILE="${PROJECT_SOURCE_DIR}/CITATION.cff")
endif()
if(TARGET mie_series_test)
  target_link_libraries(mie_series_test PRIVATE polyvol::mie)
endif()
# mie_series_test's table (tests/mie_reference_data.h) is what tests/mie_reference.py computes:
# recompute its cheap rows with mpmath (python3-mpmath; exit 77 = skipped where it is missing).
# The interpreter of the Python bindings' tests (Python_EXECUTABLE) where the tree has one.
set(polyvol_mie_python "${Python_EXECUTABLE}")
if(NOT polyvol_mie_python)
  find_package(Python3 COMPONENTS Interpreter QUIET)
  set(polyvol_mie_python "${Python3_EXECUTABLE}")
endif()
if(polyvol_mie_python)
  add_test(NAME mie_reference_live
           COMMAND ${polyvol_mie_python} ${CMAKE_CURRENT_SOURCE_DIR}/mie_reference.py
                   --check ${CMAKE_CURRENT_SOURCE_DIR}/mie_reference_data.h)
  set_tests_properties(mie_reference_live PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()

# The kernel headers are valid GLSL: compile a compute shader that includes all of them.
find_program(GLSLC glslc REQUIRED)
add_test(NAME glsl_kernels_compile
         COMMAND ${GLSLC} --target-env=vulkan1.2 -fshader-stage=compute
                 -I ${PROJECT_SOURCE_DIR}/include
                 ${CMAKE_CURRENT_SOURCE_DIR}/glsl/kernels_compile.comp
                 -o ${CMAKE_CURRENT_BINARY_DIR}/kernels_compile.spv)

# Every relative link in the Markdown files resolves; nothing names the founding documents'
# old locations (scripts/check-links.py).
find_program(POLYVOL_PYTHON3 NAMES python3)
if(POLYVOL_PYTHON3)
  add_test(NAME docs_links
           COMMAND ${POLYVOL_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check-links.py ${PROJECT_SOURCE_DIR})
endif()

# The code blocks of the docs (tests/docs/docs.cmake).
include(${CMAKE_CURRENT_SOURCE_DIR}/docs/docs.cmake)

# Install into a temporary prefix once (install_and_consume), then consume each component from it
# with find_package(polyvol COMPONENTS <c>) and with pkg-config (tests/consumer/).  Each consumer
# disables every package its component must not need: the list beside each name is what it may
# use (what its library really needs of a consumer: docs/cmake.md).
add_test(NAME install_and_consume
         COMMAND ${CMAKE_COMMAND} -DPOLYVOL_BINARY_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/install_polyvol.cmake)
set_tests_properties(install_and_consume PROPERTIES FIXTURES_SETUP polyvol_installed)
find_program(POLYVOL_PKG_CONFIG NAMES pkg-config)
set(polyvol_consumer_packages OpenEXR Imath Ceres Vulkan nlohmann_json PNG)
function(polyvol_consumer_test component allowed)
  cmake_parse_arguments(arg "" "EXPECT_ERROR;SUFFIX" "" ${ARGN})
  set(disable ${polyvol_consumer_packages})
  if(allowed)
    list(REMOVE_ITEM disable ${allowed})
  endif()
  list(JOIN disable "," disable)
  set(name install_and_consume_${component}${arg_SUFFIX})
  set(expect)
  if(DEFINED arg_EXPECT_ERROR)
    set(expect "-DEXPECT_ERROR=${arg_EXPECT_ERROR}")
  endif()
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
                   -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DCOMPONENT=${component}
                   -DDISABLE=${disable} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                   -DPKG_CONFIG=${POLYVOL_PKG_CONFIG} -DNAME_SUFFIX=${arg_SUFFIX} ${expect}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED polyvol_installed)
endfunction()
polyvol_consumer_test(media "")
polyvol_consumer_test(io "")
polyvol_consumer_test(mie "")
polyvol_consumer_test(lut "OpenEXR;Imath")  # OpenEXR: the static library's private dependency
polyvol_consumer_test(shadergen "")
if(TARGET polyvol_fit)
  polyvol_consumer_test(fit "Ceres")
endif()
if(TARGET polyvol_vulkan)
  polyvol_consumer_test(vulkan "Vulkan")
endif()
# A component whose package is missing, and one that does not exist, are refused by name.
if(NOT BUILD_SHARED_LIBS)
  polyvol_consumer_test(lut "" SUFFIX _missing_dependency
                        EXPECT_ERROR "component 'lut' needs OpenEXR, which was not found")
endif()
polyvol_consumer_test(render "" SUFFIX _unknown_component EXPECT_ERROR "unknown component 'render'")

# examples/ built against a temporary install and run (tests/examples/run_examples.cmake).
if(TARGET polyvol-bake)
  set(polyvol_examples_args)
  if(POLYVOL_PYTHON)
    set(polyvol_examples_args -DPYTHON=${Python_EXECUTABLE})
  endif()
  if(TARGET polyvol_vulkan)
    list(APPEND polyvol_examples_args -DVULKAN=ON)  # the package must offer polyvol::vulkan
  endif()
  add_test(NAME examples_build_and_run
           COMMAND ${CMAKE_COMMAND}
                   -DPOLYVOL_BINARY_DIR=${PROJECT_BINARY_DIR}
                   -DEXAMPLES_SOURCE_DIR=${PROJECT_SOURCE_DIR}/examples
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/examples_work
                   ${polyvol_examples_args}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/examples/run_examples.cmake)
  set_tests_properties(examples_build_and_run PROPERTIES TIMEOUT 300)
endif()

# The shared precompiled header (polyvol_test_pch, above), now that every target has its definitions.
foreach(name IN LISTS polyvol_test_targets)
  get_target_property(defs ${name} COMPILE_DEFINITIONS)
  if(NOT defs OR CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    target_precompile_headers(${name} REUSE_FROM polyvol_test_pch)
  endif()
endforeach()
