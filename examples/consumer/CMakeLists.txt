# A program that uses an installed octoclear: find_package(octoclear) and link its targets.
#   cmake -S examples/consumer -B build-example -DCMAKE_PREFIX_PATH=/where/octoclear/is/installed
#   cmake --build build-example && build-example/clear_table CLOUD.pcd
cmake_minimum_required(VERSION 3.22)
project(octoclear_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(octoclear 0.1 REQUIRED)
add_executable(clear_table clear_table.cpp)
target_link_libraries(clear_table PRIVATE octoclear::perception octoclear::tamp)
