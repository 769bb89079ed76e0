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
  polyvol_test_runs_clis(cli_errors_test BAKE polyvol-bake FIT polyvol-fit MEDIA polyvol-media PREVIEW polyvol-preview
                         SHADERGEN polyvol-shadergen)
endif()
