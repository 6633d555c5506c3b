# world_model: the vocabulary every other module speaks (geometry, Scene, clouds, maps, voxels).
file(GLOB_RECURSE WORLD_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(octoclear_world_model ${WORLD_MODEL_SOURCES})
add_library(octoclear::world_model ALIAS octoclear_world_model)
target_include_directories(octoclear_world_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# Eigen and OctoMap types appear in public headers; JSON and the bag libraries stay private.
target_link_libraries(octoclear_world_model
  PUBLIC Eigen3::Eigen octoclear_dep::octomap
  PRIVATE nlohmann_json::nlohmann_json PNG::PNG octoclear_dep::rosbag SQLite::SQLite3)
target_compile_definitions(octoclear_world_model PRIVATE
  OCTOCLEAR_VERSION="${PROJECT_VERSION}")
