# SPDX-License-Identifier: Apache-2.0
# Sanitizer build trees.  With -DPOLYVOL_SANITIZE=address,undefined (any list the
# compiler's -fsanitize= accepts, comma- or semicolon-separated) every target of this tree is
# compiled and linked with
#   -fsanitize=<list> -fno-omit-frame-pointer -fno-sanitize-recover=all
# so a UBSan report aborts the test that triggered it instead of printing and carrying on.
# Included by the top-level CMakeLists.txt before any target is created, so add_compile_options /
# add_link_options reach every directory (src/, lut/, tests/, tests/fuzz/, …).  Empty: no-op.
#
# Run the suite with scripts/test-sanitizers.sh, which also sets ASAN_OPTIONS/UBSAN_OPTIONS.
# libFuzzer trees (-DPOLYVOL_FUZZ=ON, clang): coverage instrumentation on every target, so the
# fuzzers (tests/fuzz/) are guided by the library code they call, not only by their own.
if(POLYVOL_FUZZ AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(NOT POLYVOL_SANITIZE)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  message(FATAL_ERROR "POLYVOL_SANITIZE needs GCC or Clang (compiler: ${CMAKE_CXX_COMPILER_ID})")
endif()

string(REPLACE ";" "," polyvol_sanitize_list "${POLYVOL_SANITIZE}")
string(REPLACE " " "" polyvol_sanitize_list "${polyvol_sanitize_list}")
set(polyvol_sanitize_flags
    -fsanitize=${polyvol_sanitize_list} -fno-omit-frame-pointer -fno-sanitize-recover=all)

# Fail at configure time, not after a long build, if the toolchain lacks the runtime.
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=${polyvol_sanitize_list}")
set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=${polyvol_sanitize_list}")
check_cxx_source_compiles("int main() { return 0; }" POLYVOL_SANITIZE_WORKS)
unset(CMAKE_REQUIRED_FLAGS)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(NOT POLYVOL_SANITIZE_WORKS)
  message(FATAL_ERROR "POLYVOL_SANITIZE=${POLYVOL_SANITIZE}: ${CMAKE_CXX_COMPILER} cannot build and link "
                      "with -fsanitize=${polyvol_sanitize_list} (sanitizer runtime missing?)")
endif()

add_compile_options(${polyvol_sanitize_flags})
add_link_options(${polyvol_sanitize_flags})
message(STATUS "polyvol: sanitizers ${polyvol_sanitize_list} on every target")
