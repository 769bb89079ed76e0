# SPDX-License-Identifier: Apache-2.0
# Link setup for the glTF scene tests (tests/gltf_*_test.cpp): the loader library
# (src/render/gltf.cmake), the assimp-testmodels folder for the hostile files, and the Sponza file.
if(TARGET polyvol_gltf)
  file(GLOB polyvol_gltf_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gltf_*_test.cpp)
  foreach(src IN LISTS polyvol_gltf_tests)
    get_filename_component(name ${src} NAME_WE)
    if(TARGET ${name})
      target_link_libraries(${name} PRIVATE polyvol_gltf nlohmann_json::nlohmann_json)
      target_compile_definitions(${name} PRIVATE
        POLYVOL_SPONZA_GLB="${PROJECT_SOURCE_DIR}/scenes/sponza/sponza.glb"
        POLYVOL_ASSIMP_GLTF2_DIR="/usr/share/assimp/models/glTF2")
    endif()
  endforeach()
endif()
if(TARGET gltf_cli_test AND TARGET polyvol-render)
  target_compile_definitions(gltf_cli_test PRIVATE POLYVOL_RENDER_EXE="$<TARGET_FILE:polyvol-render>")
  add_dependencies(gltf_cli_test polyvol-render)
endif()
