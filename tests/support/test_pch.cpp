// SPDX-License-Identifier: Apache-2.0
// The owner of the test executables' shared precompiled header (tests/CMakeLists.txt,
// polyvol_test_pch): CMake compiles the header for this target; the tests reuse it.
