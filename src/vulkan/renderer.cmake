# SPDX-License-Identifier: Apache-2.0
# polyvol::vulkan — the volume renderer: polygonal light volumes recorded into the
# caller's command buffers (include/media/vulkan/volumetric.h).  Included from
# src/vulkan/CMakeLists.txt (which found Vulkan and included cmake/EmbedSpirv.cmake).
add_library(polyvol_vulkan volumetric.cpp volumetric_setup.cpp volumetric_resources.cpp volumetric_post.cpp
                          volumetric_light.cpp volumetric_presets.cpp
                          volume_pipelines.cpp original_table_pass.cpp post_pass.cpp adaptive_mesh_pass.cpp shadow_prefilter_pass.cpp uploads.cpp
                          medium_bake_pass.cpp volume_mesh.cpp vk_util.cpp)
add_library(polyvol::vulkan ALIAS polyvol_vulkan)
target_link_libraries(polyvol_vulkan PUBLIC Vulkan::Vulkan polyvol::media polyvol::tables PRIVATE $<BUILD_INTERFACE:polyvol_warnings>)
set_target_properties(polyvol_vulkan PROPERTIES EXPORT_NAME vulkan POSITION_INDEPENDENT_CODE ON)
set(polyvol_volume_shader_dir ${CMAKE_CURRENT_SOURCE_DIR}/shaders)
polyvol_embed_spirv(polyvol_vulkan polyvol_volume_shaders.h
  SHADERS ${polyvol_volume_shader_dir}/fullscreen.vert
          ${polyvol_volume_shader_dir}/depth_copy.frag
          ${polyvol_volume_shader_dir}/volume_mesh.vert
          ${polyvol_volume_shader_dir}/volume_vertices.comp
          ${polyvol_volume_shader_dir}/volume_vertices_cube.comp
          ${polyvol_volume_shader_dir}/volume_adaptive_levels.comp
          ${polyvol_volume_shader_dir}/volume_adaptive_refine.comp
          ${polyvol_volume_shader_dir}/volume_adaptive_refine_cube.comp
          ${polyvol_volume_shader_dir}/volume_adaptive_indices.comp
          ${polyvol_volume_shader_dir}/volume_face.frag
          ${polyvol_volume_shader_dir}/volume_resolve.frag
          ${polyvol_volume_shader_dir}/volume_face_original.frag
          ${polyvol_volume_shader_dir}/volume_resolve_original.frag
          ${polyvol_volume_shader_dir}/original_table.comp
          ${polyvol_volume_shader_dir}/accumulation_clamp.frag
          ${polyvol_volume_shader_dir}/apply_lighting.frag
          ${polyvol_volume_shader_dir}/depth_downsample.frag
          ${polyvol_volume_shader_dir}/depth_copy_ms.frag
          ${polyvol_volume_shader_dir}/msaa_resolve.frag
          ${polyvol_volume_shader_dir}/upsample.frag
          ${polyvol_volume_shader_dir}/temporal.frag
          ${polyvol_volume_shader_dir}/shadow_prefilter.comp
          ${polyvol_volume_shader_dir}/shadow_prefilter_2d.comp
          ${polyvol_volume_shader_dir}/medium_bake.comp
  INCLUDE_DIRS ${polyvol_volume_shader_dir})

# kernels/shadow_volume.h must stay valid GLSL: compile a tiny shader that includes it.
if(POLYVOL_TESTS)
  add_test(NAME vulkan_shadow_volume_glsl_compile
           COMMAND ${GLSLC} --target-env=vulkan1.2 -I ${PROJECT_SOURCE_DIR}/include
                   ${polyvol_volume_shader_dir}/shadow_volume_compile.comp
                   -o ${CMAKE_CURRENT_BINARY_DIR}/shadow_volume_compile.spv)
  set_tests_properties(vulkan_shadow_volume_glsl_compile PROPERTIES LABELS glsl)  # its kind (tests/CMakeLists.txt)
endif()

# Installed and exported as the component `vulkan` by cmake/polyvolInstall.cmake (its package
# config finds Vulkan; see docs/cmake.md).
