# SPDX-License-Identifier: Apache-2.0
find_package(benchmark CONFIG REQUIRED)

# Every bench/<name>_bench.cpp is one Google Benchmark binary; each puts its baseline in the same
# run and reports the ratio as a counter.
file(GLOB polyvol_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src IN LISTS polyvol_bench_sources)
  get_filename_component(name ${src} NAME_WE)
  if(name STREQUAL "fit_bench" AND NOT TARGET polyvol::fit)
    continue()  # built only with POLYVOL_FIT (Ceres)
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE polyvol::media polyvol::io polyvol::lut benchmark::benchmark polyvol_warnings)
endforeach()

# point_bench's device bake (BM_TableBakeDevice) where the Vulkan layer is built.
if(TARGET polyvol::vulkan AND TARGET polyvol::vk_headless)
  target_link_libraries(point_bench PRIVATE polyvol::vulkan polyvol::vk_headless)
  target_compile_definitions(point_bench PRIVATE POLYVOL_BENCH_VULKAN=1)
endif()

if(TARGET fit_bench)
  target_link_libraries(fit_bench PRIVATE polyvol::fit)
endif()

# Per-area link setup (bench/cmake/<area>.cmake, owned by that area).
foreach(area vulkan render)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/${area}.cmake OPTIONAL)
endforeach()
