# SPDX-License-Identifier: Apache-2.0
# libFuzzer targets, one per parser of outside data.  Built only with -DPOLYVOL_FUZZ=ON
# and clang; meant for a tree that also sets -DPOLYVOL_SANITIZE=address,undefined (scripts/fuzz.sh
# configures exactly that).  cmake/Sanitizers.cmake adds -fsanitize=fuzzer-no-link to every target
# of such a tree, so the libraries under test carry coverage instrumentation; the fuzz targets
# themselves link libFuzzer's main with -fsanitize=fuzzer.
#
#   fuzz_lut_file         media::load_lut_from_memory   (media/lut/lut_file.h; OpenEXR)
#   fuzz_medium_json      media::medium_from_json       (include/media/io/medium_json.h)
#   fuzz_phase_curve_csv  media::parse_phase_curve_csv  (include/media/io/phase_curve_csv.h)
#   fuzz_cli_values       media::cli::parse_size / parse_choice (src/tools/cli_parse.h)
#
# Seed corpora: corpus/<target without the fuzz_ prefix>/.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "POLYVOL_FUZZ needs clang (libFuzzer); configure with CXX=clang++")
endif()

function(polyvol_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN} polyvol_warnings)
  set_property(GLOBAL APPEND PROPERTY POLYVOL_FUZZERS fuzz_${name})
endfunction()

polyvol_fuzzer(lut_file polyvol::lut)
polyvol_fuzzer(medium_json polyvol::io)
polyvol_fuzzer(phase_curve_csv polyvol::io)
polyvol_fuzzer(cli_values polyvol::media)
target_link_libraries(fuzz_cli_values PRIVATE polyvol_cli)

get_property(polyvol_fuzzers GLOBAL PROPERTY POLYVOL_FUZZERS)
add_custom_target(fuzzers DEPENDS ${polyvol_fuzzers})
