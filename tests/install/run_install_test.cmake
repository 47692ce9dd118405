# ctest install_consumer: installs the build into a temporary prefix, then builds a tiny
# consumer project against it twice, with find_package(twoview) and with pkg-config, and runs
# both and the installed `twoview` (which must find its libraries and share/twoview/ data).
# -DBUILD_DIR, -DSOURCE_DIR, -DWORK_DIR, -DCONSUMER_CXX (the compiler), -DCONSUMER_FLAGS (a
# ;-list of extra compile and link flags: the sanitizers of a sanitizer build).
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${cmd}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

string(REPLACE ";" " " consumer_flags "${CONSUMER_FLAGS}")
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f lib/cmake/twoview/twoviewConfig.cmake lib/cmake/twoview/twoviewConfigVersion.cmake
          lib/pkgconfig/twoview.pc include/twoview/geometry/pose/estimate_relative_pose.h
          share/twoview/paper/kitti_depth.csv share/twoview/models/confidence_dis.pt bin/twoview)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()

# find_package(twoview)
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/consumer -B ${WORK_DIR}/consumer -G Ninja
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CONSUMER_CXX} "-DCMAKE_CXX_FLAGS=${consumer_flags}")
run(${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
run(${WORK_DIR}/consumer/consumer)
message(STATUS "find_package consumer: ${last_output}")

# pkg-config
set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
run(pkg-config --cflags --libs twoview)
string(STRIP "${last_output}" flags)
separate_arguments(flags UNIX_COMMAND "${flags}")
run(${CONSUMER_CXX} -std=c++17 -O1 ${CONSUMER_FLAGS} ${SOURCE_DIR}/tests/install/consumer/main.cc -o ${WORK_DIR}/consumer_pc ${flags})
run(${WORK_DIR}/consumer_pc)
message(STATUS "pkg-config consumer: ${last_output}")

# The installed program: its libraries through RPATH, the paper's tables from share/twoview.
run(${prefix}/bin/twoview --version)
run(ldd ${prefix}/bin/twoview)
string(FIND "${last_output}" "${BUILD_DIR}/lib" from_build)
string(FIND "${last_output}" "not found" missing)
string(FIND "${last_output}" "${prefix}/bin/../lib/libtwoview_experiments" installed)
if(NOT from_build EQUAL -1 OR NOT missing EQUAL -1 OR installed EQUAL -1)
  message(FATAL_ERROR "installed twoview does not load the installed libraries:\n${last_output}")
endif()
execute_process(COMMAND ${prefix}/bin/twoview report --reported paper:no_such_table
                WORKING_DIRECTORY ${WORK_DIR} ERROR_VARIABLE err OUTPUT_QUIET RESULT_VARIABLE rc)
string(FIND "${err}" "${prefix}/share/twoview/paper/no_such_table.csv" at)
if(at EQUAL -1)
  message(FATAL_ERROR "installed twoview does not read share/twoview/paper: ${err}")
endif()
run(${prefix}/bin/twoview report --reported paper:kitti_depth)

# The installed libtorch plugin: loaded from beside the installed libraries on first use (a
# missing plugin is an error naming it).
if(HAVE_TORCH)
  run(${prefix}/bin/twoview flow --image0 ${SOURCE_DIR}/data/sample/tum_fr3/rgb0.png
      --image1 ${SOURCE_DIR}/data/sample/tum_fr3/rgb1.png
      --matcher torchscript:${SOURCE_DIR}/tests/data/torchscript/known_flow.pt
      --output ${WORK_DIR}/torchscript_flow.npy --json ${WORK_DIR}/torchscript_flow.json)
endif()
