# motion: robot model (urdfdom), kinematics (KDL), collision (FCL), planning (OMPL), swept volumes.
# FCL, OMPL, KDL and urdfdom stay private to this module.
file(GLOB_RECURSE MOTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(octoclear_motion ${MOTION_SOURCES})
add_library(octoclear::motion ALIAS octoclear_motion)
target_include_directories(octoclear_motion PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(octoclear_motion
  PUBLIC octoclear::world_model
  PRIVATE fcl octoclear_dep::ompl octoclear_dep::urdfdom octoclear_dep::kdl nlohmann_json::nlohmann_json)
target_link_libraries(octoclear_motion PRIVATE $<BUILD_INTERFACE:octoclear_json_field>)
