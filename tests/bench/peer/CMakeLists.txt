# The classic PCL tabletop pipeline (RANSAC plane, prism, Euclidean clusters): a peer to time
# `octoclear perceive` against as a whole process (docs/performance.md). Not part of the
# product; it needs more of PCL than octoclear links.
find_package(PCL REQUIRED COMPONENTS common io search kdtree sample_consensus segmentation filters surface)
add_executable(pcl_tabletop pcl_tabletop.cpp)
target_include_directories(pcl_tabletop PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(pcl_tabletop PRIVATE ${PCL_LIBRARIES})
