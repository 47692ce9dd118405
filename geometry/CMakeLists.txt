# Geometry: Eigen, OpenGV, Ceres (and Highway for the SIMD kernels of the scoring, the
# eight-point moments, Hartley's normalization and the cheirality count) only. No OpenCV, no
# image I/O. util/ is the base of every layer (registry, options table, timer, spec parsing) and
# depends on the C++ library alone, but for the choice of the SIMD target (simd_target.h).
find_package(hwy REQUIRED)
twoview_library(twoview_geometry
  DIRS util core solvers estimators robust pose refine structure synthetic metrics trajectory
  LINK Eigen3::Eigen opengv Ceres::ceres Threads::Threads
  PRIVATE hwy::hwy)  # Highway: SIMD kernels, dispatched at run time
# Every instruction set must give the scalar formula's values: no fused multiply-adds.
set_source_files_properties(estimators/sampson_block.cc solvers/epipolar_normal_matrix.cc
  solvers/hartley_normalization.cc pose/cheirality_kernel.cc
  PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
