#include "SimFrames.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "eeball/image/Nv12Conversion.h"
#include "eeball/image/YuyvConversion.h"

namespace eeball::tools
{
using nlohmann::json;
namespace fs = std::filesystem;

double jsonNumber(const json& j, const char* key, double def)
{
  auto it = j.find(key);
  if(it == j.end() || it->is_null() || !it->is_number())
    return def;
  return it->get<double>();
}

void readPose(const json& j, SimFrame& f)
{
  f.fx = jsonNumber(j, "fx");
  f.fy = jsonNumber(j, "fy");
  f.cx = jsonNumber(j, "cx");
  f.cy = jsonNumber(j, "cy");
  f.camera = static_cast<int>(jsonNumber(j, "camera", 0)) == 1 ? 1 : 0;
  bool ok = std::isfinite(f.fx) && std::isfinite(f.fy) && std::isfinite(f.cx) && std::isfinite(f.cy);
  auto r = j.find("rotation");
  auto t = j.find("translation");
  if(r != j.end() && r->is_array() && r->size() == 9 && t != j.end() && t->is_array() && t->size() == 3)
  {
    for(int i = 0; i < 9; ++i)
      f.R[i] = (*r)[i].is_number() ? (*r)[i].get<double>() : NAN;
    for(int i = 0; i < 3; ++i)
      f.t[i] = (*t)[i].is_number() ? (*t)[i].get<double>() : NAN;
  }
  else
    ok = false;
  f.poseOk = ok;
}

SimFrame frameFromRecord(const json& j, const fs::path& dir)
{
  SimFrame f;
  f.name = j.contains("file") && j["file"].is_string() ? j["file"].get<std::string>() : std::string();
  f.file = (dir / f.name).string();
  f.frameId = static_cast<int64_t>(jsonNumber(j, "frame_id", -1));
  f.utime = static_cast<int64_t>(jsonNumber(j, "utime", 0));
  readPose(j, f);
  f.width = static_cast<int>(jsonNumber(j, "width", 0));
  f.height = static_cast<int>(jsonNumber(j, "height", 0));
  f.nv12 = j.contains("pixel_format") && j["pixel_format"] == "nv12";
  if(auto o = j.find("odometry"); o != j.end() && o->is_array() && o->size() == 3 && (*o)[0].is_number() &&
                                  (*o)[1].is_number() && (*o)[2].is_number())
  {
    for(int i = 0; i < 3; ++i)
      f.odometry[i] = (*o)[i].get<double>();
    f.hasOdometry = std::isfinite(f.odometry[0]) && std::isfinite(f.odometry[1]) && std::isfinite(f.odometry[2]);
  }
  if(j.contains("ground_truth"))
    f.groundTruth = j["ground_truth"];
  return f;
}

std::vector<SimFrame> readSimFrames(const fs::path& dir, long limit)
{
  const fs::path list = dir / "frames.jsonl";
  std::ifstream in(list);
  if(!in)
    throw std::runtime_error("cannot read " + list.string());
  std::vector<SimFrame> frames;
  std::string line;
  for(int n = 1; std::getline(in, line) && (limit < 0 || static_cast<long>(frames.size()) < limit); ++n)
  {
    if(line.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    const json j = json::parse(line, nullptr, false);
    if(j.is_discarded() || !j.is_object() || !j.contains("file") || !j["file"].is_string())
      throw std::runtime_error(list.string() + ":" + std::to_string(n) + ": not a frame object");
    frames.push_back(frameFromRecord(j, dir));
  }
  return frames;
}

void fillCamera(const SimFrame& f, int width, int height, Image& image, CameraInfo& info, CameraMatrix& matrix)
{
  image.valid = true;
  image.frameId = f.frameId;
  image.utime = f.utime;
  image.camera = info.camera = f.camera == 1 ? CameraId::bottom : CameraId::top;
  info.width = width;
  info.height = height;
  info.fx = f.fx;
  info.fy = f.fy;
  info.cx = f.cx;
  info.cy = f.cy;
  info.valid = f.poseOk && f.fx > 0 && f.fy > 0;
  matrix.setPose(f.R, f.t);
  matrix.valid = f.poseOk && matrix.cameraToRobot.matrix().allFinite();
}

void fillRepresentations(const SimFrame& f, const cv::Mat& bgr, Image& image, CameraInfo& info, CameraMatrix& matrix)
{
  cv::Mat& yuyv = image.yuyv;  // reused across frames
  eeball::bgrToYuyv(bgr, yuyv);
  image.setYuyv(yuyv);
  fillCamera(f, bgr.cols, bgr.rows, image, info, matrix);
}

bool loadFrame(const SimFrame& f, cv::Mat& pixels, Image& image, CameraInfo& info, CameraMatrix& matrix,
               std::string& why)
{
  if(!f.nv12)
  {
    pixels = cv::imread(f.file, cv::IMREAD_COLOR);
    if(pixels.empty() || pixels.cols % 2 != 0)
    {
      why = pixels.empty() ? "unreadable" : "odd width";
      return false;
    }
    fillRepresentations(f, pixels, image, info, matrix);
    return true;
  }
  const int w = f.width, h = f.height;
  if(w <= 0 || h <= 0 || w % 2 != 0 || h % 2 != 0 || w > 16384 || h > 16384)
  {
    why = "NV12 frame of " + std::to_string(w) + "x" + std::to_string(h) + " (need an even width and height)";
    return false;
  }
  std::ifstream in(f.file, std::ios::binary | std::ios::ate);
  const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : -1;
  const std::streamoff want = static_cast<std::streamoff>(w) * h * 3 / 2;
  if(size != want)
  {
    why = size < 0 ? "unreadable" : "NV12 file of " + std::to_string(size) + " bytes, " + std::to_string(want) + " expected";
    return false;
  }
  pixels.create(h * 3 / 2, w, CV_8UC1);
  in.seekg(0);
  if(!in.read(reinterpret_cast<char*>(pixels.data), want))
  {
    why = "unreadable";
    return false;
  }
  const Nv12Planes planes = nv12View(pixels.data, w, h, static_cast<std::size_t>(w));
  image.setNv12(planes.y, planes.uv);
  fillCamera(f, w, h, image, info, matrix);
  return true;
}
} // namespace eeball::tools
