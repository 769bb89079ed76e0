# SPDX-License-Identifier: Apache-2.0
add_executable(polyvol-media media_main.cpp)
target_link_libraries(polyvol-media PRIVATE polyvol::media polyvol::io polyvol_cli polyvol_warnings)
find_package(PNG REQUIRED)
add_executable(polyvol-preview preview_main.cpp ../io/png_write.cpp)
target_include_directories(polyvol-preview PRIVATE ${PROJECT_SOURCE_DIR}/src/io)
target_link_libraries(polyvol-preview PRIVATE polyvol::media polyvol::io polyvol_cli PNG::PNG polyvol_warnings)

install(TARGETS polyvol-media polyvol-preview RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
