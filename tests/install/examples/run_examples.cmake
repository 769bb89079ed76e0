# SPDX-License-Identifier: Apache-2.0
# examples_build_and_run: installs the built polyvol into a fresh prefix, configures and builds
# examples/ against it as an engine would (find_package only; -O0, a small table), and runs each
# example.  The Vulkan example must exit 0 (every call succeeded, no validation message, a finite
# frame with in-scatter in it) and write a PNG; make_figures.py runs with the installed module
# where matplotlib is installed, and is byte-compiled otherwise.
# Inputs: POLYVOL_BINARY_DIR, EXAMPLES_SOURCE_DIR, WORK_DIR, PYTHON (empty without the bindings),
# VULKAN (ON: polyvol was built with polyvol::vulkan, so volumetric_frame must be built).
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${what}:\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc})")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
set(build ${WORK_DIR}/build)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${POLYVOL_BINARY_DIR} --prefix ${prefix}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed: ${rc}")
endif()
run("configure examples" ${CMAKE_COMMAND} -S ${EXAMPLES_SOURCE_DIR} -B ${build} -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_CXX_FLAGS=-O0 -DPOLYVOL_EXAMPLES_TABLE_SIZE=256x64)
run("build examples" ${CMAKE_COMMAND} --build ${build} -j 2)
run("lut_at_startup" ${build}/lut_at_startup ${build}/fog.exr)
if(VULKAN AND NOT EXISTS ${build}/volumetric_frame)
  message(FATAL_ERROR "the installed package offers no polyvol::vulkan: volumetric_frame was not built")
endif()
if(VULKAN)
  run("volumetric_frame" ${build}/volumetric_frame ${build}/fog.exr ${WORK_DIR}/frame.png)
  if(NOT run_output MATCHES "validation layer: on")
    message(FATAL_ERROR "volumetric_frame ran without the validation layer (Debian: vulkan-validationlayers)")
  endif()
  file(READ ${WORK_DIR}/frame.png signature LIMIT 8 HEX)
  if(NOT signature STREQUAL "89504e470d0a1a0a")
    message(FATAL_ERROR "frame.png is not a PNG file (starts ${signature})")
  endif()
endif()
# The installed module: polyvol/ under the prefix's POLYVOL_PYTHON_INSTALL_DIR.
file(GLOB_RECURSE python_init ${prefix}/__init__.py)
list(FILTER python_init INCLUDE REGEX "/polyvol/__init__.py$")
if(PYTHON AND NOT python_init)
  message(FATAL_ERROR "the install holds no polyvol Python package")
endif()
if(PYTHON)
  list(GET python_init 0 python_init)
  get_filename_component(python_dir ${python_init} DIRECTORY)
  get_filename_component(python_dir ${python_dir} DIRECTORY)
  set(ENV{PYTHONPATH} ${python_dir})
  set(ENV{MPLBACKEND} Agg)
  set(ENV{PYTHONDONTWRITEBYTECODE} 1)
  execute_process(COMMAND ${PYTHON} -c "import matplotlib" RESULT_VARIABLE no_matplotlib OUTPUT_QUIET ERROR_QUIET)
  if(no_matplotlib)
    message(STATUS "make_figures.py: matplotlib is not installed; byte-compiling only")
    run("import polyvol (installed)" ${PYTHON} -c "import polyvol; print(polyvol.__file__)")
    run("make_figures.py (compile)" ${PYTHON} -c
        "import sys; compile(open(sys.argv[1]).read(), sys.argv[1], 'exec')" ${EXAMPLES_SOURCE_DIR}/make_figures.py)
  else()
    run("make_figures.py --quick" ${PYTHON} ${EXAMPLES_SOURCE_DIR}/make_figures.py ${WORK_DIR}/figures --quick)
  endif()
endif()
