# Every dependency comes from Debian's packages (see scripts/install-deps.sh).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(octomap REQUIRED)
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(orocos_kdl REQUIRED)
# OpenCV only draws (imgproc); PNG files are written with libpng (world_model/png_writer.h).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(PNG REQUIRED)
# Debian's VTK (pulled in by PCL's config) names MPI::MPI_C in its link interface without
# finding MPI; octoclear uses no VTK, so an empty stand-in target satisfies it.
if(NOT TARGET MPI::MPI_C)
  add_library(MPI::MPI_C INTERFACE IMPORTED)
endif()
# perception uses PCL's k-d tree only; fewer components mean fewer libraries to load at start-up.
find_package(PCL REQUIRED COMPONENTS common kdtree)
find_package(Threads REQUIRED)

# Bags: ROS 1 bags through Debian's rosbag_storage, sensor_msgs and tf2_msgs (in the ROS 1 bag
# plugin only, which world_model loads on the first .bag); rosbag2 bags through SQLite 3. The catkin configs these packages install pull in
# ament_cmake, which needs Python's ament_package at configure time, so the headers and
# libraries are found directly instead.
find_package(SQLite3 REQUIRED)
find_path(OCTOCLEAR_ROSBAG_INCLUDE_DIR rosbag/bag.h)
find_path(OCTOCLEAR_SENSOR_MSGS_INCLUDE_DIR sensor_msgs/PointCloud2.h)
find_path(OCTOCLEAR_TF2_MSGS_INCLUDE_DIR tf2_msgs/TFMessage.h)
find_path(OCTOCLEAR_PLUGINLIB_INCLUDE_DIR pluginlib/class_loader.hpp PATH_SUFFIXES pluginlib)
find_path(OCTOCLEAR_CLASS_LOADER_INCLUDE_DIR class_loader/class_loader.hpp PATH_SUFFIXES class_loader)
find_path(OCTOCLEAR_RCPPUTILS_INCLUDE_DIR rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils)
find_path(OCTOCLEAR_RCUTILS_INCLUDE_DIR rcutils/types.h PATH_SUFFIXES rcutils)
find_path(OCTOCLEAR_AMENT_INDEX_INCLUDE_DIR ament_index_cpp/get_package_prefix.hpp PATH_SUFFIXES ament_index_cpp)
foreach(_dir ROSBAG SENSOR_MSGS TF2_MSGS PLUGINLIB CLASS_LOADER RCPPUTILS RCUTILS AMENT_INDEX)
  if(NOT OCTOCLEAR_${_dir}_INCLUDE_DIR)
    message(FATAL_ERROR "ROS bag headers not found (${_dir}): run scripts/install-deps.sh "
                        "(librosbag-storage-dev libsensor-msgs-dev libtf2-msgs-dev)")
  endif()
endforeach()
set(OCTOCLEAR_ROSBAG_INCLUDE_DIRS
  ${OCTOCLEAR_ROSBAG_INCLUDE_DIR} ${OCTOCLEAR_SENSOR_MSGS_INCLUDE_DIR} ${OCTOCLEAR_TF2_MSGS_INCLUDE_DIR}
  ${OCTOCLEAR_PLUGINLIB_INCLUDE_DIR} ${OCTOCLEAR_CLASS_LOADER_INCLUDE_DIR} ${OCTOCLEAR_RCPPUTILS_INCLUDE_DIR}
  ${OCTOCLEAR_RCUTILS_INCLUDE_DIR} ${OCTOCLEAR_AMENT_INDEX_INCLUDE_DIR})

# Imported wrappers for the packages that only export variables (shared with the installed
# package's config, which needs the same names).
include(${CMAKE_CURRENT_LIST_DIR}/OctoclearImportedTargets.cmake)
# The ROS 1 bag libraries: only the ROS 1 bag plugin (world_model/bag_ros1_plugin/) links them,
# so the installed package's config does not look for them.
if(NOT TARGET octoclear_dep::rosbag)
  set(_octoclear_rosbag_libs)
  foreach(_lib rosbag_storage roslz4 rostime cpp_common roscpp_serialization console_bridge boost_filesystem)
    find_library(OCTOCLEAR_LIB_${_lib} ${_lib})
    if(NOT OCTOCLEAR_LIB_${_lib})
      message(FATAL_ERROR "lib${_lib} not found: run scripts/install-deps.sh (librosbag-storage-dev)")
    endif()
    list(APPEND _octoclear_rosbag_libs ${OCTOCLEAR_LIB_${_lib}})
  endforeach()
  add_library(octoclear_dep::rosbag INTERFACE IMPORTED)
  set_target_properties(octoclear_dep::rosbag PROPERTIES INTERFACE_LINK_LIBRARIES "${_octoclear_rosbag_libs}")
  if(OCTOCLEAR_ROSBAG_INCLUDE_DIRS)
    set_target_properties(octoclear_dep::rosbag PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${OCTOCLEAR_ROSBAG_INCLUDE_DIRS}")
  endif()
endif()
