# The Python module `twoview` (pybind11): a package folder build/python/twoview/ holding
# __init__.py, the extension _twoview*.so and the .pyi stubs, importable from the build tree
# with PYTHONPATH=build/python. The extension links the layers' shared libraries through an
# RPATH: the build tree's lib/ while building, $ORIGIN-relative once installed.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the module (Debian's)")
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "twoview: Python module not built (needs /usr/bin/python3 and pybind11-dev)")
  return()
endif()
message(STATUS "twoview: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")

set(TWOVIEW_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/twoview)
file(GLOB TWOVIEW_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
pybind11_add_module(_twoview MODULE ${TWOVIEW_PYTHON_SOURCES})
target_include_directories(_twoview PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(_twoview PRIVATE twoview_experiments)
if(TARGET twoview_torch)  # the libtorch plugin, loaded on first use of a TorchScript model
  add_dependencies(_twoview twoview_torch)
endif()

# Installed next to Debian's Python: PREFIX/lib/python3.X/dist-packages/twoview (on the
# sys.path of /usr/bin/python3 for the prefixes /usr/local and /usr).
include(GNUInstallDirs)
set(TWOVIEW_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages" CACHE STRING
    "where the package twoview is installed, relative to CMAKE_INSTALL_PREFIX")
file(RELATIVE_PATH TWOVIEW_PYTHON_TO_LIB
     ${CMAKE_INSTALL_PREFIX}/${TWOVIEW_PYTHON_INSTALL_DIR}/twoview
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(_twoview PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${TWOVIEW_PYTHON_DIR}
  BUILD_RPATH ${PROJECT_BINARY_DIR}/lib
  INSTALL_RPATH "$ORIGIN/${TWOVIEW_PYTHON_TO_LIB}")

# The pure-Python part of the package, copied beside the extension.
file(GLOB TWOVIEW_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/twoview/*.py)
set(copied)
foreach(src ${TWOVIEW_PYTHON_FILES})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${TWOVIEW_PYTHON_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${TWOVIEW_PYTHON_DIR}/${name}
                     DEPENDS ${src} COMMENT "twoview/${name}")
  list(APPEND copied ${TWOVIEW_PYTHON_DIR}/${name})
endforeach()

# The stubs (.pyi) are written by importing the freshly built module: the options come from
# the same tables as the keyword arguments, so the stubs cannot go out of date.
add_custom_command(OUTPUT ${TWOVIEW_PYTHON_DIR}/__init__.pyi ${TWOVIEW_PYTHON_DIR}/solvers.pyi
                          ${TWOVIEW_PYTHON_DIR}/viz.pyi ${TWOVIEW_PYTHON_DIR}/py.typed
                   COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
                           ${TWOVIEW_PYTHON_SANITIZE_ENV} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen_stubs.py ${TWOVIEW_PYTHON_DIR}
                   DEPENDS _twoview ${copied} ${CMAKE_CURRENT_SOURCE_DIR}/gen_stubs.py
                   COMMENT "twoview: type stubs")
add_custom_target(twoview_python ALL DEPENDS ${copied} ${TWOVIEW_PYTHON_DIR}/__init__.pyi)

install(TARGETS _twoview LIBRARY DESTINATION ${TWOVIEW_PYTHON_INSTALL_DIR}/twoview)
install(DIRECTORY ${TWOVIEW_PYTHON_DIR}/ DESTINATION ${TWOVIEW_PYTHON_INSTALL_DIR}/twoview
        FILES_MATCHING PATTERN "*.py" PATTERN "*.pyi" PATTERN "py.typed" PATTERN "__pycache__" EXCLUDE)

# The pytest suites of the module (the files of tests/python that import twoview), one ctest
# per file, against the build tree.
if(TWOVIEW_BUILD_TESTS)
  file(GLOB TWOVIEW_PYTHON_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/python/test_*.py)
  foreach(test ${TWOVIEW_PYTHON_TESTS})
    file(STRINGS ${test} imports_module REGEX "^import twoview$")
    if(NOT imports_module)
      continue()
    endif()
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME python_${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python_${name} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;TWOVIEW_BINARY=$<TARGET_FILE:twoview>;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1;${TWOVIEW_PYTHON_SANITIZE_ENV}")
  endforeach()
endif()
