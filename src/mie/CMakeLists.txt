# SPDX-License-Identifier: Apache-2.0
# polyvol::mie — Lorenz–Mie solver for homogeneous spheres, size-distribution averages, RGB
# reduction and the water refractive index.  Standard library only.
add_library(polyvol_mie
  mie.cpp
  size_distribution.cpp
  polydisperse.cpp
  water.cpp)
add_library(polyvol::mie ALIAS polyvol_mie)
target_link_libraries(polyvol_mie PUBLIC polyvol::media PRIVATE $<BUILD_INTERFACE:polyvol_warnings>)
set_target_properties(polyvol_mie PROPERTIES EXPORT_NAME mie POSITION_INDEPENDENT_CODE ON)
