# octoclear_dep::<name>: imported targets for the dependencies whose CMake config only sets
# variables. Included by OctoclearDependencies.cmake (the build) and by octoclearConfig.cmake
# (an installed package), after the find_package calls.
if(NOT TARGET octoclear_dep::octomap)
  add_library(octoclear_dep::octomap INTERFACE IMPORTED)
  set_target_properties(octoclear_dep::octomap PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OCTOMAP_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OCTOMAP_LIBRARIES}")
endif()
if(NOT TARGET octoclear_dep::ompl)
  add_library(octoclear_dep::ompl INTERFACE IMPORTED)
  set_target_properties(octoclear_dep::ompl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES}")
endif()
if(NOT TARGET octoclear_dep::urdfdom)
  add_library(octoclear_dep::urdfdom INTERFACE IMPORTED)
  set_target_properties(octoclear_dep::urdfdom PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${urdfdom_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${urdfdom_LIBRARIES}")
endif()
if(NOT TARGET octoclear_dep::kdl)
  add_library(octoclear_dep::kdl INTERFACE IMPORTED)
  set_target_properties(octoclear_dep::kdl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${orocos_kdl_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${orocos_kdl_LIBRARIES}")
endif()
if(NOT TARGET octoclear_dep::pcl)
  add_library(octoclear_dep::pcl INTERFACE IMPORTED)
  set_target_properties(octoclear_dep::pcl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${PCL_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${PCL_LIBRARIES}")
endif()
# ROS 1 bag libraries (world_model links them PRIVATE; a static world_model passes them on).
# OCTOCLEAR_ROSBAG_INCLUDE_DIRS is set by the build (OctoclearDependencies.cmake) only.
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
