# The instrumented build (`make test-sanitize`, `make fuzz`, folder build-sanitize/).
#
# TWOVIEW_SANITIZE builds everything with AddressSanitizer + UndefinedBehaviorSanitizer.
# TWOVIEW_FUZZ (clang only) adds libFuzzer's coverage instrumentation to the same objects, so
# one build gives both the instrumented test suite and the fuzz harnesses (before, each
# check compiled everything once more in its own folder).
#
# Eigen stops assuming that malloc returns aligned memory when it sees AddressSanitizer and
# then frees memory that the uninstrumented OpenGV and Ceres allocated with plain malloc
# through its own handmade aligned free (every RANSAC path aborted in
# Eigen::internal::handmade_aligned_free, freeing OpenGV's complexEssentials_t).
# EIGEN_MALLOC_ALREADY_ALIGNED=1 makes our code agree with the libraries again (glibc's
# malloc is 16-byte aligned on x86-64, which is what Eigen needs without AVX).
#
# The build compiles at -O1 with line tables only (-g1 / -gline-tables-only): what
# AddressSanitizer recommends, enough for symbolized stack traces, and much less compile time
# than -O2 -g on our Eigen- and Ceres-heavy sources.
if(TWOVIEW_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TWOVIEW_FUZZ needs clang++ (libFuzzer): configure with CXX=clang++")
endif()
if(NOT TWOVIEW_SANITIZE AND NOT TWOVIEW_FUZZ)
  return()
endif()

add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1 TWOVIEW_SANITIZE=1)
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options(-fno-omit-frame-pointer -O1 -gline-tables-only)
else()
  add_compile_options(-fno-omit-frame-pointer -O1 -g1)
endif()
# TWOVIEW_SANITIZE_FLAGS: also what a program built against the instrumented libraries needs
# (tests/install builds one).
set(TWOVIEW_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined)
add_compile_options(${TWOVIEW_SANITIZE_FLAGS})
add_link_options(${TWOVIEW_SANITIZE_FLAGS})
if(TWOVIEW_FUZZ)
  # Coverage hooks everywhere; only the harnesses link libFuzzer's main (tests/fuzz).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# /usr/bin/python3 is not instrumented: importing the module (its tests and the stub
# generator) needs the AddressSanitizer runtime preloaded. Leak checking is off there: the
# interpreter keeps its allocations until exit on purpose.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-resource-dir
                  OUTPUT_VARIABLE clang_resource_dir OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(TWOVIEW_ASAN_RUNTIME ${clang_resource_dir}/lib/linux/libclang_rt.asan-x86_64.so)
  # Programs link the shared runtime too (clang links a static copy by default): a program
  # that a Python test starts inherits the preload, and two runtimes in one process abort.
  # The libraries leave the runtime's symbols to the program. The fuzz harnesses keep the
  # static runtime (property TWOVIEW_STATIC_LIBSAN): with libFuzzer, clang puts libstdc++
  # ahead of a shared runtime, which ASan refuses.
  set(shared_libsan -shared-libsan -Wl,-rpath,${clang_resource_dir}/lib/linux)
  add_link_options("$<$<AND:$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>,$<NOT:$<BOOL:$<TARGET_PROPERTY:TWOVIEW_STATIC_LIBSAN>>>>:${shared_libsan}>")
  list(APPEND TWOVIEW_SANITIZE_FLAGS ${shared_libsan})
else()
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE TWOVIEW_ASAN_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
if(NOT EXISTS ${TWOVIEW_ASAN_RUNTIME})
  message(FATAL_ERROR "AddressSanitizer runtime not found: ${TWOVIEW_ASAN_RUNTIME}")
endif()
set(TWOVIEW_PYTHON_SANITIZE_ENV
    "LD_PRELOAD=${TWOVIEW_ASAN_RUNTIME}" "ASAN_OPTIONS=detect_leaks=0:alloc_dealloc_mismatch=0")
