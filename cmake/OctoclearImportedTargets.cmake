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
  # With TinyXML, the XML reader urdfdom parses with (liburdfdom-dev depends on libtinyxml-dev,
  # and urdf_parser.h includes tinyxml.h): the URDF loader checks the joint graph with it first.
  find_library(OCTOCLEAR_LIB_tinyxml tinyxml)
  if(NOT OCTOCLEAR_LIB_tinyxml)
    message(FATAL_ERROR "libtinyxml not found: run scripts/install-deps.sh (liburdfdom-dev, libtinyxml-dev)")
  endif()
  add_library(octoclear_dep::urdfdom INTERFACE IMPORTED)
  set_target_properties(octoclear_dep::urdfdom PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${urdfdom_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${urdfdom_LIBRARIES};${OCTOCLEAR_LIB_tinyxml}")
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
