# `import bdem`: a pybind11 extension (bdem._bdem, the sources in src/) and the package around it
# (bdem/__init__.py), laid out in build/<preset>/python/bdem so that PYTHONPATH=build/<preset>/python
# imports it. Optional: without pybind11 (Debian: pybind11-dev) and Python's headers (python3-dev)
# the rest of bdem builds as before.
#
# Debian's python3-numpy and python3-pytest are for /usr/bin/python3; an interpreter found first on
# PATH (pyenv, a virtual environment) may not have them, so the system one is preferred unless
# -DPython3_EXECUTABLE=... names another.
# Under BDEM_SANITIZE (the debug preset) the extension would need the sanitizers' runtime loaded
# before Python itself (LD_PRELOAD): not built there.
if(BDEM_SANITIZE)
  message(STATUS "bdem: Python module not built with BDEM_SANITIZE (build the release preset)")
  return()
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
if(Python3_FOUND)
  find_package(pybind11 2.10 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "bdem: Python module not built (needs pybind11-dev and python3-dev)")
  return()
endif()

set(BDEM_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
pybind11_add_module(bdem_python MODULE NO_EXTRAS
  src/module.cpp src/errors.cpp src/case.cpp src/commands.cpp src/results.cpp
  src/packing.cpp)
set_target_properties(bdem_python PROPERTIES OUTPUT_NAME _bdem
  LIBRARY_OUTPUT_DIRECTORY ${BDEM_PYTHON_DIR}/bdem)
target_link_libraries(bdem_python PRIVATE bdem_core)
# The package's Python half next to the extension, copied again whenever it changes.
set(_py_sources bdem/__init__.py bdem/results.py bdem/packing.py)
foreach(f IN LISTS _py_sources)
  configure_file(${f} ${BDEM_PYTHON_DIR}/${f} COPYONLY)
endforeach()

# cmake --install: into the interpreter's site folder for the install prefix, relative to it:
# its default scheme's platlib with the prefix taken off (Debian's scheme puts "local/" before
# it for a prefix of /usr: /usr/local/lib/python3.11/dist-packages, which is on sys.path).
execute_process(COMMAND ${Python3_EXECUTABLE} -c
  "import sysconfig; p = sysconfig.get_path('platlib', vars={'base': '@P@', 'platbase': '@P@'}); p = p[len('@P@/'):]; print(p[len('local/'):] if p.startswith('local/') else p, end='')"
  OUTPUT_VARIABLE _site_rel RESULT_VARIABLE _site_status)
if(NOT _site_status EQUAL 0 OR _site_rel STREQUAL "" OR IS_ABSOLUTE "${_site_rel}")
  set(_site_rel lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
endif()
set(BDEM_PYTHON_INSTALL_DIR ${_site_rel} CACHE STRING
  "Where `cmake --install` puts the bdem package (relative: under CMAKE_INSTALL_PREFIX)")
install(TARGETS bdem_python LIBRARY DESTINATION ${BDEM_PYTHON_INSTALL_DIR}/bdem)
install(FILES ${_py_sources} DESTINATION ${BDEM_PYTHON_INSTALL_DIR}/bdem)

# The pytest suite (python/tests), run by ctest with the module's folder on PYTHONPATH; skipped
# (ctest's SKIP_RETURN_CODE) only when pytest is missing.
add_test(NAME python_module
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${BDEM_PYTHON_DIR} BDEM_BINARY=$<TARGET_FILE:bdem>
    BDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR} BDEM_BUILD_DIR=${CMAKE_BINARY_DIR}
    BDEM_PYTHON_INSTALL_DIR=${BDEM_PYTHON_INSTALL_DIR} CMAKE_COMMAND=${CMAKE_COMMAND}
    ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_pytest.py -q
    ${CMAKE_CURRENT_SOURCE_DIR}/tests
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python_module PROPERTIES SKIP_RETURN_CODE 77 LABELS python TIMEOUT 600)
