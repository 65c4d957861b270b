#pragma once
// The camera files of both cameras (a folder may hold frames of both): each read once, and only
// when a frame of that camera needs it.
#include <map>
#include <optional>
#include <string>

#include "eeball/camera/CameraConfig.h"

namespace eeball::camera
{
/// <data root>/config/camera/top.toml or bottom.toml.
std::string defaultCameraFile(int camera);

class CameraConfigSet
{
public:
  /// file: --config, the file of `camera` (or of the only camera in use when camera is empty);
  /// "" for the default files.
  CameraConfigSet(std::string file, std::optional<int> camera) : file_(std::move(file)), camera_(camera) {}

  /// Reads the file on first use; throws eeball::framework::ConfigError.
  const CameraConfig& get(int camera);

  /// The file get(camera) reads.
  std::string fileOf(int camera) const;

private:
  std::string file_;
  std::optional<int> camera_;
  std::map<int, CameraConfig> loaded_;
};
} // namespace eeball::camera
