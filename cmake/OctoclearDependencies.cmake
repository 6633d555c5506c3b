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

# Imported wrappers for the packages that only export variables (shared with the installed
# package's config, which needs the same names).
include(${CMAKE_CURRENT_LIST_DIR}/OctoclearImportedTargets.cmake)
