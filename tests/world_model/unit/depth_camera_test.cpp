#include "octoclear/world_model/depth_camera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "octoclear/world_model/error.h"
#include "octoclear/world_model/scene_generator.h"

namespace wm = octoclear::world_model;
using octoclear::Pose;
using octoclear::Vec3;

namespace {

// A camera at (0, -1, 0.5) in W looking horizontally along +y: x_C = +x_W, y_C = -z_W,
// z_C = +y_W. The rotation is exact, so depths along +y are computed without rounding.
wm::Camera horizontalCamera() {
  wm::Camera cam;
  Pose X = Pose::Identity();
  X.linear() << 1, 0, 0,  //
      0, 0, 1,            //
      0, -1, 0;
  X.translation() = Vec3(0.0, -1.0, 0.5);
  cam.X_WC = X;
  return cam;
}

wm::MovableObject object(int id, const wm::Shape& shape, const Vec3& centre) {
  wm::MovableObject o;
  o.id = id;
  o.name = "object" + std::to_string(id);
  o.shape = shape;
  o.X_WO = Pose::Identity();
  o.X_WO.translation() = centre;
  return o;
}

wm::DepthCameraConfig exact() {
  wm::DepthCameraConfig c;
  c.noise = wm::DepthNoiseModel::None;
  return c;
}

// Signed-distance-like measure of a W point to an upright object's surface: 0 on it.
double surfaceResidual(const wm::MovableObject& o, const Vec3& p_W) {
  const Vec3 q = o.X_WO.inverse() * p_W;
  const double dz = std::abs(q.z()) - 0.5 * o.shape.height_m;
  if (o.shape.type == wm::ShapeType::Cylinder) return std::max(std::hypot(q.x(), q.y()) - o.shape.radius_m, dz);
  return std::max({std::abs(q.x()) - 0.5 * o.shape.size_x_m, std::abs(q.y()) - 0.5 * o.shape.size_y_m, dz});
}

}  // namespace

TEST(DepthCamera, BoxFaceAtKnownDistanceGivesExactDepth) {
  wm::Scene s;
  s.camera = horizontalCamera();
  // Box 3: its near face is the plane y = 0, exactly 1 m in front of the camera.
  s.objects.push_back(object(3, wm::Shape::box(0.5, 0.5, 0.4), Vec3(0.0, 0.25, 0.5)));
  const wm::PointCloud cloud = wm::renderDepthCloud(s, exact());
  ASSERT_EQ(cloud.width, 640u);
  ASSERT_EQ(cloud.height, 480u);
  EXPECT_TRUE(cloud.sensor_pose.matrix() == Pose::Identity().matrix());
  int on_face = 0;
  for (std::uint32_t v = 0; v < cloud.height; ++v) {
    for (std::uint32_t u = 0; u < cloud.width; ++u) {
      const wm::CloudPoint& p = cloud.at(u, v);
      if (p.label != 5) continue;
      ++on_face;
      ASSERT_EQ(p.z, 1.0f) << u << "," << v;
      EXPECT_EQ(p.x, static_cast<float>((u - 319.5) / 525.0));
      EXPECT_EQ(p.y, static_cast<float>((v - 239.5) / 525.0));
    }
  }
  // The face spans x in [-0.25, 0.25] and z_W in [0.3, 0.7] at 1 m: 262.5 x 210 pixels.
  EXPECT_NEAR(on_face, 262 * 210, 2 * (262 + 210));
  // The centre pixel neighbourhood is on the face.
  EXPECT_EQ(cloud.at(320, 240).label, 5);
}

TEST(DepthCamera, CylinderFrontAtKnownDistance) {
  wm::Scene s;
  wm::Camera cam = horizontalCamera();
  cam.cx = 320.0;  // a pixel exactly on the optical axis
  cam.cy = 240.0;
  s.camera = cam;
  s.objects.push_back(object(0, wm::Shape::cylinder(0.25, 0.4), Vec3(0.0, 0.5, 0.5)));
  const wm::PointCloud cloud = wm::renderDepthCloud(s, exact());
  const wm::CloudPoint& p = cloud.at(320, 240);
  EXPECT_EQ(p.label, 2);
  EXPECT_EQ(p.z, 1.25f);
  EXPECT_EQ(p.x, 0.0f);
  EXPECT_EQ(p.y, 0.0f);
}

TEST(DepthCamera, TableTopAndFloorAtKnownDepth) {
  wm::Scene s;
  wm::Camera cam = horizontalCamera();
  cam.cx = 320.0;
  cam.cy = 240.0;
  s.camera = cam;  // no objects
  const wm::PointCloud cloud = wm::renderDepthCloud(s, exact());
  // Row v sees the plane z_W = 0 (0.5 m below the camera) at depth 0.5 * fy / (v - cy).
  const wm::CloudPoint& t = cloud.at(320, 240 + 210);  // depth 1.25 m: y_W = 0.25, on the table
  EXPECT_EQ(t.label, 1);
  EXPECT_FLOAT_EQ(t.z, 1.25f);
  EXPECT_FLOAT_EQ(t.y, 0.5f);
  // Straight ahead above the table: nothing (NaN); the floor is seen past the table's edge.
  EXPECT_FALSE(cloud.at(320, 100).isFinite());
  EXPECT_EQ(cloud.at(320, 100).label, 0);
  // Row 412 meets z_W = 0 at 1.53 m (y_W = 0.53, past the table's far edge at 0.45) and the
  // floor, 0.74 m below the table top, at 3.78 m (within the 4 m range).
  const wm::CloudPoint& f = cloud.at(320, 240 + 172);
  ASSERT_TRUE(f.isFinite());
  EXPECT_EQ(f.label, 0);
  EXPECT_NEAR(f.y, 0.5 + 0.74, 1e-6);
  EXPECT_NEAR(f.z, 1.24 * 525.0 / 172.0, 1e-5);
}

TEST(DepthCamera, AWallBehindTheTableIsSeenAtItsFace) {
  wm::Scene s;
  wm::Camera cam = horizontalCamera();
  cam.cx = 320.0;
  cam.cy = 240.0;
  s.camera = cam;
  s.table.walls = {wm::TableEdge::PlusY};  // inner face on y = 0.45 (the default table is 0.9 wide)
  const wm::PointCloud cloud = wm::renderDepthCloud(s, exact());
  // Straight ahead above the table the ray now meets the wall 1.45 m away, labelled 0.
  const wm::CloudPoint& p = cloud.at(320, 100);
  ASSERT_TRUE(p.isFinite());
  EXPECT_EQ(p.label, 0);
  EXPECT_FLOAT_EQ(p.z, 1.45f);
  // Without walls the same ray sees nothing (as in TableTopAndFloorAtKnownDepth).
  wm::DepthCameraConfig off = exact();
  off.render_walls = false;
  EXPECT_FALSE(wm::renderDepthCloud(s, off).at(320, 100).isFinite());
}

TEST(DepthCamera, OutOfRangeIsNaN) {
  wm::Scene s;
  wm::Camera cam = horizontalCamera();
  cam.max_range_m = 0.9;
  s.camera = cam;
  s.objects.push_back(object(3, wm::Shape::box(0.5, 0.5, 0.4), Vec3(0.0, 0.25, 0.5)));
  const wm::PointCloud cloud = wm::renderDepthCloud(s, exact());
  for (const auto& p : cloud.points) {
    EXPECT_NE(p.label, 5);
    if (p.isFinite()) {
      EXPECT_LE(p.z, 0.9f);
    }
  }
  EXPECT_FALSE(cloud.at(320, 240).isFinite());
}

TEST(DepthCamera, LabelsMatchTheObjectHit) {
  wm::GeneratorConfig c = wm::generatorPreset("paper");
  c.seed = 7;
  const wm::Scene s = wm::generateScene(c);
  const wm::PointCloud cloud = wm::renderDepthCloud(s, exact());
  const Pose& X_WC = s.camera->X_WC;
  std::vector<int> count(s.objects.size() + 2, 0);
  for (const auto& p : cloud.points) {
    if (!p.isFinite()) {
      EXPECT_EQ(p.label, 0);
      continue;
    }
    const Vec3 p_W = X_WC * Vec3(p.x, p.y, p.z);
    ASSERT_GE(p.label, 0);
    ASSERT_LT(p.label, static_cast<int>(count.size()));
    ++count[static_cast<std::size_t>(p.label)];
    if (p.label >= 2) {
      EXPECT_NEAR(surfaceResidual(*s.findObject(p.label - 2), p_W), 0.0, 2e-5) << "label " << p.label;
    } else if (p.label == 1) {
      // On the table slab's surface (the top, or the near edge's side face).
      const double t = s.table.thickness_m;
      const double r = std::max({std::abs(p_W.x()) - 0.5 * s.table.length_m, std::abs(p_W.y()) - 0.5 * s.table.width_m,
                                 std::abs(p_W.z() + 0.5 * t) - 0.5 * t});
      EXPECT_NEAR(r, 0.0, 2e-5);
    } else {
      EXPECT_NEAR(p_W.z(), -s.table.height_m, 2e-5);
    }
  }
  EXPECT_GT(count[1], 10000);
  // An object whose top centre's pixel carries another label is hidden there by something
  // nearer; most objects are seen.
  int seen = 0;
  for (const auto& o : s.objects) {
    const Vec3 top_C = X_WC.inverse() * (o.X_WO.translation() + Vec3(0, 0, 0.5 * o.shape.height_m));
    const int u = static_cast<int>(std::lround(525.0 * top_C.x() / top_C.z() + 319.5));
    const int v = static_cast<int>(std::lround(525.0 * top_C.y() / top_C.z() + 239.5));
    if (u < 0 || v < 0 || u >= 640 || v >= 480) continue;
    const wm::CloudPoint& p = cloud.at(static_cast<std::uint32_t>(u), static_cast<std::uint32_t>(v));
    if (p.label == 2 + o.id) {
      ++seen;
    } else {
      ASSERT_TRUE(p.isFinite());
      EXPECT_LT(p.z, top_C.z() + 0.01) << "object " << o.id << " should be hidden by label " << p.label;
    }
    EXPECT_GT(count[static_cast<std::size_t>(2 + o.id)], 0) << "object " << o.id << " has no points";
  }
  EXPECT_GT(seen, 30);
}

TEST(DepthCamera, NoiseStatisticsMatchTheModel) {
  for (const double depth : {1.0, 2.0}) {
    wm::Scene s;
    s.camera = horizontalCamera();
    // A wall 4 m wide and 3 m tall whose near face is `depth` in front of the camera.
    s.objects.push_back(object(0, wm::Shape::box(4.0, 0.2, 3.0), Vec3(0.0, -1.0 + depth + 0.1, 0.5)));
    wm::DepthCameraConfig cfg;
    cfg.noise = wm::DepthNoiseModel::Kinect;
    cfg.seed = 11;
    const wm::PointCloud cloud = wm::renderDepthCloud(s, cfg);
    double sum = 0.0, sum2 = 0.0;
    std::size_t n = 0, beyond2 = 0, beyond3 = 0;
    const double sigma = 0.0012 + 0.0019 * (depth - 0.4) * (depth - 0.4);
    for (std::uint32_t v = 0; v < cloud.height; ++v) {
      for (std::uint32_t u = 0; u < cloud.width; ++u) {
        const wm::CloudPoint& p = cloud.at(u, v);
        if (p.label != 2) continue;
        const double e = p.z - depth;
        sum += e;
        sum2 += e * e;
        ++n;
        beyond2 += std::abs(e) > 2.0 * sigma ? 1 : 0;
        beyond3 += std::abs(e) > 3.0 * sigma ? 1 : 0;
        // The point moved along its ray.
        EXPECT_NEAR(p.x / p.z, (u - 319.5) / 525.0, 1e-6);
      }
    }
    ASSERT_GT(n, 100000u);
    EXPECT_DOUBLE_EQ(wm::depthNoiseSigma(cfg, depth), sigma);
    const double mean = sum / n;
    const double sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_NEAR(mean, 0.0, 5.0 * sigma / std::sqrt(static_cast<double>(n))) << "depth " << depth;
    EXPECT_NEAR(sd / sigma, 1.0, 0.02) << "depth " << depth;
    // Gaussian tails: P(|e| > 2 sigma) = 4.55 %, P(|e| > 3 sigma) = 0.27 %.
    EXPECT_NEAR(static_cast<double>(beyond2) / n, 0.0455, 0.003) << "depth " << depth;
    EXPECT_NEAR(static_cast<double>(beyond3) / n, 0.0027, 0.0006) << "depth " << depth;
  }
}

TEST(DepthCamera, DeterministicAndSeeded) {
  wm::GeneratorConfig c = wm::generatorPreset("paper");
  c.objects = 15;
  const wm::Scene s = wm::generateScene(c);
  wm::DepthCameraConfig cfg;
  cfg.seed = 5;
  const wm::PointCloud a = wm::renderDepthCloud(s, cfg);
  const wm::PointCloud b = wm::renderDepthCloud(s, cfg);
  cfg.seed = 6;
  const wm::PointCloud d = wm::renderDepthCloud(s, cfg);
  ASSERT_EQ(a.points.size(), b.points.size());
  std::size_t same = 0, differ = 0;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    if (!a.points[i].isFinite()) {
      EXPECT_FALSE(b.points[i].isFinite());
      continue;
    }
    EXPECT_EQ(a.points[i].z, b.points[i].z);
    (a.points[i].z == d.points[i].z ? same : differ) += 1;
  }
  EXPECT_GT(differ, 10 * same);
}

TEST(DepthCamera, RejectsSceneWithoutCamera) {
  wm::Scene s;
  EXPECT_THROW(wm::renderDepthCloud(s), octoclear::Error);
  EXPECT_THROW(wm::depthNoiseModelFromName("gaussian"), octoclear::Error);
  EXPECT_EQ(wm::depthNoiseModelFromName("kinect"), wm::DepthNoiseModel::Kinect);
}
