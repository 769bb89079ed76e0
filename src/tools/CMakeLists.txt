# SPDX-License-Identifier: Apache-2.0
# Every polyvol command-line tool (as pbrt-v4 keeps its executables in cmd/), each a main on the
# shared front end polyvol_cli (cli_app.h, cli_parse.h, cli_common.h) linked to the libraries it
# drives.  A tool whose library is not built (POLYVOL_FIT, POLYVOL_VULKAN off) is skipped.
add_executable(polyvol-media media_main.cpp)
target_link_libraries(polyvol-media PRIVATE polyvol::media polyvol::io polyvol_cli polyvol_warnings)
add_executable(polyvol-preview preview_main.cpp)
target_link_libraries(polyvol-preview PRIVATE polyvol::lut polyvol_cli polyvol_png polyvol_warnings)

add_executable(polyvol-bake bake_main.cpp)
target_link_libraries(polyvol-bake PRIVATE polyvol::lut polyvol_cli polyvol_warnings)

add_executable(polyvol-shadergen shadergen_main.cpp)
target_link_libraries(polyvol-shadergen PRIVATE polyvol::shadergen polyvol_cli polyvol_warnings)

set(polyvol_tools polyvol-media polyvol-preview polyvol-bake polyvol-shadergen)
# polyvol-fit: the technical artist's CLI (CSV or Lorenz–Mie water droplets in, medium JSON out).
if(TARGET polyvol_fit)
  add_executable(polyvol-fit fit_main.cpp)
  target_link_libraries(polyvol-fit PRIVATE polyvol::fit polyvol::mie polyvol::io polyvol_cli polyvol_warnings)
  list(APPEND polyvol_tools polyvol-fit)
endif()
if(TARGET polyvol_render_lib)
  add_executable(polyvol-render render_main.cpp gltf_cli.cpp)  # gltf_cli: the --scene FILE.gltf options
  target_link_libraries(polyvol-render PRIVATE polyvol_render_lib polyvol_gltf polyvol_cli nlohmann_json::nlohmann_json
                                               polyvol_warnings)
  list(APPEND polyvol_tools polyvol-render)
endif()

install(TARGETS ${polyvol_tools} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
