# SPDX-License-Identifier: Apache-2.0
# The kernel headers are valid GLSL: compile a compute shader that includes all of them.
find_program(GLSLC glslc REQUIRED)
add_test(NAME glsl_kernels_compile
         COMMAND ${GLSLC} --target-env=vulkan1.2 -fshader-stage=compute
                 -I ${PROJECT_SOURCE_DIR}/include
                 ${CMAKE_CURRENT_SOURCE_DIR}/kernels_compile.comp
                 -o ${CMAKE_CURRENT_BINARY_DIR}/kernels_compile.spv)
polyvol_label_tests(glsl_kernels_compile)
