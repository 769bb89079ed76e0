# SPDX-License-Identifier: Apache-2.0
# polyvol_render_lib — demo scenes, the Vulkan scene renderer (shadow maps, lit scene, the volume
# layer, the ray-marching baseline), the CPU reference renderer, metrics and image output (polyvol-render, src/tools/, is its CLI).  Not installed: a tool and test library.
find_package(OpenEXR CONFIG REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/EmbedSpirv.cmake)

add_library(polyvol_render_lib STATIC
  scenes.cpp reference.cpp metrics.cpp image.cpp scene_renderer.cpp scene_pipelines.cpp scene_stages.cpp froxels.cpp
  bench.cpp bench_parts.cpp bench_temporal.cpp bench_markdown.cpp bench_baselines.cpp shadow_edges.cpp)
target_include_directories(polyvol_render_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(polyvol_render_lib
  PUBLIC polyvol::media polyvol::io polyvol::lut polyvol::vk_headless polyvol::vulkan nlohmann_json::nlohmann_json
  PRIVATE polyvol_png polyvol_lut_exr OpenEXR::OpenEXR polyvol_warnings)
target_include_directories(polyvol_render_lib PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/shaders)
polyvol_embed_spirv(polyvol_render_lib render_shaders.h
  SHADERS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/shadow.vert
          ${CMAKE_CURRENT_SOURCE_DIR}/shaders/scene.vert
          ${CMAKE_CURRENT_SOURCE_DIR}/shaders/scene.frag
          ${CMAKE_CURRENT_SOURCE_DIR}/shaders/raymarch.comp
          ${CMAKE_CURRENT_SOURCE_DIR}/shaders/readback.comp
          ${CMAKE_CURRENT_SOURCE_DIR}/shaders/froxel_inject.comp
          ${CMAKE_CURRENT_SOURCE_DIR}/shaders/froxel_integrate.comp
          ${CMAKE_CURRENT_SOURCE_DIR}/shaders/froxel_apply.comp
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/shaders)

include(${CMAKE_CURRENT_SOURCE_DIR}/gltf.cmake)  # glTF scenes: the loader library (polyvol-render links it: src/tools)
