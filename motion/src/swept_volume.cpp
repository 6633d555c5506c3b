// Sweeping the arm along a path into a VoxelSet: samples no more than one voxel apart, each
// primitive rasterised column by column (vertical line / primitive intersection) into a dense
// scratch grid over the sweep's bounds, then read out in key order.
#include "octoclear/motion/swept_volume.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "octoclear/world_model/error.h"

namespace octoclear::motion {
namespace {

struct Placed {
  PrimitiveType type;
  Vec3 half;        // box (inflated)
  double radius;    // cylinder/sphere (inflated)
  double half_len;  // cylinder (inflated)
  Pose X;           // world pose
  Vec3 lo, hi;      // world AABB
};

Placed place(const CollisionPrimitive& p, const Pose& X, double e) {
  Placed out{p.type, Vec3::Zero(), 0.0, 0.0, X, Vec3::Zero(), Vec3::Zero()};
  Vec3 ext;
  const Eigen::Matrix3d& R = X.linear();
  switch (p.type) {
    case PrimitiveType::Box:
      out.half = 0.5 * p.size_m + Vec3::Constant(e);
      ext = R.cwiseAbs() * out.half;
      break;
    case PrimitiveType::Cylinder: {
      out.radius = p.radius_m + e;
      out.half_len = 0.5 * p.length_m + e;
      const Vec3 a = R.col(2);
      for (int i = 0; i < 3; ++i) ext[i] = out.radius * std::sqrt(std::max(0.0, 1 - a[i] * a[i])) + out.half_len * std::abs(a[i]);
      break;
    }
    case PrimitiveType::Sphere:
      out.radius = p.radius_m + e;
      ext = Vec3::Constant(out.radius);
      break;
  }
  out.lo = X.translation() - ext;
  out.hi = X.translation() + ext;
  return out;
}

// z interval where the vertical line through (x, y) is inside the primitive; false when none.
bool verticalHit(const Placed& p, double x, double y, double& z0, double& z1) {
  const Vec3 c = p.X.translation();
  if (p.type == PrimitiveType::Sphere) {
    const double d2 = (x - c.x()) * (x - c.x()) + (y - c.y()) * (y - c.y());
    if (d2 > p.radius * p.radius) return false;
    const double h = std::sqrt(p.radius * p.radius - d2);
    z0 = c.z() - h;
    z1 = c.z() + h;
    return true;
  }
  // line p(t) = (x, y, c.z + t) in the primitive frame: o + t d
  const Eigen::Matrix3d Rt = p.X.linear().transpose();
  const Vec3 o = Rt * Vec3(x - c.x(), y - c.y(), 0.0);
  const Vec3 d = Rt.col(2);
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  auto slab = [&](double oo, double dd, double h) {
    if (std::abs(dd) < 1e-12) return std::abs(oo) <= h;
    double a = (-h - oo) / dd, b = (h - oo) / dd;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    return t0 <= t1;
  };
  if (p.type == PrimitiveType::Box) {
    if (!slab(o.x(), d.x(), p.half.x()) || !slab(o.y(), d.y(), p.half.y()) || !slab(o.z(), d.z(), p.half.z())) return false;
  } else {
    if (!slab(o.z(), d.z(), p.half_len)) return false;
    const double A = d.x() * d.x() + d.y() * d.y();
    const double B = 2 * (o.x() * d.x() + o.y() * d.y());
    const double C = o.x() * o.x() + o.y() * o.y() - p.radius * p.radius;
    if (A < 1e-12) {
      if (C > 0) return false;
    } else {
      const double disc = B * B - 4 * A * C;
      if (disc < 0) return false;
      const double s = std::sqrt(disc);
      t0 = std::max(t0, (-B - s) / (2 * A));
      t1 = std::min(t1, (-B + s) / (2 * A));
      if (t0 > t1) return false;
    }
  }
  z0 = c.z() + t0;
  z1 = c.z() + t1;
  return true;
}

}  // namespace

void sweepArmPathInto(const CollisionWorld& world, const ArmPath& path, world_model::VoxelSet& into,
                      const SweepConfig& config) {
  if (config.padding_m < 0.0) throw Error("sweep: padding_m must be >= 0");
  if (path.waypoints.empty()) return;
  const double r = into.resolution();
  const RobotModel& robot = world.robot();
  // Samples no more than one voxel apart; inflating by half a voxel closes the gaps.
  const std::vector<JointVector> samples = world.densify(path.waypoints, r);
  const double e = config.padding_m + 0.5 * r;
  std::vector<int> links = robot.armLinks();
  const auto& held = world.heldObject();
  CollisionPrimitive held_prim;
  if (held && config.include_held_object) {
    const auto& s = held->object.shape;
    if (s.type == world_model::ShapeType::Cylinder) {
      held_prim.type = PrimitiveType::Cylinder;
      held_prim.radius_m = s.radius_m;
      held_prim.length_m = s.height_m;
    } else {
      held_prim.type = PrimitiveType::Box;
      held_prim.size_m = Vec3(s.size_x_m, s.size_y_m, s.height_m);
    }
  }
  std::vector<Placed> prims;
  prims.reserve(samples.size() * 16);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& q : samples) {
    const std::vector<Pose> X = world.linkPosesWorld(q);
    for (int l : links)
      for (const auto& c : robot.links()[l].collision) prims.push_back(place(c, X[l] * c.X_LG, e));
    if (held && config.include_held_object) {
      const Pose X_WT = X[robot.armTipLink()] * robot.tcpInTip();
      prims.push_back(place(held_prim, X_WT * held->X_TO, e));
    }
  }
  for (const auto& p : prims) {
    lo = lo.cwiseMin(p.lo);
    hi = hi.cwiseMax(p.hi);
  }
  if (prims.empty()) return;
  const Eigen::Vector3i k0((lo / r).array().floor().cast<int>()), k1((hi / r).array().floor().cast<int>());
  const Eigen::Vector3i dim = k1 - k0 + Eigen::Vector3i::Ones();
  const std::size_t cells = std::size_t(dim.x()) * dim.y() * dim.z();
  if (cells > 400'000'000ull) throw Error("sweep: the path spans too large a region for resolution " + std::to_string(r));
  std::vector<std::uint8_t> grid(cells, 0);
  for (const auto& p : prims) {
    const int ix0 = static_cast<int>(std::floor(p.lo.x() / r)), ix1 = static_cast<int>(std::floor(p.hi.x() / r));
    const int iy0 = static_cast<int>(std::floor(p.lo.y() / r)), iy1 = static_cast<int>(std::floor(p.hi.y() / r));
    for (int ix = ix0; ix <= ix1; ++ix) {
      const double x = (ix + 0.5) * r;
      for (int iy = iy0; iy <= iy1; ++iy) {
        const double y = (iy + 0.5) * r;
        double z0, z1;
        if (!verticalHit(p, x, y, z0, z1)) continue;
        int kz0 = static_cast<int>(std::ceil(z0 / r - 0.5)), kz1 = static_cast<int>(std::floor(z1 / r - 0.5));
        kz0 = std::max(kz0, k0.z());
        kz1 = std::min(kz1, k1.z());
        if (kz0 > kz1) continue;
        std::uint8_t* col = grid.data() + (std::size_t(ix - k0.x()) * dim.y() + (iy - k0.y())) * dim.z();
        std::memset(col + (kz0 - k0.z()), 1, std::size_t(kz1 - kz0 + 1));
      }
    }
  }
  std::vector<std::uint64_t> keys;
  for (int ix = 0; ix < dim.x(); ++ix)
    for (int iy = 0; iy < dim.y(); ++iy) {
      const std::uint8_t* col = grid.data() + (std::size_t(ix) * dim.y() + iy) * dim.z();
      for (int iz = 0; iz < dim.z(); ++iz)
        if (col[iz]) keys.push_back(world_model::VoxelSet::pack(ix + k0.x(), iy + k0.y(), iz + k0.z()));
    }
  if (into.empty()) {
    into.assignSortedPacked(std::move(keys));
  } else {
    world_model::VoxelSet add(r);
    add.assignSortedPacked(std::move(keys));
    into.unite(add);
  }
}

world_model::VoxelSet sweepArmPath(const CollisionWorld& world, const ArmPath& path, const SweepConfig& config) {
  world_model::VoxelSet set(config.resolution_m);
  sweepArmPathInto(world, path, set, config);
  return set;
}

}  // namespace octoclear::motion
