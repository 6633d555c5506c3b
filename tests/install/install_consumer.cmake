# Installs the build into a fresh prefix, configures and builds examples/consumer against it
# and runs it on a recorded cloud; checks the installed executable finds its robots there.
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
foreach(f bin/octoclear lib/cmake/octoclear/octoclearConfig.cmake lib/cmake/octoclear/octoclearConfigVersion.cmake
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
