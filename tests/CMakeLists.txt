# One GoogleTest executable per test file, in the folder mirroring what it tests; each links
# only the layer it tests (every test case runs in its own process, and loading OpenCV's
# libraries costs ~0.1 s per process, so pure-geometry suites link twoview_geometry alone;
# libtorch is loaded only by the cases that run a TorchScript model).
include(GoogleTest)
add_subdirectory(baselines)
add_subdirectory(cli)
add_subdirectory(experiments)
add_subdirectory(geometry)
add_subdirectory(install)
add_subdirectory(learned)
add_subdirectory(scripts)

# Python tests of the confidence model's training code (pytest under /usr/bin/python3 with
# Debian's numpy, OpenCV, SciPy and torch), one ctest per file; skipped when those modules are
# missing. The suites that `import twoview` are registered by python/CMakeLists.txt.
execute_process(COMMAND /usr/bin/python3 -c "import pytest, numpy, cv2, scipy, torch"
                RESULT_VARIABLE TWOVIEW_PYTHON_TEST_DEPS OUTPUT_QUIET ERROR_QUIET)
file(GLOB TWOVIEW_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
foreach(py ${TWOVIEW_PYTHON_TESTS})
  file(STRINGS ${py} imports_module REGEX "^import twoview$")
  if(imports_module)
    continue()
  endif()
  if(NOT TWOVIEW_PYTHON_TEST_DEPS EQUAL 0)
    message(STATUS "twoview: ${py} skipped (/usr/bin/python3 lacks pytest/numpy/cv2/scipy/torch)")
    continue()
  endif()
  get_filename_component(name ${py} NAME_WE)
  add_test(NAME python_${name} COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${py}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
