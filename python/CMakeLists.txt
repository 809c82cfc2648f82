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
target_link_libraries(_qpole PRIVATE qpole_jobs qpole_study_report qpole_tune qpole_sweep qpole_run
                      qpole_render qpole_env)
set_target_properties(_qpole PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${QPOLE_PYTHON_PACKAGE_DIR})

# The pure-Python layer, its type stubs (*.pyi) and the py.typed marker (PEP
# 561). configs/ is linked into the build-tree package, as an installed
# package holds a copy: qpole.configs_dir() and the C++ defaults
# (ResolveProjectPath, studies/project_paths.h) find it beside _qpole.
file(GLOB QPOLE_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/qpole/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/qpole/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/qpole/py.typed)
add_custom_target(qpole_python ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${QPOLE_PYTHON_PACKAGE_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${QPOLE_PY_SOURCES} ${QPOLE_PYTHON_PACKAGE_DIR}
  COMMAND ${CMAKE_COMMAND} -E create_symlink ${PROJECT_SOURCE_DIR}/configs ${QPOLE_PYTHON_PACKAGE_DIR}/configs
  DEPENDS _qpole ${QPOLE_PY_SOURCES}
  COMMENT "qpole Python package in ${QPOLE_PYTHON_PACKAGE_DIR}")

set(QPOLE_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Where cmake --install puts the qpole package, relative to the prefix")
install(TARGETS _qpole LIBRARY DESTINATION ${QPOLE_PYTHON_INSTALL_DIR}/qpole)
install(FILES ${QPOLE_PY_SOURCES} DESTINATION ${QPOLE_PYTHON_INSTALL_DIR}/qpole)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs DESTINATION ${QPOLE_PYTHON_INSTALL_DIR}/qpole)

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

# Packaging (label `packaging`; the sanitizer stage leaves these out, as they
# build, install and type-check rather than run qpole's code under test):
#   python_install_test  pip install . and python3 -m build into temporary
#                        venvs (tests/packaging/install_test.sh)
#   python_stubs_test    mypy over the stubs and typed user scripts, stubtest,
#                        docstrings (tests/packaging/stubs_test.py)
#   python_docs_test     the Sphinx API reference builds without a warning
#                        (docs/, tests/packaging/docs_test.sh)
# Each skips (CTest: Skipped), saying why, where Debian's tools are missing.
if(QPOLE_BUILD_TESTS)
  set(QPOLE_PACKAGING_DIR ${PROJECT_SOURCE_DIR}/tests/packaging)
  add_test(NAME python_install_test
           COMMAND bash ${QPOLE_PACKAGING_DIR}/install_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}
                   ${Python3_EXECUTABLE})
  add_test(NAME python_stubs_test
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${QPOLE_PACKAGING_DIR}/stubs_test.py)
  add_test(NAME python_docs_test
           COMMAND bash ${QPOLE_PACKAGING_DIR}/docs_test.sh ${PROJECT_SOURCE_DIR} ${Python3_EXECUTABLE}
                   ${CMAKE_CURRENT_BINARY_DIR}/docs-test)
  set_tests_properties(python_install_test python_stubs_test python_docs_test PROPERTIES
    LABELS packaging SKIP_RETURN_CODE 77 TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};QPOLE_PACKAGE_ROOT=${CMAKE_CURRENT_BINARY_DIR};QPOLE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  # It runs `cmake --build` on this build directory (nothing to do after a
  # build), so it runs alone.
  set_tests_properties(python_install_test PROPERTIES RUN_SERIAL TRUE)
endif()
