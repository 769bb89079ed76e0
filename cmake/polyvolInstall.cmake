# SPDX-License-Identifier: Apache-2.0
# Install rules, the CMake package (one export set per component) and one pkg-config file per
# library.  Included at the end of the top-level CMakeLists.txt, once every target exists.
#
# A component is a library target polyvol_<name> (exported as polyvol::<name>).  What it needs of
# a consumer is read from its link interface, so a dependency added to a library's
# target_link_libraries reaches its package config and .pc file without an edit here:
#   polyvol::<other>          -> the component <other> (loaded first by find_package)
#   <Pkg>::<target>           -> the package <Pkg> (polyvol_find_<Pkg>, polyvol_pc_<Pkg> below)
#   $<BUILD_INTERFACE:...>    -> nothing (build-tree only, e.g. the header-only nlohmann_json)
# A static library's PRIVATE dependencies are in its link interface too ($<LINK_ONLY:...>): an
# archive carries no DT_NEEDED, so its consumers link them.  A shared library's are not.

# Every component in dependency order (each needs only ones before it).
set(polyvol_known_components media io mie tables lut fit shadergen vulkan)

# find_package() arguments of each external package a component may need ...
set(polyvol_find_glm "glm CONFIG")
set(polyvol_find_nlohmann_json "nlohmann_json 3.10 CONFIG")
set(polyvol_find_OpenEXR "OpenEXR CONFIG")
set(polyvol_find_Ceres "Ceres CONFIG")
set(polyvol_find_Vulkan "Vulkan")
set(polyvol_find_PNG "PNG")
# ... and its pkg-config module(s) and extra link flags.  Ceres ships no .pc file: its library
# and glog (which its inline CHECK macros call) stand in.
set(polyvol_pc_glm glm)
set(polyvol_pc_nlohmann_json nlohmann_json)
set(polyvol_pc_OpenEXR OpenEXR)
set(polyvol_pc_Vulkan vulkan)
set(polyvol_pc_PNG libpng)
set(polyvol_pc_Ceres libglog)
set(polyvol_pc_libs_Ceres -lceres)

# polyvol_component_deps(<target> <out components> <out packages>)
function(polyvol_component_deps target out_components out_packages)
  get_target_property(items ${target} INTERFACE_LINK_LIBRARIES)
  set(components)
  set(packages)
  foreach(item IN LISTS items)
    if(item MATCHES "^\\$<LINK_ONLY:(.*)>$")
      set(item "${CMAKE_MATCH_1}")
    endif()
    if(item STREQUAL "" OR item MATCHES "NOTFOUND$" OR item MATCHES "^\\$<BUILD_INTERFACE:")
      continue()
    endif()
    if(item MATCHES "^polyvol::(.+)$")
      list(APPEND components ${CMAKE_MATCH_1})
    elseif(item MATCHES "^([A-Za-z0-9_]+)::")
      set(pkg ${CMAKE_MATCH_1})
      if(NOT DEFINED polyvol_find_${pkg})
        message(FATAL_ERROR "polyvol: ${target} links ${item}; add polyvol_find_${pkg} and "
                            "polyvol_pc_${pkg} to cmake/polyvolInstall.cmake")
      endif()
      list(APPEND packages ${pkg})
    else()
      message(FATAL_ERROR "polyvol: ${target} links '${item}', which an installed package cannot "
                          "name (link it as <Pkg>::<target>, or $<BUILD_INTERFACE:...> if build-only)")
    endif()
  endforeach()
  list(REMOVE_DUPLICATES components)
  list(REMOVE_DUPLICATES packages)
  set(${out_components} "${components}" PARENT_SCOPE)
  set(${out_packages} "${packages}" PARENT_SCOPE)
endfunction()

install(DIRECTORY include/media DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/media/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/media)

set(polyvol_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/polyvol)
set(polyvol_pc_dir ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
# The .pc files locate the prefix from their own directory, so a prefix chosen at install time
# (cmake --install --prefix) holds working files.
string(REGEX REPLACE "[^/]+" ".." polyvol_pc_up "${polyvol_pc_dir}")
set(polyvol_installed_components)
set(polyvol_config_components)
foreach(c IN LISTS polyvol_known_components)
  set(target polyvol_${c})
  if(NOT TARGET ${target})
    continue()
  endif()
  get_target_property(type ${target} TYPE)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    # Shared on request (BUILD_SHARED_LIBS): the ABI may change with each minor version of a 0.x
    # release, as the package's SameMinorVersion compatibility says.
    set_target_properties(${target} PROPERTIES VERSION ${PROJECT_VERSION}
                          SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  endif()
  install(TARGETS ${target} EXPORT polyvol-${c}-targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT polyvol-${c}-targets NAMESPACE polyvol:: DESTINATION ${polyvol_cmake_dir})

  polyvol_component_deps(${target} components packages)
  set(finds)
  set(pc_requires)
  set(pc_libs)
  foreach(dep IN LISTS components)
    if(NOT dep IN_LIST polyvol_installed_components)
      message(FATAL_ERROR "polyvol: component ${c} needs ${dep}, which must precede it in "
                          "polyvol_known_components and be built")
    endif()
    list(APPEND pc_requires polyvol-${dep})
  endforeach()
  foreach(pkg IN LISTS packages)
    string(APPEND finds " \"${polyvol_find_${pkg}}\"")
    list(APPEND pc_requires ${polyvol_pc_${pkg}})
    list(APPEND pc_libs ${polyvol_pc_libs_${pkg}})
  endforeach()
  string(APPEND polyvol_config_components
         "set(_polyvol_${c}_components ${components})\nset(_polyvol_${c}_packages${finds})\n")
  list(APPEND polyvol_installed_components ${c})

  # pkg-config: polyvol-<c>.pc.  The core is C++20 (its headers need it), so its Cflags say so.
  list(JOIN pc_requires " " pc_requires)
  list(JOIN pc_libs " " pc_libs)
  if(type STREQUAL "INTERFACE_LIBRARY")
    set(pc_lib_line "")
    set(pc_cflags "-I\${includedir} -std=c++20")
  else()
    set(pc_lib_line "Libs: -L\${libdir} -l$<TARGET_FILE_BASE_NAME:${target}> ${pc_libs}\n")
    set(pc_cflags "-I\${includedir}")
  endif()
  file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/pkgconfig/polyvol-${c}.pc CONTENT
"prefix=\${pcfiledir}/${polyvol_pc_up}
includedir=\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}
libdir=\${prefix}/${CMAKE_INSTALL_LIBDIR}

Name: polyvol-${c}
Description: polyvol ${c} (${PROJECT_DESCRIPTION})
Version: ${PROJECT_VERSION}
Requires: ${pc_requires}
Cflags: ${pc_cflags}
${pc_lib_line}")
  install(FILES ${PROJECT_BINARY_DIR}/pkgconfig/polyvol-${c}.pc DESTINATION ${polyvol_pc_dir})
endforeach()

configure_package_config_file(cmake/polyvolConfig.cmake.in
  ${PROJECT_BINARY_DIR}/polyvolConfig.cmake
  INSTALL_DESTINATION ${polyvol_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/polyvolConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/polyvolConfig.cmake ${PROJECT_BINARY_DIR}/polyvolConfigVersion.cmake
        DESTINATION ${polyvol_cmake_dir})
