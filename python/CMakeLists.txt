# The qpole Python package: the compiled core (_qpole, pybind11) and the
# pure-Python layer (qpole/*.py), assembled in <build>/python/qpole so that
# PYTHONPATH=<build>/python imports it; `cmake --install` puts it under
# <prefix>/lib/python3.X/site-packages.
#
# Debian's Python is the default (the python3 on PATH may be another one
# without numpy); pass -DPython3_EXECUTABLE=... to build for another.
option(QPOLE_BUILD_PYTHON "Build the Python module (needs python3-dev, numpy, pybind11)" ON)
if(NOT QPOLE_BUILD_PYTHON)
  return()
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python used for the qpole module")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 CONFIG)
if(NOT Python3_FOUND OR NOT Python3_NumPy_FOUND OR NOT pybind11_FOUND)
  message(WARNING "qpole: Python module not built (needs python3-dev, python3-numpy, "
                  "pybind11-dev; scripts/deps.sh installs them)")
  return()
endif()

set(QPOLE_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/qpole)
pybind11_add_module(_qpole src/module.cc src/env_bindings.cc src/run_bindings.cc)
target_link_libraries(_qpole PRIVATE qpole_study_report qpole_reproduce qpole_tune qpole_sweep qpole_run
                      qpole_render qpole_env)
set_target_properties(_qpole PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${QPOLE_PYTHON_PACKAGE_DIR})

file(GLOB QPOLE_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/qpole/*.py)
add_custom_target(qpole_python ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${QPOLE_PYTHON_PACKAGE_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${QPOLE_PY_SOURCES} ${QPOLE_PYTHON_PACKAGE_DIR}
  DEPENDS _qpole ${QPOLE_PY_SOURCES}
  COMMENT "qpole Python package in ${QPOLE_PYTHON_PACKAGE_DIR}")

set(QPOLE_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Where cmake --install puts the qpole package, relative to the prefix")
install(TARGETS _qpole LIBRARY DESTINATION ${QPOLE_PYTHON_INSTALL_DIR}/qpole)
install(FILES ${QPOLE_PY_SOURCES} DESTINATION ${QPOLE_PYTHON_INSTALL_DIR}/qpole)

if(QPOLE_BUILD_TESTS)
  # The pytest suite (tests/python/), against the package in the build tree.
  # Gymnasium 1.4.0 is found in ../shared/peers beside the source tree when
  # present; its tests skip (with the reason) otherwise.
  add_test(NAME python_test
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(python_test PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};QPOLE_SOURCE_DIR=${PROJECT_SOURCE_DIR};QPOLE_BINARY=$<TARGET_FILE:qpole>"
    TIMEOUT 600)
endif()
