# SPDX-License-Identifier: Apache-2.0
# The package as a user gets it: installed into a temporary prefix, then consumed by component
# (consumer/), the examples built against it and run (examples/); `pip install` of the checkout
# (pip/) is registered with the Python bindings (python_bindings/CMakeLists.txt).  The whole kind
# is `slow` (it configures and builds other CMake projects): `make test` runs it, `make check` not.
#
# Install into a temporary prefix once (install_and_consume), then consume each component from it
# with find_package(polyvol COMPONENTS <c>) and with pkg-config (consumer/).  Each consumer
# disables every package its component must not need: the list beside each name is what it may
# use (what its library really needs of a consumer: docs/cmake.md).
add_test(NAME install_and_consume
         COMMAND ${CMAKE_COMMAND} -DPOLYVOL_BINARY_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/install_polyvol.cmake)
set_tests_properties(install_and_consume PROPERTIES FIXTURES_SETUP polyvol_installed)
polyvol_label_tests(install_and_consume)
find_program(POLYVOL_PKG_CONFIG NAMES pkg-config)
set(polyvol_consumer_packages OpenEXR Imath Ceres Vulkan nlohmann_json PNG)
function(polyvol_consumer_test component allowed)
  cmake_parse_arguments(arg "" "EXPECT_ERROR;SUFFIX" "" ${ARGN})
  set(disable ${polyvol_consumer_packages})
  if(allowed)
    list(REMOVE_ITEM disable ${allowed})
  endif()
  list(JOIN disable "," disable)
  set(name install_and_consume_${component}${arg_SUFFIX})
  set(expect)
  if(DEFINED arg_EXPECT_ERROR)
    set(expect "-DEXPECT_ERROR=${arg_EXPECT_ERROR}")
  endif()
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
                   -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DCOMPONENT=${component}
                   -DDISABLE=${disable} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                   -DPKG_CONFIG=${POLYVOL_PKG_CONFIG} -DNAME_SUFFIX=${arg_SUFFIX} ${expect}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED polyvol_installed)
  polyvol_label_tests(${name})
endfunction()
polyvol_consumer_test(media "")
polyvol_consumer_test(io "")
polyvol_consumer_test(mie "")
polyvol_consumer_test(tables "")
polyvol_consumer_test(lut "OpenEXR;Imath")  # OpenEXR: the static library's private dependency
polyvol_consumer_test(shadergen "")
if(TARGET polyvol_fit)
  polyvol_consumer_test(fit "Ceres")
endif()
if(TARGET polyvol_vulkan)
  polyvol_consumer_test(vulkan "Vulkan")
endif()
# A component whose package is missing, and one that does not exist, are refused by name.
if(NOT BUILD_SHARED_LIBS)
  polyvol_consumer_test(lut "" SUFFIX _missing_dependency
                        EXPECT_ERROR "component 'lut' needs OpenEXR, which was not found")
endif()
polyvol_consumer_test(render "" SUFFIX _unknown_component EXPECT_ERROR "unknown component 'render'")

# examples/ built against a temporary install and run (examples/run_examples.cmake).
if(TARGET polyvol-bake)
  set(polyvol_examples_args)
  if(POLYVOL_PYTHON)
    set(polyvol_examples_args -DPYTHON=${Python_EXECUTABLE})
  endif()
  if(TARGET polyvol_vulkan)
    list(APPEND polyvol_examples_args -DVULKAN=ON)  # the package must offer polyvol::vulkan
  endif()
  add_test(NAME examples_build_and_run
           COMMAND ${CMAKE_COMMAND}
                   -DPOLYVOL_BINARY_DIR=${PROJECT_BINARY_DIR}
                   -DEXAMPLES_SOURCE_DIR=${PROJECT_SOURCE_DIR}/examples
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/examples_work
                   ${polyvol_examples_args}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/examples/run_examples.cmake)
  set_tests_properties(examples_build_and_run PROPERTIES TIMEOUT 300)
  polyvol_label_tests(examples_build_and_run)
endif()
