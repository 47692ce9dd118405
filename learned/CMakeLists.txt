# Matchers, masks and depth models. Files ending in _torch.cc need libtorch and are only
# compiled when it was found (they are the only translation units that include Torch headers).
file(GLOB_RECURSE TWOVIEW_LEARNED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
file(GLOB_RECURSE TWOVIEW_LEARNED_TORCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_torch.cc)
if(TWOVIEW_LEARNED_TORCH_SOURCES)
  list(REMOVE_ITEM TWOVIEW_LEARNED_SOURCES ${TWOVIEW_LEARNED_TORCH_SOURCES})
endif()
add_library(twoview_learned STATIC ${TWOVIEW_LEARNED_SOURCES})
target_include_directories(twoview_learned PUBLIC ${PROJECT_SOURCE_DIR})
find_package(hwy REQUIRED)  # Highway: SIMD kernels of the plane sweep, dispatched at run time
target_link_libraries(twoview_learned PUBLIC twoview_geometry ${OpenCV_LIBS} PRIVATE hwy::hwy)
target_include_directories(twoview_learned PUBLIC ${OpenCV_INCLUDE_DIRS})
if(TWOVIEW_HAVE_TORCH AND TWOVIEW_LEARNED_TORCH_SOURCES)
  add_library(twoview_learned_torch STATIC ${TWOVIEW_LEARNED_TORCH_SOURCES})
  target_include_directories(twoview_learned_torch PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(twoview_learned_torch PRIVATE ${TORCH_LIBRARIES} PUBLIC twoview_geometry ${OpenCV_LIBS})
  target_compile_definitions(twoview_learned PUBLIC TWOVIEW_HAVE_TORCH=1)
  target_link_libraries(twoview_learned PUBLIC twoview_learned_torch)
endif()
