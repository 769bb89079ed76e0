# polyvol::lut — the LUT file format (OpenEXR; lut_file.h), the measured error model
# (error_model.h) and the polyvol-bake CLI.  OpenEXR stays out of the public headers.
find_package(OpenEXR CONFIG REQUIRED)

add_library(polyvol_lut STATIC lut_file.cpp error_model.cpp)
add_library(polyvol::lut ALIAS polyvol_lut)
target_include_directories(polyvol_lut
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/polyvol>)
target_link_libraries(polyvol_lut
  PUBLIC polyvol::media polyvol::io
  PRIVATE OpenEXR::OpenEXR $<BUILD_INTERFACE:polyvol_warnings>)
set_target_properties(polyvol_lut PROPERTIES EXPORT_NAME lut POSITION_INDEPENDENT_CODE ON)
install(FILES lut_file.h error_model.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/polyvol)

if(POLYVOL_TOOLS)
  add_executable(polyvol-bake bake_main.cpp)
  target_link_libraries(polyvol-bake PRIVATE polyvol::lut polyvol_cli polyvol_warnings)
  install(TARGETS polyvol-bake RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
