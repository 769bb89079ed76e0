# SPDX-License-Identifier: Apache-2.0
# python_pip_install: `pip install --no-build-isolation --no-deps --target <tmp> <checkout>` builds
# the module through setup.py (its own CMake configure, python_bindings target only), offline
# (PIP_NO_INDEX), into a temporary directory; then `import polyvol` from there alone
# (PYTHONPATH = that directory; the source tree and the build tree are not on the path) and a
# tiny computation.  The CMake build tree (WORK_DIR/build) is kept between runs, so a second run
# rebuilds only what changed.  Inputs: PYTHON, SOURCE_DIR, WORK_DIR, CMAKE_ARGS.
set(target ${WORK_DIR}/site)
file(REMOVE_RECURSE ${target})
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env PIP_NO_INDEX=1 PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_CACHE_DIR=1
          POLYVOL_PIP_BUILD_DIR=${WORK_DIR}/build "POLYVOL_CMAKE_ARGS=${CMAKE_ARGS}"
          ${PYTHON} -m pip install --no-build-isolation --no-deps --target ${target} ${SOURCE_DIR}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pip install failed (${rc}):\n${out}\n${err}")
endif()
file(GLOB installed LIST_DIRECTORIES true RELATIVE ${target} ${target}/*)
message(STATUS "pip installed: ${installed}")

file(READ ${SOURCE_DIR}/CMakeLists.txt top)
string(REGEX MATCH "project\\(polyvol VERSION ([0-9.]+)" _ "${top}")
set(version ${CMAKE_MATCH_1})
# Run from the work directory so that neither the checkout nor a build tree can be what gets
# imported: the module must come from the pip target.  The computation: an isotropic medium
# (σ_s = 0.01, σ_a = 0.002) lit by a directional light, whose in-scatter over depth d has the
# closed form σ_s/(4π) (1 − e^{−σ_t d})/σ_t; both sides are a few double operations, so 1e-12
# relative leaves room for expm1-vs-exp rounding (a few ulps) and nothing else.
set(check [=[
import math, os, sys, polyvol
where = os.path.dirname(polyvol.__file__)
assert where.startswith(sys.argv[1]), where
assert polyvol.__version__ == sys.argv[2], (polyvol.__version__, sys.argv[2])
m = polyvol.Medium([polyvol.PhaseTerm("isotropic", 0.01)], 0.002)
l = polyvol.inscatter_directional(m, 0.5, 100.0)
ref = 0.01 / (4 * math.pi) * -math.expm1(-0.012 * 100.0) / 0.012
assert l.shape == (3,) and all(abs(x - ref) <= 1e-12 * ref for x in l), (list(l), ref)
print("polyvol", polyvol.__version__, "from", where, "in-scatter", l[0], "closed form", ref)
]=])
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${target} PYTHONNOUSERSITE=1 PYTHONDONTWRITEBYTECODE=1
                        ${PYTHON} -c "${check}" ${target} ${version}
                WORKING_DIRECTORY ${WORK_DIR}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "import from the pip target failed (${rc})")
endif()
