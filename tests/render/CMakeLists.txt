# SPDX-License-Identifier: Apache-2.0
# The render tests (render_*_test.cpp; built only with POLYVOL_VULKAN): the scene renderer, the
# CPU reference and the polyvol-render CLI (src/render), through support/render_fixture.h (one
# device, medium table and renderer per process, the medium table cached on disk between the
# processes).  One ctest test per file.
set(polyvol_render_cache ${CMAKE_CURRENT_BINARY_DIR}/render_cache)
file(MAKE_DIRECTORY ${polyvol_render_cache})
foreach(name render_adaptive_test render_attenuation_test render_bench_test render_cascades_test render_cases_test
             render_cli_test render_gpu_test render_prefilter_test render_scenes_test render_light_scale_test
             render_exposure_test render_froxels_test render_baselines_test render_original_test gltf_sponza_reference_test
             gltf_lights_reference_test)
  polyvol_gtest(${name} ONE_PROCESS)
  target_link_libraries(${name} PRIVATE polyvol_render_lib)
  target_compile_definitions(${name} PRIVATE POLYVOL_RENDER_TEST_CACHE="${polyvol_render_cache}")
endforeach()
polyvol_test_runs_clis(render_cli_test RENDER polyvol-render)
polyvol_test_runs_clis(render_bench_test RENDER polyvol-render)  # the --bench smoke run

# glTF scenes (src/render/gltf_loader.h, polyvol_gltf): the loader on files the tests write, the
# hostile files of Debian's assimp-testmodels, polyvol-render --scene FILE, and the GPU against the
# CPU reference on Sponza (scenes/sponza/) and on the tests' own KHR_lights_punctual scene.
foreach(name gltf_loader_test gltf_hostile_test gltf_cli_test)
  polyvol_gtest(${name})
endforeach()
polyvol_test_runs_clis(gltf_cli_test RENDER polyvol-render)
foreach(name gltf_loader_test gltf_hostile_test gltf_cli_test gltf_sponza_reference_test gltf_lights_reference_test)
  target_link_libraries(${name} PRIVATE polyvol_gltf nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE POLYVOL_SPONZA_GLB="${PROJECT_SOURCE_DIR}/scenes/sponza/sponza.glb"
                                             POLYVOL_ASSIMP_GLTF2_DIR="/usr/share/assimp/models/glTF2")
endforeach()
