# SPDX-License-Identifier: Apache-2.0
# The CLIs run as processes: every CLI on hostile input (cli_errors_test), polyvol-bake's bakes and
# checks (bake_cli_test) and the tools' defaults
# against the library's (lut_defaults_test).  The executables come in as compile definitions and
# are built first (polyvol_test_runs_clis).
polyvol_gtest(cli_errors_test)
target_link_libraries(cli_errors_test PRIVATE polyvol::lut)
polyvol_test_runs_clis(cli_errors_test BAKE polyvol-bake FIT polyvol-fit MEDIA polyvol-media PREVIEW polyvol-preview
                       SHADERGEN polyvol-shadergen RENDER polyvol-render)
polyvol_gcc12_string_warnings_off(cli_errors_test)  # (tests/CMakeLists.txt)

polyvol_gtest(bake_cli_test)  # polyvol-bake: a tiny bake, its --check, and its refusals
target_link_libraries(bake_cli_test PRIVATE polyvol::lut)
polyvol_test_runs_clis(bake_cli_test BAKE polyvol-bake)

polyvol_gtest(lut_defaults_test)
polyvol_test_runs_clis(lut_defaults_test BAKE polyvol-bake SHADERGEN polyvol-shadergen PREVIEW polyvol-preview
                       RENDER polyvol-render)
target_link_libraries(lut_defaults_test PRIVATE polyvol::shadergen)
