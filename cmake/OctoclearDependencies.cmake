# Every dependency comes from Debian's packages (see scripts/install-deps.sh).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(octomap REQUIRED)
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
# Debian's VTK (pulled in by PCL's config) names MPI::MPI_C in its link interface without
# finding MPI; octoclear uses no VTK, so an empty stand-in target satisfies it.
if(NOT TARGET MPI::MPI_C)
  add_library(MPI::MPI_C INTERFACE IMPORTED)
endif()
find_package(PCL REQUIRED COMPONENTS common io search kdtree sample_consensus segmentation filters features surface)
find_package(Threads REQUIRED)

# Imported wrappers for the packages that only export variables.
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
