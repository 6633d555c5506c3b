# world_model: the vocabulary every other module speaks (geometry, Scene, clouds, maps, voxels).
file(GLOB_RECURSE WORLD_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(octoclear_world_model ${WORLD_MODEL_SOURCES})
add_library(octoclear::world_model ALIAS octoclear_world_model)
target_include_directories(octoclear_world_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# Eigen and OctoMap types appear in public headers; JSON, PNG and SQLite stay private. The ROS 1
# bag libraries are not linked at all: the ROS 1 bag plugin below holds them, loaded with
# dlopen on the first .bag (src/bag_ros1.cpp).
target_link_libraries(octoclear_world_model
  PUBLIC Eigen3::Eigen octoclear_dep::octomap
  PRIVATE nlohmann_json::nlohmann_json PNG::PNG SQLite::SQLite3 ${CMAKE_DL_LIBS})
target_compile_definitions(octoclear_world_model PRIVATE
  OCTOCLEAR_VERSION="${PROJECT_VERSION}")

# The ROS 1 bag plugin, liboctoclear_bag_ros1.so: rosbag_storage pulls in some 20 libraries
# (libpython among them) that a process reading no .bag should not load. It links no octoclear
# library (world_model encodes and decodes the clouds) and exports one symbol.
add_library(octoclear_bag_ros1 MODULE ${CMAKE_CURRENT_SOURCE_DIR}/bag_ros1_plugin/bag_ros1_plugin.cpp)
target_include_directories(octoclear_bag_ros1 PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(octoclear_bag_ros1 PRIVATE Eigen3::Eigen octoclear_dep::rosbag)
target_compile_definitions(octoclear_bag_ros1 PRIVATE OCTOCLEAR_VERSION="${PROJECT_VERSION}")
set_target_properties(octoclear_bag_ros1 PROPERTIES
  PREFIX "lib" OUTPUT_NAME octoclear_bag_ros1
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Where it lives and how it links: octoclear_link_loaded_module in the top-level CMakeLists.txt.
octoclear_link_loaded_module(octoclear_bag_ros1 ${CMAKE_CURRENT_SOURCE_DIR}/bag_ros1_plugin/exports.map)
target_compile_definitions(octoclear_world_model PRIVATE
  OCTOCLEAR_PLUGIN_RELATIVE_DIR="${OCTOCLEAR_PLUGIN_RELATIVE_DIR}"
  OCTOCLEAR_PLUGIN_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/octoclear"
  OCTOCLEAR_PLUGIN_BUILD_DIR="${OCTOCLEAR_PLUGIN_BUILD_DIR}")
# Whatever is built with world_model can read bags.
add_dependencies(octoclear_world_model octoclear_bag_ros1)

# The one JSON field reader (json_field/json_field.h): header-only and private. The modules
# that read JSON files (world_model, perception, motion, tamp) link it PRIVATE, no public
# header includes it, and it is never installed.
add_library(octoclear_json_field INTERFACE)
target_include_directories(octoclear_json_field INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/json_field)
target_link_libraries(octoclear_json_field INTERFACE nlohmann_json::nlohmann_json)
target_link_libraries(octoclear_world_model PRIVATE $<BUILD_INTERFACE:octoclear_json_field>)
