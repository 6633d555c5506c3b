// Geometry the perception stages share: planes, RANSAC, voxel clusters, polygon rasters,
// circle fits, percentiles.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

#include <Eigen/Eigenvalues>

#include "geometry2d.h"
#include "pipeline.h"

namespace octoclear::perception::detail {

// Axial noise of Kinect-class sensors, sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2 metres
// (C. V. Nguyen, S. Izadi, D. Lovell, "Modeling Kinect Sensor Noise for Improved 3D
// Reconstruction and Tracking", 3DIMPVT 2012).
double kinectSigma(double z) { return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4); }

UnionFind::UnionFind(std::size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }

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
  // Each touching pair once (the 13 offsets after (0, 0, 0)): the pieces, and their roots (the
  // smallest cell index of each), do not depend on the order of the unions.
  for (int i = 0; i < nc; ++i) {
    const Eigen::Vector3i& c = cells[i];
    for (int dx = 0; dx <= 1; ++dx)
      for (int dy = dx == 0 ? 0 : -1; dy <= 1; ++dy)
        for (int dz = (dx == 0 && dy == 0) ? 1 : -1; dz <= 1; ++dz) {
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

PolygonRaster::PolygonRaster(const std::vector<Vec2>& poly, double margin, double cell_m) : cell(cell_m) {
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
  this->poly = poly;
  sd.assign(static_cast<std::size_t>(nx) * ny, std::numeric_limits<float>::quiet_NaN());
}

float PolygonRaster::cellDistance(int i, int j) const {
  return static_cast<float>(detail::polygonSignedDistance(poly, lo + Vec2((i + 0.5) * cell, (j + 0.5) * cell)));
}

void planeBasis(const Vec3& n, Vec3& e1, Vec3& e2) {
  const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  e1 = n.cross(a).normalized();
  e2 = n.cross(e1).normalized();
}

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

}  // namespace octoclear::perception::detail
