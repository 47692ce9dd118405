# One GoogleTest executable per test file, in the folder mirroring what it tests; each links
# only the layer it tests (every test case runs in its own process, and loading OpenCV and
# libtorch costs ~0.8 s CPU per process, so pure-geometry suites link twoview_geometry alone).
include(GoogleTest)
add_subdirectory(baselines)
add_subdirectory(cli)
add_subdirectory(experiments)
add_subdirectory(geometry)
add_subdirectory(install)
add_subdirectory(learned)
add_subdirectory(scripts)
