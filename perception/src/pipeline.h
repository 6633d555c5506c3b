#pragma once
// The stages of perceive(), each with its typed input and output (private to perception).
// The data flow: preprocess -> intrinsics -> table plane -> walls -> support points -> normals
// -> segmentation (graph, patches, convex merge, stack/neighbour splits, attach) -> shapes
// (fit, stacks, a valid scene) -> robot base -> map.
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "octoclear/perception/perception.h"
#include "octoclear/world_model/point_cloud.h"

namespace octoclear::perception::detail {

// ---------------------------------------------------------------------------------------------
// Shared geometry (pipeline_geometry.cpp).

/// Axial noise of Kinect-class sensors at range z, metres.
double kinectSigma(double z);

struct Plane {
  Vec3 n = Vec3::UnitZ();  ///< unit, towards the sensor
  double d = 0.0;          ///< n.p + d = 0
  double dist(const Vec3& p) const { return n.dot(p) + d; }
};

/// Least-squares plane through points (PCA); false for fewer than 3 points.
bool fitPlane(const std::vector<Vec3>& pts, Plane& out);

/// Union-find whose roots are the smallest member index (deterministic).
struct UnionFind {
  std::vector<int> p;
  explicit UnionFind(std::size_t n);
  int find(int x) {
    while (p[x] != x) {
      p[x] = p[p[x]];
      x = p[x];
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) p[b] = a; else p[a] = b;
  }
};

/// Voxel subsample of pts[idx]: one point (the first in order) per voxel of size `leaf`.
std::vector<int> voxelSubsample(const std::vector<Vec3>& pts, const std::vector<int>& idx, double leaf);

/// Seeded RANSAC for one plane on pts[idx]; `inliers` gets positions into idx.
bool ransacPlane(const std::vector<Vec3>& pts, const std::vector<int>& idx, double thr, int iterations,
                 std::mt19937& rng, Plane& best, std::vector<int>& inliers);

/// Largest connected piece of pts[idx]: voxels of size `cell` that touch (26-neighbourhood).
std::vector<int> largestCluster(const std::vector<Vec3>& pts, const std::vector<int>& idx, double cell);

/// A raster of a convex polygon's signed distance, for fast point-in-region tests. A cell's
/// distance is computed when a point first falls into it (most cells are never asked for).
struct PolygonRaster {
  Vec2 lo = Vec2::Zero();
  double cell = 0.01;
  int nx = 0, ny = 0;
  std::vector<Vec2> poly;
  mutable std::vector<float> sd;  ///< NaN: not computed yet
  PolygonRaster(const std::vector<Vec2>& poly, double margin, double cell_m);
  double at(const Vec2& q) const {
    const int i = static_cast<int>(std::floor((q.x() - lo.x()) / cell));
    const int j = static_cast<int>(std::floor((q.y() - lo.y()) / cell));
    if (i < 0 || j < 0 || i >= nx || j >= ny) return 1e9;
    float& v = sd[static_cast<std::size_t>(j) * nx + i];
    if (std::isnan(v)) v = cellDistance(i, j);
    return v;
  }

 private:
  float cellDistance(int i, int j) const;
};

/// An orthonormal basis (e1, e2) of the plane with normal n.
void planeBasis(const Vec3& n, Vec3& e1, Vec3& e2);

/// Circle through 2D points: algebraic fit refined by Gauss-Newton on the geometric distance.
bool fitCircle(const std::vector<Vec2>& q, Vec2& c, double& r);
/// fitCircle refitted without outliers (see pipeline_geometry.cpp); `trimmed_m` gets the last
/// threshold used, 0 when no point was left out.
bool fitCircleRobust(const std::vector<Vec2>& q, Vec2& c, double& r, double& trimmed_m);
/// The q-quantile (0..1) of v, by nth_element at floor(q (n - 1)); 0 for an empty v.
double percentile(std::vector<double> v, double q);

// ---------------------------------------------------------------------------------------------
// Stages.

/// Preprocess: the cloud's points in S, the finite ones within the range.
struct Preprocessed {
  std::vector<Vec3> P;       ///< S, one per input point; NaN where not finite
  std::vector<int> valid;    ///< finite and within [min_range_m, max_range_m], ascending
  std::size_t finite_points = 0;
  bool organized = false;    ///< an image grid of at least 8 x 8
  Vec3 origin_S = Vec3::Zero();
  int width = 0, height = 0;
};
/// Throws Error for an inconsistent width x height or more than cfg.max_points points.
Preprocessed preprocess(const world_model::PointCloud& cloud, const PerceptionConfig& cfg);

/// Intrinsics of an organized cloud (u = fx x / z + cx), when S is an optical camera frame.
struct Intrinsics {
  bool camera_frame = false;
  world_model::Camera camera;
  double fx_signed = 0.0, fy_signed = 0.0;  ///< u = fx_signed x / z + cx (camera_frame only)
  Vec3 image_up_S = Vec3::Zero();           ///< "image up" in S (camera_frame only)
};
Intrinsics estimateIntrinsics(const Preprocessed& pre);

struct PlaneCandidate {
  Plane plane;
  std::vector<int> inliers;  ///< indices into P (largest connected piece)
  std::vector<Vec2> hull;    ///< in the plane's 2D basis
  Vec3 e1, e2;               ///< plane basis
  Vec3 origin;               ///< a point on the plane
  double score = 0.0;
  std::size_t objects = 0;
};
Vec2 toPlane2D(const PlaneCandidate& c, const Vec3& p);

/// Table plane: the candidate planes, the supporting one, W and the table model.
struct TablePlane {
  std::vector<PlaneCandidate> cands;
  int best = -1;             ///< index into cands; -1: no table
  Plane table;               ///< refitted on full-resolution inliers
  Pose X_SW = Pose::Identity(), X_WS = Pose::Identity();
  world_model::Table model;  ///< length, width, support polygon, height (walls: see findWalls)
  bool floor_seen = false;
};
TablePlane findTablePlane(const Preprocessed& pre, const Intrinsics& intr, const PerceptionConfig& cfg);

/// Walls: the other candidate planes that stand upright beside an edge and face the table,
/// sorted by edge.
std::vector<WallReport> findWalls(const Preprocessed& pre, const TablePlane& tp, const PerceptionConfig& cfg);

/// Support points: every valid point in W, the table's points, the object candidates above it.
struct SupportPoints {
  std::vector<Vec3> PW;               ///< W, one per input point; NaN where not valid
  std::vector<int> cand;              ///< candidate positions -> point indices, ascending
  std::vector<int> cand_of;           ///< point index -> candidate position, -1 when none
  std::vector<std::int32_t> labels;   ///< one per input point: 1 on the table, else 0
  std::size_t table_points = 0;
};
SupportPoints selectSupportPoints(const Preprocessed& pre, const TablePlane& tp,
                                  const std::vector<WallReport>& walls, const PerceptionConfig& cfg);

/// Normals of the candidates (S, towards the sensor) and their curvature.
struct Normals {
  std::vector<Vec3> n;                ///< per candidate
  std::vector<float> curvature;       ///< PCA, 0..1/3; 1 where unknown
  std::vector<std::vector<int>> knn;  ///< unorganized clouds: k nearest candidates
};
Normals estimateNormals(const Preprocessed& pre, const SupportPoints& sp, const PerceptionConfig& cfg);

/// What the segmentation stages read.
struct SegmentationInput {
  const world_model::PointCloud& cloud;
  const Preprocessed& pre;
  const Intrinsics& intr;
  const TablePlane& tp;
  const SupportPoints& sp;
  const Normals& normals;
  const PerceptionConfig& cfg;
};

/// Graph: distance-connected candidate pairs and their adjacency (CSR).
struct PointGraph {
  std::vector<std::pair<int, int>> edges;
  std::vector<int> adj_start, adj;
};
PointGraph buildGraph(const SegmentationInput& in);

/// Patches: smooth pieces of the graph, small ones grown into their large neighbours.
std::vector<int> smoothPatches(const SegmentationInput& in, const PointGraph& g, int& patch_count);

/// Segments: candidate position -> root, root -> candidate positions (ascending).
struct Segments {
  std::vector<int> seg_of;
  std::map<int, std::vector<int>> segs;
  std::map<int, std::vector<int>> part_segs;  ///< before containers joined; empty: none did
};
/// Convex merge: patches joined across convex junctions.
Segments mergeConvexPatches(const SegmentationInput& in, const PointGraph& g, const std::vector<int>& patch_of,
                            int patch_count);
/// Stack and neighbour splits (detail::splitStackAtSupportTop, splitShorterNeighbour).
void splitStacksAndNeighbours(const SegmentationInput& in, Segments& s);

/// Neighbours of a candidate within a distance: an image window when organized, a kd-tree
/// otherwise.
class CandidateNeighbours {
 public:
  explicit CandidateNeighbours(const SegmentationInput& in);
  ~CandidateNeighbours();
  void find(int k, std::vector<int>& out, double dist_m) const;

 private:
  struct Tree;
  const SegmentationInput& in_;
  Tree* tree_ = nullptr;
};
/// Attach: small and floating segments join the larger one they touch most.
void attachSmallSegments(const SegmentationInput& in, const CandidateNeighbours& nb, Segments& s);
/// Parts: caps, handles and slivers join the object they belong to.
void joinParts(const SegmentationInput& in, const CandidateNeighbours& nb, Segments& s);
/// Containers: an open container's inside joins its wall, and what lies within it.
void joinContainerInsides(const SegmentationInput& in, Segments& s);

/// Segmentation result: the objects (candidate positions, ordered by their first point) and
/// the part labels (the table and the parts before containers joined).
struct Segmentation {
  std::vector<std::vector<int>> objects;
  std::vector<std::int32_t> part_labels;
};
Segmentation segment(const SegmentationInput& in);

/// One fitted upright shape.
struct FittedShape {
  world_model::Shape shape;
  Pose X_WO = Pose::Identity();
  double residual_m = 0.0;
};
FittedShape fitShape(const std::vector<Vec3>& P, const std::vector<Vec3>& N, const Vec3& sensor_W,
                     const PerceptionConfig& cfg);

/// Shapes: one object per segment, stacks, rim slivers, a valid scene.
struct Shapes {
  std::vector<world_model::MovableObject> objects;
  std::vector<std::vector<int>> members;     ///< per object: candidate positions
  std::vector<std::int32_t> labels;          ///< one per input point (table and objects)
  std::vector<MergeReport> suspected_merges;
  std::vector<std::string> warnings;         ///< the rim slivers joined
  double tallest_m = 0.0;
};
Shapes fitShapes(const SegmentationInput& in, std::vector<std::vector<int>> objects, const Vec3& sensor_W);
/// Stacks: supports, then rim slivers joined into their object (renumbering).
void resolveStacks(const SegmentationInput& in, Shapes& sh);
/// Shrinks interpenetrating footprints and moves footprints into the support region.
void makeSceneValid(Shapes& sh, const world_model::Table& table);

/// The robot's base, robot_standoff_m outside the table edge nearest the sensor.
world_model::RobotPlacement placeRobotBase(const world_model::Table& table, const Vec3& sensor_W,
                                           const PerceptionConfig& cfg);

/// Map building: the OctoMap in W and the unknown fraction over the table.
struct MapInput {
  const Preprocessed& pre;
  const SupportPoints& sp;
  const std::vector<std::int32_t>& labels;
  const world_model::Scene& scene;
  Vec3 sensor_W;
  double tallest_m;
  const PerceptionConfig& cfg;
};
double buildMap(const MapInput& in, world_model::OccupancyMap& map);

}  // namespace octoclear::perception::detail
