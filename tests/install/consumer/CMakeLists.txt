# SPDX-License-Identifier: Apache-2.0
# A downstream project built against an installed polyvol: find_package(polyvol COMPONENTS <c>)
# for one component, whose tiny program is <c>.cpp (run_consumer_test.cmake drives it).
cmake_minimum_required(VERSION 3.22)
project(polyvol_consumer LANGUAGES CXX)
set(POLYVOL_COMPONENT media CACHE STRING "The polyvol component this consumer uses")
find_package(polyvol 0.1 CONFIG REQUIRED COMPONENTS ${POLYVOL_COMPONENT})
add_executable(consumer ${POLYVOL_COMPONENT}.cpp)
target_link_libraries(consumer PRIVATE polyvol::${POLYVOL_COMPONENT})
