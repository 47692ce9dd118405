# Geometry: Eigen, OpenGV, Ceres only. No OpenCV, no image I/O. util/ is the base of every
# layer (registry, options table, timer, spec parsing) and depends on the C++ library alone.
twoview_library(twoview_geometry
  DIRS util core solvers estimators robust pose refine structure synthetic metrics trajectory
  LINK Eigen3::Eigen opengv Ceres::ceres Threads::Threads)
