# One GoogleTest executable per tests/test_*.cc file; each test case is registered with ctest.
include(GoogleTest)
file(GLOB_RECURSE TWOVIEW_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cc)
foreach(src ${TWOVIEW_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  # Pure-geometry suites link only the geometry library: every test case runs in its own
  # process, and a binary that links OpenCV + libtorch spends ~0.8 s CPU just loading them.
  if(name MATCHES "^test_(geometry|trajectory|depth_metrics)")
    target_link_libraries(${name} PRIVATE twoview_geometry GTest::gtest_main)
  else()
    target_link_libraries(${name} PRIVATE twoview_experiments GTest::gtest_main)
  endif()
  target_compile_definitions(${name} PRIVATE
    TWOVIEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TWOVIEW_BINARY="$<TARGET_FILE:twoview>"
    TWOVIEW_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
  add_dependencies(${name} twoview)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endforeach()

# Python tests (pytest under /usr/bin/python3 with Debian's numpy, OpenCV, SciPy and torch),
# one ctest per file; skipped when those modules are missing.
execute_process(COMMAND /usr/bin/python3 -c "import pytest, numpy, cv2, scipy, torch"
                RESULT_VARIABLE TWOVIEW_PYTHON_TEST_DEPS OUTPUT_QUIET ERROR_QUIET)
file(GLOB TWOVIEW_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
foreach(py ${TWOVIEW_PYTHON_TESTS})
  if(NOT TWOVIEW_PYTHON_TEST_DEPS EQUAL 0)
    message(STATUS "twoview: ${py} skipped (/usr/bin/python3 lacks pytest/numpy/cv2/scipy/torch)")
    continue()
  endif()
  get_filename_component(name ${py} NAME_WE)
  add_test(NAME python_${name} COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${py}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
