#pragma once
/// `octoclear scene generate` as a function, so the pipeline's entry point (`octoclear run`)
/// can make its embedded default scene the same way the subcommand does.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace octoclear::apps {

/// The options of `octoclear scene generate`; unset optionals take the preset's values.
struct SceneGenerateOptions {
  std::string preset = "default";
  std::optional<int> objects;          ///< default: the preset's (default 25, paper 40)
  std::uint64_t seed = 1;
  std::optional<std::string> shapes;   ///< comma-separated "cylinder,box"; default: the preset's
  std::string target = "auto";         ///< an object id, or "auto"
  std::string noise = "kinect";        ///< "kinect" or "none"
  std::string format = "pcd";          ///< pcd, pcd-ascii, pcd-compressed, ply, ply-ascii
  std::optional<double> min_gap_m;     ///< default: the preset's
  int width_px = 640;
  int height_px = 480;
  double fx = 525.0, fy = 525.0;
  std::optional<double> cx, cy;        ///< default: the image centre, (width - 1) / 2, (height - 1) / 2
  double min_range_m = 0.4;            ///< depths outside [min, max] give NaN points
  double max_range_m = 4.0;
  std::filesystem::path out;
  bool overwrite = false;
  bool quiet = false;                  ///< no summary on stdout
};

/// Writes DIR/scene.json and DIR/cloud.pcd (or .ply). Returns an ExitCode; throws
/// octoclear::Error for bad options or an output directory that is not empty without
/// `overwrite`.
int runSceneGenerate(const SceneGenerateOptions& options);

/// The options of `octoclear scene render`.
struct SceneRenderOptions {
  std::filesystem::path scene;         ///< input scene.json (with a camera)
  std::optional<std::uint64_t> seed;   ///< noise seed; default: the scene's generator seed, else 1
  std::string noise = "kinect";
  std::string format = "pcd";
  std::filesystem::path out;           ///< must not be the input's directory; empty: only --bag
  /// A bag to write the cloud into (.bag ROS 1 or .db3 rosbag2), with the camera pose on
  /// /tf_static (world -> camera_link -> camera_optical_frame); empty: none.
  std::filesystem::path bag;
  int frames = 1;  ///< bag messages; frame k has noise seed seed + k and stamp kBagStartS + k / 30 s
  bool overwrite = false;
  bool quiet = false;
};

/// The header stamp of the first frame `scene render --bag` writes, seconds since the epoch.
inline constexpr double kBagStartS = 1700000000.0;

/// Renders an existing scene's head camera cloud into DIR (scene.json copy + cloud). Throws
/// octoclear::Error for a bad or camera-less scene file and for an output directory that holds
/// the input.
int runSceneRender(const SceneRenderOptions& options);

}  // namespace octoclear::apps
