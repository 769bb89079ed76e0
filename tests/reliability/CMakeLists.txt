# SPDX-License-Identifier: Apache-2.0
# Link setup for the reliability tests: tests/hostile_input_test.cpp (every parser of
# outside data, and the regressions found by fuzzing and review), tests/cli_errors_test.cpp (every
# CLI on hostile input: the executables come in as compile definitions and are built first) and
# tests/domain_sweep_test.cpp (header-only kernels; nothing to add).  The libFuzzer targets live in
# tests/fuzz/ (POLYVOL_FUZZ), the sanitizer tree in cmake/Sanitizers.cmake.
if(TARGET hostile_input_test)
  find_package(OpenEXR CONFIG REQUIRED)
  target_link_libraries(hostile_input_test PRIVATE polyvol::lut OpenEXR::OpenEXR)
endif()

# GCC 12 at -O3 reports -Wrestrict, -Warray-bounds and -Wstringop-overflow inside libstdc++ for
# these two files' string concatenations ("'" + std::string(s) + …) and vector<string> built from
# arrays: false positives of GCC 12's inlining (plain value semantics; clang does not warn).  Off
# for these one-file test targets only, and only for GCC 12 and older.  The tools' shared quote()
# (src/tools/cli_parse.h), compiled into every tool, avoids the pattern instead.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  foreach(t cli_errors_test hostile_input_test)
    if(TARGET ${t})
      target_compile_options(${t} PRIVATE -Wno-restrict -Wno-array-bounds -Wno-stringop-overflow)
    endif()
  endforeach()
endif()

if(TARGET cli_errors_test)
  target_link_libraries(cli_errors_test PRIVATE polyvol::lut)
  polyvol_test_runs_clis(cli_errors_test BAKE polyvol-bake FIT polyvol-fit MEDIA polyvol-media PREVIEW polyvol-preview
                         SHADERGEN polyvol-shadergen)
endif()

# tests/io_files_test.cpp: the file layer (src/io/atomic_write.h, output_set.h, png_write.h) and
# every reader's size cap, the LUT reader's included.
if(TARGET io_files_test)
  find_package(PNG REQUIRED)
  target_sources(io_files_test PRIVATE ${PROJECT_SOURCE_DIR}/src/io/png_write.cpp)
  target_link_libraries(io_files_test PRIVATE polyvol::lut PNG::PNG)
endif()
