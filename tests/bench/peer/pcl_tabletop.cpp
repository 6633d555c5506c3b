// The classic PCL tabletop pipeline, as a peer for timing `octoclear perceive` as a whole
// process (not part of the product): read a PCD, fit the support plane with RANSAC, take the
// points in the prism above its convex hull, split them into Euclidean clusters, and write
// every point's label (0 none, 1 table, 2 + k cluster k) as a binary-compressed PCD.
//   pcl_tabletop IN.pcd OUT_labels.pcd
#include <pcl/ModelCoefficients.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/extract_polygonal_prism_data.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/surface/convex_hull.h>

#include <cmath>
#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s IN.pcd OUT_labels.pcd\n", argv[0]);
    return 2;
  }
  using Cloud = pcl::PointCloud<pcl::PointXYZ>;
  Cloud::Ptr cloud(new Cloud);
  if (pcl::io::loadPCDFile(argv[1], *cloud) != 0) {
    std::fprintf(stderr, "%s: cannot read\n", argv[1]);
    return 2;
  }
  // Finite points only; `finite` maps back to the input's point order.
  pcl::IndicesPtr finite(new pcl::Indices);
  for (std::size_t i = 0; i < cloud->size(); ++i)
    if (std::isfinite((*cloud)[i].x) && std::isfinite((*cloud)[i].y) && std::isfinite((*cloud)[i].z))
      finite->push_back(static_cast<int>(i));

  pcl::PointCloud<pcl::PointXYZL> labels;
  labels.resize(cloud->size());
  labels.width = cloud->width;
  labels.height = cloud->height;
  labels.is_dense = cloud->is_dense;
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const auto& p = (*cloud)[i];
    labels[i].x = p.x, labels[i].y = p.y, labels[i].z = p.z, labels[i].label = 0;
  }

  // 1. The support plane: RANSAC, 1 cm inliers.
  pcl::SACSegmentation<pcl::PointXYZ> sac;
  sac.setModelType(pcl::SACMODEL_PLANE);
  sac.setMethodType(pcl::SAC_RANSAC);
  sac.setDistanceThreshold(0.01);
  sac.setMaxIterations(200);
  sac.setInputCloud(cloud);
  sac.setIndices(finite);
  pcl::PointIndices::Ptr plane(new pcl::PointIndices);
  pcl::ModelCoefficients coefficients;
  sac.segment(*plane, coefficients);
  int clusters_found = 0;
  if (!plane->indices.empty()) {
    for (int i : plane->indices) labels[i].label = 1;
    // 2. The prism above the plane's convex hull, 1-40 cm.
    Cloud::Ptr plane_points(new Cloud);
    pcl::copyPointCloud(*cloud, plane->indices, *plane_points);
    Cloud::Ptr hull(new Cloud);
    pcl::ConvexHull<pcl::PointXYZ> chull;
    chull.setInputCloud(plane_points);
    chull.setDimension(2);
    chull.reconstruct(*hull);
    pcl::PointIndices::Ptr above(new pcl::PointIndices);
    if (hull->size() >= 3) {
      pcl::ExtractPolygonalPrismData<pcl::PointXYZ> prism;
      prism.setInputCloud(cloud);
      prism.setIndices(finite);
      prism.setInputPlanarHull(hull);
      prism.setHeightLimits(0.01, 0.40);
      prism.segment(*above);
    }
    // 3. Euclidean clusters of the points above, 1.5 cm apart, at least 100 points.
    if (!above->indices.empty()) {
      pcl::IndicesPtr above_idx(new pcl::Indices(above->indices));
      pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
      tree->setInputCloud(cloud, above_idx);
      std::vector<pcl::PointIndices> clusters;
      pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
      ec.setClusterTolerance(0.015);
      ec.setMinClusterSize(100);
      ec.setMaxClusterSize(1000000);
      ec.setSearchMethod(tree);
      ec.setInputCloud(cloud);
      ec.setIndices(above_idx);
      ec.extract(clusters);
      for (const auto& c : clusters) {
        for (int i : c.indices) labels[i].label = static_cast<std::uint32_t>(2 + clusters_found);
        ++clusters_found;
      }
    }
  }
  if (pcl::io::savePCDFileBinaryCompressed(argv[2], labels) != 0) {
    std::fprintf(stderr, "%s: cannot write\n", argv[2]);
    return 2;
  }
  std::printf("plane %zu points, %d clusters\n", plane->indices.size(), clusters_found);
  return clusters_found > 0 ? 0 : 1;
}
