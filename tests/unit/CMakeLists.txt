# SPDX-License-Identifier: Apache-2.0
# Link setup for tests/shadergen_test.cpp (area: media::shadergen).  The test compiles the
# generated GLSL with glslc and validates the SPIR-V with spirv-val, compares the embedded kernels
# with include/media/kernels/ and runs the polyvol-shadergen CLI when it is built.
if(TARGET shadergen_test)
  find_program(GLSLC glslc REQUIRED)
  find_program(SPIRV_VAL spirv-val REQUIRED)
  target_link_libraries(shadergen_test PRIVATE polyvol::shadergen)
  target_compile_definitions(shadergen_test PRIVATE
    POLYVOL_GLSLC="${GLSLC}"
    POLYVOL_SPIRV_VAL="${SPIRV_VAL}"
    POLYVOL_KERNEL_DIR="${PROJECT_SOURCE_DIR}/include/media/kernels")
  if(TARGET polyvol-shadergen)
    target_compile_definitions(shadergen_test PRIVATE POLYVOL_SHADERGEN_EXE="$<TARGET_FILE:polyvol-shadergen>")
    add_dependencies(shadergen_test polyvol-shadergen)
  endif()
endif()
