# SPDX-License-Identifier: Apache-2.0
# polyvol_gltf — glTF 2.0 scenes for polyvol-render (src/render/gltf_loader.h: the loader with
# KHR_lights_punctual; gltf_scene.h: the --scene FILE.gltf|FILE.glb options and the Scene built
# from a file).  TinyGLTF (libtinygltf-dev, header only) is compiled into it without images.
find_path(POLYVOL_TINYGLTF_INCLUDE tiny_gltf.h)
if(NOT POLYVOL_TINYGLTF_INCLUDE)
  message(FATAL_ERROR "tiny_gltf.h not found: install libtinygltf-dev (make deps, scripts/install-deps.sh)")
endif()
add_library(polyvol_gltf STATIC
  ${CMAKE_CURRENT_LIST_DIR}/tinygltf_impl.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gltf_loader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gltf_schema.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gltf_scene.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bench_baselines_cases.cpp)  # the bench's Sponza cases (bench_baselines.h)
target_include_directories(polyvol_gltf SYSTEM PRIVATE ${POLYVOL_TINYGLTF_INCLUDE})
target_include_directories(polyvol_gltf PRIVATE ${PROJECT_SOURCE_DIR}/src/tools)  # cli_parse.h one_line (header only)
# Every file including tiny_gltf.h sees the same configuration (its inline constructor differs).
target_compile_definitions(polyvol_gltf PRIVATE TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE TINYGLTF_NO_EXTERNAL_IMAGE)
target_include_directories(polyvol_gltf PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(polyvol_gltf PUBLIC polyvol_render_lib nlohmann_json::nlohmann_json PRIVATE polyvol_warnings)
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/tinygltf_impl.cpp PROPERTIES COMPILE_OPTIONS "-w")
