# Datasets, pipelines, studies and reports (twoview_experiments), the `twoview` program and the
# benchmarks. yaml-cpp (Debian libyaml-cpp-dev) parses study configs. DeMoN's HDF5 test sets
# (datasets/demon*.cc) need HDF5's C API (libhdf5-dev), LZ4 (liblz4-dev) for their depth maps
# and libwebp (libwebp-dev) for their images.
find_package(yaml-cpp REQUIRED)
enable_language(C)  # FindHDF5 probes the library with a C program
find_package(HDF5 REQUIRED COMPONENTS C)
find_path(LZ4_INCLUDE_DIR lz4.h REQUIRED)
find_library(LZ4_LIBRARY lz4 REQUIRED)
find_path(WEBP_INCLUDE_DIR webp/decode.h REQUIRED)
find_library(WEBP_LIBRARY webp REQUIRED)

twoview_library(twoview_experiments
  DIRS datasets io pipelines reports studies
  LINK twoview_baselines twoview_learned twoview_geometry ${OpenCV_LIBS}
       nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp Threads::Threads ${HDF5_C_LIBRARIES} ${LZ4_LIBRARY} ${WEBP_LIBRARY})
target_include_directories(twoview_experiments PRIVATE ${HDF5_C_INCLUDE_DIRS} ${LZ4_INCLUDE_DIR} ${WEBP_INCLUDE_DIR})
# `twoview report --reported paper:NAME` reads docs/paper/NAME.csv.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/reports/reported_rows.cc PROPERTIES
  COMPILE_DEFINITIONS TWOVIEW_PAPER_DIR="${PROJECT_SOURCE_DIR}/docs/paper")
# `type: rendered` datasets run learned/confidence/render_dataset.py (installed under
# share/twoview/confidence, cmake/TwoviewInstall.cmake).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/datasets/renderer_process.cc PROPERTIES
  COMPILE_DEFINITIONS TWOVIEW_RENDERER_SCRIPT="${PROJECT_SOURCE_DIR}/learned/confidence/render_dataset.py")

# Each subcommand registers itself (cli/command.h); the files are compiled into the program.
file(GLOB TWOVIEW_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(twoview ${TWOVIEW_CLI_SOURCES})
target_link_libraries(twoview PRIVATE twoview_experiments CLI11::CLI11 Threads::Threads)
set_target_properties(twoview PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
if(TARGET twoview_torch)  # loaded at run time, not linked: built with the program (and its tests)
  add_dependencies(twoview twoview_torch)
endif()

if(TWOVIEW_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    file(GLOB TWOVIEW_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc)
    foreach(src ${TWOVIEW_BENCH_SOURCES})
      get_filename_component(name ${src} NAME_WE)
      add_executable(${name} ${src})
      target_link_libraries(${name} PRIVATE twoview_experiments benchmark::benchmark)
      set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
    endforeach()
  endif()
endif()
