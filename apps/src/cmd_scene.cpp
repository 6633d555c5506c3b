// octoclear scene generate: a random cluttered table (ground truth scene.json) and the cloud
// the robot's head camera sees of it (cloud.pcd / cloud.ply).
#include <iostream>
#include <sstream>

#include "core/output_directory.h"
#include "command.h"
#include "octoclear/world_model/bag_io.h"
#include "octoclear/world_model/cloud_io.h"
#include "octoclear/world_model/depth_camera.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/scene_generator.h"
#include "octoclear/world_model/scene_io.h"
#include "octoclear/world_model/file_guard.h"
#include "motion_factory.h"
#include "run_common.h"
#include "scene_command.h"

namespace octoclear::apps {
namespace fs = std::filesystem;
namespace wm = octoclear::world_model;

namespace {

std::vector<wm::ShapeType> parseShapes(const std::string& list) {
  std::vector<wm::ShapeType> shapes;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const wm::ShapeType t = wm::shapeTypeFromName(item);
    if (std::find(shapes.begin(), shapes.end(), t) == shapes.end()) shapes.push_back(t);
  }
  if (shapes.empty()) throw Error("--shapes: expected a comma-separated list of cylinder, box; got '" + list + "'");
  return shapes;
}

struct CloudOutput {
  wm::CloudFormat format;
  std::string file;
};

CloudOutput cloudOutput(const std::string& name) {
  if (name == "pcd") return {wm::CloudFormat::PcdBinary, "cloud.pcd"};
  if (name == "pcd-ascii") return {wm::CloudFormat::PcdAscii, "cloud.pcd"};
  if (name == "pcd-compressed") return {wm::CloudFormat::PcdBinaryCompressed, "cloud.pcd"};
  if (name == "ply") return {wm::CloudFormat::PlyBinary, "cloud.ply"};
  if (name == "ply-ascii") return {wm::CloudFormat::PlyAscii, "cloud.ply"};
  throw Error("--format: unknown format '" + name + "' (expected pcd, pcd-ascii, pcd-compressed, ply or ply-ascii)");
}

/// The --out directory of a scene command, made ready for scene.json and its cloud file (either
/// format's, so that --overwrite leaves no cloud of the other format beside the new scene.json).
void prepareSceneOutput(const fs::path& out, bool overwrite, const std::vector<fs::path>& inputs) {
  prepareOutputDirectory(out, overwrite ? ExistingOutput::Overwrite : ExistingOutput::Refuse,
                         {"scene.json", "cloud.pcd", "cloud.ply"}, inputs, "--overwrite to replace its scene files");
}

}  // namespace

int runSceneGenerate(const SceneGenerateOptions& opt) {
  wm::GeneratorConfig config = wm::generatorPreset(opt.preset);
  if (opt.objects) {
    if (*opt.objects < 0 || *opt.objects > static_cast<int>(wm::kMaxSceneObjects))
      throw Error("--objects: must be in [0, " + std::to_string(wm::kMaxSceneObjects) + "], got " +
                  std::to_string(*opt.objects));
    config.objects = *opt.objects;
  }
  config.seed = opt.seed;
  if (opt.shapes) config.shapes = parseShapes(*opt.shapes);
  if (opt.target != "auto") {
    std::size_t used = 0;
    int id = -1;
    try {
      id = std::stoi(opt.target, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != opt.target.size() || id < 0)
      throw Error("--target: expected an object id (0.." + std::to_string(config.objects - 1) + ") or 'auto', got '" +
                  opt.target + "'");
    if (id >= config.objects)
      throw Error("--target: object " + opt.target + " does not exist; the scene has ids 0.." +
                  std::to_string(config.objects - 1));
    config.target_id = id;
  }
  if (opt.min_gap_m) {
    if (!(*opt.min_gap_m >= 0.0)) throw Error("--min-gap: must be >= 0 metres, got " + std::to_string(*opt.min_gap_m));
    config.min_gap_m = *opt.min_gap_m;
  }
  if (opt.width_px <= 0 || opt.height_px <= 0 || opt.width_px > wm::kMaxCameraSidePx ||
      opt.height_px > wm::kMaxCameraSidePx)
    throw Error("--camera-width/--camera-height: must be in [1, " + std::to_string(wm::kMaxCameraSidePx) +
                "] pixels, got " + std::to_string(opt.width_px) + " x " + std::to_string(opt.height_px));
  if (!(opt.fx > 0.0) || !(opt.fy > 0.0)) throw Error("--fx/--fy: focal lengths must be > 0 pixels");
  config.camera.width_px = opt.width_px;
  config.camera.height_px = opt.height_px;
  config.camera.fx = opt.fx;
  config.camera.fy = opt.fy;
  if (!(opt.min_range_m >= 0.0) || !(opt.max_range_m > opt.min_range_m))
    throw Error("--min-range/--max-range: need 0 <= min < max metres, got " + std::to_string(opt.min_range_m) + " and " +
                std::to_string(opt.max_range_m));
  config.camera.min_range_m = opt.min_range_m;
  config.camera.max_range_m = opt.max_range_m;
  config.camera.cx = opt.cx ? *opt.cx : 0.5 * (opt.width_px - 1);
  config.camera.cy = opt.cy ? *opt.cy : 0.5 * (opt.height_px - 1);

  wm::DepthCameraConfig camera_config;
  camera_config.noise = wm::depthNoiseModelFromName(opt.noise);
  camera_config.seed = opt.seed;
  const CloudOutput cloud_out = cloudOutput(opt.format);

  // Everything that can be refused is checked before the output directory is touched.
  wm::Scene scene = wm::generateScene(config);
  scene.generator->noise_model = wm::depthNoiseModelName(camera_config.noise);
  scene.generator->cloud_file = cloud_out.file;
  const wm::PointCloud cloud = wm::renderDepthCloud(scene, camera_config);

  prepareSceneOutput(opt.out, opt.overwrite, {});
  wm::saveCloud(opt.out / cloud_out.file, cloud, cloud_out.format);
  wm::saveScene(opt.out / "scene.json", scene);
  if (!opt.quiet) {
    std::cout << "wrote " << (opt.out / "scene.json").string() << ": " << scene.objects.size() << " objects ("
              << opt.preset << " preset, seed " << opt.seed << "), target "
              << (scene.target_id ? "object" + std::to_string(*scene.target_id) : std::string("none")) << "\n"
              << "wrote " << (opt.out / cloud_out.file).string() << ": " << cloud.width << "x" << cloud.height
              << " organized, " << cloud.finiteCount() << " finite points, noise " << opt.noise << "\n";
  }
  return kExitOk;
}

int runSceneRender(const SceneRenderOptions& opt) {
  const wm::Scene input = wm::loadScene(opt.scene);
  if (!input.camera) throw Error(opt.scene.string() + ": the scene has no camera to render from (field 'camera' is null)");
  if (opt.out.empty() && opt.bag.empty()) throw Error("--out or --bag: give at least one output");
  if (opt.frames < 1 || opt.frames > 100000)
    throw Error("--frames: expected 1 to 100000, got " + std::to_string(opt.frames));
  if (opt.frames > 1 && opt.bag.empty()) throw Error("--frames: only a bag (--bag) holds several frames");
  std::error_code ec;
  if (!opt.bag.empty()) {
    if (fs::exists(opt.bag, ec) && fs::equivalent(opt.bag, opt.scene, ec))
      throw Error("--bag: '" + opt.bag.string() + "' is the input scene (inputs are never overwritten)");
    if (fs::exists(opt.bag, ec) && !opt.overwrite)
      throw Error("--bag: '" + opt.bag.string() + "' exists; pass --overwrite to replace it");
    const std::string ext = opt.bag.extension().string();
    if (ext != ".bag" && ext != ".db3")
      throw Error("--bag: '" + opt.bag.string() + "': expected a name ending in .bag (ROS 1) or .db3 (rosbag2)");
  }
  if (!opt.out.empty()) refuseInputDirectory(opt.out, {opt.scene}, "--out");
  if (!opt.bag.empty()) refuseOverwritingInputs({opt.bag}, {opt.scene}, "--bag");
  wm::DepthCameraConfig camera_config;
  camera_config.noise = wm::depthNoiseModelFromName(opt.noise);
  camera_config.seed = opt.seed ? *opt.seed : (input.generator ? input.generator->seed : 1);
  const CloudOutput cloud_out = cloudOutput(opt.format);
  wm::Scene scene = input;
  if (scene.generator) {
    scene.generator->noise_model = wm::depthNoiseModelName(camera_config.noise);
    scene.generator->cloud_file = cloud_out.file;
  }
  const wm::PointCloud cloud = wm::renderDepthCloud(scene, camera_config);
  if (!opt.out.empty()) {
    prepareSceneOutput(opt.out, opt.overwrite, {opt.scene});
    wm::saveCloud(opt.out / cloud_out.file, cloud, cloud_out.format);
    wm::saveScene(opt.out / "scene.json", scene);
  }
  if (!opt.bag.empty()) {
    wm::BagWriteInput in;
    const Pose& X_WC = scene.camera->X_WC;
    Pose X_WL = Pose::Identity();
    X_WL.translation() = X_WC.translation();
    Pose X_LC = Pose::Identity();
    X_LC.linear() = X_WC.linear();
    in.static_transforms = {{"world", "camera_link", X_WL}, {"camera_link", in.frame_id, X_LC}};
    for (int k = 0; k < opt.frames; ++k) {
      wm::DepthCameraConfig ck = camera_config;
      ck.seed = camera_config.seed + static_cast<std::uint64_t>(k);
      in.clouds.push_back(k == 0 ? cloud : wm::renderDepthCloud(scene, ck));
      in.stamps_s.push_back(kBagStartS + k / 30.0);
    }
    if (!opt.bag.parent_path().empty()) fs::create_directories(opt.bag.parent_path(), ec);
    wm::writeBag(opt.bag, in);
  }
  if (!opt.quiet) {
    if (!opt.out.empty())
      std::cout << "wrote " << (opt.out / cloud_out.file).string() << ": " << cloud.width << "x" << cloud.height
                << " organized, " << cloud.finiteCount() << " finite points, noise " << opt.noise << " (seed "
                << camera_config.seed << ")\n"
                << "wrote " << (opt.out / "scene.json").string() << "\n";
    if (!opt.bag.empty())
      std::cout << "wrote " << opt.bag.string() << ": " << opt.frames << " frame(s) of " << cloud.width << "x"
                << cloud.height << " on /camera/depth/points (noise seeds " << camera_config.seed << ".."
                << camera_config.seed + opt.frames - 1 << "), camera pose on /tf_static\n";
  }
  return kExitOk;
}

void registerSceneCommands(CLI::App& app, Runner& run) {
  CLI::App* scene = app.add_subcommand("scene", "Synthetic scenes: ground truth and simulated camera clouds");
  scene->require_subcommand(1);
  CLI::App* gen = scene->add_subcommand(
      "generate",
      "Place random objects on a table and render the robot's head camera cloud; writes DIR/scene.json and "
      "DIR/cloud.pcd (or cloud.ply)");
  auto opt = std::make_shared<SceneGenerateOptions>();
  auto objects = std::make_shared<int>(0);
  auto shapes = std::make_shared<std::string>();
  auto min_gap = std::make_shared<double>(0.0);
  auto cx = std::make_shared<double>(0.0);
  auto cy = std::make_shared<double>(0.0);
  std::string presets;
  for (const auto& n : wm::generatorPresetNames()) presets += (presets.empty() ? "" : ", ") + n;

  gen->add_option("--preset", opt->preset, "Scene preset: " + presets + " (default: default)");
  CLI::Option* o_objects = gen->add_option(
      "--objects", *objects, "Number of objects, >= 0 (default: the preset's, 25 for default, 40 for paper)");
  gen->add_option("--seed", opt->seed, "Random seed for placement, target and noise, unsigned 64-bit (default: 1)")
      ->check(unsignedInteger());
  CLI::Option* o_shapes = gen->add_option(
      "--shapes", *shapes, "Comma-separated shapes to draw from: cylinder,box (default: the preset's; paper: cylinder)");
  gen->add_option("--target", opt->target, "Target object id, or 'auto' to pick one in the far half from the seed (default: auto)");
  gen->add_option("--noise", opt->noise, "Depth noise model: kinect (Nguyen et al. 2012) or none (default: kinect)")
      ->check(CLI::IsMember({"kinect", "none"}));
  gen->add_option("--format", opt->format,
                  "Cloud file format: pcd (binary), pcd-ascii, pcd-compressed, ply (binary), ply-ascii (default: pcd)")
      ->check(CLI::IsMember({"pcd", "pcd-ascii", "pcd-compressed", "ply", "ply-ascii"}));
  CLI::Option* o_gap = gen->add_option(
      "--min-gap", *min_gap, "Smallest gap between two objects, metres (default: the preset's, 0.02)");
  gen->add_option("--camera-width", opt->width_px,
                  "Image width, pixels, at most " + std::to_string(wm::kMaxCameraSidePx) + " (default: 640)");
  gen->add_option("--camera-height", opt->height_px,
                  "Image height, pixels, at most " + std::to_string(wm::kMaxCameraSidePx) + " (default: 480)");
  gen->add_option("--fx", opt->fx, "Focal length x, pixels (default: 525)");
  gen->add_option("--fy", opt->fy, "Focal length y, pixels (default: 525)");
  CLI::Option* o_cx = gen->add_option("--cx", *cx, "Principal point x, pixels (default: (width - 1) / 2 = 319.5)");
  CLI::Option* o_cy = gen->add_option("--cy", *cy, "Principal point y, pixels (default: (height - 1) / 2 = 239.5)");
  gen->add_option("--min-range", opt->min_range_m, "Nearest depth the camera measures, metres (default: 0.4)");
  gen->add_option("--max-range", opt->max_range_m, "Farthest depth the camera measures, metres (default: 4.0)");
  gen->add_option("--out", opt->out, "Output directory (required); refused when it exists and is not empty")
      ->required()
      ->check(nonEmptyOutput());
  gen->add_flag("--overwrite", opt->overwrite, "Write into an existing non-empty output directory (default: off)");
  gen->add_flag("--quiet", opt->quiet, "Print no summary (default: off)");

  CLI::App* render = scene->add_subcommand(
      "render", "Render the head camera cloud of an existing scene.json; writes DIR/scene.json and DIR/cloud.pcd (or .ply)");
  auto ropt = std::make_shared<SceneRenderOptions>();
  auto rseed = std::make_shared<std::uint64_t>(0);
  render->add_option("--scene", ropt->scene, "Input scene.json (required)")->required()->check(CLI::ExistingFile);
  CLI::Option* o_rseed =
      render->add_option("--seed", *rseed, "Noise seed, unsigned 64-bit (default: the scene's generator seed, else 1)")
          ->check(unsignedInteger());
  render->add_option("--noise", ropt->noise, "Depth noise model: kinect or none (default: kinect)")
      ->check(CLI::IsMember({"kinect", "none"}));
  render->add_option("--format", ropt->format, "Cloud file format: pcd, pcd-ascii, pcd-compressed, ply, ply-ascii (default: pcd)")
      ->check(CLI::IsMember({"pcd", "pcd-ascii", "pcd-compressed", "ply", "ply-ascii"}));
  render->add_option("--out", ropt->out,
                     "Output directory for scene.json and the cloud file; not the input's directory (required "
                     "unless --bag)")
      ->check(nonEmptyOutput());
  render->add_option("--bag", ropt->bag,
                     "Also write the cloud into a bag: .bag (ROS 1) or .db3 (rosbag2, with metadata.yaml beside "
                     "it), topic /camera/depth/points in camera_optical_frame, the camera pose on /tf_static "
                     "(default: none)");
  render->add_option("--frames", ropt->frames,
                     "Bag messages to write; frame k is rendered with noise seed + k, stamped 1/30 s apart "
                     "(default: 1)");
  render->add_flag("--overwrite", ropt->overwrite, "Write into an existing non-empty output directory (default: off)");
  render->add_flag("--quiet", ropt->quiet, "Print no summary (default: off)");
  render->callback([&run, ropt, rseed, o_rseed]() {
    if (o_rseed->count()) ropt->seed = *rseed;
    run = [ropt]() { return runSceneRender(*ropt); };
  });

  CLI::App* validate = scene->add_subcommand(
      "validate", "Check scene.json files (fields, dimensions, overlaps, support, ids, format); exit 0 when all are valid");
  auto files = std::make_shared<std::vector<fs::path>>();
  validate->add_option("files", *files, "scene.json files to check (required)")->required();
  validate->callback([&run, files]() {
    run = [files]() {
      for (const auto& f : *files) {
        const wm::Scene s = wm::loadScene(f);
        // As strict as `plan`: the robot named by the scene loads and stands where it says.
        wm::validateRobotPlacement(s, f.string());
        try {
          (void)makeMotion("robot", s, 0);
        } catch (const Error& e) {
          throw Error(f.string() + ": field 'robot' (urdf '" + s.robot.urdf + "', torso_lift_m " +
                      std::to_string(s.robot.torso_lift_m) + "): " + e.what());
        }
        std::cout << f.string() << ": valid (" << s.objects.size() << " objects"
                  << (s.target_id ? ", target object" + std::to_string(*s.target_id) : std::string()) << ")\n";
      }
      return static_cast<int>(kExitOk);
    };
  });

  gen->callback([&run, opt, objects, shapes, min_gap, cx, cy, o_objects, o_shapes, o_gap, o_cx, o_cy]() {
    if (o_objects->count()) opt->objects = *objects;
    if (o_shapes->count()) opt->shapes = *shapes;
    if (o_gap->count()) opt->min_gap_m = *min_gap;
    if (o_cx->count()) opt->cx = *cx;
    if (o_cy->count()) opt->cy = *cy;
    run = [opt]() { return runSceneGenerate(*opt); };
  });
}

}  // namespace octoclear::apps
