# apps: the octoclear command line; the only place that knows files, flags and exit codes.
file(GLOB_RECURSE APPS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_executable(octoclear ${APPS_SOURCES})
target_link_libraries(octoclear PRIVATE
  octoclear::world_model octoclear::perception octoclear::motion octoclear::pddl octoclear::tamp
  CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads
  opencv_core opencv_imgproc)
target_compile_definitions(octoclear PRIVATE
  OCTOCLEAR_VERSION="${PROJECT_VERSION}"
  OCTOCLEAR_DATASETS_DIR="${OCTOCLEAR_DATASETS_DIR}")
# An installed octoclear (bin/) finds its robots in ../share/octoclear (cmake/OctoclearInstall.cmake).
set_property(SOURCE src/motion_factory.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  OCTOCLEAR_INSTALLED_DATA_DIR_FROM_BIN="../${CMAKE_INSTALL_DATADIR}/octoclear")
