# Sanitizer and fuzzing builds (each in its own build folder: `make test-sanitize`, `make fuzz`).
#
# Eigen stops assuming that malloc returns aligned memory when it sees AddressSanitizer and
# then frees memory that the uninstrumented OpenGV and Ceres allocated with plain malloc
# through its own handmade aligned free (every RANSAC path aborted in
# Eigen::internal::handmade_aligned_free, freeing OpenGV's complexEssentials_t).
# EIGEN_MALLOC_ALREADY_ALIGNED=1 makes our code agree with the libraries again (glibc's
# malloc is 16-byte aligned on x86-64, which is what Eigen needs without AVX).
if(TWOVIEW_SANITIZE OR TWOVIEW_FUZZ)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_compile_options(-fno-omit-frame-pointer -g)
endif()

if(TWOVIEW_SANITIZE)
  set(TWOVIEW_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined)
  add_compile_options(${TWOVIEW_SANITIZE_FLAGS})
  add_link_options(${TWOVIEW_SANITIZE_FLAGS})
  add_compile_definitions(TWOVIEW_SANITIZE=1)
endif()

if(TWOVIEW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TWOVIEW_FUZZ needs clang++ (libFuzzer): configure with CXX=clang++")
  endif()
  # Libraries get coverage instrumentation; the harnesses link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(TWOVIEW_SANITIZE=1)
endif()
