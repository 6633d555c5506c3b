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
  Vec3 ex, ey, ez;  // world x, y, z axes expressed in the primitive frame (rows of R)
};

Placed place(const CollisionPrimitive& p, const Pose& X, double e) {
  Placed out{p.type, Vec3::Zero(), 0.0, 0.0, X, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  const Eigen::Matrix3d Rt = X.linear().transpose();
  out.ex = Rt.col(0);
  out.ey = Rt.col(1);
  out.ez = Rt.col(2);
  Vec3 ext = Vec3::Zero();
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
  const Vec3 o = (x - c.x()) * p.ex + (y - c.y()) * p.ey;
  const Vec3& d = p.ez;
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

/// verticalHit for the n columns (x, (iy0 + k + 0.5) r), k < n, of a box or a cylinder, with the
/// same floating-point operations in the same order (so the same z0, z1 and hits), written
/// without early exits so that the compiler can evaluate several columns at once.
void rowHits(const Placed& p, double x, double r, int iy0, int n, double* z0, double* z1, std::uint8_t* hit) {
  const Vec3 c = p.X.translation();
  const Vec3& d = p.ez;
  const double dx = x - c.x();
  const double ox_x = dx * p.ex.x(), ox_y = dx * p.ex.y(), ox_z = dx * p.ex.z();
  const double inf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    z0[k] = -inf;
    z1[k] = inf;
    hit[k] = 1;
  }
  auto slab = [&](double ox, double ey, double dd, double h) {
    if (std::abs(dd) < 1e-12) {
      for (int k = 0; k < n; ++k) {
        const double y = (iy0 + k + 0.5) * r;
        const double oo = ox + (y - c.y()) * ey;
        hit[k] &= static_cast<std::uint8_t>(std::abs(oo) <= h);
      }
      return;
    }
    for (int k = 0; k < n; ++k) {
      const double y = (iy0 + k + 0.5) * r;
      const double oo = ox + (y - c.y()) * ey;
      double a = (-h - oo) / dd, b = (h - oo) / dd;
      const double lo = a > b ? b : a, hi = a > b ? a : b;
      z0[k] = z0[k] < lo ? lo : z0[k];
      z1[k] = hi < z1[k] ? hi : z1[k];
    }
  };
  if (p.type == PrimitiveType::Box) {
    slab(ox_x, p.ey.x(), d.x(), p.half.x());
    slab(ox_y, p.ey.y(), d.y(), p.half.y());
    slab(ox_z, p.ey.z(), d.z(), p.half.z());
  } else {
    slab(ox_z, p.ey.z(), d.z(), p.half_len);
    const double A = d.x() * d.x() + d.y() * d.y();
    for (int k = 0; k < n; ++k) {
      const double y = (iy0 + k + 0.5) * r;
      const double oxx = ox_x + (y - c.y()) * p.ey.x(), oyy = ox_y + (y - c.y()) * p.ey.y();
      const double B = 2 * (oxx * d.x() + oyy * d.y());
      const double C = oxx * oxx + oyy * oyy - p.radius * p.radius;
      if (A < 1e-12) {
        hit[k] &= static_cast<std::uint8_t>(!(C > 0));
      } else {
        const double disc = B * B - 4 * A * C;
        hit[k] &= static_cast<std::uint8_t>(!(disc < 0));
        const double sq = std::sqrt(disc < 0 ? 0.0 : disc);
        const double lo = (-B - sq) / (2 * A), hi = (-B + sq) / (2 * A);
        z0[k] = z0[k] < lo ? lo : z0[k];
        z1[k] = hi < z1[k] ? hi : z1[k];
      }
    }
  }
  for (int k = 0; k < n; ++k) {
    hit[k] &= static_cast<std::uint8_t>(z0[k] <= z1[k]);
    z0[k] = c.z() + z0[k];
    z1[k] = c.z() + z1[k];
  }
}

}  // namespace

namespace {

/// One primitive of the swept geometry at one configuration, in W.
struct Geo {
  const CollisionPrimitive* prim;
  Pose X;
  double radius;  // bounding radius about the primitive's centre
};

/// The geometry that sweeps: the arm's links' primitives and, when asked, the held object.
class SweepGeometry {
 public:
  SweepGeometry(const CollisionWorld& world, bool include_held_object)
      : world_(world), robot_(world.robot()), links_(robot_.armLinks()), held_(world.heldObject()) {
    with_held_ = held_ && include_held_object;
    if (with_held_) {
      const auto& s = held_->object.shape;
      if (s.type == world_model::ShapeType::Cylinder) {
        held_prim_.type = PrimitiveType::Cylinder;
        held_prim_.radius_m = s.radius_m;
        held_prim_.length_m = s.height_m;
      } else {
        held_prim_.type = PrimitiveType::Box;
        held_prim_.size_m = Vec3(s.size_x_m, s.size_y_m, s.height_m);
      }
    }
  }

  /// The primitives at configuration q, in W (the same order for every q).
  std::vector<Geo> at(const JointVector& q) const {
    std::vector<Geo> g;
    const std::vector<Pose> X = world_.linkPosesWorld(q);
    for (int l : links_)
      for (const auto& c : robot_.links()[l].collision) {
        const double rad = c.type == PrimitiveType::Box ? 0.5 * c.size_m.norm()
                           : c.type == PrimitiveType::Sphere ? c.radius_m
                                                             : std::hypot(c.radius_m, 0.5 * c.length_m);
        g.push_back({&c, X[l] * c.X_LG, rad});
      }
    if (with_held_) {
      const Pose X_WT = X[robot_.armTipLink()] * robot_.tcpInTip();
      const double rad = held_prim_.type == PrimitiveType::Box ? 0.5 * held_prim_.size_m.norm()
                                                               : std::hypot(held_prim_.radius_m, 0.5 * held_prim_.length_m);
      g.push_back({&held_prim_, X_WT * held_->X_TO, rad});
    }
    return g;
  }

 private:
  const CollisionWorld& world_;
  const RobotModel& robot_;
  std::vector<int> links_;
  const std::optional<HeldObject>& held_;
  bool with_held_ = false;
  CollisionPrimitive held_prim_;
};

/// How far one primitive moves between two poses: the translation plus the chord bound angle * radius.
double moved(const Geo& a, const Geo& b) {
  const double ang = Eigen::AngleAxisd(a.X.linear().transpose() * b.X.linear()).angle();
  return (a.X.translation() - b.X.translation()).norm() + ang * a.radius;
}

/// Largest displacement of any point of the geometry between two configurations (exact up to
/// the rotation term, which bounds the chord by angle * radius).
double displacement(const std::vector<Geo>& a, const std::vector<Geo>& b) {
  double d = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double ang = Eigen::AngleAxisd(a[i].X.linear().transpose() * b[i].X.linear()).angle();
    d = std::max(d, (a[i].X.translation() - b[i].X.translation()).norm() + ang * a[i].radius);
  }
  return d;
}

/// Global samples of the path's geometry: no point moves more than `spacing` between
/// consecutive ones (each segment subdivided, doubling up to five times).
std::vector<std::vector<Geo>> globalSamples(const SweepGeometry& geometry, const RobotModel& robot,
                                            const std::vector<JointVector>& wps, double spacing) {
  std::vector<std::vector<Geo>> global;
  global.push_back(geometry.at(wps[0]));
  for (size_t i = 1; i < wps.size(); ++i) {
    const JointVector& qa = wps[i - 1];
    const JointVector& qb = wps[i];
    std::vector<Geo> g_end = geometry.at(qb);
    int n = std::max(1, static_cast<int>(std::ceil(displacement(global.back(), g_end) / spacing)));
    for (int attempt = 0; attempt < 6; ++attempt) {
      std::vector<std::vector<Geo>> gs;
      gs.reserve(n);  // `last` points into gs: no reallocation
      const std::vector<Geo>* last = &global.back();
      bool ok = true;
      for (int k = 1; k <= n && ok; ++k) {
        JointVector q = qa;
        for (int j = 0; j < robot.armDof(); ++j) {
          const double dq = robot.armContinuous()[j] ? wrapAngle(qb[j] - qa[j]) : qb[j] - qa[j];
          q[j] = qa[j] + dq * double(k) / n;
        }
        gs.push_back(k == n ? g_end : geometry.at(q));
        if (displacement(*last, gs.back()) > spacing * 1.0000001) ok = false;
        last = &gs.back();
      }
      if (ok || attempt == 5) {
        for (auto& g : gs) global.push_back(std::move(g));
        break;
      }
      n *= 2;
    }
  }
  return global;
}

/// Per primitive, only the samples it needs, inflated by e: a pose is skipped while the
/// primitive's next pose is still within `spacing` of the last emitted one (so emitted poses
/// stay <= spacing apart). Slow links (shoulder, upper arm) are rasterised far less often than
/// the gripper.
std::vector<Placed> emittedPrimitives(const std::vector<std::vector<Geo>>& global, double spacing, double e) {
  std::vector<Placed> prims;
  prims.reserve(512);
  const size_t np = global.front().size();
  for (size_t p = 0; p < np; ++p) {
    const Geo* last = &global[0][p];
    prims.push_back(place(*last->prim, last->X, e));
    for (size_t k = 1; k < global.size(); ++k) {
      const bool final_sample = k + 1 == global.size();
      if (final_sample || moved(*last, global[k + 1][p]) > spacing * 1.0000001) {
        last = &global[k][p];
        prims.push_back(place(*last->prim, last->X, e));
      }
    }
  }
  return prims;
}

/// Columns of a row tested together (rowHits): enough for the vector unit, few to waste after
/// the row's run of hits has ended.
constexpr int kRowChunk = 16;

/// The voxels (resolution r) whose centres lie inside a primitive, united into `into`.
void rasterise(const std::vector<Placed>& prims, double r, world_model::VoxelSet& into) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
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
  std::vector<double> row_z0, row_z1;
  std::vector<std::uint8_t> row_hit;
  for (const auto& p : prims) {
    const int ix0 = static_cast<int>(std::floor(p.lo.x() / r)), ix1 = static_cast<int>(std::floor(p.hi.x() / r));
    const int iy0 = static_cast<int>(std::floor(p.lo.y() / r)), iy1 = static_cast<int>(std::floor(p.hi.y() / r));
    const int n = iy1 - iy0 + 1;
    if (n <= 0) continue;
    row_z0.resize(static_cast<std::size_t>(n));
    row_z1.resize(static_cast<std::size_t>(n));
    row_hit.resize(static_cast<std::size_t>(n));
    for (int ix = ix0; ix <= ix1; ++ix) {
      const double x = (ix + 0.5) * r;
      // The row is tested a chunk of columns at a time, and no further once the run of hits
      // has ended (the projection of a convex primitive is convex: hits are one run). Each
      // column's test is the same whichever chunk it falls in.
      bool entered = false, left = false;
      for (int k_begin = 0; k_begin < n && !left; k_begin += kRowChunk) {
        const int len = std::min(kRowChunk, n - k_begin);
        if (p.type == PrimitiveType::Sphere) {
          for (int k = k_begin; k < k_begin + len; ++k)
            row_hit[k] = verticalHit(p, x, (iy0 + k + 0.5) * r, row_z0[k], row_z1[k]) ? 1 : 0;
        } else {
          rowHits(p, x, r, iy0 + k_begin, len, row_z0.data() + k_begin, row_z1.data() + k_begin,
                  row_hit.data() + k_begin);
        }
        for (int k = k_begin; k < k_begin + len; ++k) {
          const int iy = iy0 + k;
          if (!row_hit[k]) {
            if (entered) {
              left = true;
              break;
            }
            continue;
          }
          entered = true;
          const double z0 = row_z0[k], z1 = row_z1[k];
          int kz0 = static_cast<int>(std::ceil(z0 / r - 0.5)), kz1 = static_cast<int>(std::floor(z1 / r - 0.5));
          kz0 = std::max(kz0, k0.z());
          kz1 = std::min(kz1, k1.z());
          if (kz0 > kz1) continue;
          std::uint8_t* col = grid.data() + (std::size_t(ix - k0.x()) * dim.y() + (iy - k0.y())) * dim.z();
          std::memset(col + (kz0 - k0.z()), 1, std::size_t(kz1 - kz0 + 1));
        }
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

}  // namespace

void sweepArmPathInto(const CollisionWorld& world, const ArmPath& path, world_model::VoxelSet& into,
                      const SweepConfig& config) {
  if (config.padding_m < 0.0) throw Error("sweep: padding_m must be >= 0");
  if (path.waypoints.empty()) return;
  const double r = into.resolution();
  // Samples no more than one voxel apart; inflating by half a voxel closes the gaps.
  if (config.sample_spacing_m < 0.0) throw Error("sweep: sample_spacing_m must be >= 0");
  const double spacing = config.sample_spacing_m > 0.0 ? config.sample_spacing_m : r;
  const double e = config.padding_m + 0.5 * spacing;
  const SweepGeometry geometry(world, config.include_held_object);
  const std::vector<std::vector<Geo>> global = globalSamples(geometry, world.robot(), path.waypoints, spacing);
  rasterise(emittedPrimitives(global, spacing, e), r, into);
}

world_model::VoxelSet sweepArmPath(const CollisionWorld& world, const ArmPath& path, const SweepConfig& config) {
  world_model::VoxelSet set(config.resolution_m);
  sweepArmPathInto(world, path, set, config);
  return set;
}

}  // namespace octoclear::motion
