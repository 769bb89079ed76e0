# SPDX-License-Identifier: Apache-2.0
# One component consumed from the installed prefix (install_polyvol.cmake), twice:
#   1. CMake: find_package(polyvol COMPONENTS ${COMPONENT}) with every package the component must
#      not need disabled (CMAKE_DISABLE_FIND_PACKAGE_<Pkg>), then build and run <component>.cpp;
#   2. pkg-config: c++ <component>.cpp $(pkg-config --cflags --libs polyvol-<component>), run it.
# With EXPECT_ERROR set, step 1 must instead fail to configure and print EXPECT_ERROR (a missing
# dependency or component is named, not a wall of CMake errors); step 2 is skipped.
# Inputs: WORK_DIR (holds prefix/), CONSUMER_SOURCE_DIR, COMPONENT, DISABLE (packages),
#         CXX_COMPILER, PKG_CONFIG (empty: step 2 skipped), EXPECT_ERROR, NAME_SUFFIX (work folder).
set(prefix ${WORK_DIR}/prefix)
set(dir ${WORK_DIR}/${COMPONENT}${NAME_SUFFIX})
file(REMOVE_RECURSE ${dir})
string(REPLACE "," ";" DISABLE "${DISABLE}")
set(disable_args)
foreach(pkg IN LISTS DISABLE)
  list(APPEND disable_args -DCMAKE_DISABLE_FIND_PACKAGE_${pkg}=ON)
endforeach()
# -O0 and no build type: the consumers are tiny and only have to compile, link and run.
execute_process(COMMAND ${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${dir}/cmake
                        -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
                        -DCMAKE_BUILD_TYPE= -DCMAKE_CXX_FLAGS=-O0 -DPOLYVOL_COMPONENT=${COMPONENT}
                        ${disable_args}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(DEFINED EXPECT_ERROR)
  if(rc EQUAL 0)
    message(FATAL_ERROR "find_package(polyvol COMPONENTS ${COMPONENT}) with ${DISABLE} disabled "
                        "succeeded; expected it to fail with: ${EXPECT_ERROR}")
  endif()
  string(REGEX REPLACE "[ \n]+" " " err_text "${err}")  # CMake wraps the reason it prints
  string(FIND "${err_text}" "${EXPECT_ERROR}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "configure failed without saying '${EXPECT_ERROR}':\n${err}")
  endif()
  message(STATUS "refused as expected: ${EXPECT_ERROR}")
  return()
endif()
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "consumer of ${COMPONENT} (disabled: ${DISABLE}): configure failed: ${rc}\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${dir}/cmake RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "consumer of ${COMPONENT}: build failed: ${rc}\n${out}\n${err}")
endif()
# Shared libraries (BUILD_SHARED_LIBS=ON) load from the prefix.
set(run_env ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${prefix}/lib)
execute_process(COMMAND ${run_env} ${dir}/cmake/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "CMake consumer of ${COMPONENT} printed: ${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "CMake consumer of ${COMPONENT}: run failed: ${rc}")
endif()

if(NOT PKG_CONFIG)
  message(STATUS "pkg-config not found: polyvol-${COMPONENT}.pc not checked")
  return()
endif()
file(GLOB pc_dirs LIST_DIRECTORIES true ${prefix}/lib*/pkgconfig ${prefix}/lib/*/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "${pc_dirs}")
execute_process(COMMAND ${PKG_CONFIG} --cflags --libs polyvol-${COMPONENT}
                RESULT_VARIABLE rc OUTPUT_VARIABLE flags ERROR_VARIABLE err OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkg-config --cflags --libs polyvol-${COMPONENT} failed: ${err}")
endif()
message(STATUS "pkg-config --cflags --libs polyvol-${COMPONENT}: ${flags}")
separate_arguments(flags UNIX_COMMAND "${flags}")
execute_process(COMMAND ${CXX_COMPILER} -O0 ${CONSUMER_SOURCE_DIR}/${COMPONENT}.cpp ${flags} -o ${dir}/pc_consumer
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkg-config consumer of ${COMPONENT}: compile/link failed: ${rc}\n${out}\n${err}")
endif()
execute_process(COMMAND ${run_env} ${dir}/pc_consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "pkg-config consumer of ${COMPONENT} printed: ${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkg-config consumer of ${COMPONENT}: run failed: ${rc}")
endif()
