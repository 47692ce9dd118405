# Installs into a temporary prefix and builds a consumer project against it (find_package and
# pkg-config); needs the whole build, so it runs after the other tests have built everything.
# The consumer is compiled by the project's compiler; in a sanitizer build with the same
# sanitizers (an instrumented library needs their runtime in the program that loads it).
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test "-DCONSUMER_FLAGS=${TWOVIEW_SANITIZE_FLAGS}"
          -DCONSUMER_CXX=${CMAKE_CXX_COMPILER} -DHAVE_TORCH=${TWOVIEW_HAVE_TORCH} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600)
