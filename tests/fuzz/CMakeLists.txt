# libFuzzer targets for every reader (docs/reliability.md). A project of its own, built by
# scripts/fuzz.sh with clang and -fsanitize=fuzzer,address,undefined. Each target compiles only
# the sources its reader needs, so the fuzz build stays small.
cmake_minimum_required(VERSION 3.22)
project(octoclear_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
get_filename_component(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

# The product's dependency list (the world model's cloud reader also reads bags: SQLite, and the
# ROS 1 bag plugin, which the fuzz targets do not build, through dlopen).
include(${ROOT}/cmake/OctoclearDependencies.cmake)

set(SAN -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g -O1)
add_compile_options(${SAN})
add_compile_definitions(OCTOCLEAR_VERSION="fuzz" OCTOCLEAR_DATASETS_DIR="${ROOT}/datasets"
                        OCTOCLEAR_TAMP_DOMAIN_DIR="${ROOT}/tamp/domains")
include_directories(${ROOT}/world_model/include ${ROOT}/perception/include ${ROOT}/motion/include
                    ${ROOT}/tamp/include ${ROOT}/tamp/pddl/include ${OCTOMAP_INCLUDE_DIRS}
                    ${ROOT}/world_model/json_field)

file(GLOB WM_SOURCES ${ROOT}/world_model/src/*.cpp)
add_library(fuzz_world_model STATIC ${WM_SOURCES})
target_link_libraries(fuzz_world_model PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json ${OCTOMAP_LIBRARIES}
                      PNG::PNG SQLite::SQLite3 ${CMAKE_DL_LIBS})

file(GLOB PDDL_SOURCES ${ROOT}/tamp/pddl/src/*.cpp)
add_library(fuzz_pddl_lib STATIC ${PDDL_SOURCES})
target_link_libraries(fuzz_pddl_lib PUBLIC fuzz_world_model)

# The plan.json reader, the validator and the point arm it replays plans with: no OMPL, FCL or
# OpenCV (the picture is in plan_picture.cpp, which is left out).
set(PLAN_SOURCES plan_io plan plan_rules problem footprint swept_region stacking validator point_arm_motion
    motion_interface)
list(TRANSFORM PLAN_SOURCES PREPEND ${ROOT}/tamp/src/)
list(TRANSFORM PLAN_SOURCES APPEND .cpp)
add_library(fuzz_plan_lib STATIC ${PLAN_SOURCES})
target_link_libraries(fuzz_plan_lib PUBLIC fuzz_world_model)

function(octoclear_fuzz_target name)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE fuzz_world_model Threads::Threads)
endfunction()

octoclear_fuzz_target(fuzz_pcd)
octoclear_fuzz_target(fuzz_ply)
octoclear_fuzz_target(fuzz_scene)
octoclear_fuzz_target(fuzz_perception_config ${ROOT}/perception/src/config.cpp)
octoclear_fuzz_target(fuzz_robot_config ${ROOT}/motion/src/robot_model.cpp ${ROOT}/motion/src/fcl_util.cpp
  ${ROOT}/motion/src/urdf_joint_graph.cpp)
target_include_directories(fuzz_robot_config PRIVATE ${ROOT}/motion/src ${urdfdom_INCLUDE_DIRS})
target_link_libraries(fuzz_robot_config PRIVATE ${urdfdom_LIBRARIES} tinyxml fcl)
octoclear_fuzz_target(fuzz_pddl)
target_link_libraries(fuzz_pddl PRIVATE fuzz_pddl_lib)
octoclear_fuzz_target(fuzz_plan)
target_link_libraries(fuzz_plan PRIVATE fuzz_plan_lib)
target_compile_definitions(fuzz_plan PRIVATE OCTOCLEAR_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
