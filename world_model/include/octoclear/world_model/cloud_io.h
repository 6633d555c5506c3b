#pragma once
/// Reading and writing point clouds: PCD (ascii, binary, binary_compressed) and PLY (ascii,
/// binary little/big endian), with fields x y z, optional rgb or rgba, optional label.
/// NaNs and the organization (width x height) are kept. The PCD VIEWPOINT becomes
/// PointCloud::sensor_pose. Truncated or corrupt files give an octoclear::Error naming the file
/// and what was wrong. Written files are deterministic (same cloud, same bytes).
#include <filesystem>

#include "octoclear/world_model/point_cloud.h"

namespace octoclear::world_model {

enum class CloudFormat { PcdAscii, PcdBinary, PcdBinaryCompressed, PlyAscii, PlyBinary };

/// Loads a .pcd or .ply file (chosen by its extension, case-insensitive). Throws Error.
PointCloud loadCloud(const std::filesystem::path& path);

/// Writes a cloud atomically in the given format. Colour and label are written when the cloud
/// has them. Throws Error.
void saveCloud(const std::filesystem::path& path, const PointCloud& cloud,
               CloudFormat format = CloudFormat::PcdBinary);

/// The format for a file name: .ply -> PlyBinary, otherwise PcdBinary.
CloudFormat cloudFormatForPath(const std::filesystem::path& path);

}  // namespace octoclear::world_model
