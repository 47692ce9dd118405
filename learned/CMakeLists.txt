# Matchers, masks and depth models on images (OpenCV). Files ending in _torch.cc are the only
# ones that include Torch headers (about 20 s and 1.2 GiB each to compile); they are compiled
# into the library only when libtorch is found, and register their matchers and depth models
# themselves, so nothing else refers to Torch.
find_package(hwy REQUIRED)
set(TWOVIEW_LEARNED_DIRS image io flow masks sparse depth matching)
twoview_library(twoview_learned
  DIRS ${TWOVIEW_LEARNED_DIRS}
  EXCLUDE "_torch\\.cc$"
  LINK twoview_geometry ${OpenCV_LIBS}
  PRIVATE Threads::Threads hwy::hwy)  # Highway: SIMD kernels of the plane sweep, dispatched at run time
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
  target_sources(twoview_learned PRIVATE ${torch_sources})
  target_link_libraries(twoview_learned PRIVATE ${TORCH_LIBRARIES})
  target_compile_definitions(twoview_learned PUBLIC TWOVIEW_HAVE_TORCH=1)
endif()
