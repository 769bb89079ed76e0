# SPDX-License-Identifier: Apache-2.0
# polyvol::fit — phase-function fitting (HG mixtures, HG + Draine) with Ceres.
# Ceres stays out of the public header media/fit/fit.h, so it is a PRIVATE dependency.
find_package(Ceres CONFIG REQUIRED)

add_library(polyvol_fit fit.cpp)
add_library(polyvol::fit ALIAS polyvol_fit)
target_link_libraries(polyvol_fit PUBLIC polyvol::media PRIVATE Ceres::ceres $<BUILD_INTERFACE:polyvol_warnings>)
set_target_properties(polyvol_fit PROPERTIES EXPORT_NAME fit POSITION_INDEPENDENT_CODE ON)
