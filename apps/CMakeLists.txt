# apps: the octoclear command line; the only place that knows files, flags and exit codes.
# apps core (src/core/): the parts of the command line that are pure enough to unit-test on
# their own (the bench's bootstrap statistics, the --out directory); linked by the binary and
# by the apps unit tests, not installed.
file(GLOB APPS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp)
add_library(octoclear_apps_core STATIC ${APPS_CORE_SOURCES})
target_include_directories(octoclear_apps_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(octoclear_apps_core PUBLIC octoclear::world_model)
set_target_properties(octoclear_apps_core PROPERTIES POSITION_INDEPENDENT_CODE ON)  # also linkable into a module

file(GLOB_RECURSE APPS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER APPS_SOURCES EXCLUDE REGEX "/src/core/")
add_executable(octoclear ${APPS_SOURCES})
target_link_libraries(octoclear PRIVATE octoclear_apps_core
  octoclear::world_model octoclear::perception octoclear::motion octoclear::pddl octoclear::tamp
  CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads
  opencv_core opencv_imgproc)
target_compile_definitions(octoclear PRIVATE
  OCTOCLEAR_VERSION="${PROJECT_VERSION}"
  OCTOCLEAR_DATASETS_DIR="${OCTOCLEAR_DATASETS_DIR}")
# An installed octoclear (bin/) finds its robots in ../share/octoclear (cmake/OctoclearInstall.cmake).
set_property(SOURCE src/motion_factory.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  OCTOCLEAR_INSTALLED_DATA_DIR_FROM_BIN="../${CMAKE_INSTALL_DATADIR}/octoclear")
