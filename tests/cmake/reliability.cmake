# Link setup for the reliability tests (issue 9): tests/hostile_input_test.cpp (every parser of
# outside data, and the regressions found by fuzzing and review), tests/cli_errors_test.cpp (every
# CLI on hostile input: the executables come in as compile definitions and are built first) and
# tests/domain_sweep_test.cpp (header-only kernels; nothing to add).  The libFuzzer targets live in
# tests/fuzz/ (POLYVOL_FUZZ), the sanitizer tree in cmake/Sanitizers.cmake.
if(TARGET hostile_input_test)
  find_package(OpenEXR CONFIG REQUIRED)
  target_link_libraries(hostile_input_test PRIVATE polyvol::lut OpenEXR::OpenEXR)
endif()

if(TARGET cli_errors_test)
  target_link_libraries(cli_errors_test PRIVATE polyvol::lut)
  foreach(pair "BAKE;polyvol-bake" "FIT;polyvol-fit" "MEDIA;polyvol-media" "PREVIEW;polyvol-preview"
               "SHADERGEN;polyvol-shadergen")
    list(GET pair 0 key)
    list(GET pair 1 exe)
    if(TARGET ${exe})
      target_compile_definitions(cli_errors_test PRIVATE POLYVOL_${key}_EXE="$<TARGET_FILE:${exe}>")
      add_dependencies(cli_errors_test ${exe})
    endif()
  endforeach()
endif()

# tests/io_files_test.cpp: the file layer (src/io/atomic_write.h, output_set.h, png_write.h) and
# every reader's size cap, the LUT reader's included.
if(TARGET io_files_test)
  find_package(PNG REQUIRED)
  target_sources(io_files_test PRIVATE ${PROJECT_SOURCE_DIR}/src/io/png_write.cpp)
  target_link_libraries(io_files_test PRIVATE polyvol::lut PNG::PNG)
endif()
