cmake_minimum_required(VERSION 3.22)
project(octoclear VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the benchmarks and the planner budgets assume an optimised build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(OCTOCLEAR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OCTOCLEAR_BUILD_TESTS "Build the tests" ON)
option(OCTOCLEAR_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)

if(OCTOCLEAR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options(-Wall -Wextra -Wno-deprecated-declarations)
# A library named on the link line but never used is not loaded at start-up.
add_link_options(LINKER:--as-needed)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(OctoclearDependencies)

# Modules loaded with dlopen (the command line's liboctoclear_cli.so, the ROS 1 bag plugin) live in
# <prefix>/lib/octoclear when installed, and in the build tree at the same place relative to the
# octoclear executable (apps/), so one rule relative to the executable finds them in both.
file(RELATIVE_PATH OCTOCLEAR_PLUGIN_RELATIVE_DIR ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/octoclear)
get_filename_component(OCTOCLEAR_PLUGIN_BUILD_DIR ${PROJECT_BINARY_DIR}/apps/${OCTOCLEAR_PLUGIN_RELATIVE_DIR} ABSOLUTE)
set(OCTOCLEAR_PLUGIN_INSTALL_SUBDIR ${CMAKE_INSTALL_LIBDIR}/octoclear)
# Links such a module: only the symbols of `exports_map` exported (every other reference binds
# inside the module), no undefined symbol left (except under the sanitizers, whose runtime
# resolves them), written to the plugin folder.
function(octoclear_link_loaded_module target exports_map)
  target_link_options(${target} PRIVATE LINKER:--version-script=${exports_map})
  set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${exports_map})
  if(NOT OCTOCLEAR_SANITIZE)
    target_link_options(${target} PRIVATE LINKER:--no-undefined)
  endif()
  set_target_properties(${target} PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${OCTOCLEAR_PLUGIN_BUILD_DIR})
endfunction()

set(OCTOCLEAR_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(OCTOCLEAR_DATASETS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/datasets)
# Recorded clouds live outside the repository (never committed); tests skip when absent.
set(OCTOCLEAR_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "Folder holding datasets/real and pddl/ipc (read-only test data)")

# Dependency order (one-directional):
#   world_model <- perception
#   world_model <- motion <- tamp
#   world_model <- pddl   <- tamp   (pddl is built from tamp/pddl/)
#   apps depends on all of them.
add_subdirectory(world_model)
add_subdirectory(perception)
add_subdirectory(motion)
add_subdirectory(tamp)
add_subdirectory(apps)
include(OctoclearInstall)

if(OCTOCLEAR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
