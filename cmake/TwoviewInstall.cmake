# `cmake --install build --prefix DIR` (and `make install PREFIX=DIR`):
#   lib/          libtwoview_{geometry,learned,baselines,experiments}.so (exported as twoview::*)
#   bin/twoview   finds its libraries through RPATH $ORIGIN/../lib
#   include/twoview/  the headers, in the source layout (#include "geometry/pose/estimate_relative_pose.h")
#   lib/cmake/twoview/  twoviewConfig.cmake, twoviewConfigVersion.cmake, twoviewTargets.cmake
#   lib/pkgconfig/twoview.pc
#   share/twoview/paper/*.csv (read by `twoview report --reported paper:NAME`), share/twoview/schema/,
#   share/twoview/models/confidence_dis.pt (the learned mask's default model),
#   share/twoview/confidence/*.py (the renderer of `type: rendered` study datasets)
include(CMakePackageConfigHelpers)

set_target_properties(twoview PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS twoview RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

foreach(layer geometry learned baselines experiments)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/twoview/${layer}
          FILES_MATCHING PATTERN "*.h" PATTERN "cli" EXCLUDE PATTERN "bench" EXCLUDE)
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/paper/ DESTINATION ${CMAKE_INSTALL_DATADIR}/twoview/paper
        FILES_MATCHING PATTERN "*.csv")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/schema/ DESTINATION ${CMAKE_INSTALL_DATADIR}/twoview/schema
        FILES_MATCHING PATTERN "*.json")
# The shipped learned-confidence model (found by learned/masks/learned_confidence.cc).
install(FILES ${PROJECT_SOURCE_DIR}/data/models/confidence_dis.pt DESTINATION ${CMAKE_INSTALL_DATADIR}/twoview/models)
# The renderer of rendered study datasets (found by experiments/datasets/renderer_process.cc).
install(FILES ${PROJECT_SOURCE_DIR}/learned/confidence/render_dataset.py
              ${PROJECT_SOURCE_DIR}/learned/confidence/render.py
              ${PROJECT_SOURCE_DIR}/learned/confidence/scene.py
              ${PROJECT_SOURCE_DIR}/learned/confidence/textures.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/twoview/confidence)

set(TWOVIEW_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/twoview)
install(EXPORT twoviewTargets NAMESPACE twoview:: DESTINATION ${TWOVIEW_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/twoviewConfig.cmake.in
  ${PROJECT_BINARY_DIR}/twoviewConfig.cmake INSTALL_DESTINATION ${TWOVIEW_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/twoviewConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/twoviewConfig.cmake ${PROJECT_BINARY_DIR}/twoviewConfigVersion.cmake
        DESTINATION ${TWOVIEW_CMAKE_DIR})

configure_file(${PROJECT_SOURCE_DIR}/cmake/twoview.pc.in ${PROJECT_BINARY_DIR}/twoview.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/twoview.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
