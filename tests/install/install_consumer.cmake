# Installs the build into a fresh prefix, configures and builds examples/consumer against it
# and runs it on a recorded cloud; checks the installed executable finds its robots, its
# commands (lib/octoclear/liboctoclear_cli.so) and the ROS 1 bag plugin there.
# Run by CTest (tests/CMakeLists.txt, test `install_consumer`):
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DCLOUD=... [-DLAUNCHER=ccache] -P install_consumer.cmake
foreach(v BUILD_DIR SOURCE_DIR WORK_DIR CLOUD)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "install_consumer.cmake: -D${v}=... is required")
  endif()
endforeach()
if(NOT EXISTS "${CLOUD}")
  message("SKIPPED: recorded cloud ${CLOUD} is absent")
  return()
endif()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${cmd}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
foreach(f bin/octoclear lib/octoclear/liboctoclear_cli.so lib/octoclear/liboctoclear_bag_ros1.so lib/cmake/octoclear/octoclearConfig.cmake lib/cmake/octoclear/octoclearConfigVersion.cmake
          include/octoclear/tamp/clearance_planner.h include/octoclear/pddl/pddl.h
          lib/liboctoclear_pddl.a share/octoclear/robots/pr2_like.urdf
          share/octoclear/domains/clearance.pddl)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "the installed prefix has no ${f}")
  endif()
endforeach()

set(launcher)
if(LAUNCHER)
  set(launcher "-DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}")
endif()
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/consumer" -B "${WORK_DIR}/build"
    "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_BUILD_TYPE=Release ${launcher})
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
run("${WORK_DIR}/build/clear_table" "${CLOUD}")
if(NOT last_output MATCHES "perceived [1-9][0-9]* objects" OR NOT last_output MATCHES "PICKUP")
  message(FATAL_ERROR "clear_table printed no plan:\n${last_output}")
endif()
message("${last_output}")

# The installed executable resolves relative robot names inside its own prefix.
run("${prefix}/bin/octoclear" --robots-dir)
string(FIND "${last_output}" "${prefix}/share/octoclear/robots" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "installed octoclear looks for robots in ${last_output}, not in ${prefix}/share/octoclear/robots")
endif()

# The installed executable writes and reads a ROS 1 bag through its installed plugin.
run("${prefix}/bin/octoclear" scene generate --preset paper --objects 3 --seed 1 --out "${WORK_DIR}/scene" --quiet)
run("${prefix}/bin/octoclear" scene render --scene "${WORK_DIR}/scene/scene.json" --bag "${WORK_DIR}/bag/scene.bag")
run("${prefix}/bin/octoclear" bag info "${WORK_DIR}/bag/scene.bag")
if(NOT last_output MATCHES "sensor_msgs/PointCloud2")
  message(FATAL_ERROR "installed octoclear did not read its ROS 1 bag:\n${last_output}")
endif()
