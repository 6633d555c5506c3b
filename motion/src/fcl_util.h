#pragma once
// Internal FCL helpers shared by the robot model, the collision world and the sweeps.
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>

#include <memory>
#include <utility>
#include <vector>

#include "octoclear/motion/robot_model.h"

namespace octoclear::motion::detail {

/// World-axis-aligned box.
struct Aabb {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  bool overlaps(const Aabb& o) const {
    return lo.x() <= o.hi.x() && o.lo.x() <= hi.x() && lo.y() <= o.hi.y() && o.lo.y() <= hi.y() &&
           lo.z() <= o.hi.z() && o.lo.z() <= hi.z();
  }
};

/// A primitive ready for FCL: geometry plus the numbers the fast AABB needs.
struct Prim {
  PrimitiveType type = PrimitiveType::Box;
  Vec3 half = Vec3::Zero();   // box half extents
  double radius = 0.0;        // cylinder / sphere
  double half_length = 0.0;   // cylinder
  std::shared_ptr<fcl::CollisionGeometryd> geom;
};

inline Prim makePrim(const CollisionPrimitive& p, double padding) {
  Prim out;
  out.type = p.type;
  switch (p.type) {
    case PrimitiveType::Box:
      out.half = 0.5 * p.size_m + Vec3::Constant(padding);
      out.geom = std::make_shared<fcl::Boxd>(2.0 * out.half);
      break;
    case PrimitiveType::Cylinder:
      out.radius = p.radius_m + padding;
      out.half_length = 0.5 * p.length_m + padding;
      out.geom = std::make_shared<fcl::Cylinderd>(out.radius, 2.0 * out.half_length);
      break;
    case PrimitiveType::Sphere:
      out.radius = p.radius_m + padding;
      out.geom = std::make_shared<fcl::Sphered>(out.radius);
      break;
  }
  return out;
}

inline Aabb aabbOf(const Prim& p, const Pose& X) {
  Vec3 e;
  const Eigen::Matrix3d& R = X.linear();
  switch (p.type) {
    case PrimitiveType::Box: e = R.cwiseAbs() * p.half; break;
    case PrimitiveType::Cylinder: {
      const Vec3 a = R.col(2);
      for (int i = 0; i < 3; ++i)
        e[i] = p.radius * std::sqrt(std::max(0.0, 1.0 - a[i] * a[i])) + p.half_length * std::abs(a[i]);
      break;
    }
    case PrimitiveType::Sphere: e = Vec3::Constant(p.radius); break;
  }
  return {X.translation() - e, X.translation() + e};
}

inline bool collideGeom(const fcl::CollisionGeometryd* a, const Pose& Xa, const fcl::CollisionGeometryd* b,
                        const Pose& Xb) {
  fcl::CollisionRequestd req;
  fcl::CollisionResultd res;
  fcl::Transform3d ta(Xa.matrix()), tb(Xb.matrix());
  return fcl::collide(a, ta, b, tb, req, res) > 0;
}

/// Pairs of links (a < b) that touch in the link poses X (robot geometry unpadded).
std::vector<std::pair<int, int>> touchingLinkPairs(const RobotModel& robot, const std::vector<Pose>& X);

}  // namespace octoclear::motion::detail
