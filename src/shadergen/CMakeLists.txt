# SPDX-License-Identifier: Apache-2.0
# media::shadergen — GLSL headers for a medium: the kernels (embedded at build time from
# include/media/kernels/, byte for byte), its constants, generated medium functions and the table
# binding (polyvol-shadergen, src/tools/, is its CLI).

# The kernel set is globbed, not listed: a header added to include/media/kernels/ re-runs the
# configure step (CONFIGURE_DEPENDS) and is embedded; editing one re-runs the embedding.
set(polyvol_kernel_dir ${PROJECT_SOURCE_DIR}/include/media/kernels)
file(GLOB polyvol_kernel_headers CONFIGURE_DEPENDS ${polyvol_kernel_dir}/*.h)
set(polyvol_embedded_kernels ${CMAKE_CURRENT_BINARY_DIR}/embedded_kernels.cpp)
add_custom_command(
  OUTPUT ${polyvol_embedded_kernels}
  COMMAND ${CMAKE_COMMAND} -DKERNEL_DIR=${polyvol_kernel_dir} -DOUTPUT=${polyvol_embedded_kernels}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_kernels.cmake
  DEPENDS ${polyvol_kernel_headers} ${CMAKE_CURRENT_SOURCE_DIR}/embed_kernels.cmake
  COMMENT "Embedding the GLSL kernels of include/media/kernels/"
  VERBATIM)

add_library(polyvol_shadergen shadergen.cpp ${polyvol_embedded_kernels})
add_library(polyvol::shadergen ALIAS polyvol_shadergen)
target_include_directories(polyvol_shadergen PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(polyvol_shadergen PRIVATE POLYVOL_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(polyvol_shadergen PUBLIC polyvol::media polyvol::io PRIVATE $<BUILD_INTERFACE:polyvol_warnings>)
set_target_properties(polyvol_shadergen PROPERTIES EXPORT_NAME shadergen POSITION_INDEPENDENT_CODE ON)
# Installed and exported as the component `shadergen` by cmake/polyvolInstall.cmake; the public
# header installs with include/media.
