#include "eeball/camera/FrameSources.h"

#include "eeball/kinematics/RobotStateJson.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/videoio.hpp>

namespace eeball::camera
{
namespace fs = std::filesystem;
using nlohmann::json;

namespace
{
double number(const json& j, const std::string& what)
{
  if(!j.is_number())
    throw std::runtime_error(what + " must be a number");
  const double v = j.get<double>();
  if(!std::isfinite(v))
    throw std::runtime_error(what + " must be finite");
  return v;
}

bool readFile(const fs::path& path, std::vector<uint8_t>& bytes)
{
  std::ifstream in(path, std::ios::binary);
  if(!in)
    return false;
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

std::string lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

bool isImageFile(const fs::path& p)
{
  const std::string e = lower(p.extension().string());
  return e == ".png" || e == ".jpg" || e == ".jpeg";
}

bool isJpeg(const std::vector<uint8_t>& b) { return b.size() > 3 && b[0] == 0xff && b[1] == 0xd8 && b[2] == 0xff; }

Sidecar sidecarFrom(const json& j)
{
  if(!j.is_object())
    throw std::runtime_error("not a JSON object");
  Sidecar s;
  if(j.contains("camera"))
  {
    const json& c = j["camera"];
    if(c == 0 || c == "top")
      s.camera = 0;
    else if(c == 1 || c == "bottom")
      s.camera = 1;
    else
      throw std::runtime_error("camera must be 0, 1, \"top\" or \"bottom\"");
  }
  if(j.contains("utime"))
  {
    if(!j["utime"].is_number_integer())
      throw std::runtime_error("utime must be an integer (µs since the epoch)");
    s.utime = j["utime"].get<int64_t>();
  }
  const int intr = int(j.contains("fx")) + int(j.contains("fy")) + int(j.contains("cx")) + int(j.contains("cy"));
  if(intr != 0 && intr != 4)
    throw std::runtime_error("intrinsics need all of fx, fy, cx, cy");
  if(intr == 4)
  {
    s.hasIntrinsics = true;
    s.fx = number(j["fx"], "fx");
    s.fy = number(j["fy"], "fy");
    s.cx = number(j["cx"], "cx");
    s.cy = number(j["cy"], "cy");
  }
  if(j.contains("rotation") != j.contains("translation"))
    throw std::runtime_error("a pose needs both rotation and translation");
  if(j.contains("rotation"))
  {
    json r = j["rotation"];
    if(r.is_array() && r.size() == 3 && r[0].is_array())
    {
      json flat = json::array();
      for(const json& row : r)
      {
        if(!row.is_array() || row.size() != 3)
          throw std::runtime_error("rotation must be 9 numbers or 3 rows of 3");
        for(const json& v : row)
          flat.push_back(v);
      }
      r = flat;
    }
    if(!r.is_array() || r.size() != 9)
      throw std::runtime_error("rotation must be 9 numbers (row-major) or 3 rows of 3");
    for(int i = 0; i < 9; ++i)
      s.rotation[i] = number(r[std::size_t(i)], "rotation[" + std::to_string(i) + "]");
    const json& t = j["translation"];
    if(!t.is_array() || t.size() != 3)
      throw std::runtime_error("translation must be 3 numbers (m)");
    for(int i = 0; i < 3; ++i)
      s.translation[i] = number(t[std::size_t(i)], "translation[" + std::to_string(i) + "]");
    s.hasPose = true;
  }
  if(j.contains("robot_state"))
    s.robotState = kinematics::robotStateFromJson(j["robot_state"], "robot_state");
  return s;
}

/// Reads the image file into out; false and why for an unreadable one.
bool loadImage(const fs::path& path, SourceFrame& out, std::string& why)
{
  std::vector<uint8_t> bytes;
  if(!readFile(path, bytes))
  {
    why = path.string() + ": cannot read the file";
    return false;
  }
  if(bytes.empty())
  {
    why = path.string() + ": empty file";
    return false;
  }
  cv::Mat img;
  try
  {
    img = cv::imdecode(bytes, cv::IMREAD_COLOR);
  }
  catch(const cv::Exception& e)
  {
    img.release();
  }
  if(img.empty() || img.cols < 2 || img.rows < 1)
  {
    why = path.string() + ": not a readable PNG/JPEG image";
    return false;
  }
  out.bgr = evenWidth(img);
  out.jpeg.clear();
  if(isJpeg(bytes) && out.bgr.cols == img.cols)
    out.jpeg = std::move(bytes);
  return true;
}

class FolderSource : public FrameSource
{
public:
  struct Entry
  {
    fs::path file;
    std::string error;  ///< a list line that could not be read: skipped with this reason
    std::optional<Sidecar> sidecar;
    fs::path sidecarFile;
    std::string group;
  };

  explicit FolderSource(const std::string& dir) : dir_(dir)
  {
    std::error_code ec;
    if(!fs::is_directory(dir_, ec))
      throw SourceError(dir + ": not a readable folder" + (ec ? " (" + ec.message() + ")" : std::string()));
    const fs::path list = dir_ / "frames.jsonl";
    if(fs::exists(list, ec))
      readList(list);
    else
      listFolder();
    if(entries_.empty())
      throw SourceError(dir + ": no frames (no frames.jsonl and no *.png, *.jpg, *.jpeg files)");
  }

  Next next(SourceFrame& out, std::string& why) override
  {
    if(pos_ >= entries_.size())
      return Next::end;
    const Entry& e = entries_[pos_++];
    out = SourceFrame{};
    out.name = e.file.string();
    out.group = e.group;
    if(!e.error.empty())
    {
      why = e.error;
      return Next::skipped;
    }
    if(e.sidecar)
      out.sidecar = *e.sidecar;
    else if(!e.sidecarFile.empty())
    {
      std::vector<uint8_t> bytes;
      if(!readFile(e.sidecarFile, bytes))
      {
        why = e.sidecarFile.string() + ": cannot read the sidecar";
        return Next::skipped;
      }
      try
      {
        out.sidecar = sidecarFrom(json::parse(bytes.begin(), bytes.end()));
      }
      catch(const std::exception& ex)
      {
        why = e.sidecarFile.string() + ": " + ex.what();
        return Next::skipped;
      }
    }
    if(!loadImage(e.file, out, why))
      return Next::skipped;
    return Next::frame;
  }

  void rewind() override { pos_ = 0; }
  std::string describe() const override
  {
    return dir_.string() + " (" + std::to_string(entries_.size()) + " frames" + (fromList_ ? ", frames.jsonl" : "") + ")";
  }

private:
  void readList(const fs::path& list)
  {
    fromList_ = true;
    std::ifstream in(list);
    if(!in)
      throw SourceError(list.string() + ": cannot read");
    std::string line;
    int lineNo = 0;
    while(std::getline(in, line))
    {
      ++lineNo;
      if(line.find_first_not_of(" \t\r") == std::string::npos)
        continue;
      Entry e;
      const std::string at = list.string() + ":" + std::to_string(lineNo);
      e.file = at;
      e.group = "line " + std::to_string(lineNo);
      try
      {
        const json j = json::parse(line);
        if(!j.is_object() || !j.contains("file") || !j["file"].is_string())
          throw std::runtime_error("needs \"file\" (the image, relative to the folder)");
        const fs::path f = j["file"].get<std::string>();
        e.file = f.is_absolute() ? f : dir_ / f;
        e.sidecar = sidecarFrom(j);
        // the records of one instant (both cameras) share frame_id or utime
        if(j.contains("frame_id"))
          e.group = "frame_id " + j["frame_id"].dump();
        else if(e.sidecar->utime)
          e.group = "utime " + std::to_string(*e.sidecar->utime);
      }
      catch(const std::exception& ex)
      {
        e.error = at + ": " + ex.what();
      }
      entries_.push_back(std::move(e));
    }
    if(in.bad())
      throw SourceError(list.string() + ": read error");
  }

  void listFolder()
  {
    std::vector<fs::path> files;
    std::error_code ec;
    fs::directory_iterator it(dir_, ec), end;
    if(ec)
      throw SourceError(dir_.string() + ": cannot list the folder (" + ec.message() + ")");
    for(; it != end; it.increment(ec))
    {
      if(ec)
        throw SourceError(dir_.string() + ": cannot list the folder (" + ec.message() + ")");
      if(isImageFile(it->path()))
        files.push_back(it->path());
    }
    std::sort(files.begin(), files.end());
    for(const fs::path& f : files)
    {
      Entry e;
      e.file = f;
      e.group = f.filename().string();
      fs::path side = f;
      side.replace_extension(".json");
      if(fs::exists(side, ec))
        e.sidecarFile = side;
      entries_.push_back(std::move(e));
    }
  }

  fs::path dir_;
  bool fromList_ = false;
  std::vector<Entry> entries_;
  std::size_t pos_ = 0;
};

class VideoSource : public FrameSource
{
public:
  explicit VideoSource(const std::string& file) : file_(file)
  {
    std::error_code ec;
    if(!fs::is_regular_file(file, ec))
      throw SourceError(file + ": no such file");
    std::ifstream probe(file, std::ios::binary);
    if(!probe)
      throw SourceError(file + ": cannot read the file");
    open();
    cv::Mat first;
    if(!cap_.read(first) || first.empty())
      throw SourceError(file + ": not a readable video (no frame decodes)");
    open();
  }
  Next next(SourceFrame& out, std::string& why) override
  {
    cv::Mat img;
    bool ok;
    try
    {
      ok = cap_.read(img);
    }
    catch(const cv::Exception& e)
    {
      ok = false;
    }
    if(!ok || img.empty())
      return Next::end;
    out = SourceFrame{};
    out.name = file_ + " frame " + std::to_string(index_);
    out.group = std::to_string(index_++);
    if(img.type() != CV_8UC3 || img.cols < 2)
    {
      why = out.name + ": unexpected frame type";
      return Next::skipped;
    }
    out.bgr = evenWidth(img);
    return Next::frame;
  }
  void rewind() override { open(); }
  std::string describe() const override { return file_ + " (" + cap_.getBackendName() + ")"; }

private:
  void open()
  {
    index_ = 0;
    cap_.release();
    // FFmpeg, then OpenCV's own MJPEG reader: the file readers. Not CAP_ANY: that also probes the
    // camera backends (libdc1394 enumerates USB devices and leaks while doing so). The backends'
    // own complaints about a file they cannot read are not shown (the error below says it).
    const auto level = cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    for(int api : {int(cv::CAP_FFMPEG), int(cv::CAP_OPENCV_MJPEG)})
    {
      try
      {
        if(cap_.open(file_, api))
          break;
      }
      catch(const cv::Exception&)
      {
      }
    }
    cv::utils::logging::setLogLevel(level);
    if(!cap_.isOpened())
      throw SourceError(file_ + ": not a video OpenCV can open");
  }
  std::string file_;
  cv::VideoCapture cap_;
  int64_t index_ = 0;
};
} // namespace

Sidecar parseSidecar(const std::string& jsonText) { return sidecarFrom(json::parse(jsonText)); }

cv::Mat evenWidth(const cv::Mat& bgr)
{
  if(bgr.cols % 2 == 0)
    return bgr;
  return bgr(cv::Rect(0, 0, bgr.cols - 1, bgr.rows)).clone();
}

std::unique_ptr<FrameSource> openFolder(const std::string& dir) { return std::make_unique<FolderSource>(dir); }

std::unique_ptr<FrameSource> openVideo(const std::string& file)
{ return std::make_unique<VideoSource>(file); }
} // namespace eeball::camera
