# Geometry: Eigen, OpenGV, Ceres only. No OpenCV, no image I/O.
file(GLOB_RECURSE TWOVIEW_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(twoview_geometry STATIC ${TWOVIEW_GEOMETRY_SOURCES})
target_include_directories(twoview_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(twoview_geometry PUBLIC Eigen3::Eigen opengv Ceres::ceres Threads::Threads)
