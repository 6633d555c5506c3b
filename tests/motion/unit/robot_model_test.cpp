#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "motion_fixtures.h"
#include "octoclear_test_paths.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/robot_conventions.h"

namespace octoclear::motion {
namespace {

using test::datasetsDir;

TEST(RobotModel, LoadsPr2LikeArmChain) {
  auto r = test::pr2();
  ASSERT_EQ(r->armDof(), 7);
  EXPECT_EQ(r->armJointNames().front(), "r_shoulder_pan_joint");
  EXPECT_EQ(r->armJointNames().back(), "r_wrist_roll_joint");
  EXPECT_GE(r->cameraLink(), 0);
  EXPECT_GE(r->torsoVariable(), 0);
  EXPECT_EQ(r->gripperVariables().size(), 2u);
  EXPECT_TRUE(r->withinLimits(r->home()));
  // PR2 joint limits (shoulder lift)
  EXPECT_NEAR(r->armLower()[1], -0.5236, 1e-9);
  EXPECT_NEAR(r->armUpper()[1], 1.3963, 1e-9);
}

TEST(RobotModel, ForwardKinematicsKnownAnswer) {
  auto r = test::pr2();
  // Arm straight out: TCP at shoulder offset + 0.1 + 0.4 + 0.321 + 0.18 along x of the torso.
  JointVector q = JointVector::Zero(7);
  const Pose X = r->tcpInArmBase(q);
  EXPECT_NEAR(X.translation().x(), 1.001, 1e-9);
  EXPECT_NEAR(X.translation().y(), -0.188, 1e-9);
  EXPECT_NEAR(X.translation().z(), 0.0, 1e-9);
  // Elbow flexed by -pi/2 about y: forearm points up (+z) for PR2 sign convention.
  q[3] = -M_PI / 2;
  const Pose X2 = r->tcpInArmBase(q);
  EXPECT_NEAR(X2.translation().x(), 0.5, 1e-9);
  EXPECT_NEAR(X2.translation().z(), 0.501, 1e-9);
}

TEST(RobotModel, CameraMatchesTheSyntheticCamera) {
  auto r = test::pr2();
  Eigen::VectorXd v = r->defaultVariables();
  v[r->torsoVariable()] = 0.0;
  for (double pan : {0.0, 0.7}) {
    for (double tilt : {0.0, 0.6}) {
      v[r->variableJoints().size() > 0 ? r->joints()[r->jointIndex("head_pan_joint")].variable : 0] = pan;
      v[r->joints()[r->jointIndex("head_tilt_joint")].variable] = tilt;
      std::vector<Pose> X;
      r->linkPoses(Pose::Identity(), v, X);
      const Vec3 p = X[r->cameraLink()].translation();
      EXPECT_NEAR(p.x(), 0.05, 1e-9);
      EXPECT_NEAR(p.y(), 0.0, 1e-9);
      EXPECT_NEAR(p.z(), 1.55, 1e-9);
      // optical z axis looks along the head's x (forward at pan = tilt = 0)
      if (pan == 0.0 && tilt == 0.0) {
        EXPECT_NEAR(X[r->cameraLink()].linear().col(2).x(), 1.0, 1e-9);
      }
    }
  }
}

TEST(RobotModel, CameraLinkIsWhereTheSceneGeneratorRendersFrom) {
  world_model::Table table;
  world_model::RobotPlacement placement = world_model::defaultRobotPlacement(table);
  placement.base.x = 0.2;
  placement.base.yaw = 1.3;
  CollisionWorld w(test::pr2(), table);
  w.setBase(placement.base);
  w.setTorso(0.0);
  const auto X = w.linkPosesWorld(test::pr2()->home());
  const Vec3 expected = world_model::headCameraPosition(table, placement);
  EXPECT_LT((X[test::pr2()->cameraLink()].translation() - expected).norm(), 1e-9);
}

TEST(RobotModel, IkRoundTripsRandomConfigurations) {
  auto r = test::pr2();
  std::mt19937_64 rng(42);
  const JointVector lo = r->armLower(), hi = r->armUpper();
  int solved = 0;
  const int n = 60;
  for (int k = 0; k < n; ++k) {
    JointVector q(7);
    for (int i = 0; i < 7; ++i) q[i] = lo[i] + (hi[i] - lo[i]) * std::uniform_real_distribution<double>(0, 1)(rng);
    const Pose X = r->tcpInArmBase(q);
    IkConfig cfg;
    cfg.seed = 1000 + k;
    IkResult res = solveIk(*r, X, r->home(), cfg);
    if (res.status != IkStatus::Solved) continue;
    ++solved;
    const Pose Y = r->tcpInArmBase(res.q);
    EXPECT_LT((Y.translation() - X.translation()).norm(), 2e-4);
    EXPECT_LT(Eigen::AngleAxisd(Y.linear() * X.linear().transpose()).angle(), 2e-3);
    EXPECT_TRUE(r->withinLimits(res.q));
  }
  EXPECT_GE(solved, n * 95 / 100);
}

TEST(RobotModel, IkIsDeterministicAndHonoursTheFilter) {
  auto r = test::pr2();
  JointVector q(7);
  q << -0.3, 0.2, -1.0, -1.2, 0.5, -0.8, 0.3;
  const Pose X = r->tcpInArmBase(q);
  IkConfig cfg;
  cfg.seed = 7;
  JointVector seed = r->home();
  IkResult a = solveIk(*r, X, seed, cfg), b = solveIk(*r, X, seed, cfg);
  ASSERT_EQ(a.status, IkStatus::Solved);
  EXPECT_EQ(a.q, b.q);
  IkResult none = solveIk(*r, X, seed, cfg, [](const JointVector&) { return false; });
  EXPECT_EQ(none.status, IkStatus::NoSolution);
  EXPECT_GT(none.rejected_by_filter, 0);
  // out of reach
  Pose far = X;
  far.translation().x() += 5.0;
  EXPECT_EQ(solveIk(*r, far, seed, cfg).status, IkStatus::NoSolution);
}

TEST(RobotModel, IkStartsKeptForAnotherFilterGiveSolveIksAnswer) {
  // One IkStarts asked with filters that refuse the first m kinematic solutions (m = 0..3, and
  // all of them) answers as solveIk does with that filter: status, solution, starts tried and
  // solutions refused, whatever was asked of it before.
  auto r = test::pr2();
  std::mt19937_64 rng(11);
  const JointVector lo = r->armLower(), hi = r->armUpper();
  int refused_then_solved = 0;
  for (int k = 0; k < 12; ++k) {
    JointVector q(7);
    for (int i = 0; i < 7; ++i) q[i] = lo[i] + (hi[i] - lo[i]) * std::uniform_real_distribution<double>(0, 1)(rng);
    Pose X = r->tcpInArmBase(q);
    if (k % 4 == 3) X.translation().x() += 5.0;  // out of reach: no start at all
    IkConfig cfg;
    cfg.seed = 300 + k;
    cfg.max_restarts = 8;
    IkStarts kept(*r, X, r->home(), cfg);
    for (int m : {2, 0, 3, 1, 100}) {
      int seen_kept = 0, seen_fresh = 0;
      const IkResult a = kept.solve([&](const JointVector&) { return seen_kept++ >= m; });
      const IkResult b = solveIk(*r, X, r->home(), cfg, [&](const JointVector&) { return seen_fresh++ >= m; });
      EXPECT_EQ(a.status, b.status) << "target " << k << ", refusing " << m;
      EXPECT_EQ(a.q, b.q) << "target " << k << ", refusing " << m;
      EXPECT_EQ(a.attempts, b.attempts) << "target " << k << ", refusing " << m;
      EXPECT_EQ(a.rejected_by_filter, b.rejected_by_filter) << "target " << k << ", refusing " << m;
      if (m > 0 && a.status == IkStatus::Solved) ++refused_then_solved;
    }
    if (k % 4 == 3) EXPECT_EQ(kept.count(), 0);
  }
  EXPECT_GT(refused_then_solved, 0);  // some answers came from a later start
}

TEST(RobotModel, SelfCollisionPairsKeepTheArmAgainstTheBody) {
  auto r = test::pr2();
  EXPECT_FALSE(r->collisionDisabled(r->linkIndex("r_forearm_link"), r->linkIndex("torso_lift_link")));
  EXPECT_FALSE(r->collisionDisabled(r->linkIndex("r_gripper_palm_link"), r->linkIndex("base_link")));
  EXPECT_TRUE(r->collisionDisabled(r->linkIndex("r_upper_arm_link"), r->linkIndex("r_elbow_flex_link")));
}

TEST(RobotModel, SecondArmLoadsThroughTheSameCode) {
  auto r = RobotModel::load(datasetsDir() / "robots" / "simple_arm6.json");
  ASSERT_EQ(r->armDof(), 6);
  EXPECT_EQ(r->cameraLink(), -1);
  EXPECT_EQ(r->torsoVariable(), -1);
  const Pose X = r->tcpInArmBase(JointVector::Zero(6));
  EXPECT_NEAR(X.translation().x(), 0.4 + 0.35 + 0.13, 1e-9);
  EXPECT_NEAR(X.translation().z(), 0.85, 1e-9);
  JointVector q(6);
  q << 0.4, -0.3, 1.2, 0.2, 0.6, -0.4;
  IkResult res = solveIk(*r, r->tcpInArmBase(q), r->home(), IkConfig{});
  ASSERT_EQ(res.status, IkStatus::Solved);
  EXPECT_LT((r->tcpInArmBase(res.q).translation() - r->tcpInArmBase(q).translation()).norm(), 2e-4);
  // and the collision world works with it (no torso, no camera)
  CollisionWorld w(r, world_model::Table{});
  w.setBase(Pose2D{0.0, -0.8, M_PI / 2});
  EXPECT_TRUE(w.isFree(r->home()));
}

std::string readDataset(const std::string& name) {
  std::ifstream f(datasetsDir() / "robots" / name);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

void expectErrorMentions(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "expected an octoclear::Error mentioning " << needle;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(RobotModel, BadUrdfNamesTheElement) {
  RobotConfig cfg = loadRobotConfig(datasetsDir() / "robots" / "pr2_like.json");
  std::string urdf = readDataset("pr2_like.urdf");
  // a mesh on the forearm
  std::string mesh = urdf;
  const std::string cyl = "<cylinder radius=\"0.045\" length=\"0.22\"/>";
  mesh.replace(mesh.find(cyl), cyl.size(), "<mesh filename=\"forearm.stl\"/>");
  expectErrorMentions([&] { RobotModel::fromUrdfString(mesh, cfg, "bad.urdf"); }, "r_forearm_link");
  // not XML at all
  expectErrorMentions([&] { RobotModel::fromUrdfString("<robot", cfg, "bad.urdf"); }, "bad.urdf");
  // inverted limits
  std::string lim = urdf;
  const std::string l = "<limit lower=\"-0.5236\" upper=\"1.3963\"";
  lim.replace(lim.find(l), l.size(), "<limit lower=\"1.5\" upper=\"1.3963\"");
  expectErrorMentions([&] { RobotModel::fromUrdfString(lim, cfg, "bad.urdf"); }, "r_shoulder_lift_joint");
}

/// The joints must form a tree: urdfdom builds its links' pointers before checking that, and a
/// joint that is its own child or a loop of joints would leave them unfreed (the sanitizer
/// build fails this test then); the loader refuses such a file first, naming the joint or link.
TEST(RobotModel, UrdfJointsThatAreNotATreeAreRefusedNamingTheJoint) {
  RobotConfig cfg = loadRobotConfig(datasetsDir() / "robots" / "pr2_like.json");
  const std::string urdf = readDataset("pr2_like.urdf");
  const std::string lift = "<parent link=\"r_shoulder_pan_link\"/><child link=\"r_shoulder_lift_link\"/>";
  ASSERT_NE(urdf.find(lift), std::string::npos);
  auto with = [&](const std::string& joint_links) {
    std::string u = urdf;
    u.replace(u.find(lift), lift.size(), joint_links);
    return u;
  };
  // its own child
  expectErrorMentions([&] {
    RobotModel::fromUrdfString(with("<parent link=\"r_shoulder_lift_link\"/><child link=\"r_shoulder_lift_link\"/>"),
                               cfg, "self.urdf");
  }, "joint 'r_shoulder_lift_joint': its parent and its child are the same link 'r_shoulder_lift_link'");
  // a link below the lift joint made the lift link's parent: a loop
  expectErrorMentions([&] {
    RobotModel::fromUrdfString(with("<parent link=\"r_forearm_link\"/><child link=\"r_shoulder_lift_link\"/>"),
                               cfg, "loop.urdf");
  }, "the joints form a loop");
  // a second parent for the pan link's child
  expectErrorMentions([&] {
    RobotModel::fromUrdfString(with("<parent link=\"r_shoulder_pan_link\"/><child link=\"r_forearm_link\"/>"),
                               cfg, "two.urdf");
  }, "is the child of two joints");
  // the file itself still loads
  EXPECT_NO_THROW(RobotModel::fromUrdfString(urdf, cfg, "pr2_like.urdf"));
}

/// The inputs fuzz_robot_config found (tests/fuzz/regressions/robot_config/: a robot config, a
/// NUL byte, the URDF it names as fuzz.urdf) end in an error, without a leak under the sanitizers.
TEST(RobotModel, FuzzRegressionsEndInAnError) {
  const std::filesystem::path dir = octoclear::test::sourceDir() / "tests" / "fuzz" / "regressions" / "robot_config";
  const std::filesystem::path scratch = octoclear::test::scratchDir("robot_config_fuzz_regressions");
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string all = octoclear::readFile(e.path());
    const auto nul = all.find('\0');
    ASSERT_NE(nul, std::string::npos) << e.path();
    octoclear::writeFileAtomic(scratch / "robot.json", all.substr(0, nul));
    octoclear::writeFileAtomic(scratch / "fuzz.urdf", all.substr(nul + 1));
    EXPECT_THROW(RobotModel::load(scratch / "robot.json"), Error) << e.path();
    ++n;
  }
  EXPECT_GE(n, 1);
}

TEST(RobotModel, BadConfigNamesTheField) {
  const std::string urdf = readDataset("pr2_like.urdf");
  RobotConfig cfg = loadRobotConfig(datasetsDir() / "robots" / "pr2_like.json");
  RobotConfig c1 = cfg;
  c1.arm_tip_link = "r_no_such_link";
  expectErrorMentions([&] { RobotModel::fromUrdfString(urdf, c1, "x.urdf"); }, "arm.tip_link");
  RobotConfig c2 = cfg;
  c2.home = {0.0, 0.0};
  expectErrorMentions([&] { RobotModel::fromUrdfString(urdf, c2, "x.urdf"); }, "home");
  RobotConfig c3 = cfg;
  c3.gripper_joints = {"r_elbow_flex_joint_typo"};
  expectErrorMentions([&] { RobotModel::fromUrdfString(urdf, c3, "x.urdf"); }, "gripper.joints");
  // JSON-level errors
  const auto dir = test::scratchDir("robot_config");
  std::ofstream(dir / "a.json") << R"({"format": "octoclear.robot/1", "urdf": "x.urdf", "arm": {"base_link": "a"}})";
  expectErrorMentions([&] { loadRobotConfig(dir / "a.json"); }, "arm.tip_link");
  std::ofstream(dir / "b.json") << R"({"format": "octoclear.robot/2"})";
  expectErrorMentions([&] { loadRobotConfig(dir / "b.json"); }, "format");
  std::ofstream(dir / "c.json") << R"({"format": "octoclear.robot/1", "urdf": "x.urdf", "arms": 1})";
  expectErrorMentions([&] { loadRobotConfig(dir / "c.json"); }, "arms");
  std::ofstream(dir / "d.json") << R"({"format": "octoclear.robot/1", "urdf": "x.urdf",
    "arm": {"base_link": "a", "tip_link": "b"}, "tcp": {"parent_link": "b", "xyz": [0, 0, 0], "rpy": [0, 0, 0]},
    "gripper": {"joints": [], "open_position": 0, "closed_position": 0, "max_opening_m": 0.09,
                "finger_length_m": 0.07, "side_grasp_min_height_m": -0.01}})";
  expectErrorMentions([&] { loadRobotConfig(dir / "d.json"); }, "gripper.side_grasp_min_height_m");
}

// The PR2-like hand needs its TCP 4.5 cm above a surface for a horizontal grasp (its wrist is
// a 4 cm sphere at the TCP's height); the field is optional (0: no limit).
TEST(RobotModel, SideGraspMinimumHeightComesFromTheRobotFile) {
  EXPECT_NEAR(loadRobotConfig(datasetsDir() / "robots" / "pr2_like.json").gripper_side_grasp_min_height_m, 0.045, 1e-12);
  EXPECT_EQ(loadRobotConfig(datasetsDir() / "robots" / "simple_arm6.json").gripper_side_grasp_min_height_m, 0.0);
}

}  // namespace
}  // namespace octoclear::motion
