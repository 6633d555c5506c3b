# apps: the octoclear command line; the only place that knows files, flags and exit codes.
file(GLOB_RECURSE APPS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_executable(octoclear ${APPS_SOURCES})
target_link_libraries(octoclear PRIVATE
  octoclear::world_model octoclear::perception octoclear::motion octoclear::tamp
  CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads
  opencv_core opencv_imgproc opencv_imgcodecs)
target_compile_definitions(octoclear PRIVATE
  OCTOCLEAR_VERSION="${PROJECT_VERSION}"
  OCTOCLEAR_DATASETS_DIR="${OCTOCLEAR_DATASETS_DIR}")
