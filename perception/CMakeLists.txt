# perception: cloud in, Scene out. PCL and OpenCV stay private to this module.
file(GLOB_RECURSE PERCEPTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(octoclear_perception ${PERCEPTION_SOURCES})
add_library(octoclear::perception ALIAS octoclear_perception)
target_include_directories(octoclear_perception PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(octoclear_perception
  PUBLIC octoclear::world_model
  PRIVATE octoclear_dep::pcl opencv_core opencv_imgproc nlohmann_json::nlohmann_json)
target_link_libraries(octoclear_perception PRIVATE $<BUILD_INTERFACE:octoclear_json_field>)
