# Tests: GoogleTest through CTest, one executable per module and kind.
#   tests/<module>/unit/*.cpp         -> octoclear_<module>_unit_tests         (label: unit)
#   tests/<module>/integration/*.cpp  -> octoclear_<module>_integration_tests  (label: integration)
#   tests/regression/*.cpp            -> octoclear_regression_tests            (label: regression)
#   tests/bench/*.cpp                 -> bench_<name> (Google Benchmark; not run by ctest)
#   tests/bench/peer/                 -> pcl_tabletop (the classic PCL pipeline, a timing peer)
find_package(GTest REQUIRED)
include(GoogleTest)

set(OCTOCLEAR_TEST_DEFINITIONS
  OCTOCLEAR_SOURCE_DIR="${OCTOCLEAR_SOURCE_DIR}"
  OCTOCLEAR_DATASETS_DIR="${OCTOCLEAR_DATASETS_DIR}"
  OCTOCLEAR_SHARED_DIR="${OCTOCLEAR_SHARED_DIR}"
  OCTOCLEAR_BINARY="$<TARGET_FILE:octoclear>")

add_library(octoclear_test_support INTERFACE)
target_include_directories(octoclear_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(octoclear_test_support INTERFACE ${OCTOCLEAR_TEST_DEFINITIONS})

function(octoclear_add_test_suite name label)
  file(GLOB sources CONFIGURE_DEPENDS ${ARGN})
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE
    octoclear::world_model octoclear::perception octoclear::motion octoclear::pddl octoclear::tamp
    octoclear_test_support GTest::gtest GTest::gtest_main GTest::gmock
    nlohmann_json::nlohmann_json Threads::Threads)
  add_dependencies(${name} octoclear)
  gtest_discover_tests(${name}
    DISCOVERY_TIMEOUT 120
    PROPERTIES LABELS ${label} ENVIRONMENT "OCTOCLEAR_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endfunction()

foreach(module world_model perception motion pddl tamp apps)
  octoclear_add_test_suite(octoclear_${module}_unit_tests unit
    ${CMAKE_CURRENT_SOURCE_DIR}/${module}/unit/*.cpp)
  octoclear_add_test_suite(octoclear_${module}_integration_tests integration
    ${CMAKE_CURRENT_SOURCE_DIR}/${module}/integration/*.cpp)
endforeach()
# The launcher's test compares `--version` with the project's version.
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/apps/integration/launcher_cli_test.cpp APPEND PROPERTY
             COMPILE_DEFINITIONS OCTOCLEAR_VERSION_FOR_TESTS="${PROJECT_VERSION}")
octoclear_add_test_suite(octoclear_regression_tests regression
  ${CMAKE_CURRENT_SOURCE_DIR}/regression/*.cpp)

# The cluster test: a single-node Slurm started in the test's own temporary directory runs a
# small bench as a job array and merges it (skipped, saying why, without slurm-wlm and munge).
add_test(NAME cluster.slurm_bench
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_bench_test.sh $<TARGET_FILE:octoclear> ${OCTOCLEAR_SOURCE_DIR})
set_tests_properties(cluster.slurm_bench PROPERTIES LABELS cluster SKIP_RETURN_CODE 77 TIMEOUT 600)

# The bad-input catalogue (docs/reliability.md): every case of catalogue/cases.tsv run against
# the octoclear binary, checking exit code, message, untouched inputs and no output left.
add_test(NAME bad_input_catalogue
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/catalogue/run_catalogue.sh $<TARGET_FILE:octoclear>
          ${OCTOCLEAR_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/catalogue)
set_tests_properties(bad_input_catalogue PROPERTIES LABELS integration TIMEOUT 600)

# The apps unit tests test the apps core (apps/src/core/) on its own.
target_link_libraries(octoclear_apps_unit_tests PRIVATE octoclear_apps_core)

if(OCTOCLEAR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  foreach(src ${bench_sources})
    get_filename_component(stem ${src} NAME_WE)
    add_executable(${stem} ${src})
    target_link_libraries(${stem} PRIVATE
      octoclear::world_model octoclear::perception octoclear::motion octoclear::pddl octoclear::tamp
      octoclear_test_support benchmark::benchmark nlohmann_json::nlohmann_json)
  endforeach()
  add_subdirectory(bench/peer)
endif()

# The installed package: every public header compiles on its own with only its module's public
# usage requirements (no PCL, FCL, OMPL or KDL include paths), none names those libraries, and
# a consumer builds and runs against `cmake --install` into a temporary prefix.
# <module>/include/ and, for a library inside another module's folder, <module>/<lib>/include/.
file(GLOB_RECURSE octoclear_public_headers CONFIGURE_DEPENDS
     ${OCTOCLEAR_SOURCE_DIR}/*/include/octoclear/*.h ${OCTOCLEAR_SOURCE_DIR}/*/*/include/octoclear/*.h)
set(header_check_sources)
foreach(h ${octoclear_public_headers})
  string(REGEX REPLACE "^.*/include/(octoclear/([a-z_]+)/.*)$" "\\1" rel "${h}")
  string(REGEX REPLACE "[/.]" "_" stem "${rel}")
  set(src ${CMAKE_CURRENT_BINARY_DIR}/header_check/${stem}.cpp)
  file(CONFIGURE OUTPUT ${src} CONTENT "#include \"${rel}\"\n#include \"${rel}\"\n")
  list(APPEND header_check_sources ${src})
endforeach()
add_library(octoclear_header_check OBJECT ${header_check_sources})
target_link_libraries(octoclear_header_check PRIVATE
  octoclear::world_model octoclear::perception octoclear::motion octoclear::pddl octoclear::tamp)
add_test(NAME public_headers_hide_private_dependencies
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${OCTOCLEAR_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/install/header_scan.cmake)
set_tests_properties(public_headers_hide_private_dependencies PROPERTIES LABELS unit)
find_program(OCTOCLEAR_CCACHE ccache)
# Each library target configures, compiles and links on its own with only its declared
# dependencies, and the dependency closure of each matches the layering (tests/build/). Its
# build tree sits beside this one (e.g. build-targets-alone/, ignored by git) so that ccache
# hits the compiles of this build; it is removed at the end. Not in a sanitizer build: the
# check configures without the sanitizer, so it would repeat the same test.
if(NOT OCTOCLEAR_SANITIZE)
  add_test(NAME library_targets_build_alone
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${OCTOCLEAR_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_BINARY_DIR}-targets-alone
                   -DLAUNCHER=${OCTOCLEAR_CCACHE} -DJOBS=2
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/build/targets_alone.cmake)
  set_tests_properties(library_targets_build_alone PROPERTIES LABELS unit TIMEOUT 1200)
endif()
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${OCTOCLEAR_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/tmp/install_consumer
                 -DCLOUD=${OCTOCLEAR_SHARED_DIR}/datasets/real/mosd/learn/learn0.pcd
                 -DLAUNCHER=${OCTOCLEAR_CCACHE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS integration SKIP_REGULAR_EXPRESSION "SKIPPED:")

# The world model's unit tests include the private JSON field reader (world_model/json_field/).
target_link_libraries(octoclear_world_model_unit_tests PRIVATE octoclear_json_field)

# Function lengths (docs/architecture.md): no function outside tests is over 120 lines, and the
# loop's (clearance_planner.cpp) and perception's (perceive.cpp) top-level functions are under
# 80. The checker scans the sources as text (tests/build/function_lengths.cpp); its self-test
# proves on a fixture that it reports a function one line too long. Not in a sanitizer build
# (which builds only the unit-test executables): a scan of the sources as text would repeat
# the same test.
if(NOT OCTOCLEAR_SANITIZE)
  add_executable(octoclear_function_lengths ${CMAKE_CURRENT_SOURCE_DIR}/build/function_lengths.cpp)
  add_test(NAME function_length_checker_finds_long_functions
           COMMAND ${CMAKE_COMMAND} -DCHECKER=$<TARGET_FILE:octoclear_function_lengths>
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/tmp/function_lengths
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/build/function_lengths_self_test.cmake)
  add_test(NAME functions_within_length_limits
           COMMAND octoclear_function_lengths 120 ${OCTOCLEAR_SOURCE_DIR} apps world_model motion perception tamp
                   --file-limit tamp/src/clearance_planner.cpp:79 perception/src/perceive.cpp:79)
  set_tests_properties(function_length_checker_finds_long_functions functions_within_length_limits
                       PROPERTIES LABELS unit)
endif()

# The apps integration and regression tests read runs.csv with the apps' own CSV reader
# (apps/src/core/csv.h, through apps/integration/e2e_cli_support.h).
target_link_libraries(octoclear_apps_integration_tests PRIVATE octoclear_apps_core)
target_link_libraries(octoclear_regression_tests PRIVATE octoclear_apps_core)
