# SPDX-License-Identifier: Apache-2.0
# Link setup for the render tests (tests/render_*_test.cpp, built only with POLYVOL_VULKAN): the
# scene renderer, the CPU reference and the polyvol-render CLI (src/render).
if(TARGET polyvol_render_lib)
  file(GLOB polyvol_render_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render_*_test.cpp)
  set(polyvol_render_cache ${CMAKE_CURRENT_BINARY_DIR}/render_cache)
  file(MAKE_DIRECTORY ${polyvol_render_cache})
  foreach(src IN LISTS polyvol_render_tests)
    get_filename_component(name ${src} NAME_WE)
    if(TARGET ${name})
      target_link_libraries(${name} PRIVATE polyvol_render_lib)
      target_compile_definitions(${name} PRIVATE POLYVOL_RENDER_TEST_CACHE="${polyvol_render_cache}")
    endif()
  endforeach()
  if(TARGET render_cli_test AND TARGET polyvol-render)
    target_compile_definitions(render_cli_test PRIVATE POLYVOL_RENDER_EXE="$<TARGET_FILE:polyvol-render>")
    add_dependencies(render_cli_test polyvol-render)
  endif()
  if(TARGET render_bench_test AND TARGET polyvol-render)  # the --bench smoke run
    target_compile_definitions(render_bench_test PRIVATE POLYVOL_RENDER_EXE="$<TARGET_FILE:polyvol-render>")
    add_dependencies(render_bench_test polyvol-render)
  endif()
endif()
