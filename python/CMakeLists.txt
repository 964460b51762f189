# SPDX-License-Identifier: MIT
# The Python module `vibroimpact` (docs/python.md): a pybind11 extension `_core` over the
# public headers, and the pure-Python package around it. Built when Python (with its
# development files) and pybind11 are found; otherwise skipped with a message.
#
# Build tree: ${CMAKE_BINARY_DIR}/python is a package root (PYTHONPATH=build/release/python).
# Install: <prefix>/${VIBROIMPACT_PYTHON_INSTALL_DIR} (Debian's layout, lib/python3/dist-packages).

# Debian's interpreter unless the user names one: a pyenv or virtualenv python3 first on PATH
# would otherwise be found, whose headers and ABI differ from the Debian packages'.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the vibroimpact module")
endif()
find_package(Python 3.8 COMPONENTS Interpreter Development.Module QUIET)
if(NOT Python_FOUND)
  message(STATUS "vibroimpact: Python development files not found: the Python module is not built")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "vibroimpact: pybind11 not found: the Python module is not built")
  return()
endif()
message(STATUS "vibroimpact: Python module for ${Python_EXECUTABLE} (${Python_VERSION}), pybind11 ${pybind11_VERSION}")

# A static library linked into a shared module must be position independent. Without
# semantic interposition the PIC code is optimised like the executables' PIE code.
set_target_properties(vibroimpact_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(vibroimpact_lib PRIVATE -fno-semantic-interposition)
endif()

set(VIBROIMPACT_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/vibroimpact)
file(GLOB VIBROIMPACT_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(vibroimpact_python MODULE NO_EXTRAS ${VIBROIMPACT_PYTHON_SOURCES})
set_target_properties(vibroimpact_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${VIBROIMPACT_PYTHON_PACKAGE_DIR})
target_link_libraries(vibroimpact_python PRIVATE vibroimpact_lib)
vibroimpact_enable_warnings(vibroimpact_python)

# The pure-Python part, copied next to _core in the build tree (re-copied when it changes).
file(GLOB VIBROIMPACT_PYTHON_FILES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/vibroimpact/*.py ${CMAKE_CURRENT_SOURCE_DIR}/vibroimpact/*.pyi
  ${CMAKE_CURRENT_SOURCE_DIR}/vibroimpact/py.typed)
foreach(file ${VIBROIMPACT_PYTHON_FILES})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${VIBROIMPACT_PYTHON_PACKAGE_DIR}/${name} COPYONLY)
endforeach()

set(VIBROIMPACT_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where the Python package is installed, relative to the prefix (Debian's layout)")
install(TARGETS vibroimpact_python LIBRARY DESTINATION ${VIBROIMPACT_PYTHON_INSTALL_DIR}/vibroimpact)
install(FILES ${VIBROIMPACT_PYTHON_FILES} DESTINATION ${VIBROIMPACT_PYTHON_INSTALL_DIR}/vibroimpact)

if(VIBROIMPACT_BUILD_TESTS)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest, numpy"
                  RESULT_VARIABLE VIBROIMPACT_PYTEST_MISSING OUTPUT_QUIET ERROR_QUIET)
  if(VIBROIMPACT_PYTEST_MISSING)
    message(WARNING "vibroimpact: pytest or numpy missing for ${Python_EXECUTABLE}: the Python tests are not "
                    "added (scripts/install-deps.sh installs them)")
  else()
    # One ctest per test file, so that ctest runs them in parallel and names the failing one.
    file(GLOB VIBROIMPACT_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
    foreach(test_file ${VIBROIMPACT_PYTHON_TESTS})
      get_filename_component(test_name ${test_file} NAME_WE)
      add_test(NAME python.${test_name}
               COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file})
      set_tests_properties(python.${test_name} PROPERTIES TIMEOUT 300 LABELS python
        ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};MPLBACKEND=Agg;VIBROIMPACT_CLI=$<TARGET_FILE:vibroimpact>;VIBROIMPACT_SOURCE_DIR=${PROJECT_SOURCE_DIR};VIBROIMPACT_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
    endforeach()
    # `cmake --install` into a fresh prefix, then `import vibroimpact` from it with this Python.
    add_test(NAME python.install_and_import
             COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DPREFIX=${CMAKE_BINARY_DIR}/python_install_test
                     -DPYTHON=${Python_EXECUTABLE} -DSITE_DIR=${VIBROIMPACT_PYTHON_INSTALL_DIR}
                     -DEXAMPLE=${PROJECT_SOURCE_DIR}/examples/paper_constant_mass.toml
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_and_import.cmake)
    set_tests_properties(python.install_and_import PROPERTIES TIMEOUT 300 LABELS python)
  endif()
endif()
