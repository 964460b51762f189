# SPDX-License-Identifier: MIT
# ctest python.install_and_import: installs the build into a fresh prefix and imports the
# module from there with the given Python (PYTHONPATH = PREFIX/SITE_DIR only), then simulates.
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
set(script "
import sys, vibroimpact
prefix = sys.argv[1]
assert vibroimpact.__file__.startswith(prefix), vibroimpact.__file__
assert vibroimpact._core.__file__.startswith(prefix), vibroimpact._core.__file__
r = vibroimpact.simulate(vibroimpact.Case.from_file(sys.argv[2]))
assert r.status == 'finished' and len(r.impacts) > 100, (r.status, len(r.impacts))
print('imported', vibroimpact.__file__, vibroimpact.__version__, len(r.impacts), 'impacts')
")
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=PYTHONHOME PYTHONPATH=${PREFIX}/${SITE_DIR}
                        ${PYTHON} -c "${script}" ${PREFIX} ${EXAMPLE}
                WORKING_DIRECTORY ${PREFIX} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(rc)
  message(FATAL_ERROR "import from the installed prefix failed (${rc})")
endif()
