# Datasets, pipelines, studies and reports (twoview_experiments), the `twoview` program and the
# benchmarks. yaml-cpp (Debian libyaml-cpp-dev) parses study configs.
find_package(yaml-cpp REQUIRED)
twoview_library(twoview_experiments
  DIRS datasets io pipelines reports studies
  LINK twoview_baselines twoview_learned twoview_geometry ${OpenCV_LIBS}
       nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp Threads::Threads)

# Each subcommand registers itself (cli/command.h); the files are compiled into the program.
file(GLOB TWOVIEW_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(twoview ${TWOVIEW_CLI_SOURCES})
target_link_libraries(twoview PRIVATE twoview_experiments CLI11::CLI11 Threads::Threads)
set_target_properties(twoview PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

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
