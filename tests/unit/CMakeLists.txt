# SPDX-License-Identifier: Apache-2.0
# Unit tests: each library's C++ API against independent references (closed forms, quadrature in
# double, published values, mpmath), one GoogleTest executable per file, every case a ctest test.
polyvol_gtest(cone_test)
polyvol_gtest(directional_test)
polyvol_gtest(light_table_test)
polyvol_gtest(medium_test)
polyvol_gtest(medium_json_test)
polyvol_gtest(phase_test)
polyvol_gtest(quadrature_test)
polyvol_gtest(sampling_test)
polyvol_gtest(volume_bounds_test)
polyvol_gtest(light_packing_test)  # the GPU light's rules and packing, without a device
polyvol_gtest(header_light_test)   # the renderer's light on the core light types, no table builder
polyvol_gtest(khr_range_test)
polyvol_gtest(result_test)
polyvol_gtest(point_lut_test TABLES)
polyvol_gtest(spot_test TABLES)

polyvol_gtest(ceres_jet_test)
find_package(Ceres CONFIG REQUIRED)
target_link_libraries(ceres_jet_test PRIVATE Ceres::ceres)

if(TARGET polyvol::fit)
  polyvol_gtest(fit_test)
  target_link_libraries(fit_test PRIVATE polyvol::fit polyvol::mie)
else()
  polyvol_gtest_not_built(fit_test "POLYVOL_FIT is off (Ceres)")
endif()

polyvol_gtest(mie_test)
target_link_libraries(mie_test PRIVATE polyvol::mie)
polyvol_gtest(mie_series_test)
target_link_libraries(mie_series_test PRIVATE polyvol::mie)
# mie_series_test's table (mie_reference_data.h) is what mie_reference.py computes: recompute its
# cheap rows with mpmath (python3-mpmath; exit 77 = skipped where it is missing).  The interpreter
# of the Python bindings' tests (Python_EXECUTABLE) where the tree has one.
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
  polyvol_label_tests(mie_reference_live)
endif()

polyvol_gtest(lut_file_test)
target_link_libraries(lut_file_test PRIVATE polyvol::lut OpenEXR::OpenEXR)

# media/version.h against the project version and CITATION.cff.
polyvol_gtest(version_test)
target_compile_definitions(version_test PRIVATE POLYVOL_PROJECT_VERSION="${PROJECT_VERSION}"
                           POLYVOL_CITATION_FILE="${PROJECT_SOURCE_DIR}/CITATION.cff")

# The file layer (src/io/atomic_write.h, output_set.h, png_write.h) and every reader's size cap,
# the LUT reader's included.
polyvol_gtest(io_files_test)
target_link_libraries(io_files_test PRIVATE polyvol::lut polyvol_png)

# media::shadergen: the test compiles the generated GLSL with glslc and validates the SPIR-V with
# spirv-val, compares the embedded kernels with include/media/kernels/ and runs the
# polyvol-shadergen CLI when it is built.
polyvol_gtest(shadergen_test)
find_program(GLSLC glslc REQUIRED)
find_program(SPIRV_VAL spirv-val REQUIRED)
target_link_libraries(shadergen_test PRIVATE polyvol::shadergen)
target_compile_definitions(shadergen_test PRIVATE
  POLYVOL_GLSLC="${GLSLC}"
  POLYVOL_SPIRV_VAL="${SPIRV_VAL}"
  POLYVOL_KERNEL_DIR="${PROJECT_SOURCE_DIR}/include/media/kernels")
polyvol_test_runs_clis(shadergen_test SHADERGEN polyvol-shadergen)
