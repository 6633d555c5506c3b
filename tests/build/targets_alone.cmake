# Proves that each library target's declared dependencies are complete and one-directional.
# One fresh configure of the source tree (tests and benchmarks off) with target_checks.cmake
# included, which checks each library's dependency closure against the layering; then each
# library's link check is built on its own, leaves first: the build compiles the library
# with only the include paths its declared dependencies give (a source that includes a
# header of an undeclared module fails to compile) and links all of its object files against
# only its declared dependencies (an undeclared library fails to link). Builds are
# incremental in the one tree (a library built for an earlier check is reused) and compiles
# go through LAUNCHER (ccache) when given. Put WORK_DIR beside the main build directory (same
# depth below the source tree): ccache's base_dir then sees the same relative paths and the
# compiles are cache hits, so the test takes seconds after a build.
#   cmake -DSOURCE_DIR=... -DWORK_DIR=... [-DLAUNCHER=ccache] [-DJOBS=2] -P targets_alone.cmake
foreach(v SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "targets_alone.cmake: -D${v}=... is required")
  endif()
endforeach()
if(NOT JOBS)
  set(JOBS 2)
endif()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    string(LENGTH "${out}" n)
    if(n GREATER 6000)  # the compiler's message is at the end
      math(EXPR from "${n} - 6000")
      string(SUBSTRING "${out}" ${from} -1 out)
    endif()
    message(FATAL_ERROR "failed (${rc}): ${cmd}\n${out}\n${err}")
  endif()
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
set(launcher)
if(LAUNCHER)
  set(launcher "-DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}")
endif()
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${WORK_DIR}"
    "-DCMAKE_PROJECT_octoclear_INCLUDE=${CMAKE_CURRENT_LIST_DIR}/target_checks.cmake" -DCMAKE_BUILD_TYPE=Release
    -DOCTOCLEAR_BUILD_TESTS=OFF -DOCTOCLEAR_BUILD_BENCHMARKS=OFF ${launcher})
message("the dependency closure of every library matches the layering")

foreach(module world_model pddl motion perception tamp)
  run(${CMAKE_COMMAND} --build "${WORK_DIR}" --target link_check_${module} --parallel ${JOBS})
  message("octoclear_${module}: compiles and links with its declared dependencies only")
endforeach()
file(REMOVE_RECURSE "${WORK_DIR}")
