#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <ctime>
#include <map>
#include <cstdio>
#include <numeric>
#include <random>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include <Eigen/Eigenvalues>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "geometry2d.h"
#include "stack_split.h"
#include "octoclear/perception/perception.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/footprint.h"
#include "octoclear/world_model/robot_conventions.h"

namespace octoclear::perception {
namespace {

using world_model::CloudPoint;
using world_model::PointCloud;
using Clock = std::chrono::steady_clock;

// CPU time of the calling thread, milliseconds.
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Axial noise of Kinect-class sensors, sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2 metres
// (C. V. Nguyen, S. Izadi, D. Lovell, "Modeling Kinect Sensor Noise for Improved 3D
// Reconstruction and Tracking", 3DIMPVT 2012).
double kinectSigma(double z) { return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4); }

struct Plane {
  Vec3 n = Vec3::UnitZ();  // unit, towards the sensor
  double d = 0.0;          // n.p + d = 0
  double dist(const Vec3& p) const { return n.dot(p) + d; }
};

// Least-squares plane through points (PCA).
bool fitPlane(const std::vector<Vec3>& pts, Plane& out) {
  if (pts.size() < 3) return false;
  Vec3 c = Vec3::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) C += (p - c) * (p - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  out.n = es.eigenvectors().col(0).normalized();
  out.d = -out.n.dot(c);
  return true;
}

struct UnionFind {
  std::vector<int> p;
  explicit UnionFind(std::size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }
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

// Voxel subsample: one point (the first in order) per voxel; deterministic.
std::vector<int> voxelSubsample(const std::vector<Vec3>& pts, const std::vector<int>& idx,
                                double leaf) {
  std::unordered_set<std::int64_t> cells;
  cells.reserve(idx.size() / 4 + 16);
  std::vector<int> out;
  for (int i : idx) {
    const Vec3& p = pts[i];
    const std::int64_t x = static_cast<std::int64_t>(std::floor(p.x() / leaf)) & 0x1FFFFF;
    const std::int64_t y = static_cast<std::int64_t>(std::floor(p.y() / leaf)) & 0x1FFFFF;
    const std::int64_t z = static_cast<std::int64_t>(std::floor(p.z() / leaf)) & 0x1FFFFF;
    if (cells.insert((x << 42) | (y << 21) | z).second) out.push_back(i);  // first point wins
  }
  return out;
}

// Seeded RANSAC for one plane on pts[idx]; returns inlier positions into idx.
bool ransacPlane(const std::vector<Vec3>& pts, const std::vector<int>& idx, double thr,
                 int iterations, std::mt19937& rng, Plane& best, std::vector<int>& inliers) {
  if (idx.size() < 50) return false;
  std::uniform_int_distribution<std::size_t> pick(0, idx.size() - 1);
  std::size_t best_count = 0;
  // Hypotheses are scored on a random subset of at most 3000 points (the refit below uses all).
  std::vector<int> eval;
  if (idx.size() <= 3000) {
    eval = idx;
  } else {
    for (int k = 0; k < 3000; ++k) eval.push_back(idx[pick(rng)]);
  }
  for (int it = 0; it < iterations; ++it) {
    const Vec3& a = pts[idx[pick(rng)]];
    const Vec3& b = pts[idx[pick(rng)]];
    const Vec3& c = pts[idx[pick(rng)]];
    Vec3 n = (b - a).cross(c - a);
    if (n.norm() < 1e-9) continue;
    n.normalize();
    const double d = -n.dot(a);
    std::size_t count = 0;
    for (int i : eval) count += std::abs(n.dot(pts[i]) + d) < thr ? 1 : 0;
    if (count > best_count) {
      best_count = count;
      best.n = n;
      best.d = d;
    }
  }
  if (best_count < 3) return false;
  for (int refine = 0; refine < 2; ++refine) {
    std::vector<Vec3> in;
    for (int i : idx)
      if (std::abs(best.dist(pts[i])) < thr) in.push_back(pts[i]);
    Plane p;
    if (!fitPlane(in, p)) break;
    best = p;
  }
  inliers.clear();
  for (std::size_t k = 0; k < idx.size(); ++k)
    if (std::abs(best.dist(pts[idx[k]])) < thr) inliers.push_back(static_cast<int>(k));
  return true;
}

struct PlaneCandidate {
  Plane plane;
  std::vector<int> inliers;  // indices into pts (largest connected piece)
  std::vector<Vec2> hull;    // in the plane's 2D basis
  Vec3 e1, e2;               // plane basis
  Vec3 origin;               // a point on the plane
  double score = 0.0;
  std::size_t objects = 0;
};

Vec2 toPlane2D(const PlaneCandidate& c, const Vec3& p) {
  const Vec3 q = p - c.origin;
  return Vec2(q.dot(c.e1), q.dot(c.e2));
}

// Largest connected piece of the given points: voxels of size `cell` that touch (26-neighbourhood).
std::vector<int> largestCluster(const std::vector<Vec3>& pts, const std::vector<int>& idx, double cell) {
  if (idx.empty()) return {};
  auto key = [&](int x, int y, int z) {
    return (static_cast<std::int64_t>(x & 0x1FFFFF) << 42) | (static_cast<std::int64_t>(y & 0x1FFFFF) << 21) |
           static_cast<std::int64_t>(z & 0x1FFFFF);
  };
  std::vector<Eigen::Vector3i> cells(idx.size());
  std::unordered_map<std::int64_t, int> cell_id;
  std::vector<int> point_cell(idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const Vec3& p = pts[idx[k]];
    const Eigen::Vector3i c(static_cast<int>(std::floor(p.x() / cell)), static_cast<int>(std::floor(p.y() / cell)),
                            static_cast<int>(std::floor(p.z() / cell)));
    auto it = cell_id.emplace(key(c.x(), c.y(), c.z()), static_cast<int>(cell_id.size())).first;
    point_cell[k] = it->second;
    cells[it->second] = c;
  }
  const int nc = static_cast<int>(cell_id.size());
  UnionFind uf(nc);
  for (int i = 0; i < nc; ++i) {
    const Eigen::Vector3i& c = cells[i];
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cell_id.find(key(c.x() + dx, c.y() + dy, c.z() + dz));
          if (it != cell_id.end()) uf.unite(i, it->second);
        }
  }
  std::vector<int> count(nc, 0);
  for (std::size_t k = 0; k < idx.size(); ++k) ++count[uf.find(point_cell[k])];
  int best = 0;
  for (int i = 0; i < nc; ++i)
    if (count[i] > count[best]) best = i;
  std::vector<int> out;
  for (std::size_t k = 0; k < idx.size(); ++k)
    if (uf.find(point_cell[k]) == best) out.push_back(idx[k]);
  return out;
}

// A raster of a convex polygon's signed distance, 1 cm cells, for fast point-in-region tests.
struct PolygonRaster {
  Vec2 lo = Vec2::Zero();
  double cell = 0.01;
  int nx = 0, ny = 0;
  std::vector<float> sd;
  PolygonRaster(const std::vector<Vec2>& poly, double margin, double cell_m) : cell(cell_m) {
    Vec2 mn(1e9, 1e9), mx(-1e9, -1e9);
    for (const auto& q : poly) {
      mn = mn.cwiseMin(q);
      mx = mx.cwiseMax(q);
    }
    lo = mn - Vec2::Constant(margin + cell);
    nx = static_cast<int>(std::ceil((mx.x() - mn.x() + 2 * (margin + cell)) / cell)) + 1;
    ny = static_cast<int>(std::ceil((mx.y() - mn.y() + 2 * (margin + cell)) / cell)) + 1;
    if (poly.size() < 3 || nx <= 0 || ny <= 0 || static_cast<double>(nx) * ny > 4e7) {
      nx = ny = 0;
      return;
    }
    sd.resize(static_cast<std::size_t>(nx) * ny);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        sd[static_cast<std::size_t>(j) * nx + i] = static_cast<float>(
            detail::polygonSignedDistance(poly, lo + Vec2((i + 0.5) * cell, (j + 0.5) * cell)));
  }
  double at(const Vec2& q) const {
    const int i = static_cast<int>(std::floor((q.x() - lo.x()) / cell));
    const int j = static_cast<int>(std::floor((q.y() - lo.y()) / cell));
    if (i < 0 || j < 0 || i >= nx || j >= ny) return 1e9;
    return sd[static_cast<std::size_t>(j) * nx + i];
  }
};

void planeBasis(const Vec3& n, Vec3& e1, Vec3& e2) {
  const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  e1 = n.cross(a).normalized();
  e2 = n.cross(e1).normalized();
}

// ---------------------------------------------------------------------------------------------
// Shapes.

struct FittedShape {
  world_model::Shape shape;
  Pose X_WO = Pose::Identity();
  double residual_m = 0.0;
};

bool fitCircle(const std::vector<Vec2>& q, Vec2& c, double& r) {
  if (q.size() < 5) return false;
  // Kasa algebraic fit: x^2 + y^2 + D x + E y + F = 0.
  Vec2 m = Vec2::Zero();
  for (const auto& p : q) m += p;
  m /= static_cast<double>(q.size());
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& p0 : q) {
    const Vec2 p = p0 - m;
    const Eigen::Vector3d row(p.x(), p.y(), 1.0);
    A += row * row.transpose();
    b += row * (-(p.squaredNorm()));
  }
  const Eigen::Vector3d s = A.ldlt().solve(b);
  if (!s.allFinite()) return false;
  c = Vec2(-s(0) / 2, -s(1) / 2);
  const double r2 = c.squaredNorm() - s(2);
  if (!(r2 > 0)) return false;
  r = std::sqrt(r2);
  c += m;
  // Gauss-Newton on the geometric distance.
  for (int it = 0; it < 15; ++it) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
    for (const auto& p : q) {
      const Vec2 d = p - c;
      const double dn = d.norm();
      if (dn < 1e-9) continue;
      const double res = dn - r;
      const Eigen::Vector3d J(-d.x() / dn, -d.y() / dn, -1.0);
      JtJ += J * J.transpose();
      Jtr += J * res;
    }
    const Eigen::Vector3d delta = JtJ.ldlt().solve(-Jtr);
    if (!delta.allFinite()) break;
    c += delta.head<2>();
    r += delta(2);
    if (delta.norm() < 1e-7) break;
  }
  return std::isfinite(r) && r > 0;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// fitCircle, then refitted (up to three times) without the points farther from the circle than
// max(5 mm, 3 robust sigmas): a handle beside a mug's body, a sliver of another surface. Such
// outliers on one side widen the circle; a refit that comes out wider than the plain fit is a
// short noisy arc's instability, and the plain fit stands, as it does for fewer than 100
// points or when fewer than 60 % would stay. `trimmed_m` gets the last threshold used, 0 when
// no point was left out.
bool fitCircleRobust(const std::vector<Vec2>& q, Vec2& c, double& r, double& trimmed_m) {
  trimmed_m = 0.0;
  if (!fitCircle(q, c, r)) return false;
  if (q.size() < 100) return true;
  const double r_plain = r;
  std::size_t kept = q.size();
  for (int it = 0; it < 3; ++it) {
    std::vector<double> res;
    res.reserve(q.size());
    for (const auto& p : q) res.push_back(std::abs((p - c).norm() - r));
    const double thr = std::max(0.005, 3.0 * 1.4826 * percentile(res, 0.5));
    std::vector<Vec2> in;
    for (std::size_t i = 0; i < q.size(); ++i)
      if (res[i] <= thr) in.push_back(q[i]);
    if (in.size() == kept || in.size() < 20 || static_cast<double>(in.size()) < 0.6 * static_cast<double>(q.size()))
      break;
    Vec2 c2;
    double r2 = 0;
    if (!fitCircle(in, c2, r2) || r2 > r_plain) break;
    c = c2;
    r = r2;
    kept = in.size();
    trimmed_m = in.size() < q.size() ? thr : 0.0;
  }
  return true;
}

FittedShape fitShape(const std::vector<Vec3>& P, const std::vector<Vec3>& N, const Vec3& sensor_W,
                     const PerceptionConfig& cfg) {
  FittedShape out;
  std::vector<double> zs;
  for (const auto& p : P) zs.push_back(p.z());
  const double height = std::max(0.01, percentile(zs, 0.98));
  std::vector<Vec2> side, all;
  std::vector<double> side_yaw;
  Vec2 top_mean = Vec2::Zero();
  int ntop = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const Vec2 q(P[i].x(), P[i].y());
    all.push_back(q);
    if (std::abs(N[i].z()) < 0.6) {
      side.push_back(q);
      side_yaw.push_back(std::atan2(N[i].y(), N[i].x()));
    } else if (N[i].z() > 0.8) {
      top_mean += q;
      ++ntop;
    }
  }
  if (ntop) top_mean /= ntop;
  const std::vector<Vec2>& fit_pts = side.size() >= 20 ? side : all;

  auto topResidual = [&](double& sum, int& n) {
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (N[i].z() > 0.8) {
        sum += (P[i].z() - height) * (P[i].z() - height);
        ++n;
      }
    }
  };

  // Cylinder.
  Vec2 cc;
  double cr = 0.0;
  double cyl_res = 1e9;
  bool cyl_ok = false;
  double trimmed_m = 0.0;  // side points farther than this from the circle were left out of it
  if (side.size() >= 20 && fitCircleRobust(side, cc, cr, trimmed_m) && cr <= cfg.max_cylinder_radius_m && cr > 0.005) {
    // The visible arc must face the sensor: the centre lies behind the points.
    double sum = 0;
    int n = 0;
    for (const auto& q : side) {
      const double e = (q - cc).norm() - cr;
      sum += e * e;
      ++n;
    }
    topResidual(sum, n);
    cyl_res = std::sqrt(sum / std::max(1, n));
    cyl_ok = true;
  } else if (side.size() < 20 && ntop >= 20) {
    // Seen from above only: the top disk.
    cc = top_mean;
    std::vector<double> d;
    for (const auto& q : all) d.push_back((q - cc).norm());
    cr = std::max(0.005, percentile(d, 0.97));
    cyl_res = 0.0;
    double sum = 0;
    int n = 0;
    topResidual(sum, n);
    cyl_res = std::sqrt(sum / std::max(1, n));
    cyl_ok = cr <= cfg.max_cylinder_radius_m;
  }

  // Box: yaw from the side normals (mod 90 deg), else from the footprint's rectangle.
  double yaw = 0.0;
  if (side_yaw.size() >= 10) {
    double sx = 0, sy = 0;
    for (double a : side_yaw) {
      sx += std::cos(4 * a);
      sy += std::sin(4 * a);
    }
    yaw = std::atan2(sy, sx) / 4.0;
  } else {
    const auto rect = detail::minAreaRect(detail::convexHull(all));
    yaw = std::atan2(rect.axis_long.y(), rect.axis_long.x());
  }
  const Vec2 ex(std::cos(yaw), std::sin(yaw)), ey(-std::sin(yaw), std::cos(yaw));
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  std::vector<double> us, vs;
  for (const auto& q : all) {
    us.push_back(q.dot(ex));
    vs.push_back(q.dot(ey));
  }
  u0 = percentile(us, 0.01);
  u1 = percentile(us, 0.99);
  v0 = percentile(vs, 0.01);
  v1 = percentile(vs, 0.99);
  // One face seen only: extend away from the sensor to a plausible depth.
  const Vec2 s2(sensor_W.x(), sensor_W.y());
  const double min_extent = 0.02;
  if (u1 - u0 < min_extent) {
    const double depth = std::max(cfg.default_box_depth_m, u1 - u0);
    if (s2.dot(ex) < 0.5 * (u0 + u1)) u1 = u0 + depth; else u0 = u1 - depth;
  }
  if (v1 - v0 < min_extent) {
    const double depth = std::max(cfg.default_box_depth_m, v1 - v0);
    if (s2.dot(ey) < 0.5 * (v0 + v1)) v1 = v0 + depth; else v0 = v1 - depth;
  }
  double box_res;
  {
    double sum = 0;
    int n = 0;
    for (const auto& q : fit_pts) {
      const double u = q.dot(ex), v = q.dot(ey);
      const double e = std::min(std::min(std::abs(u - u0), std::abs(u - u1)),
                                std::min(std::abs(v - v0), std::abs(v - v1)));
      sum += e * e;
      ++n;
    }
    topResidual(sum, n);
    box_res = std::sqrt(sum / std::max(1, n));
  }
  if (cyl_ok && cyl_res <= box_res * cfg.cylinder_preference) {
    // A cylinder is at least as wide as what the sensor sees of it: a circle fitted to a
    // flattish, noisy far arc can come out far too small. Across the viewing direction the
    // visible points span (2nd to 98th percentile) at most the diameter; when the fit is
    // narrower, widen it and put its centre a radius behind the visible front. Points the
    // robust fit left out beyond the circle (a handle) do not count.
    {
      std::vector<Vec2> body;
      for (const auto& q : all)
        if (trimmed_m == 0.0 || (q - cc).norm() <= cr + trimmed_m) body.push_back(q);
      Vec2 mean = Vec2::Zero();
      for (const auto& q : body) mean += q;
      mean /= static_cast<double>(std::max<std::size_t>(1, body.size()));
      Vec2 d = mean - Vec2(sensor_W.x(), sensor_W.y());
      if (d.norm() > 1e-6 && body.size() >= 20) {
        d.normalize();
        const Vec2 e(-d.y(), d.x());
        std::vector<double> across, along;
        for (const auto& q : body) {
          across.push_back(q.dot(e));
          along.push_back(q.dot(d));
        }
        const double lo = percentile(across, 0.02), hi = percentile(across, 0.98);
        const double width = hi - lo;
        if (2.0 * cr < 0.9 * width && 0.5 * width <= cfg.max_cylinder_radius_m) {
          cr = 0.5 * width;
          const double front = percentile(along, 0.05);
          cc = 0.5 * (lo + hi) * e + (front + cr) * d;
        }
      }
    }
    out.shape = world_model::Shape::cylinder(cr, height);
    out.X_WO = poseFromXYZYaw(cc.x(), cc.y(), height / 2, 0.0);
    out.residual_m = cyl_res;
  } else {
    const Vec2 c = 0.5 * (u0 + u1) * ex + 0.5 * (v0 + v1) * ey;
    out.shape = world_model::Shape::box(std::max(0.005, u1 - u0), std::max(0.005, v1 - v0), height);
    out.X_WO = poseFromXYZYaw(c.x(), c.y(), height / 2, wrapAngle(yaw));
    out.residual_m = box_res;
  }
  return out;
}

}  // namespace

const char* toString(PerceptionStatus s) {
  switch (s) {
    case PerceptionStatus::Ok: return "ok";
    case PerceptionStatus::NoObjects: return "no objects on the table";
    case PerceptionStatus::NoTable: return "no supporting plane found";
    case PerceptionStatus::NoPoints: return "no finite point in range";
  }
  return "?";
}

PerceptionResult perceive(const PointCloud& cloud, const PerceptionConfig& cfg) {
  validateConfig(cfg);
  const auto t_start = Clock::now();
  const double cpu_start = threadCpuMs();
  if (cloud.points.size() != static_cast<std::size_t>(cloud.width) * cloud.height) {
    throw Error("cloud: " + std::to_string(cloud.points.size()) + " points but width x height = " +
                std::to_string(cloud.width) + " x " + std::to_string(cloud.height));
  }
  if (cloud.points.size() > cfg.max_points) {
    throw Error("cloud: " + std::to_string(cloud.points.size()) +
                " points exceed max_points = " + std::to_string(cfg.max_points) +
                " (raise it in the --config file, or downsample the cloud)");
  }
  PerceptionResult R;
  R.scene.perception = world_model::PerceptionInfo{};
  auto& info = *R.scene.perception;
  R.labels.assign(cloud.points.size(), 0);
  R.part_labels = R.labels;  // filled again once the objects are known
  R.map = world_model::OccupancyMap(cfg.map_resolution_m);
  const std::size_t npts = cloud.points.size();
  const Vec3 origin_S = cfg.sensor_origin_S ? *cfg.sensor_origin_S : Vec3(cloud.sensor_pose.translation());

  // ---- Preprocess: finite points in range.
  auto t0 = Clock::now();
  std::vector<Vec3> P(npts, Vec3::Constant(NAN));
  std::vector<int> valid;
  valid.reserve(npts);
  for (std::size_t i = 0; i < npts; ++i) {
    const CloudPoint& c = cloud.points[i];
    if (!c.isFinite()) continue;
    ++R.finite_points;
    P[i] = Vec3(c.x, c.y, c.z);
    const double r = (P[i] - origin_S).norm();
    if (r < cfg.min_range_m || r > cfg.max_range_m) continue;
    valid.push_back(static_cast<int>(i));
  }
  const bool organized = cloud.isOrganized() && cloud.width >= 8 && cloud.height >= 8;
  R.organized_path = organized;
  R.timings.preprocess_ms = msSince(t0);
  if (valid.size() < 100) {
    R.status = PerceptionStatus::NoPoints;
    info.warnings.push_back(valid.empty() ? "the cloud has no finite point within the range"
                                          : "the cloud has only " + std::to_string(valid.size()) +
                                                " finite points within the range");
    R.timings.total_ms = msSince(t_start);
    return R;
  }

  // Camera intrinsics from an organized cloud (u = fx x/z + cx): tells whether S is an optical
  // camera frame, and which way is "image up" (a camera looks down on its table).
  bool camera_frame = false;
  world_model::Camera camera;
  double fx_signed = 0.0, fy_signed = 0.0;  // u = fx_signed x / z + cx (camera_frame only)
  Vec3 image_up_S = Vec3::Zero();
  if (organized) {
    double sxx = 0, sx = 0, su = 0, sxu = 0, n = 0, syy = 0, sy = 0, sv = 0, syv = 0;
    const std::size_t step = std::max<std::size_t>(1, valid.size() / 5000);
    for (std::size_t k = 0; k < valid.size(); k += step) {
      const int i = valid[k];
      const Vec3& p = P[i];
      if (std::abs(p.z()) < 1e-3) continue;
      const double a = p.x() / p.z(), b = p.y() / p.z();
      const double u = static_cast<double>(i % cloud.width), v = static_cast<double>(i / cloud.width);
      sxx += a * a; sx += a; su += u; sxu += a * u;
      syy += b * b; sy += b; sv += v; syv += b * v;
      n += 1;
    }
    const double fx = (n * sxu - sx * su) / (n * sxx - sx * sx);
    const double cx = (su - fx * sx) / n;
    const double fy = (n * syv - sy * sv) / (n * syy - sy * sy);
    const double cy = (sv - fy * sy) / n;
    double err = 0;
    int m = 0;
    for (std::size_t k = 0; k < valid.size(); k += step) {
      const int i = valid[k];
      const Vec3& p = P[i];
      if (std::abs(p.z()) < 1e-3) continue;
      const double u = static_cast<double>(i % cloud.width), v = static_cast<double>(i / cloud.width);
      err += std::abs(fx * p.x() / p.z() + cx - u) + std::abs(fy * p.y() / p.z() + cy - v);
      ++m;
    }
    err /= std::max(1, m);
    if (std::isfinite(err) && err < 2.0 && std::isfinite(fx) && std::isfinite(fy)) {
      camera_frame = true;
      fx_signed = fx;
      fy_signed = fy;
      camera.width_px = static_cast<int>(cloud.width);
      camera.height_px = static_cast<int>(cloud.height);
      camera.fx = std::abs(fx);
      camera.fy = std::abs(fy);
      camera.cx = cx;
      camera.cy = cy;
      double zs = 0;
      for (std::size_t k = 0; k < valid.size(); k += step) zs += P[valid[k]].z();
      const double zsign = zs >= 0 ? 1.0 : -1.0;
      // Rows grow with fy*y/z; image up is the direction of decreasing rows.
      image_up_S = Vec3(0, -(fy >= 0 ? 1.0 : -1.0) * zsign, 0);
    }
  }

  // ---- Candidate planes on a subsample.
  t0 = Clock::now();
  std::vector<int> sub = voxelSubsample(P, valid, cfg.plane_sample_leaf_m);
  std::mt19937 rng(cfg.ransac_seed);
  std::vector<PlaneCandidate> cands;
  {
    std::vector<int> rest = sub;
    const std::size_t min_in = std::max<std::size_t>(30, static_cast<std::size_t>(cfg.plane_min_fraction * sub.size()));
    for (int k = 0; k < cfg.plane_max_candidates && rest.size() >= min_in; ++k) {
      Plane pl;
      std::vector<int> in_pos;
      if (!ransacPlane(P, rest, cfg.plane_distance_m, cfg.ransac_iterations, rng, pl, in_pos)) break;
      if (in_pos.size() < min_in) break;
      if (pl.dist(origin_S) < 0) {
        pl.n = -pl.n;
        pl.d = -pl.d;
      }
      std::vector<int> in_idx;
      std::vector<char> is_in(rest.size(), 0);
      for (int q : in_pos) {
        in_idx.push_back(rest[q]);
        is_in[q] = 1;
      }
      std::vector<int> next;
      for (std::size_t q = 0; q < rest.size(); ++q)
        if (!is_in[q]) next.push_back(rest[q]);
      rest.swap(next);
      PlaneCandidate c;
      c.plane = pl;
      c.inliers = largestCluster(P, in_idx, 1.5 * cfg.plane_sample_leaf_m);
      if (c.inliers.size() < min_in) continue;
      planeBasis(pl.n, c.e1, c.e2);
      c.origin = -pl.d * pl.n;
      std::vector<Vec2> q;
      for (int i : c.inliers) q.push_back(toPlane2D(c, P[i]));
      c.hull = detail::convexHull(q);
      if (c.hull.size() < 3) continue;
      cands.push_back(std::move(c));
    }
  }
  // Score: subsample points standing on the plane inside its hull, not on another plane.
  std::vector<char> on_some_plane(npts, 0);
  for (const auto& c : cands)
    for (int i : c.inliers) on_some_plane[i] = 1;
  for (auto& c : cands) {
    const PolygonRaster raster(c.hull, 0.05, 0.02);
    if (cfg.up_hint_S) {
      const double ang = std::acos(std::clamp(c.plane.n.dot(cfg.up_hint_S->normalized()), -1.0, 1.0));
      if (ang > cfg.up_hint_max_angle_deg * M_PI / 180.0) {
        c.score = -1;
        continue;
      }
    }
    std::size_t count = 0;
    for (int i : sub) {
      if (on_some_plane[i]) continue;
      const double h = c.plane.dist(P[i]);
      const double noise_h = 3.0 * kinectSigma((P[i] - origin_S).norm());
      if (h < std::max(cfg.object_min_height_m + 0.005, noise_h) || h > cfg.object_max_height_m) continue;
      if (raster.at(toPlane2D(c, P[i])) > cfg.hull_margin_m) continue;
      ++count;
    }
    c.objects = count;
    // Objects standing on it count most; a plane facing image-up (a camera looks down on its
    // table) is preferred over a wall; its size breaks ties.
    double facing = 1.0;
    if (camera_frame) facing = 0.5 + std::max(0.0, c.plane.n.dot(image_up_S));
    c.score = (static_cast<double>(count) + 0.02 * static_cast<double>(c.inliers.size())) * facing;
  }
  // A plane with a large parallel plane 0.3 to 1.3 m above it (a table over a floor) is a
  // floor: it loses unless it has far more standing on it.
  for (auto& f : cands) {
    if (f.score <= 0) continue;
    for (const auto& t : cands) {
      if (&t == &f || t.inliers.size() < f.inliers.size() / 20) continue;
      if (std::abs(t.plane.n.dot(f.plane.n)) < std::cos(10.0 * M_PI / 180.0)) continue;
      double h = 0;
      for (int i : t.inliers) h += f.plane.dist(P[i]);
      h /= static_cast<double>(t.inliers.size());
      if (h >= cfg.floor_min_drop_m && h <= cfg.floor_max_drop_m) {
        f.score *= 0.05;
        break;
      }
    }
  }
  int best = -1;
  for (std::size_t k = 0; k < cands.size(); ++k)
    if (cands[k].score > 0 && (best < 0 || cands[k].score > cands[best].score)) best = static_cast<int>(k);
  if (best < 0) {
    R.status = PerceptionStatus::NoTable;
    info.warnings.push_back("no supporting plane found (" + std::to_string(cands.size()) +
                            " plane candidates, none facing up with enough points)");
    R.timings.table_ms = msSince(t0);
    R.timings.total_ms = msSince(t_start);
    return R;
  }
  const PlaneCandidate& T = cands[best];
  // Refit the plane on the full-resolution inliers inside the hull.
  Plane table = T.plane;
  {
    const PolygonRaster T_raster(T.hull, 0.02, 0.01);
    std::vector<Vec3> in;
    const std::size_t step = std::max<std::size_t>(1, valid.size() / 60000);
    for (std::size_t k = 0; k < valid.size(); k += step) {
      const Vec3& p = P[valid[k]];
      if (std::abs(table.dist(p)) < cfg.table_inlier_m && T_raster.at(toPlane2D(T, p)) < 0.01) {
        in.push_back(p);
      }
    }
    Plane refit;
    if (fitPlane(in, refit)) {
      if (refit.n.dot(table.n) < 0) {
        refit.n = -refit.n;
        refit.d = -refit.d;
      }
      if (refit.n.dot(table.n) > std::cos(5.0 * M_PI / 180.0)) table = refit;
    }
  }
  // W frame from the support region's minimum-area rectangle.
  std::vector<Vec2> hull2;  // in T's basis, projected onto the refined plane
  for (const auto& h : T.hull) hull2.push_back(h);
  const detail::OrientedRect rect = detail::minAreaRect(hull2);
  Vec3 z_S = table.n;
  Vec3 x_S = (rect.axis_long.x() * T.e1 + rect.axis_long.y() * T.e2);
  x_S = (x_S - x_S.dot(z_S) * z_S).normalized();
  Vec3 y_S = z_S.cross(x_S);
  Vec3 c_S = T.origin + rect.center.x() * T.e1 + rect.center.y() * T.e2;
  c_S -= table.dist(c_S) * z_S;
  if ((origin_S - c_S).dot(y_S) > 0) {  // the sensor on W's -y side
    x_S = -x_S;
    y_S = -y_S;
  }
  Pose X_SW = Pose::Identity();
  X_SW.linear().col(0) = x_S;
  X_SW.linear().col(1) = y_S;
  X_SW.linear().col(2) = z_S;
  X_SW.translation() = c_S;
  const Pose X_WS = X_SW.inverse();
  info.X_WS = X_WS;
  info.table_plane_S = Eigen::Vector4d(table.n.x(), table.n.y(), table.n.z(), table.d);
  auto& tbl = R.scene.table;
  tbl.length_m = rect.length;
  tbl.width_m = rect.width;
  std::vector<Vec2> hull_W;
  for (const auto& h : hull2) {
    const Vec3 p_S = T.origin + h.x() * T.e1 + h.y() * T.e2;
    const Vec3 p_W = X_WS * p_S;
    hull_W.emplace_back(p_W.x(), p_W.y());
  }
  hull_W = detail::convexHull(hull_W);
  tbl.support_polygon_W = hull_W;
  // Table height from a parallel plane below (the floor).
  tbl.height_m = cfg.table_default_height_m;
  bool floor_seen = false;
  for (std::size_t k = 0; k < cands.size(); ++k) {
    if (static_cast<int>(k) == best) continue;
    const Plane& f = cands[k].plane;
    if (std::abs(f.n.dot(table.n)) < std::cos(10.0 * M_PI / 180.0)) continue;
    double drop = 0;
    for (int i : cands[k].inliers) drop += table.dist(P[i]);
    drop = -drop / static_cast<double>(cands[k].inliers.size());
    if (drop >= cfg.floor_min_drop_m && drop <= cfg.floor_max_drop_m) {
      tbl.height_m = drop;
      floor_seen = true;
      break;
    }
  }
  if (!floor_seen) {
    info.warnings.push_back("no floor seen below the table: table height set to the default " +
                            std::to_string(cfg.table_default_height_m) + " m");
  }
  // Walls: the other candidate planes that stand upright beside an edge and face the table.
  if (cfg.wall_min_coverage > 0) {
    const double cos_tilt = std::cos(cfg.wall_max_tilt_deg * M_PI / 180.0);
    for (std::size_t k = 0; k < cands.size(); ++k) {
      if (static_cast<int>(k) == best) continue;
      const Vec3 n_W = X_WS.linear() * cands[k].plane.n;  // towards the sensor
      if (std::abs(n_W.z()) > std::sin(cfg.wall_max_tilt_deg * M_PI / 180.0)) continue;
      const Vec2 n2 = Vec2(n_W.x(), n_W.y()).normalized();
      // Not the sensor's side (-y).
      for (const auto edge : {world_model::TableEdge::MinusX, world_model::TableEdge::PlusX, world_model::TableEdge::PlusY}) {
        const Vec2 out = world_model::tableEdgeOutward(edge), along_dir(-out.y(), out.x());
        const double half = 0.5 * (out.x() != 0.0 ? tbl.length_m : tbl.width_m);
        const double half_along = 0.5 * (out.x() != 0.0 ? tbl.width_m : tbl.length_m);
        if (-n2.dot(out) < cos_tilt) continue;  // it must face the table across this edge
        std::vector<double> off, along, up;
        for (int i : cands[k].inliers) {
          const Vec3 p = X_WS * P[i];
          off.push_back(Vec2(p.x(), p.y()).dot(out) - half);
          along.push_back(Vec2(p.x(), p.y()).dot(along_dir));
          up.push_back(p.z());
        }
        WallReport w;
        w.edge = edge;
        w.offset_m = percentile(off, 0.5);
        w.width_m = percentile(along, 0.95) - percentile(along, 0.05);
        w.height_m = percentile(up, 0.95);
        w.points = static_cast<int>(cands[k].inliers.size());
        if (w.offset_m < -0.05 || w.offset_m > cfg.wall_max_offset_m) continue;
        if (w.width_m < cfg.wall_min_coverage * 2.0 * half_along || w.height_m < cfg.wall_min_height_m) continue;
        bool known = false;
        for (const auto& o : R.walls) known |= o.edge == w.edge;
        if (!known) R.walls.push_back(w);
      }
    }
    std::sort(R.walls.begin(), R.walls.end(),
              [](const WallReport& a, const WallReport& b) { return a.edge < b.edge; });
    for (const auto& w : R.walls) tbl.walls.push_back(w.edge);
  }
  R.timings.table_ms = msSince(t0);

  // ---- Points above the support region; table points.
  t0 = Clock::now();
  std::vector<Vec3> PW(npts, Vec3::Constant(NAN));
  std::vector<int> cand;
  std::vector<int> cand_of(npts, -1);
  const PolygonRaster hull_raster(hull_W, std::max(0.03, cfg.hull_margin_m + 0.01), 0.01);
  // A wall's face (and 1.5 cm in front of it, its noise) is no object: along each walled
  // edge's outward normal, how far from W's origin the points stop counting.
  std::vector<std::pair<Vec2, double>> wall_faces;
  for (const auto& wr : R.walls) {
    const Vec2 out = world_model::tableEdgeOutward(wr.edge);
    wall_faces.emplace_back(out, 0.5 * (out.x() != 0.0 ? tbl.length_m : tbl.width_m) + wr.offset_m - 0.015);
  }
  for (int i : valid) {
    PW[i] = X_WS * P[i];
    const Vec3& w = PW[i];
    bool on_wall = false;
    for (const auto& [out, face] : wall_faces) on_wall |= Vec2(w.x(), w.y()).dot(out) >= face;
    if (on_wall) continue;
    const double range = (P[i] - origin_S).norm();
    const double min_h = std::max(cfg.object_min_height_m, 2.5 * kinectSigma(range));
    const double sd = hull_raster.at(Vec2(w.x(), w.y()));
    if (std::abs(w.z()) < min_h && sd < 0.02) {
      R.labels[i] = 1;
      ++R.table_points;
    } else if (w.z() >= min_h && w.z() <= cfg.object_max_height_m && sd <= cfg.hull_margin_m) {
      cand_of[i] = static_cast<int>(cand.size());
      cand.push_back(i);
    }
  }
  R.timings.table_ms += msSince(t0);

  // ---- Normals of the candidates (in S), towards the sensor.
  t0 = Clock::now();
  const std::size_t nc = cand.size();
  std::vector<Vec3> normals(nc, Vec3::Zero());
  std::vector<float> curvature(nc, 1.0f);
  std::vector<std::vector<int>> knn;  // unorganized graph
  std::size_t normal_k = 0;
  auto pcaNormal = [&](const std::vector<int>& nb, const Vec3& p) -> Vec3 {
    if (nb.size() < 3) return Vec3::Zero();
    Vec3 c = Vec3::Zero();
    for (int j : nb) c += P[j];
    c /= static_cast<double>(nb.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (int j : nb) C += (P[j] - c) * (P[j] - c).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(C);  // closed form for 3x3: several times faster than the iterative solver
    Vec3 n = es.eigenvectors().col(0);
    if (n.dot(origin_S - p) < 0) n = -n;
    const double tr = es.eigenvalues().sum();
    curvature[normal_k] = tr > 0 ? static_cast<float>(es.eigenvalues()(0) / tr) : 1.0f;
    return n;
  };
  if (organized) {
    const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
    const int r = cfg.normal_window_px;
    std::vector<int> nb;
    for (std::size_t k = 0; k < nc; ++k) {
      const int i = cand[k];
      const int u = i % w, v = i / w;
      const Vec3& p = P[i];
      const double thr = 3.0 * (cfg.neighbour_distance_m + cfg.neighbour_distance_per_m2 * p.squaredNorm()) * r;
      nb.clear();
      const int step = r >= 3 ? 2 : 1;  // every other pixel of wide windows: same plane, 1/4 of the work
      for (int dv = -r; dv <= r; dv += step) {
        const int vv = v + dv;
        if (vv < 0 || vv >= h) continue;
        for (int du = -r; du <= r; du += step) {
          const int uu = u + du;
          if (uu < 0 || uu >= w) continue;
          const int j = vv * w + uu;
          if (cand_of[j] < 0) continue;
          if ((P[j] - p).squaredNorm() > thr * thr) continue;
          nb.push_back(j);
        }
      }
      normal_k = k;
      normals[k] = pcaNormal(nb, p);
    }
  } else if (nc > 0) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr pc(new pcl::PointCloud<pcl::PointXYZ>);
    pc->resize(nc);
    for (std::size_t k = 0; k < nc; ++k) {
      const Vec3& p = P[cand[k]];
      (*pc)[k] = pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    }
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    tree.setInputCloud(pc);
    knn.resize(nc);
    std::vector<int> nn;
    std::vector<float> d2;
    std::vector<int> nb;
    for (std::size_t k = 0; k < nc; ++k) {
      tree.nearestKSearch((*pc)[k], cfg.normal_knn, nn, d2);
      nb.clear();
      for (int j : nn) nb.push_back(cand[j]);
      normal_k = k;
      normals[k] = pcaNormal(nb, P[cand[k]]);
      knn[k] = nn;
    }
  }
  R.timings.normals_ms = msSince(t0);

  // ---- Segmentation: smooth patches, then merges across convex junctions.
  t0 = Clock::now();
  const double cos_smooth = std::cos(cfg.smooth_angle_deg * M_PI / 180.0);
  auto connected = [&](int a, int b) {  // candidate positions
    const Vec3& p = P[cand[a]];
    const Vec3& q = P[cand[b]];
    const double thr = cfg.neighbour_distance_m + cfg.neighbour_distance_per_m2 * p.squaredNorm();
    return (p - q).squaredNorm() < thr * thr;
  };
  std::vector<std::pair<int, int>> edges;  // distance-connected candidate pairs
  if (organized) {
    const int w = static_cast<int>(cloud.width);
    for (std::size_t k = 0; k < nc; ++k) {
      const int i = cand[k];
      const int u = i % w;
      const int right = (u + 1 < w) ? cand_of[i + 1] : -1;
      const int down = (i + w < static_cast<int>(npts)) ? cand_of[i + w] : -1;
      if (right >= 0 && connected(static_cast<int>(k), right)) edges.emplace_back(static_cast<int>(k), right);
      if (down >= 0 && connected(static_cast<int>(k), down)) edges.emplace_back(static_cast<int>(k), down);
    }
  } else {
    for (std::size_t k = 0; k < nc; ++k)
      for (int j : knn[k])
        if (j > static_cast<int>(k) && connected(static_cast<int>(k), j)) edges.emplace_back(static_cast<int>(k), j);
  }
  auto colorDist = [&](int a, int b) {
    const CloudPoint& p = cloud.points[cand[a]];
    const CloudPoint& q = cloud.points[cand[b]];
    const double dr = p.r - q.r, dg = p.g - q.g, db = p.b - q.b;
    return std::sqrt(dr * dr + dg * dg + db * db);
  };
  // Adjacency (CSR) of the distance-connected graph.
  std::vector<int> adj_start(nc + 1, 0), adj;
  for (const auto& [a, b] : edges) {
    ++adj_start[a + 1];
    ++adj_start[b + 1];
  }
  for (std::size_t k = 0; k < nc; ++k) adj_start[k + 1] += adj_start[k];
  adj.resize(adj_start[nc]);
  {
    std::vector<int> fill(adj_start.begin(), adj_start.end() - 1);
    for (const auto& [a, b] : edges) {
      adj[fill[a]++] = b;
      adj[fill[b]++] = a;
    }
  }
  // Smooth patches: neighbours with similar normals, both away from creases (low curvature).
  const float max_curv = static_cast<float>(cfg.max_curvature);
  UnionFind uf(nc);
  for (const auto& [a, b] : edges) {
    if (curvature[a] > max_curv || curvature[b] > max_curv) continue;
    if (normals[a].dot(normals[b]) < cos_smooth) continue;
    if (cfg.color_max_distance > 0 && cloud.has_color && colorDist(a, b) > cfg.color_max_distance) continue;
    uf.unite(a, b);
  }
  // Patches.
  std::vector<int> patch_of(nc);
  std::map<int, int> root_to_patch;
  for (std::size_t k = 0; k < nc; ++k) {
    const int r = uf.find(static_cast<int>(k));
    auto it = root_to_patch.emplace(r, static_cast<int>(root_to_patch.size())).first;
    patch_of[k] = it->second;
  }
  int np = static_cast<int>(root_to_patch.size());
  // Small patches and crease points: grow the large patches into them (breadth first, so each
  // joins the nearest large patch through the graph).
  {
    std::vector<int> psize(np, 0);
    for (std::size_t k = 0; k < nc; ++k) ++psize[patch_of[k]];
    std::vector<int> owner(nc, -1);
    std::vector<int> frontier;
    for (std::size_t k = 0; k < nc; ++k) {
      if (psize[patch_of[k]] >= cfg.min_patch_points) {
        owner[k] = patch_of[k];
        frontier.push_back(static_cast<int>(k));
      }
    }
    while (!frontier.empty()) {
      std::vector<int> next;
      for (int k : frontier) {
        for (int e = adj_start[k]; e < adj_start[k + 1]; ++e) {
          const int j = adj[e];
          if (owner[j] >= 0) continue;
          owner[j] = owner[k];
          next.push_back(j);
        }
      }
      frontier.swap(next);
    }
    for (std::size_t k = 0; k < nc; ++k)
      if (owner[k] >= 0) patch_of[k] = owner[k];
  }
  // Junctions between patches: convexity judged locally, from the points of each side within
  // a few graph steps of the junction (as LCCP judges neighbouring supervoxels).
  std::map<std::pair<int, int>, std::vector<int>> junction_edges;  // -> edge indices
  for (std::size_t e = 0; e < edges.size(); ++e) {
    int pa = patch_of[edges[e].first], pb = patch_of[edges[e].second];
    if (pa == pb) continue;
    if (pa > pb) std::swap(pa, pb);
    junction_edges[{pa, pb}].push_back(static_cast<int>(e));
  }
  std::vector<int> visit_mark(nc, -1);
  int visit_id = 0;
  auto localStats = [&](int seed, int patch, Vec3& c, Vec3& n) {
    ++visit_id;
    std::vector<int> cur{seed}, next;
    visit_mark[seed] = visit_id;
    c = Vec3::Zero();
    n = Vec3::Zero();
    int count = 0;
    for (int depth = 0; depth <= cfg.junction_depth && !cur.empty(); ++depth) {
      next.clear();
      for (int k : cur) {
        c += P[cand[k]];
        n += normals[k];
        ++count;
        for (int e = adj_start[k]; e < adj_start[k + 1]; ++e) {
          const int j = adj[e];
          if (visit_mark[j] == visit_id || patch_of[j] != patch) continue;
          visit_mark[j] = visit_id;
          next.push_back(j);
        }
      }
      cur.swap(next);
    }
    c /= std::max(1, count);
    n.normalize();
    return count;
  };
  const double cos_tol = std::cos(cfg.convex_tolerance_deg * M_PI / 180.0);
  UnionFind suf(np);
  for (const auto& [key, list] : junction_edges) {
    if (static_cast<int>(list.size()) < cfg.min_junction_edges) continue;
    const int pa = key.first, pb = key.second;
    int convex = 0, concave = 0;
    const std::size_t stride = std::max<std::size_t>(1, list.size() / 24);
    for (std::size_t s2 = 0; s2 < list.size(); s2 += stride) {
      int a = edges[list[s2]].first, b = edges[list[s2]].second;
      if (patch_of[a] != pa) std::swap(a, b);
      Vec3 ca, na, cb, nb;
      if (localStats(a, pa, ca, na) < 4 || localStats(b, pb, cb, nb) < 4) continue;
      const Vec3 d = (ca - cb).normalized();
      const double bend = (na - nb).dot(d);  // > 0 convex, < 0 concave
      if (na.dot(nb) > cos_tol) {
        // Nearly parallel: a smooth continuation, unless it bends the concave way (a can
        // touching a box's face meets it at a shallow valley).
        if (cfg.strict_convexity && bend < 0.0) ++concave; else ++convex;
        continue;
      }
      // Convex: each side's centre lies behind the other side's tangent plane, to within the
      // sensor's noise at that range. An occluding edge in front of the surface behind it, or
      // a face stepping out over another, passes the summed test with one side in front.
      const double in_front_m = std::max((ca - cb).dot(nb), (cb - ca).dot(na));
      const bool behind = !cfg.strict_convexity || in_front_m <= kinectSigma((ca - origin_S).norm());
      if (bend > 0.0 && behind) ++convex; else ++concave;
    }
    if (convex > 0 && convex >= 2 * concave) suf.unite(pa, pb);
  }
  std::vector<int> seg_of(nc);
  std::map<int, std::vector<int>> segs;  // root -> candidate positions (ascending)
  for (std::size_t k = 0; k < nc; ++k) {
    seg_of[k] = suf.find(patch_of[k]);
    segs[seg_of[k]].push_back(static_cast<int>(k));
  }
  // Stacks seen as one segment: the sides of an object resting on another continue the
  // support's sides, so no junction parts them; the outline of the sides, which an upright
  // object keeps along its height, steps at the support's top (detail::splitStackAtSupportTop).
  // Touching neighbours of different heights: below the shorter one's top the outline reaches
  // out at one side (detail::splitShorterNeighbour). The piece split off becomes its own
  // segment, rooted at an id no segment has.
  if (cfg.stack_split_min_step_m > 0 || cfg.neighbour_split_min_extent_m > 0) {
    detail::StackSplitConfig sc;
    sc.min_step_m = cfg.stack_split_min_step_m;
    sc.min_support_height_m = cfg.stack_min_lift_m > 0 ? cfg.stack_min_lift_m : sc.min_support_height_m;
    detail::NeighbourSplitConfig nc_cfg;
    nc_cfg.min_extent_m = cfg.neighbour_split_min_extent_m;
    const Eigen::Matrix3d R_WS = X_WS.linear();
    const Vec2 sensor_xy_W = (X_WS * origin_S).head<2>();
    std::vector<detail::StackPoint> sp;
    // A nearer surface (by 2 cm) of another segment within 4 pixels to either side or below:
    // an occluder.
    int split_root = -1;  // the segment being split
    detail::OccludedBeside occluded_beside;
    if (organized) {
      occluded_beside = [&](int pixel) {
        const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
        const int u = pixel % w, v = pixel / w;
        const double range = (P[pixel] - origin_S).norm();
        for (int vv = v; vv <= std::min(h - 1, v + 4); ++vv)
          for (int uu = std::max(0, u - 4); uu <= std::min(w - 1, u + 4); ++uu) {
            const int j = vv * w + uu;
            if (cand_of[j] < 0 || seg_of[cand_of[j]] == split_root) continue;
            if ((P[j] - origin_S).norm() < range - 0.02) return true;
          }
        return false;
      };
    }
    int next_root = 0;  // the next id below nc that roots no segment
    auto freeRoot = [&]() {
      while (next_root < static_cast<int>(nc) && segs.count(next_root)) ++next_root;
      return next_root < static_cast<int>(nc) ? next_root++ : -1;
    };
    // Two passes: the pieces of a split may hold another stack or neighbour.
    std::vector<int> work;
    for (const auto& [root, members] : segs) work.push_back(root);
    for (int pass = 0; pass < 2 && !work.empty(); ++pass) {
      std::vector<int> next_work;
      for (int root : work) {
        std::vector<int>& members = segs[root];
        if (static_cast<int>(members.size()) < 2 * sc.min_piece_points) continue;
        sp.resize(members.size());
        for (std::size_t m = 0; m < members.size(); ++m) {
          const int k = members[m];
          sp[m].p_W = PW[cand[k]];
          sp[m].nz_W = R_WS.row(2).dot(normals[k]);
          sp[m].pixel = organized ? cand[k] : -1;
        }
        split_root = root;
        std::vector<bool> off = detail::splitStackAtSupportTop(sp, sensor_xy_W, occluded_beside, sc);
        if (std::find(off.begin(), off.end(), true) == off.end())
          off = detail::splitShorterNeighbour(sp, sensor_xy_W, nc_cfg);
        std::vector<int> kept, piece;
        for (std::size_t m = 0; m < members.size(); ++m) (off[m] ? piece : kept).push_back(members[m]);
        if (piece.empty()) continue;
        const int r = freeRoot();
        if (r < 0) break;
        members.swap(kept);
        for (int k : piece) seg_of[k] = r;
        segs.emplace(r, std::move(piece));
        next_work.push_back(root);
        next_work.push_back(r);
      }
      work.swap(next_work);
    }
  }
  std::map<int, std::vector<int>> part_segs;  // the segments before containers joined; empty: none did
  // Small segments (a cap, a handle, a fragment of a noisy surface) join the larger segment
  // they touch (points within attach_distance_m) most: caps sit concavely on bottles, so the
  // convexity merge alone keeps them apart.
  if (cfg.attach_max_points > 0 && !segs.empty()) {
    // Neighbours within attach_distance_m: an image window when organized, a kd-tree otherwise.
    pcl::PointCloud<pcl::PointXYZ>::Ptr pc(new pcl::PointCloud<pcl::PointXYZ>);
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    if (!organized) {
      pc->resize(nc);
      for (std::size_t k = 0; k < nc; ++k) {
        const Vec3& p = P[cand[k]];
        (*pc)[k] = pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
      }
      tree.setInputCloud(pc);
    }
    const double fx_guess = camera_frame ? camera.fx : 525.0;
    auto neighbours = [&](int k, std::vector<int>& out, double dist_m) {
      out.clear();
      if (!organized) {
        std::vector<float> d2;
        tree.radiusSearch((*pc)[k], static_cast<float>(dist_m), out, d2);
        return;
      }
      const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
      const int i = cand[k];
      const Vec3& p = P[i];
      const double depth = std::max(0.3, (p - origin_S).norm());
      const int r = std::clamp(static_cast<int>(std::ceil(dist_m * fx_guess / depth)), 1, 30);
      const int u = i % w, v = i / w;
      const double d2max = dist_m * dist_m;
      for (int vv = std::max(0, v - r); vv <= std::min(h - 1, v + r); ++vv)
        for (int uu = std::max(0, u - r); uu <= std::min(w - 1, u + r); ++uu) {
          const int j = cand_of[vv * w + uu];
          if (j >= 0 && (P[cand[j]] - p).squaredNorm() <= d2max) out.push_back(j);
        }
    };
    std::map<int, int> size_of;
    for (const auto& [root, members] : segs) size_of[root] = static_cast<int>(members.size());
    std::vector<std::pair<int, int>> order;  // (size, root), smallest first
    for (const auto& [root, n] : size_of) {
      // Small segments, and larger ones that float above the table (a handle, a cap: they
      // cannot stand by themselves).
      double low = 1e9;
      for (int k : segs[root]) low = std::min(low, PW[cand[k]].z());
      const bool floating = low >= cfg.attach_min_lift_m && n <= cfg.attach_lifted_max_points;
      if (n > cfg.attach_max_points && !floating) continue;
      order.emplace_back(n, root);
    }
    std::sort(order.begin(), order.end());
    std::vector<int> nn;
    std::vector<float> d2;
    UnionFind att(nc);
    std::map<int, int> merged_size = size_of;
    for (const auto& [n, root] : order) {
      std::map<int, int> votes;
      const auto& members = segs[root];
      const std::size_t stride = std::max<std::size_t>(1, members.size() / 200);
      for (std::size_t m = 0; m < members.size(); m += stride) {
        neighbours(members[m], nn, cfg.attach_distance_m);
        std::set<int> seen;
        for (int j : nn) {
          const int other = att.find(seg_of[j]);
          if (other == att.find(root) || seen.count(other)) continue;
          seen.insert(other);
          ++votes[other];
        }
      }
      int best_seg = -1, best_votes = 0;
      for (const auto& [other, v] : votes) {
        if (merged_size[other] > n && v > best_votes) {
          best_votes = v;
          best_seg = other;
        }
      }
      if (best_seg >= 0) {
        const int r1 = att.find(root), r2 = att.find(best_seg);
        const int total = merged_size[r1] + merged_size[r2];
        att.unite(r1, r2);
        merged_size[att.find(r1)] = total;
      }
    }
    std::map<int, std::vector<int>> joined;
    for (std::size_t k = 0; k < nc; ++k) {
      seg_of[k] = att.find(seg_of[k]);
      joined[seg_of[k]].push_back(static_cast<int>(k));
    }
    segs.swap(joined);

    // Object parts: a segment too small (largest extent) or too thin (second extent) to be a
    // graspable object by itself, touching a segment at least twice its size, inside or just
    // beside that segment's footprint (a cap on a bottle, a handle, a sliver at a body's
    // silhouette) joins it. Smallest first; each judged against the segments as they are.
    if (cfg.part_max_points > 0) {
      struct SegStats {
        int n = 0;
        double extent1 = 0, extent2 = 0;  // largest, second-largest extent (3D), m
        Vec2 centre = Vec2::Zero();       // footprint (W, xy): centre and radius
        double radius = 0;
        double z_low = 0, z_high = 0;     // 5th and 98th percentile height above the table
        bool part_like = false;
      };
      auto statsOf = [&](const std::vector<int>& members) {
        SegStats st;
        st.n = static_cast<int>(members.size());
        Vec3 c = Vec3::Zero();
        for (int k : members) c += PW[cand[k]];
        c /= std::max(1, st.n);
        Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
        for (int k : members) C += (PW[cand[k]] - c) * (PW[cand[k]] - c).transpose();
        C /= std::max(1, st.n);
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
        es.computeDirect(C);
        // 4 sigma: the full width of a uniform spread (2 sqrt(3) sigma) plus noise.
        st.extent1 = 4.0 * std::sqrt(std::max(0.0, es.eigenvalues()(2)));
        st.extent2 = 4.0 * std::sqrt(std::max(0.0, es.eigenvalues()(1)));
        st.centre = Vec2(c.x(), c.y());
        std::vector<double> d;
        d.reserve(members.size());
        for (int k : members) d.push_back((Vec2(PW[cand[k]].x(), PW[cand[k]].y()) - st.centre).norm());
        const std::size_t q = std::min(d.size() - 1, static_cast<std::size_t>(0.95 * static_cast<double>(d.size())));
        std::nth_element(d.begin(), d.begin() + static_cast<long>(q), d.end());
        st.radius = d.empty() ? 0.0 : d[q];
        std::vector<double> z;
        z.reserve(members.size());
        for (int k : members) z.push_back(PW[cand[k]].z());
        st.z_low = percentile(z, 0.05);
        st.z_high = percentile(z, 0.98);
        // Too thin to grasp (a sliver, a thin handle), or small and off the table (a cap); a
        // small thing standing on the table is an object.
        st.part_like = st.extent2 < cfg.part_max_width_m ||
                       (st.extent1 < cfg.part_max_extent_m && st.z_low >= cfg.attach_min_lift_m);
        return st;
      };
      std::map<int, SegStats> stats;
      for (const auto& [root, members] : segs) stats[root] = statsOf(members);
      std::vector<std::pair<int, int>> parts;  // (size, root), smallest first
      for (const auto& [root, st] : stats) {
        if (st.n > cfg.part_max_points) continue;
        // Parts: too small or too thin to grasp, or hanging off the ground (a handle; judged
        // against the neighbour below).
        if (st.part_like || st.z_low >= cfg.attach_min_lift_m) parts.emplace_back(st.n, root);
      }
      std::sort(parts.begin(), parts.end());
      UnionFind puf(nc);
      // Whether segment `self` is lifted because something hides or carries its bottom rather
      // than hanging from `by` (roots): for at least half of its points within 1 cm of its
      // 5th-percentile height, the pixel where the point 3 cm lower (never below
      // object_min_height_m) would be seen shows another segment: `by` at least 2 cm nearer
      // the sensor (`self` stands behind `by`, which hides its lower part), or a third one
      // (`self` rests on it or stands behind it). Below a handle the sensor sees the table or
      // its body. Needs the camera's pixels (an organized cloud in an optical frame); false
      // otherwise.
      auto hiddenBelowBy = [&](const std::vector<int>& members, int self, int by) {
        if (!camera_frame || members.empty()) return false;
        std::vector<double> z;
        z.reserve(members.size());
        for (int k : members) z.push_back(PW[cand[k]].z());
        const double z_low = percentile(z, 0.05);
        const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
        int low = 0, hidden = 0;
        const std::size_t stride = std::max<std::size_t>(1, members.size() / 400);
        for (std::size_t m = 0; m < members.size(); m += stride) {
          const Vec3& p_W = PW[cand[members[m]]];
          if (p_W.z() > z_low + 0.01) continue;
          ++low;
          const Vec3 q_S = X_SW * Vec3(p_W.x(), p_W.y(), std::max(cfg.object_min_height_m, p_W.z() - 0.03));
          if (!(q_S.z() > 1e-3)) continue;
          const int u = static_cast<int>(std::lround(fx_signed * q_S.x() / q_S.z() + camera.cx));
          const int v = static_cast<int>(std::lround(fy_signed * q_S.y() / q_S.z() + camera.cy));
          if (u < 0 || v < 0 || u >= w || v >= h) continue;
          const int j = cand_of[v * w + u];
          if (j < 0) continue;
          const int seen = puf.find(seg_of[j]);
          if (seen == self) continue;
          if (seen != by || (P[cand[j]] - origin_S).norm() < (q_S - origin_S).norm() - 0.02) ++hidden;
        }
        return low > 0 && 2 * hidden >= low;
      };
      std::map<int, int> psize;
      for (const auto& [root, st] : stats) psize[root] = st.n;
      std::map<int, std::vector<int>> pmembers = segs;  // members per current root
      for (const auto& [n, root] : parts) {
        const auto& members = segs[root];
        const int self = puf.find(root);
        std::map<int, int> votes;
        const std::size_t stride = std::max<std::size_t>(1, members.size() / 150);
        for (std::size_t m = 0; m < members.size(); m += stride) {
          neighbours(members[m], nn, cfg.part_touch_distance_m);
          std::set<int> seen;
          for (int j : nn) {
            const int other = puf.find(seg_of[j]);
            if (other == self || !seen.insert(other).second) continue;
            ++votes[other];
          }
        }
        int best_seg = -1, best_votes = 0;
        for (const auto& [other, v] : votes) {
          if (psize[other] < std::max(2 * n, cfg.min_object_points) || v <= best_votes) continue;
          const SegStats& o = stats[other];
          const SegStats& a = stats[self];
          if (o.part_like) continue;  // a part joins an object, not another part
          // A lifted segment that is neither small nor thin is a part only when it hangs at
          // the other's side (its bottom well below the other's top): a box stacked on
          // another rests on its top and stays apart.
          if (!a.part_like) {
            if (a.z_low > o.z_high - 0.03) continue;
            // Lifted beyond the noise: the lowest points of an object standing on the table
            // come out up to about 2 sigma higher than attach_min_lift_m at long range.
            if (cfg.handle_lift_evidence) {
              std::vector<double> range;
              for (std::size_t m = 0; m < members.size(); m += stride) range.push_back((P[cand[members[m]]] - origin_S).norm());
              if (a.z_low < cfg.attach_min_lift_m + 2.0 * kinectSigma(percentile(range, 0.5))) continue;
            }
            // Lifted because hidden: an object standing behind the other, whose lower part the
            // other hides, is no handle of it.
            if (cfg.handle_lift_evidence && hiddenBelowBy(members, self, other)) continue;
            // Beside, not inside: most of its points outside the circle fitted to the other's
            // footprint (a handle sticks out of the body; a cup's inside lies within its wall).
            std::vector<Vec2> body;
            const auto& om = pmembers[other];
            const std::size_t ostride = std::max<std::size_t>(1, om.size() / 2000);
            for (std::size_t m = 0; m < om.size(); m += ostride)
              body.emplace_back(PW[cand[om[m]]].x(), PW[cand[om[m]]].y());
            Vec2 bc;
            double br = 0;
            if (!fitCircle(body, bc, br)) continue;
            std::vector<double> dist;
            for (std::size_t m = 0; m < members.size(); m += stride)
              dist.push_back((Vec2(PW[cand[members[m]]].x(), PW[cand[members[m]]].y()) - bc).norm());
            if (percentile(dist, 0.5) <= br + 0.005) continue;
          }
          // Inside or beside the other's footprint: most of its points within the other's
          // footprint radius plus the margin.
          int inside = 0, total = 0;
          for (std::size_t m = 0; m < members.size(); m += stride) {
            const Vec3& p = PW[cand[members[m]]];
            inside += (Vec2(p.x(), p.y()) - o.centre).norm() <= o.radius + cfg.part_footprint_margin_m ? 1 : 0;
            ++total;
          }
          if (inside < 0.8 * total) continue;
          best_votes = v;
          best_seg = other;
        }
        if (best_seg < 0) continue;
        const int total = psize[self] + psize[best_seg];
        puf.unite(self, best_seg);
        // Keep the larger segment's root (its stats describe the merged footprint well enough).
        const int r = puf.find(self);
        psize[r] = total;
        if (r != best_seg) stats[r] = stats[best_seg];
        const int gone = r == self ? best_seg : self;
        auto& keep = pmembers[r];
        keep.insert(keep.end(), pmembers[gone].begin(), pmembers[gone].end());
        pmembers.erase(gone);
      }
      std::map<int, std::vector<int>> joined2;
      for (std::size_t k = 0; k < nc; ++k) {
        seg_of[k] = puf.find(seg_of[k]);
        joined2[seg_of[k]].push_back(static_cast<int>(k));
      }
      segs.swap(joined2);
    }

    // The inside of an open container: a cup seen from above and in front shows its outer
    // wall and, over the rim, the far half of its inner wall, two segments (a depth jump at
    // the rim) that overlap in the footprint. As two objects they would interpenetrate. A
    // segment joins a segment it touches when the points of both lie on one vertical cylinder
    // wall, it ends no higher than that one's rim, and it is that wall's inside: its normals
    // (towards the sensor) point to the wall's axis, the other's away from it. The segments
    // before this are kept as the parts (PerceptionResult::part_labels).
    if (cfg.inside_wall_max_residual_m > 0 && segs.size() > 1) {
      std::map<int, double> top;  // 98th percentile height above the table
      for (const auto& [root, members] : segs) {
        std::vector<double> z;
        z.reserve(members.size());
        for (int k : members) z.push_back(PW[cand[k]].z());
        top[root] = percentile(z, 0.98);
      }
      const Eigen::Matrix3d R_WS_seg = X_WS.linear();
      const Vec3 eye_W = X_WS * origin_S;
      auto centroid = [&](const std::vector<int>& mem) {
        Vec2 c = Vec2::Zero();
        for (int k : mem) c += Vec2(PW[cand[k]].x(), PW[cand[k]].y());
        return Vec2(c / static_cast<double>(std::max<std::size_t>(1, mem.size())));
      };
      // A cheap test first: an inside seen over the rim lies behind the outer wall, as seen
      // from the sensor, and not off to its side (side-by-side neighbours do).
      auto behind = [&](const Vec2& ca, const Vec2& co, const Eigen::AlignedBox2d& o_box) {
        Vec2 d = co - eye_W.head<2>();
        if (d.norm() < 1e-6) return false;
        d.normalize();
        const Vec2 e(-d.y(), d.x());
        const double half = 0.5 * (o_box.sizes().maxCoeff() - 2.0 * cfg.part_touch_distance_m);
        return (ca - co).dot(d) > 0.0 && std::abs((ca - co).dot(e)) <= std::max(0.01, half);
      };
      // Fraction of a subsample of `mem` whose horizontal normal points towards `c`.
      auto inwardFraction = [&](const std::vector<int>& mem, const Vec2& c) {
        const std::size_t st = std::max<std::size_t>(1, mem.size() / 400);
        int in = 0, total = 0;
        for (std::size_t m = 0; m < mem.size(); m += st) {
          const Vec3 n = R_WS_seg * normals[mem[m]];
          const Vec2 nh(n.x(), n.y());
          const Vec2 to_c = c - Vec2(PW[cand[mem[m]]].x(), PW[cand[mem[m]]].y());
          if (nh.norm() < 0.3 || to_c.norm() < 1e-6) continue;  // a rim or floor point
          ++total;
          in += nh.dot(to_c) > 0.0 ? 1 : 0;
        }
        return total == 0 ? 0.5 : static_cast<double>(in) / total;
      };
      // `am` is the inside of the wall `om`: one circle fits both footprints (about 400
      // points each), `am` faces its axis and `om` faces away. The circle (centre, radius,
      // RMS distance), or nullopt.
      struct Wall {
        Vec2 centre;
        double radius, rms;
      };
      auto circleOf = [&](const std::vector<Vec2>& q) -> std::optional<Wall> {
        Vec2 wc;
        double wr = 0;
        if (!fitCircle(q, wc, wr) || wr > cfg.max_cylinder_radius_m) return std::nullopt;
        double sum = 0;
        for (const auto& p : q) sum += ((p - wc).norm() - wr) * ((p - wc).norm() - wr);
        return Wall{wc, wr, std::sqrt(sum / static_cast<double>(q.size()))};
      };
      auto insideOf = [&](const std::vector<int>& am, const std::vector<int>& om, double top_a,
                          double top_o) -> std::optional<Wall> {
        std::vector<Vec2> wall;
        for (const auto* mem : {&am, &om}) {
          const std::size_t st = std::max<std::size_t>(1, mem->size() / 400);
          for (std::size_t m = 0; m < mem->size(); m += st)
            wall.emplace_back(PW[cand[(*mem)[m]]].x(), PW[cand[(*mem)[m]]].y());
        }
        std::optional<Wall> w = circleOf(wall);
        if (!w || w->rms > cfg.inside_wall_max_residual_m) {
          // A bowl: the inside spans the footprint and slopes, so no one wall fits both; but the
          // front rim (the outer segment's top) and the far rim (the inside's top) lie on one
          // circle at the same height, and the whole inside lies within it.
          w.reset();
          if (cfg.rim_max_residual_m <= 0 || std::abs(top_a - top_o) > cfg.inside_wall_top_tolerance_m)
            return std::nullopt;
          // The rim: the points within rim_band_m of each segment's top (a thin band: up to
          // 4000 points of each looked at).
          std::vector<Vec2> rim;
          for (const auto* mem : {&am, &om}) {
            const double t = mem == &am ? top_a : top_o;
            const std::size_t rs = std::max<std::size_t>(1, mem->size() / 4000);
            for (std::size_t m = 0; m < mem->size(); m += rs) {
              const Vec3& p = PW[cand[(*mem)[m]]];
              if (p.z() >= t - cfg.rim_band_m) rim.emplace_back(p.x(), p.y());
            }
          }
          if (rim.size() < 20) return std::nullopt;
          const auto r = circleOf(rim);
          if (!r || r->rms > cfg.rim_max_residual_m) return std::nullopt;
          const std::size_t st = std::max<std::size_t>(1, am.size() / 400);
          int in = 0, total = 0;
          for (std::size_t m = 0; m < am.size(); m += st, ++total)
            in += (Vec2(PW[cand[am[m]]].x(), PW[cand[am[m]]].y()) - r->centre).norm() <= r->radius + 0.01 ? 1 : 0;
          if (in < 0.9 * total) return std::nullopt;
          w = r;
        }
        if (inwardFraction(am, w->centre) < 0.8 || inwardFraction(om, w->centre) > 0.2) return std::nullopt;
        return w;
      };
      // Footprint bounding boxes (W, xy), grown by part_touch_distance_m: only segments whose
      // boxes overlap can be one wall (a wide one touches the other only at its two ends).
      auto box = [&](const std::vector<int>& mem) {
        Eigen::AlignedBox2d b;
        for (int k : mem) b.extend(Vec2(PW[cand[k]].x(), PW[cand[k]].y()));
        b.min() -= Vec2::Constant(cfg.part_touch_distance_m);
        b.max() += Vec2::Constant(cfg.part_touch_distance_m);
        return b;
      };
      std::vector<std::pair<int, int>> order;  // (size, root), smallest first
      for (const auto& [root, members] : segs)
        if (static_cast<int>(members.size()) >= cfg.min_object_points)
          order.emplace_back(static_cast<int>(members.size()), root);
      std::sort(order.begin(), order.end());
      UnionFind wuf(nc);
      std::map<int, std::vector<int>> wmembers;  // members per current root, of the sizeable ones
      std::map<int, Eigen::AlignedBox2d> wbox;
      std::map<int, Vec2> wcentre;
      for (const auto& [n, root] : order) {
        wmembers[root] = segs[root];
        wbox[root] = box(segs[root]);
        wcentre[root] = centroid(segs[root]);
      }
      bool joined_any = false;
      std::map<int, Wall> containers;  // root -> its wall, for the segments that joined one
      for (const auto& [n, root] : order) {
        const int self = wuf.find(root);
        const auto& members = segs[root];
        const Eigen::AlignedBox2d self_box = box(members);
        int best_seg = -1;
        Wall best{Vec2::Zero(), 0.0, 0.0};
        for (const auto& [other, om] : wmembers) {
          if (other == self || !wbox[other].intersects(self_box)) continue;
          if (top[root] > top[other] + cfg.inside_wall_top_tolerance_m) continue;
          if (!behind(wcentre[root], wcentre[other], wbox[other])) continue;
          const auto wall = insideOf(members, om, top[root], top[other]);
          if (!wall || (best_seg >= 0 && wall->rms >= best.rms)) continue;
          best = *wall;
          best_seg = other;
        }
        if (best_seg < 0) continue;
        joined_any = true;
        wuf.unite(self, best_seg);
        const int r = wuf.find(self);
        std::vector<int> merged = wmembers[self];
        merged.insert(merged.end(), wmembers[best_seg].begin(), wmembers[best_seg].end());
        const double rim = top[best_seg];  // the outer wall's
        for (int gone : {self, best_seg}) {
          wmembers.erase(gone);
          wbox.erase(gone);
        }
        wbox[r] = box(merged);
        wcentre[r] = wcentre[best_seg];  // the outer wall's: what lies behind it is judged from it
        wmembers[r] = std::move(merged);
        top[r] = rim;
        containers.erase(self);
        containers.erase(best_seg);
        containers[r] = best;
      }
      // What lies within a container's wall and below its rim (a sliver of the rim, the
      // contents) belongs to it: points at most 1 cm outside the wall's circle, the top at
      // most inside_wall_top_tolerance_m above the rim.
      for (const auto& [root, members] : segs) {
        const int self = wuf.find(root);
        if (containers.count(self)) continue;
        for (const auto& [c, wall_ref] : containers) {
          const Wall wall = wall_ref;
          if (!wbox[c].intersects(box(members)) || top[root] > top[c] + cfg.inside_wall_top_tolerance_m) continue;
          int inside = 0;
          for (int k : members)
            inside += (Vec2(PW[cand[k]].x(), PW[cand[k]].y()) - wall.centre).norm() <= wall.radius + 0.01 ? 1 : 0;
          if (inside < 0.9 * static_cast<double>(members.size())) continue;
          wuf.unite(self, c);
          const int r = wuf.find(self);
          if (r != c) {
            const Eigen::AlignedBox2d b = wbox[c];
            const double rim = top[c];
            containers.erase(c);
            containers[r] = wall;
            wbox[r] = b;
            top[r] = rim;
          }
          joined_any = true;
          break;
        }
      }
      if (joined_any) {
        part_segs = segs;
        std::map<int, std::vector<int>> joined3;
        for (std::size_t k = 0; k < nc; ++k) {
          seg_of[k] = wuf.find(seg_of[k]);
          joined3[seg_of[k]].push_back(static_cast<int>(k));
        }
        segs.swap(joined3);
      }
    }
  }
  // Keep segments large enough; order by their first point index (deterministic ids).
  std::vector<std::vector<int>> objects;
  for (auto& [root, members] : segs)
    if (static_cast<int>(members.size()) >= cfg.min_object_points) objects.push_back(std::move(members));
  std::sort(objects.begin(), objects.end(),
            [&](const auto& a, const auto& b) { return cand[a.front()] < cand[b.front()]; });
  R.part_labels = R.labels;  // the table so far
  {
    std::vector<std::vector<int>> parts;
    if (part_segs.empty()) {
      parts = objects;
    } else {
      for (auto& [root, members] : part_segs)
        if (static_cast<int>(members.size()) >= cfg.min_object_points) parts.push_back(std::move(members));
      std::sort(parts.begin(), parts.end(), [&](const auto& a, const auto& b) { return cand[a.front()] < cand[b.front()]; });
    }
    for (std::size_t k = 0; k < parts.size(); ++k)
      for (int m : parts[k]) R.part_labels[cand[m]] = 2 + static_cast<int>(k);
  }
  R.timings.segmentation_ms = msSince(t0);
  R.timings.segmentation_cpu_ms = threadCpuMs() - cpu_start;

  // ---- Shapes.
  t0 = Clock::now();
  const Vec3 sensor_W = X_WS * origin_S;
  R.sensor_origin_W = sensor_W;
  const Eigen::Matrix3d R_WS = X_WS.linear();
  double tallest = 0.0;
  for (std::size_t id = 0; id < objects.size(); ++id) {
    std::vector<Vec3> pts, nrm;
    Eigen::Vector3d col = Eigen::Vector3d::Zero();
    for (int k : objects[id]) {
      const int i = cand[k];
      pts.push_back(PW[i]);
      nrm.push_back(R_WS * normals[k]);
      R.labels[i] = 2 + static_cast<int>(id);
      col += Eigen::Vector3d(cloud.points[i].r, cloud.points[i].g, cloud.points[i].b);
    }
    col /= static_cast<double>(pts.size());
    const FittedShape f = fitShape(pts, nrm, sensor_W, cfg);
    world_model::MovableObject o;
    o.id = static_cast<int>(id);
    o.name = "object" + std::to_string(id);
    o.shape = f.shape;
    o.X_WO = f.X_WO;
    o.color = world_model::Color{static_cast<std::uint8_t>(col.x()), static_cast<std::uint8_t>(col.y()),
                                 static_cast<std::uint8_t>(col.z())};
    o.point_count = static_cast<int>(pts.size());
    o.fit_residual_m = f.residual_m;
    const double rs = f.residual_m / 0.006;
    o.confidence = std::min(1.0, pts.size() / 400.0) / (1.0 + rs * rs);
    tallest = std::max(tallest, f.shape.height_m);
    // What may still be merged: footprints larger than household objects, poor fits.
    const double foot = f.shape.type == world_model::ShapeType::Cylinder
                            ? 2 * f.shape.radius_m
                            : std::max(f.shape.size_x_m, f.shape.size_y_m);
    if (foot > 0.30) {
      R.suspected_merges.push_back({o.id, "footprint " + std::to_string(foot) +
                                              " m wider than one household object: may be several touching objects"});
    } else if (f.residual_m > 0.012) {
      R.suspected_merges.push_back({o.id, "fit residual " + std::to_string(f.residual_m) +
                                              " m: the cluster may hold more than one object"});
    }
    R.scene.objects.push_back(o);
  }
  // Stacks: an object lifted off the table whose bottom lies on another's top, over its
  // footprint and touching it, rests on it (lowest first, so a support's own shape is final).
  if (cfg.stack_min_lift_m > 0 && objects.size() > 1) {
    const std::size_t n_obj = objects.size();
    std::vector<double> z_low(n_obj), z_top(n_obj);
    for (std::size_t id = 0; id < n_obj; ++id) {
      std::vector<double> z;
      z.reserve(objects[id].size());
      for (int k : objects[id]) z.push_back(PW[cand[k]].z());
      z_low[id] = percentile(z, 0.05);
      z_top[id] = R.scene.objects[id].shape.height_m;
    }
    std::vector<std::size_t> order(n_obj);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return z_low[a] < z_low[b]; });
    auto overFootprint = [&](const Vec3& p, const world_model::MovableObject& b) {
      const Vec3 q = b.X_WO.inverse() * Vec3(p.x(), p.y(), b.X_WO.translation().z());
      const double grow = 0.02;
      if (b.shape.type == world_model::ShapeType::Cylinder) return Vec2(q.x(), q.y()).norm() <= b.shape.radius_m + grow;
      return std::abs(q.x()) <= 0.5 * b.shape.size_x_m + grow && std::abs(q.y()) <= 0.5 * b.shape.size_y_m + grow;
    };
    // Whether object `b` already rests, directly or through others, on object `a` (ids are
    // the indices here): `a` resting on `b` would close a cycle.
    auto restsOn = [&](std::size_t b, std::size_t a) {
      std::optional<int> s = R.scene.objects[b].support_id;
      for (std::size_t steps = 0; s && steps <= n_obj; ++steps) {
        if (static_cast<std::size_t>(*s) == a) return true;
        s = R.scene.objects[static_cast<std::size_t>(*s)].support_id;
      }
      return false;
    };
    for (std::size_t a : order) {
      if (z_low[a] < cfg.stack_min_lift_m) continue;
      auto& oa = R.scene.objects[a];
      const auto& ma = objects[a];
      const std::size_t stride = std::max<std::size_t>(1, ma.size() / 300);
      int best = -1;
      double best_gap = 1e9;
      for (std::size_t b = 0; b < n_obj; ++b) {
        if (b == a || restsOn(b, a)) continue;
        const auto& ob = R.scene.objects[b];
        const double top_b = ob.X_WO.translation().z() + 0.5 * ob.shape.height_m;
        const double gap = z_low[a] - top_b;
        if (gap < -cfg.stack_top_tolerance_m || gap > 2 * cfg.stack_top_tolerance_m) continue;
        int over = 0, total = 0;
        for (std::size_t m = 0; m < ma.size(); m += stride) {
          over += overFootprint(PW[cand[ma[m]]], ob) ? 1 : 0;
          ++total;
        }
        if (over < 0.6 * total) continue;
        // Contact: some of its lowest points lie within stack_contact_m of the other's points.
        const auto& mb = objects[b];
        const std::size_t bstride = std::max<std::size_t>(1, mb.size() / 1500);
        int touching = 0;
        const double c2 = cfg.stack_contact_m * cfg.stack_contact_m;
        for (std::size_t m = 0; m < ma.size() && touching < 5; m += std::max<std::size_t>(1, stride / 3)) {
          const Vec3& p = PW[cand[ma[m]]];
          if (p.z() > z_low[a] + 0.01) continue;
          for (std::size_t q = 0; q < mb.size(); q += bstride)
            if ((PW[cand[mb[q]]] - p).squaredNorm() <= c2) {
              ++touching;
              break;
            }
        }
        if (touching < 5 || std::abs(gap) >= best_gap) continue;
        best_gap = std::abs(gap);
        best = static_cast<int>(b);
      }
      if (best < 0) continue;
      const auto& ob = R.scene.objects[static_cast<std::size_t>(best)];
      const double base = ob.X_WO.translation().z() + 0.5 * ob.shape.height_m;
      const double top = z_top[a];
      if (top - base < 0.01) continue;  // nothing of it above the support's top
      oa.support_id = ob.id;
      oa.shape.height_m = top - base;
      Vec3 t = oa.X_WO.translation();
      t.z() = base + 0.5 * oa.shape.height_m;
      oa.X_WO.translation() = t;
    }
    // Rim slivers: a lifted object resting on nothing, smaller than an object it touches, whose
    // points lie over that object's footprint and whose top is at that object's top (a piece of
    // a container's rim) cannot stand by itself: it joins that object (a warning says so). An
    // occluded object's visible top lies behind the front object's footprint and stays.
    std::vector<int> joins(n_obj, -1);
    for (std::size_t a : order) {
      const auto& oa = R.scene.objects[a];
      if (z_low[a] < cfg.stack_min_lift_m || oa.support_id) continue;
      bool carries = false;
      for (const auto& o : R.scene.objects) carries = carries || o.support_id == oa.id;
      if (carries) continue;
      const auto& ma = objects[a];
      const std::size_t stride = std::max<std::size_t>(1, ma.size() / 300);
      int best = -1;
      int best_touch = 0;
      for (std::size_t b = 0; b < n_obj; ++b) {
        if (b == a || joins[b] >= 0 || objects[b].size() <= ma.size()) continue;
        const auto& ob = R.scene.objects[b];
        const double top_b = ob.X_WO.translation().z() + 0.5 * ob.shape.height_m;
        if (std::abs(z_top[a] - top_b) > cfg.stack_top_tolerance_m) continue;
        int over = 0, total = 0;
        for (std::size_t m = 0; m < ma.size(); m += stride, ++total) over += overFootprint(PW[cand[ma[m]]], ob) ? 1 : 0;
        if (over < 0.8 * total) continue;
        const auto& mb = objects[b];
        const std::size_t bstride = std::max<std::size_t>(1, mb.size() / 1500);
        const double c2 = cfg.stack_contact_m * cfg.stack_contact_m;
        int touching = 0;
        for (std::size_t m = 0; m < ma.size(); m += stride) {
          const Vec3& p = PW[cand[ma[m]]];
          for (std::size_t q = 0; q < mb.size(); q += bstride)
            if ((PW[cand[mb[q]]] - p).squaredNorm() <= c2) {
              ++touching;
              break;
            }
        }
        if (touching < 5 || touching <= best_touch) continue;
        best_touch = touching;
        best = static_cast<int>(b);
      }
      if (best >= 0) joins[a] = best;
    }
    // A sliver may join an object that later joins a larger one: each joins the end of its
    // chain (sizes grow strictly along a chain, so it ends).
    for (std::size_t id = 0; id < n_obj; ++id)
      while (joins[id] >= 0 && joins[static_cast<std::size_t>(joins[id])] >= 0)
        joins[id] = joins[static_cast<std::size_t>(joins[id])];
    if (std::any_of(joins.begin(), joins.end(), [](int j) { return j >= 0; })) {
      // Renumber: the joined ones leave, the others keep their order.
      std::vector<int> new_id(n_obj, -1);
      int next = 0;
      for (std::size_t id = 0; id < n_obj; ++id)
        if (joins[id] < 0) new_id[id] = next++;
      std::vector<std::vector<int>> kept;
      std::vector<world_model::MovableObject> kept_objects;
      for (std::size_t id = 0; id < n_obj; ++id) {
        if (joins[id] >= 0) continue;
        kept.push_back(std::move(objects[id]));
        world_model::MovableObject o = R.scene.objects[id];
        o.id = new_id[id];
        o.name = "object" + std::to_string(o.id);
        if (o.support_id) o.support_id = new_id[static_cast<std::size_t>(*o.support_id)];
        kept_objects.push_back(o);
      }
      for (std::size_t id = 0; id < n_obj; ++id) {
        if (joins[id] < 0) continue;
        const int into = new_id[static_cast<std::size_t>(joins[id])];
        auto& host = kept[static_cast<std::size_t>(into)];
        host.insert(host.end(), objects[id].begin(), objects[id].end());
        kept_objects[static_cast<std::size_t>(into)].point_count += static_cast<int>(objects[id].size());
        char line[200];
        std::snprintf(line, sizeof line,
                      "a segment of %zu points %.1f cm above the table, resting on nothing, at object %d's top and "
                      "over its footprint (a rim sliver), joined object %d",
                      objects[id].size(), 100.0 * z_low[id], into, into);
        info.warnings.push_back(line);
      }
      std::vector<MergeReport> kept_reports;
      for (auto m : R.suspected_merges)
        if (joins[static_cast<std::size_t>(m.object_id)] < 0) {
          m.object_id = new_id[static_cast<std::size_t>(m.object_id)];
          kept_reports.push_back(m);
        }
      R.suspected_merges = kept_reports;
      objects = std::move(kept);
      R.scene.objects = std::move(kept_objects);
      for (std::size_t id = 0; id < objects.size(); ++id)
        for (int k : objects[id]) R.labels[cand[k]] = 2 + static_cast<int>(id);
    }
  }
  auto stacked = [](const world_model::MovableObject& a, const world_model::MovableObject& b) {
    return a.support_id == b.id || b.support_id == a.id;
  };
  // Make the fitted scene a valid scene: fitted footprints that interpenetrate (noise,
  // extrapolated depths) are shrunk, footprints sticking out of the support region are moved
  // in (and shrunk when that is not enough).
  {
    auto shrink = [](world_model::MovableObject& o, double f) {
      if (o.shape.type == world_model::ShapeType::Cylinder) {
        o.shape.radius_m *= f;
      } else {
        o.shape.size_x_m *= f;
        o.shape.size_y_m *= f;
      }
    };
    auto& objs = R.scene.objects;
    for (int pass = 0; pass < 30; ++pass) {
      bool changed = false;
      for (std::size_t a = 0; a < objs.size(); ++a)
        for (std::size_t b = a + 1; b < objs.size(); ++b)
          if (!stacked(objs[a], objs[b]) && world_model::footprintClearance(objs[a], objs[b]) < 0.0005) {
            shrink(objs[a], 0.95);
            shrink(objs[b], 0.95);
            changed = true;
          }
      for (auto& o : objs) {
        const double m = world_model::supportMargin(tbl, o);
        if (m >= 0.0005) continue;
        const Vec3 c = o.X_WO.translation();
        const Vec2 in = -Vec2(c.x(), c.y()).normalized();
        o.X_WO.translation() += Vec3(in.x(), in.y(), 0) * std::min(0.01, 0.0005 - m);
        if (pass > 5) shrink(o, 0.95);
        changed = true;
      }
      if (!changed) break;
    }
  }
  R.timings.shapes_ms = msSince(t0);
  for (const auto& m : R.suspected_merges)
    info.warnings.push_back("object " + std::to_string(m.object_id) + ": " + m.reason);

  // ---- Robot base: on the floor, robot_standoff_m outside the table edge nearest the camera,
  // facing the table.
  {
    const double L = tbl.length_m / 2, Wd = tbl.width_m / 2;
    struct Edge { Vec2 a, b, out; };
    const Edge es[4] = {{{-L, -Wd}, {L, -Wd}, {0, -1}}, {{L, Wd}, {-L, Wd}, {0, 1}},
                        {{L, -Wd}, {L, Wd}, {1, 0}}, {{-L, Wd}, {-L, -Wd}, {-1, 0}}};
    const Vec2 s(sensor_W.x(), sensor_W.y());
    double best_d = 1e300;
    for (const auto& e : es) {
      const Vec2 ab = e.b - e.a;
      const double t = std::clamp((s - e.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      const Vec2 foot = e.a + t * ab;
      const double d = (s - foot).norm() - 1e-9 * (e.out.y() < 0 ? 1 : 0);
      if (d < best_d) {
        best_d = d;
        const Vec2 base = foot + cfg.robot_standoff_m * e.out;
        R.scene.robot.base = Pose2D{base.x(), base.y(), std::atan2(-e.out.y(), -e.out.x())};
        R.scene.robot.torso_lift_m = world_model::workingTorsoLift(tbl);
      }
    }
  }
  if (camera_frame) {
    camera.X_WC = X_WS;
    R.scene.camera = camera;
  }

  // ---- OctoMap in W.
  t0 = Clock::now();
  const double cpu_map = threadCpuMs();
  {
    std::vector<Vec3> mp;
    std::vector<int> ml;
    mp.reserve(valid.size());
    ml.reserve(valid.size());
    for (int i : valid) {
      mp.push_back(PW[i]);
      ml.push_back(R.labels[i]);
    }
    world_model::OccupancyMapConfig mc;
    mc.resolution_m = cfg.map_resolution_m;
    mc.max_range_m = cfg.max_range_m;
    const double Lh = tbl.length_m / 2 + cfg.map_margin_m, Wh = tbl.width_m / 2 + cfg.map_margin_m;
    mc.ray_box_W.min = Vec3(-Lh, -Wh, -0.03);
    mc.ray_box_W.max = Vec3(Lh, Wh, std::max(tallest, 0.1) + cfg.map_margin_m);
    R.map.insertCloud(mp, ml, sensor_W, mc);
    world_model::AlignedBox3 nb;
    nb.min = Vec3(-tbl.length_m / 2, -tbl.width_m / 2, 0.5 * cfg.map_resolution_m);
    nb.max = Vec3(tbl.length_m / 2, tbl.width_m / 2, std::max(tallest, 0.1));
    info.unknown_fraction = R.map.unknownFraction(nb);
    if (cfg.fill_object_volumes) {
      std::vector<std::pair<world_model::UprightVolume, int>> volumes;
      for (const auto& o : R.scene.objects) {
        world_model::UprightVolume v;
        v.cylinder = o.shape.type == world_model::ShapeType::Cylinder;
        v.X_WO = o.X_WO;
        v.radius_m = o.shape.radius_m;
        v.size_x_m = o.shape.size_x_m;
        v.size_y_m = o.shape.size_y_m;
        v.height_m = o.shape.height_m;
        volumes.emplace_back(v, world_model::ownerOfObject(o.id));
      }
      R.map.fillObjectVolumes(volumes);
    }
  }
  R.timings.octomap_ms = msSince(t0);
  R.timings.octomap_cpu_ms = threadCpuMs() - cpu_map;
  R.status = R.scene.objects.empty() ? PerceptionStatus::NoObjects : PerceptionStatus::Ok;
  if (R.scene.objects.empty()) info.warnings.push_back("a table was found, but nothing stands on it");
  R.timings.total_ms = msSince(t_start);
  return R;
}

}  // namespace octoclear::perception
