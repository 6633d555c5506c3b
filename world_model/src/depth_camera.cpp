#include "octoclear/world_model/depth_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "octoclear/world_model/error.h"
#include "random.h"

namespace octoclear::world_model {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMinT = 1e-9;  // hits closer than this to the optical centre are ignored

// One object in a form cheap to intersect: upright, so only the yaw matters.
struct Primitive {
  bool is_cylinder = true;
  Vec3 centre = Vec3::Zero();
  double half_h = 0.0;
  double radius = 0.0, radius2 = 0.0;   // cylinder
  double c = 1.0, s = 0.0;              // box: cos/sin of the yaw (W -> box: rotate by -yaw)
  double half_x = 0.0, half_y = 0.0;    // box
  int label = 0;
  Color color;
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;  // conservative image bounding rectangle
};

struct Hit {
  double t = kInf;   // ray parameter = depth along the optical axis (d_C.z == 1)
  Vec3 normal_W = Vec3::UnitZ();
  int label = 0;
  Color color;
};

// Ray / axis-aligned box [lo, hi] (slab method). Returns the entry t and the entry normal.
bool rayAabb(const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi, double& t_out, Vec3& n_out) {
  double tnear = -kInf, tfar = kInf;
  int axis = -1;
  double sign = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (o[i] < lo[i] || o[i] > hi[i]) return false;
      continue;
    }
    double t0 = (lo[i] - o[i]) / d[i];
    double t1 = (hi[i] - o[i]) / d[i];
    double s = -1.0;  // entering through the lo face: normal -e_i
    if (t0 > t1) {
      std::swap(t0, t1);
      s = 1.0;
    }
    if (t0 > tnear) {
      tnear = t0;
      axis = i;
      sign = s;
    }
    tfar = std::min(tfar, t1);
    if (tnear > tfar) return false;
  }
  if (axis < 0 || tnear <= kMinT) return false;  // starts inside (not a case that arises) or behind
  t_out = tnear;
  n_out = Vec3::Zero();
  n_out[axis] = sign;
  return true;
}

void intersectCylinder(const Primitive& p, const Vec3& o, const Vec3& d, Hit& hit) {
  const double ox = o.x() - p.centre.x(), oy = o.y() - p.centre.y(), oz = o.z() - p.centre.z();
  // Side: |(o + t d)_xy|^2 = r^2.
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 0.0) {
    const double b = ox * d.x() + oy * d.y();  // half of the linear coefficient
    const double cc = ox * ox + oy * oy - p.radius2;
    const double disc = b * b - a * cc;
    if (disc >= 0.0) {
      const double t = (-b - std::sqrt(disc)) / a;
      if (t > kMinT && t < hit.t) {
        const double z = oz + t * d.z();
        if (z >= -p.half_h && z <= p.half_h) {
          hit.t = t;
          hit.normal_W = Vec3((ox + t * d.x()) / p.radius, (oy + t * d.y()) / p.radius, 0.0);
          hit.label = p.label;
          hit.color = p.color;
        }
      }
    }
  }
  // Caps.
  if (d.z() != 0.0) {
    for (double zc : {p.half_h, -p.half_h}) {
      const double t = (zc - oz) / d.z();
      if (t > kMinT && t < hit.t) {
        const double x = ox + t * d.x(), y = oy + t * d.y();
        if (x * x + y * y <= p.radius2) {
          hit.t = t;
          hit.normal_W = Vec3(0.0, 0.0, zc > 0.0 ? 1.0 : -1.0);
          hit.label = p.label;
          hit.color = p.color;
        }
      }
    }
  }
}

void intersectBox(const Primitive& p, const Vec3& o, const Vec3& d, Hit& hit) {
  // Into the box frame: rotate by -yaw about z.
  const double ox = o.x() - p.centre.x(), oy = o.y() - p.centre.y();
  const Vec3 ob(p.c * ox + p.s * oy, -p.s * ox + p.c * oy, o.z() - p.centre.z());
  const Vec3 db(p.c * d.x() + p.s * d.y(), -p.s * d.x() + p.c * d.y(), d.z());
  double t;
  Vec3 n;
  if (rayAabb(ob, db, Vec3(-p.half_x, -p.half_y, -p.half_h), Vec3(p.half_x, p.half_y, p.half_h), t, n) && t < hit.t) {
    hit.t = t;
    hit.normal_W = Vec3(p.c * n.x() - p.s * n.y(), p.s * n.x() + p.c * n.y(), n.z());
    hit.label = p.label;
    hit.color = p.color;
  }
}

// Conservative image rectangle of a primitive: the projection of its bounding box's corners,
// or the whole image when a corner is not in front of the camera.
void imageBounds(Primitive& p, const Camera& cam, const Eigen::Matrix3d& R_CW, const Vec3& t_CW) {
  const double rxy = p.is_cylinder ? p.radius : std::hypot(p.half_x, p.half_y);
  double umin = kInf, umax = -kInf, vmin = kInf, vmax = -kInf;
  for (int i = 0; i < 8; ++i) {
    const Vec3 corner_W = p.centre + Vec3((i & 1) ? rxy : -rxy, (i & 2) ? rxy : -rxy, (i & 4) ? p.half_h : -p.half_h);
    const Vec3 q = R_CW * corner_W + t_CW;
    if (q.z() <= 1e-6) {
      p.u0 = 0;
      p.u1 = cam.width_px - 1;
      p.v0 = 0;
      p.v1 = cam.height_px - 1;
      return;
    }
    const double u = cam.fx * q.x() / q.z() + cam.cx, v = cam.fy * q.y() / q.z() + cam.cy;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
  // One pixel of margin against rounding.
  auto clampi = [](double x, int lo, int hi) {
    if (x < lo) return lo;
    if (x > hi) return hi;
    return static_cast<int>(x);
  };
  p.u0 = clampi(std::floor(umin) - 1, 0, cam.width_px);
  p.u1 = clampi(std::ceil(umax) + 1, -1, cam.width_px - 1);
  p.v0 = clampi(std::floor(vmin) - 1, 0, cam.height_px);
  p.v1 = clampi(std::ceil(vmax) + 1, -1, cam.height_px - 1);
}

std::uint8_t shade(std::uint8_t c, double f) {
  const double v = std::round(c * f);
  return static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
}

// Counter-based standard normal per pixel: keyed by (seed, pixel index), so the noise of a
// pixel does not depend on the order pixels are visited.
double pixelNormal(std::uint64_t key, std::uint64_t pixel) {
  std::uint64_t state = key ^ (pixel * 0xD1B54A32D192ED03ull);
  return detail::ZigguratNormal::instance()(state);
}

}  // namespace

DepthNoiseModel depthNoiseModelFromName(const std::string& name) {
  if (name == "none") return DepthNoiseModel::None;
  if (name == "kinect") return DepthNoiseModel::Kinect;
  throw Error("unknown depth noise model '" + name + "' (expected kinect or none)");
}

std::string depthNoiseModelName(DepthNoiseModel model) { return model == DepthNoiseModel::None ? "none" : "kinect"; }

double depthNoiseSigma(const DepthCameraConfig& config, double z_m) {
  if (config.noise == DepthNoiseModel::None) return 0.0;
  const double dz = z_m - config.noise_z0_m;
  return config.noise_a_m + config.noise_b_per_m * dz * dz;
}

namespace {

/// The scene's objects as ray-cast primitives with their rectangles in the image of `cam`
/// (R_CW, t_CW: the world-to-camera transform).
std::vector<Primitive> imagePrimitives(const Scene& scene, const Camera& cam, const Eigen::Matrix3d& R_CW,
                                       const Vec3& t_CW) {
  std::vector<Primitive> prims;
  prims.reserve(scene.objects.size());
  for (const auto& obj : scene.objects) {
    Primitive p;
    p.is_cylinder = obj.shape.type == ShapeType::Cylinder;
    p.centre = obj.X_WO.translation();
    p.half_h = 0.5 * obj.shape.height_m;
    p.radius = obj.shape.radius_m;
    p.radius2 = p.radius * p.radius;
    const double yaw = yawOf(obj.X_WO);
    p.c = std::cos(yaw);
    p.s = std::sin(yaw);
    p.half_x = 0.5 * obj.shape.size_x_m;
    p.half_y = 0.5 * obj.shape.size_y_m;
    p.label = 2 + obj.id;
    p.color = obj.color;
    imageBounds(p, cam, R_CW, t_CW);
    prims.push_back(p);
  }
  return prims;
}

}  // namespace

PointCloud renderDepthCloud(const Scene& scene, const DepthCameraConfig& config) {
  if (!scene.camera) throw Error("renderDepthCloud: the scene has no camera");
  const Camera& cam = *scene.camera;
  if (cam.width_px <= 0 || cam.height_px <= 0 || !(cam.fx > 0.0) || !(cam.fy > 0.0) || !(cam.min_range_m >= 0.0) ||
      !(cam.max_range_m > cam.min_range_m))
    throw Error("renderDepthCloud: invalid camera (need width/height > 0, fx, fy > 0, 0 <= min_range < max_range)");
  if (!(config.noise_a_m >= 0.0) || !(config.noise_b_per_m >= 0.0) || !std::isfinite(config.noise_z0_m))
    throw Error("renderDepthCloud: the noise parameters a and b must be >= 0");
  if (!(config.shading >= 0.0 && config.shading <= 1.0)) throw Error("renderDepthCloud: shading must be in [0, 1]");

  const Eigen::Matrix3d R_WC = cam.X_WC.linear();
  const Vec3 o = cam.X_WC.translation();
  const Eigen::Matrix3d R_CW = R_WC.transpose();
  const Vec3 t_CW = -(R_CW * o);

  const std::vector<Primitive> prims = imagePrimitives(scene, cam, R_CW, t_CW);
  // Per image row, the objects whose image rectangle spans it.
  std::vector<std::vector<int>> rows(static_cast<std::size_t>(cam.height_px));
  for (int i = 0; i < static_cast<int>(prims.size()); ++i)
    for (int v = prims[i].v0; v <= prims[i].v1; ++v) rows[static_cast<std::size_t>(v)].push_back(i);

  const Table& table = scene.table;
  const Vec3 table_lo(-0.5 * table.length_m, -0.5 * table.width_m, -table.thickness_m);
  const Vec3 table_hi(0.5 * table.length_m, 0.5 * table.width_m, 0.0);
  const double floor_z = -table.height_m;
  std::vector<std::pair<Vec3, Vec3>> walls;  // axis-aligned boxes in W: min, max
  if (config.render_walls)
    for (const auto& w : wallBoxes(table)) walls.emplace_back(w.center_W - 0.5 * w.size_m, w.center_W + 0.5 * w.size_m);
  const std::uint64_t noise_key = detail::splitMix64(config.seed ^ 0x6E6F697365ull);
  const bool noisy = config.noise != DepthNoiseModel::None;

  PointCloud cloud;
  cloud.width = static_cast<std::uint32_t>(cam.width_px);
  cloud.height = static_cast<std::uint32_t>(cam.height_px);
  cloud.has_color = true;
  cloud.has_label = true;
  cloud.sensor_pose = Pose::Identity();
  cloud.points.assign(static_cast<std::size_t>(cam.width_px) * static_cast<std::size_t>(cam.height_px), CloudPoint{});

  for (int v = 0; v < cam.height_px; ++v) {
    const double yc = (v - cam.cy) / cam.fy;
    const auto& candidates = rows[static_cast<std::size_t>(v)];
    for (int u = 0; u < cam.width_px; ++u) {
      const double xc = (u - cam.cx) / cam.fx;
      // d_C = (xc, yc, 1): the ray parameter is the depth along the optical axis.
      const Vec3 d = R_WC.col(0) * xc + R_WC.col(1) * yc + R_WC.col(2);
      Hit hit;
      {
        double t;
        Vec3 n;
        if (rayAabb(o, d, table_lo, table_hi, t, n)) {
          hit.t = t;
          hit.normal_W = n;
          hit.label = 1;
          hit.color = config.table_color;
        }
      }
      for (int idx : candidates) {
        const Primitive& p = prims[static_cast<std::size_t>(idx)];
        if (u < p.u0 || u > p.u1) continue;
        if (p.is_cylinder)
          intersectCylinder(p, o, d, hit);
        else
          intersectBox(p, o, d, hit);
      }
      for (const auto& [lo, hi] : walls) {
        double t;
        Vec3 n;
        if (rayAabb(o, d, lo, hi, t, n) && t < hit.t) {
          hit.t = t;
          hit.normal_W = n;
          hit.label = 0;
          hit.color = config.wall_color;
        }
      }
      if (config.render_floor && d.z() < 0.0) {
        const double t = (floor_z - o.z()) / d.z();
        if (t > kMinT && t < hit.t) {
          hit.t = t;
          hit.normal_W = Vec3::UnitZ();
          hit.label = 0;
          hit.color = config.floor_color;
        }
      }
      if (!(hit.t < kInf)) continue;
      const std::size_t index = static_cast<std::size_t>(v) * static_cast<std::size_t>(cam.width_px) + static_cast<std::size_t>(u);
      double z = hit.t;
      if (noisy) z += depthNoiseSigma(config, hit.t) * pixelNormal(noise_key, index);
      if (z < cam.min_range_m || z > cam.max_range_m) continue;
      CloudPoint& pt = cloud.points[index];
      pt.x = static_cast<float>(xc * z);
      pt.y = static_cast<float>(yc * z);
      pt.z = static_cast<float>(z);
      const double cos_incidence = std::abs(hit.normal_W.dot(d)) / d.norm();
      const double f = 1.0 - config.shading * (1.0 - cos_incidence);
      pt.r = shade(hit.color.r, f);
      pt.g = shade(hit.color.g, f);
      pt.b = shade(hit.color.b, f);
      pt.a = 255;
      pt.label = hit.label;
    }
  }
  return cloud;
}

}  // namespace octoclear::world_model
