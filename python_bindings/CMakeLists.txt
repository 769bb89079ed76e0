# SPDX-License-Identifier: Apache-2.0
# `import polyvol`: the pybind11 extension polyvol._polyvol plus the pure-Python package.
#
# Build layout: ${PROJECT_BINARY_DIR}/python/polyvol/ holds _polyvol<EXT_SUFFIX> and copies of
# polyvol/*.py, so `PYTHONPATH=build/python python3 -c "import polyvol"` works from the build tree.
# Install: the same package under ${CMAKE_INSTALL_PREFIX}/${POLYVOL_PYTHON_INSTALL_DIR}.
#
# FindPython must run before pybind11's config so that pybind11 adopts the same interpreter
# (configure with -DPython_EXECUTABLE=/usr/bin/python3 on Debian, whose numpy lives there).
find_package(Python 3 COMPONENTS Interpreter Development.Module NumPy REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

# Default install dir: the interpreter's platlib relative to the prefix.  Debian's default scheme
# (posix_local) spells it "local/lib/python3.X/dist-packages" relative to /usr; relative to
# CMAKE_INSTALL_PREFIX (= /usr/local by default) that is lib/python3.X/dist-packages.
execute_process(
  COMMAND ${Python_EXECUTABLE} -c
    "import sysconfig; p = sysconfig.get_path('platlib', vars={'platbase': '@', 'base': '@'}); p = p[2:] if p.startswith('@/') else 'lib/python3/dist-packages'; print(p[6:] if p.startswith('local/') else p)"
  OUTPUT_VARIABLE polyvol_default_pydir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE polyvol_pydir_rc)
if(NOT polyvol_pydir_rc EQUAL 0 OR polyvol_default_pydir STREQUAL "")
  set(polyvol_default_pydir lib/python3/dist-packages)
endif()
set(POLYVOL_PYTHON_INSTALL_DIR "${polyvol_default_pydir}" CACHE STRING
    "Install directory of the polyvol Python package, relative to CMAKE_INSTALL_PREFIX")

set(polyvol_py_out ${PROJECT_BINARY_DIR}/python/polyvol)

pybind11_add_module(polyvol_python MODULE
  src/module.cpp
  src/bind_phase.cpp
  src/bind_medium.cpp
  src/bind_inscatter.cpp
  src/bind_lut.cpp
  src/bind_mie.cpp
  src/bind_fit.cpp)
target_link_libraries(polyvol_python PRIVATE polyvol::media polyvol::io polyvol::lut polyvol::mie
                      Python::NumPy polyvol_warnings)
if(TARGET polyvol::fit)
  target_link_libraries(polyvol_python PRIVATE polyvol::fit)
  target_compile_definitions(polyvol_python PRIVATE POLYVOL_HAVE_FIT=1)
endif()
# polyvol.render (src/bind_render.cpp): the scene renderer and the glTF loader, where they are
# built (POLYVOL_VULKAN with the tools, tests or benchmarks); without them the Python package
# reports polyvol.render as unavailable.  Their static libraries go into this shared module, so
# they are compiled position-independent.
if(TARGET polyvol_gltf)
  set_target_properties(polyvol_gltf polyvol_render_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_sources(polyvol_python PRIVATE src/bind_render.cpp)
  target_link_libraries(polyvol_python PRIVATE polyvol_gltf)
  target_compile_definitions(polyvol_python PRIVATE POLYVOL_HAVE_RENDER=1)
endif()
# pybind11 headers trip -Wshadow/-Wconversion; they are system headers for us.
target_compile_options(polyvol_python PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-shadow -Wno-conversion>)
set_target_properties(polyvol_python PROPERTIES
  OUTPUT_NAME _polyvol
  LIBRARY_OUTPUT_DIRECTORY ${polyvol_py_out}
  LIBRARY_OUTPUT_DIRECTORY_RELEASE ${polyvol_py_out}
  LIBRARY_OUTPUT_DIRECTORY_DEBUG ${polyvol_py_out}
  LIBRARY_OUTPUT_DIRECTORY_RELWITHDEBINFO ${polyvol_py_out})

# The pure-Python package, copied at build time (re-copied when a file changes).
file(GLOB polyvol_py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/polyvol/*.py)
set(polyvol_py_copied)
foreach(src IN LISTS polyvol_py_sources)
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${polyvol_py_out}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${polyvol_py_out}/${name}
                     DEPENDS ${src} COMMENT "polyvol python: ${name}" VERBATIM)
  list(APPEND polyvol_py_copied ${polyvol_py_out}/${name})
endforeach()
add_custom_target(polyvol_python_files ALL DEPENDS ${polyvol_py_copied})
add_dependencies(polyvol_python polyvol_python_files)

# A shared-library build (BUILD_SHARED_LIBS=ON): the installed module finds libpolyvol_* in the
# prefix's library directory.
if(BUILD_SHARED_LIBS)
  file(RELATIVE_PATH polyvol_py_to_lib /${POLYVOL_PYTHON_INSTALL_DIR}/polyvol /${CMAKE_INSTALL_LIBDIR})
  set_target_properties(polyvol_python PROPERTIES INSTALL_RPATH "$ORIGIN/${polyvol_py_to_lib}")
endif()
install(TARGETS polyvol_python LIBRARY DESTINATION ${POLYVOL_PYTHON_INSTALL_DIR}/polyvol COMPONENT python)
install(FILES ${polyvol_py_sources} DESTINATION ${POLYVOL_PYTHON_INSTALL_DIR}/polyvol COMPONENT python)

if(POLYVOL_TESTS)
  add_test(NAME python_bindings
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # POLYVOL_EXPECT_RENDER: tests/python/test_render.py fails (rather than skips) if polyvol.render
  # is missing from a module that should have it.
  if(TARGET polyvol_gltf)
    set(polyvol_expect_render 1)
  else()
    set(polyvol_expect_render 0)
  endif()
  set_tests_properties(python_bindings PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1;POLYVOL_EXPECT_RENDER=${polyvol_expect_render}"
    TIMEOUT 600 LABELS "python;slow")  # kind and speed: tests/CMakeLists.txt

  # `pip install --no-build-isolation` of the checkout into a temporary directory, imported from
  # there (tests/install/pip/run_pip_install_test.cmake).  The minimal module configuration keeps it short:
  # no Ceres (polyvol.fit reports itself unavailable), -O0 and no LTO; the compiler (and its
  # launcher, if this tree has one) are this tree's.  Its CMake tree persists in the build directory, so only
  # the first run compiles the module.
  set(polyvol_pip_args "-DPOLYVOL_FIT=OFF -DCMAKE_CXX_FLAGS_RELEASE=-O0 -DCMAKE_INTERPROCEDURAL_OPTIMIZATION=OFF")
  string(APPEND polyvol_pip_args " -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}")
  if(CMAKE_CXX_COMPILER_LAUNCHER)
    string(APPEND polyvol_pip_args " -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}")
  endif()
  add_test(NAME python_pip_install
           COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python_EXECUTABLE} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${PROJECT_BINARY_DIR}/pip_install_test "-DCMAKE_ARGS=${polyvol_pip_args}"
                   -P ${PROJECT_SOURCE_DIR}/tests/install/pip/run_pip_install_test.cmake)
  set_tests_properties(python_pip_install PROPERTIES TIMEOUT 900 LABELS "install;slow")
endif()
