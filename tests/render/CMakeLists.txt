# SPDX-License-Identifier: Apache-2.0
# The render tests (render_*_test.cpp; built only with POLYVOL_VULKAN): the scene renderer, the
# CPU reference and the polyvol-render CLI (src/render), through support/render_fixture.h (one
# device, medium table and renderer per process, the medium table cached on disk between the
# processes).  One ctest test per file.
set(polyvol_render_cache ${CMAKE_CURRENT_BINARY_DIR}/render_cache)
file(MAKE_DIRECTORY ${polyvol_render_cache})
foreach(name render_adaptive_test render_attenuation_test render_bench_test render_cascades_test render_cases_test
             render_cli_test render_gpu_test render_prefilter_test render_scenes_test)
  polyvol_gtest(${name} ONE_PROCESS)
  target_link_libraries(${name} PRIVATE polyvol_render_lib)
  target_compile_definitions(${name} PRIVATE POLYVOL_RENDER_TEST_CACHE="${polyvol_render_cache}")
endforeach()
polyvol_test_runs_clis(render_cli_test RENDER polyvol-render)
polyvol_test_runs_clis(render_bench_test RENDER polyvol-render)  # the --bench smoke run
