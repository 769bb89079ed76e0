# SPDX-License-Identifier: Apache-2.0
# Reliability tests: every parser of outside data on hostile input, and the regressions found by
# fuzzing and review (hostile_input_test), every entry point's input domain and error paths, the
# statistical sweeps over the kernels' whole domains (domain_sweep_test: header-only kernels), the
# LUT builders' accuracy over the media domain and their robustness.  The libFuzzer targets live
# in tests/fuzz/ (POLYVOL_FUZZ), the sanitizer tree in cmake/Sanitizers.cmake.
polyvol_gtest(entry_point_sweep_test)
polyvol_gtest(input_domain_test)
polyvol_gtest(lut_robustness_test)
polyvol_gtest(domain_sweep_test TABLES)
polyvol_gtest(lut_domain_test)
target_link_libraries(lut_domain_test PRIVATE polyvol::lut)

polyvol_gtest(hostile_input_test)
target_link_libraries(hostile_input_test PRIVATE polyvol::lut polyvol_cli OpenEXR::OpenEXR)  # polyvol_cli: cli_parse.h

polyvol_gcc12_string_warnings_off(hostile_input_test)  # (tests/CMakeLists.txt)
