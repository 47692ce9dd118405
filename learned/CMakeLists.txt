# Matchers, masks and depth models on images (OpenCV). Files ending in _torch.cc are the only
# ones that include Torch headers (about 20 s and 1.2 GiB each to compile); when libtorch is
# found they form the plugin libtwoview_torch.so, which libtwoview_learned loads on the first
# use of a TorchScript model (learned/plugin/torch_plugin.h): libtorch's start-up costs a
# program 0.38 s, so nothing links it.
find_package(hwy REQUIRED)
set(TWOVIEW_LEARNED_DIRS image io flow masks sparse depth matching plugin)
twoview_library(twoview_learned
  DIRS ${TWOVIEW_LEARNED_DIRS}
  EXCLUDE "_torch\\.cc$"
  LINK twoview_geometry ${OpenCV_LIBS}
  PRIVATE Threads::Threads hwy::hwy ${CMAKE_DL_LIBS})  # Highway: SIMD kernels, dispatched at run time
target_include_directories(twoview_learned SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# The shipped learned-confidence model (docs/learned.md), found in the source tree.
set_source_files_properties(masks/learned_confidence.cc PROPERTIES COMPILE_DEFINITIONS
  TWOVIEW_CONFIDENCE_MODEL="${PROJECT_SOURCE_DIR}/data/models/confidence_dis.pt")
if(TWOVIEW_HAVE_TORCH)
  set(torch_sources)
  foreach(dir ${TWOVIEW_LEARNED_DIRS})
    file(GLOB found CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_torch.cc)
    list(APPEND torch_sources ${found})
  endforeach()
  add_library(twoview_torch MODULE ${torch_sources})
  target_link_libraries(twoview_torch PRIVATE twoview_learned ${TORCH_LIBRARIES})
  set_target_properties(twoview_torch PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib INSTALL_RPATH "$ORIGIN")
  install(TARGETS twoview_torch LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  target_compile_definitions(twoview_learned PUBLIC TWOVIEW_HAVE_TORCH=1
    PRIVATE TWOVIEW_TORCH_PLUGIN_FILE="$<TARGET_FILE_NAME:twoview_torch>")
endif()
