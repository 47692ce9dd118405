# libFuzzer harnesses (TWOVIEW_FUZZ=ON, clang++): one executable per fuzz_*.cc, all built by
# the fuzz_all target; seed corpora in corpus/<harness>/ (make fuzz, run_fuzzers.sh).
file(GLOB TWOVIEW_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cc)
add_custom_target(fuzz_all)
foreach(src ${TWOVIEW_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE twoview_experiments)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz
                        TWOVIEW_STATIC_LIBSAN ON)
  add_dependencies(fuzz_all ${name})
endforeach()
