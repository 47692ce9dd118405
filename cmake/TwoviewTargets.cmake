# Helpers that keep every target's dependencies explicit.
include(GNUInstallDirs)
#
# twoview_library(NAME DIRS dir... [EXCLUDE regex] LINK lib... [PRIVATE lib...])
#   One shared library per layer from the .cc files of the listed folders (relative to the
#   calling CMakeLists). Shared, so that the static registrations of matchers, masks, solvers,
#   ... (geometry/util/registry.h) run whenever the library is loaded: a static library would
#   drop the object files nothing refers to, and their registrations with them.
#
#   Installed with the exported targets (cmake/TwoviewInstall.cmake).
#
# twoview_add_test(NAME name SOURCES file... LINK lib...)
#   One GoogleTest executable; every test case is registered with ctest on its own.

function(twoview_library name)
  cmake_parse_arguments(A "" "EXCLUDE" "DIRS;LINK;PRIVATE" ${ARGN})
  set(sources)
  foreach(dir ${A_DIRS})
    file(GLOB found CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cc)
    list(APPEND sources ${found})
  endforeach()
  if(A_EXCLUDE)
    list(FILTER sources EXCLUDE REGEX "${A_EXCLUDE}")
  endif()
  add_library(${name} SHARED ${sources})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/twoview>)
  target_link_libraries(${name} PUBLIC ${A_LINK} PRIVATE ${A_PRIVATE})
  # Installed as twoview::<layer> (twoview_geometry -> twoview::geometry), next to each other,
  # so that each finds the others through $ORIGIN.
  string(REGEX REPLACE "^twoview_" "" export_name ${name})
  set_target_properties(${name} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
    EXPORT_NAME ${export_name} INSTALL_RPATH "$ORIGIN")
  add_library(twoview::${export_name} ALIAS ${name})
  install(TARGETS ${name} EXPORT twoviewTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

function(twoview_add_test)
  cmake_parse_arguments(A "" "NAME" "SOURCES;LINK" ${ARGN})
  add_executable(${A_NAME} ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE ${A_LINK} GTest::gtest_main)
  target_compile_definitions(${A_NAME} PRIVATE
    TWOVIEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TWOVIEW_BINARY="$<TARGET_FILE:twoview>"
    TWOVIEW_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
  add_dependencies(${A_NAME} twoview)
  gtest_discover_tests(${A_NAME} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()
