// eeball.native: images as the robot holds them (YUYV), the patch extractor and the candidate stage
// (the perception process's candidate modules through the framework, as extract_candidates runs them).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "Arrays.h"
#include "Bindings.h"
#include "Json.h"
#include "eeball/framework/Config.h"
#include "eeball/framework/ModuleManager.h"
#include "eeball/image/Nv12Conversion.h"
#include "eeball/image/YuyvConversion.h"
#include "eeball/perception/PatchExtractor.h"
#include "eeball/perception/tools/SimFrames.h"
#include "eeball/representations/BallCandidates.h"
#include "eeball/representations/BallPatches.h"
#include "eeball/representations/BallPrediction.h"
#include "eeball/representations/CameraInfo.h"
#include "eeball/representations/CameraMatrix.h"
#include "eeball/representations/FieldBoundary.h"
#include "eeball/representations/FieldColor.h"
#include "eeball/representations/FrameTiming.h"
#include "eeball/representations/Image.h"

namespace eeball::python
{
using namespace pybind11::literals;

namespace
{
constexpr py::ssize_t kSide = BallPatch::side;
constexpr std::size_t kPatchBytes = BallPatch::side * BallPatch::side * BallPatch::channels;

/// An image as the perception modules hold it (packed YUYV or NV12, owned).
struct NativeImage
{
  Image image;
  cv::Mat storage;  ///< the bytes an NV12 image's planes point into (loadFrame)
};

NativeImage fromBgr(const py::handle& obj)
{
  const auto bgr = uint8Array(obj, "bgr");
  requireShape(bgr, {-1, -1, 3}, "bgr", "(H, W, 3)");
  if(bgr.shape(1) % 2 != 0 || bgr.shape(0) == 0 || bgr.shape(1) == 0)
    throw py::value_error("bgr: the width must be even and the image not empty (YUYV holds pixel pairs), got " +
                          shapeText(bgr));
  const cv::Mat view(static_cast<int>(bgr.shape(0)), static_cast<int>(bgr.shape(1)), CV_8UC3,
                     const_cast<std::uint8_t*>(bgr.data()));
  NativeImage out;
  eeball::bgrToYuyv(view, out.image.yuyv);
  out.image.valid = true;
  return out;
}

NativeImage fromYuyv(const py::handle& obj)
{
  const auto yuyv = uint8Array(obj, "yuyv");
  requireShape(yuyv, {-1, -1, 2}, "yuyv", "(H, W, 2)");
  if(yuyv.shape(1) % 2 != 0 || yuyv.shape(0) == 0)
    throw py::value_error("yuyv: the width must be even and the image not empty, got " + shapeText(yuyv));
  NativeImage out;
  cv::Mat(static_cast<int>(yuyv.shape(0)), static_cast<int>(yuyv.shape(1)), CV_8UC2,
          const_cast<std::uint8_t*>(yuyv.data())).copyTo(out.image.yuyv);
  out.image.valid = true;
  return out;
}

NativeImage fromNv12(const py::handle& yObj, const py::handle& uvObj)
{
  const auto y = uint8Array(yObj, "y");
  const auto uv = uint8Array(uvObj, "uv");
  requireShape(y, {-1, -1}, "y", "(H, W)");
  if(y.shape(0) % 2 != 0 || y.shape(1) % 2 != 0 || y.shape(0) == 0)
    throw py::value_error("y: NV12 needs an even width and height, got " + shapeText(y));
  requireShape(uv, {y.shape(0) / 2, y.shape(1) / 2, 2}, "uv", "(H / 2, W / 2, 2)");
  cv::Mat yPlane, uvPlane;
  cv::Mat(static_cast<int>(y.shape(0)), static_cast<int>(y.shape(1)), CV_8UC1, const_cast<std::uint8_t*>(y.data()))
      .copyTo(yPlane);
  cv::Mat(static_cast<int>(uv.shape(0)), static_cast<int>(uv.shape(1)), CV_8UC2, const_cast<std::uint8_t*>(uv.data()))
      .copyTo(uvPlane);
  NativeImage out;
  out.image.setNv12(yPlane, uvPlane);
  out.image.valid = true;
  return out;
}

/// The image file as the C++ tools read it (cv::imread, BGR, then YUYV).
NativeImage readImage(const std::string& path)
{
  const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if(bgr.empty())
    throw py::value_error("cannot read the image " + path);
  if(bgr.cols % 2 != 0)
    throw py::value_error("image " + path + ": odd width " + std::to_string(bgr.cols) + " (YUYV holds pixel pairs)");
  NativeImage out;
  eeball::bgrToYuyv(bgr, out.image.yuyv);
  out.image.valid = true;
  return out;
}

/// A frames.jsonl record's image as the C++ tools load it (tools::loadFrame: an image file as YUYV,
/// a raw NV12 file of "pixel_format": "nv12" as NV12).
NativeImage loadRecordImage(const py::dict& record)
{
  const eeball::tools::SimFrame f = eeball::tools::frameFromRecord(toJson(record), "");
  NativeImage out;
  CameraInfo info;
  CameraMatrix matrix;
  std::string why;
  if(!eeball::tools::loadFrame(f, out.storage, out.image, info, matrix, why))
    throw py::value_error("cannot load the image " + f.file + " (" + why + ")");
  if(out.image.isNv12())
    return out;
  out.storage.release();  // a YUYV image owns its pixels; the decoded BGR is not needed
  return out;
}

py::array_t<std::uint8_t> matArray(const cv::Mat& m, int channels)
{
  py::array_t<std::uint8_t> out({py::ssize_t(m.rows), py::ssize_t(m.cols), py::ssize_t(channels)});
  for(int r = 0; r < m.rows; ++r)
    std::memcpy(out.mutable_data(r), m.ptr(r), std::size_t(m.cols) * channels);
  return out;
}

py::array_t<std::uint8_t> patchesArray(std::size_t n)
{
  return py::array_t<std::uint8_t>({py::ssize_t(n), kSide, kSide, py::ssize_t(3)});
}

int integral(double v, const char* what)
{
  if(!std::isfinite(v) || v != std::floor(v) || std::fabs(v) > 1e7)
    throw py::value_error(std::string(what) + ": box values must be whole pixels, got " + std::to_string(v));
  return static_cast<int>(v);
}

PatchExtractor makeExtractor(float patchScale, int minBoxSize, int fillValue)
{
  // the ranges of PatchParams::visit (a config file gets the same checks)
  if(!(patchScale >= 0.5f && patchScale <= 5.f))
    throw py::value_error("patch_scale must be in [0.5, 5], got " + std::to_string(patchScale));
  if(minBoxSize < 2 || minBoxSize > 1000)
    throw py::value_error("min_box_size must be in [2, 1000], got " + std::to_string(minBoxSize));
  if(fillValue < 0 || fillValue > 255)
    throw py::value_error("fill_value must be in [0, 255], got " + std::to_string(fillValue));
  PatchExtractor e;
  e.params.patchScale = patchScale;
  e.params.minBoxSize = minBoxSize;
  e.params.fillValue = fillValue;
  return e;
}

/// (K, 3) candidates [x, y, radius] -> (K, 3) int boxes [x0, y0, side] (PatchExtractor::boxes).
py::array_t<int> boxesOf(const PatchExtractor& e, const py::handle& obj)
{
  const auto c = doubleArray(obj, "candidates");
  requireShape(c, {-1, 3}, "candidates", "(K, 3): x, y, radius");
  BallCandidates cands;
  for(py::ssize_t i = 0; i < c.shape(0); ++i)
  {
    BallCandidate bc;
    bc.x = static_cast<float>(c.at(i, 0));
    bc.y = static_cast<float>(c.at(i, 1));
    bc.radius = static_cast<float>(c.at(i, 2));
    cands.candidates.push_back(bc);
  }
  BallPatches patches;
  e.boxes(cands, patches);
  py::array_t<int> out({c.shape(0), py::ssize_t(3)});
  for(py::ssize_t i = 0; i < c.shape(0); ++i)
  {
    const BallPatch& p = patches.patches[static_cast<std::size_t>(i)];
    out.mutable_at(i, 0) = static_cast<int>(p.originX);
    out.mutable_at(i, 1) = static_cast<int>(p.originY);
    out.mutable_at(i, 2) = static_cast<int>(p.size);
  }
  return out;
}

/// The patches of (K, 3) boxes [x0, y0, side] in px (PatchExtractor::extractBox).
py::array_t<std::uint8_t> cutBoxes(PatchExtractor& e, const NativeImage& img, const py::handle& obj)
{
  const auto b = doubleArray(obj, "boxes");
  requireShape(b, {-1, 3}, "boxes", "(K, 3): x0, y0, side");
  std::vector<int> boxes(static_cast<std::size_t>(b.size()));
  for(py::ssize_t i = 0; i < b.shape(0); ++i)
  {
    for(int k = 0; k < 3; ++k)
      boxes[std::size_t(i) * 3 + k] = integral(b.at(i, k), "boxes");
    if(boxes[std::size_t(i) * 3 + 2] < 1 || boxes[std::size_t(i) * 3 + 2] > 4096)
      throw py::value_error("boxes: side must be in [1, 4096], got " + std::to_string(boxes[std::size_t(i) * 3 + 2]));
  }
  auto out = patchesArray(static_cast<std::size_t>(b.shape(0)));
  std::uint8_t* dst = out.mutable_data();
  {
    py::gil_scoped_release release;
    BallPatch patch;
    for(std::size_t i = 0; i < boxes.size() / 3; ++i)
    {
      e.extractBox(img.image, boxes[3 * i], boxes[3 * i + 1], boxes[3 * i + 2], patch);
      std::memcpy(dst + i * kPatchBytes, patch.data(), kPatchBytes);
    }
  }
  return out;
}

/// The candidate modules of the perception process (FieldColorProvider, ScanLinesProvider,
/// FieldBoundaryProvider, BallCandidateProvider, BallPatchProvider) through the framework's
/// ModuleManager, on one image at a time: the graph extract_candidates runs.
class CandidateStage
{
public:
  explicit CandidateStage(const std::optional<std::string>& configFile)
  {
    static const char* modules[][2] = {{"FieldColor", "FieldColorProvider"},
                                       {"ScanLines", "ScanLinesProvider"},
                                       {"FieldBoundary", "FieldBoundaryProvider"},
                                       {"BallCandidates", "BallCandidateProvider"},
                                       {"BallPatches", "BallPatchProvider"}};
    toml::table config, providers, params;
    for(auto& m : modules)
      providers.insert(m[0], m[1]);
    config.insert("providers", providers);
    std::string name = "eeball.native.CandidateStage (built-in graph)";
    if(configFile)
    {
      toml::table file = eeball::framework::parseConfigFile(*configFile);
      if(const toml::table* p = file["parameters"].as_table())
        for(auto& m : modules)
          if(const toml::table* own = (*p)[m[1]].as_table())
            params.insert(m[1], *own);
      name = *configFile;
    }
    // every patch is returned: cut them all in the patch module (timed there), not lazily
    toml::table* patchParams = params.get_as<toml::table>("BallPatchProvider");
    if(!patchParams)
      patchParams = params.insert("BallPatchProvider", toml::table{}).first->second.as_table();
    patchParams->insert_or_assign("lazy", false);
    config.insert("parameters", params);
    manager_ = std::make_unique<eeball::framework::ModuleManager>(
        name, config, std::set<std::string>{"Image", "CameraInfo", "CameraMatrix", "BallPrediction"});
    auto& bb = manager_->blackboard();
    image_ = &bb.get<Image>("Image");
    info_ = &bb.get<CameraInfo>("CameraInfo");
    matrix_ = &bb.get<CameraMatrix>("CameraMatrix");
    bb.get<BallPrediction>("BallPrediction").valid = false;
    candidates_ = &bb.get<BallCandidates>("BallCandidates");
    patches_ = &bb.get<BallPatches>("BallPatches");
    fieldColor_ = &bb.get<FieldColor>("FieldColor");
    boundary_ = &bb.get<FieldBoundary>("FieldBoundary");
  }

  /// frame: the camera fields of a frames.jsonl record (fx, fy, cx, cy, rotation, translation,
  /// camera, frame_id, utime), read by the tools' reader (a missing or non-finite one: no pose).
  py::dict run(const NativeImage& img, const py::dict& frame, int repeat)
  {
    if(repeat < 1)
      throw py::value_error("repeat must be >= 1, got " + std::to_string(repeat));
    const eeball::tools::SimFrame f = eeball::tools::frameFromRecord(toJson(frame), "");  // the tools' reader
    if(img.image.isNv12())  // shared pixels, read only by the modules
      image_->setNv12(img.image.nv12Y, img.image.nv12UV);
    else
      image_->setYuyv(img.image.yuyv);
    eeball::tools::fillCamera(f, img.image.width(), img.image.height(), *image_, *info_, *matrix_);

    const FrameTiming& timing = manager_->timing();
    std::vector<std::vector<double>> runs;
    {
      py::gil_scoped_release release;
      cv::setNumThreads(1);  // one thread, as on the robot (and as extract_candidates runs)
      runs.resize(timing.moduleMicros.size());
      for(int k = 0; k < repeat; ++k)
      {
        manager_->runFrame();
        runs.resize(timing.moduleMicros.size());
        for(std::size_t m = 0; m < runs.size(); ++m)
          runs[m].push_back(timing.moduleMicros[m]);
      }
    }
    // every module's median run of the `repeat` (lower middle for an even count), never the fastest
    py::dict timingUs;
    double stage = 0, patchUs = 0;
    for(std::size_t m = 0; m < runs.size(); ++m)
    {
      std::sort(runs[m].begin(), runs[m].end());
      const double med = runs[m][(runs[m].size() - 1) / 2];
      timingUs[py::str(timing.moduleNames[m])] = med;
      (timing.moduleNames[m] == "BallPatchProvider" ? patchUs : stage) += med;
    }
    timingUs["candidates"] = stage;
    timingUs["patches"] = patchUs;
    timingUs["total"] = stage + patchUs;

    const std::size_t n = candidates_->candidates.size();
    py::list cands;
    auto patches = patchesArray(n);
    for(std::size_t i = 0; i < n; ++i)
    {
      const BallCandidate& c = candidates_->candidates[i];
      const BallPatch& p = patches_->pixels(i);
      cands.append(py::dict("x"_a = c.x, "y"_a = c.y, "radius"_a = c.radius, "score"_a = c.score,
                            "source"_a = sourceName(c.source),
                            "box"_a = py::make_tuple(p.originX, p.originY, p.size)));
      std::memcpy(patches.mutable_data() + i * kPatchBytes, p.data(), kPatchBytes);
    }
    return py::dict("frame_id"_a = f.frameId, "utime"_a = f.utime, "camera"_a = f.camera,
                    "width"_a = image_->width(), "height"_a = image_->height(),
                    "pose_valid"_a = info_->valid && matrix_->valid,
                    "field_color"_a = py::dict("valid"_a = fieldColor_->valid, "y"_a = fieldColor_->y,
                                               "u"_a = fieldColor_->u, "v"_a = fieldColor_->v,
                                               "support"_a = fieldColor_->support),
                    "field_boundary_valid"_a = boundary_->valid, "raw_count"_a = candidates_->rawCount,
                    "timing_us"_a = timingUs, "candidates"_a = cands, "patches"_a = patches);
  }

  std::string describe() const { return manager_->describe(); }

private:
  std::unique_ptr<eeball::framework::ModuleManager> manager_;
  Image* image_ = nullptr;
  CameraInfo* info_ = nullptr;
  CameraMatrix* matrix_ = nullptr;
  const BallCandidates* candidates_ = nullptr;
  const BallPatches* patches_ = nullptr;
  const FieldColor* fieldColor_ = nullptr;
  const FieldBoundary* boundary_ = nullptr;
};
} // namespace

void bindPerception(py::module_& m)
{
  py::class_<NativeImage>(m, "Image", "A camera image as the perception modules hold it: packed YUYV 4:2:2 or NV12 4:2:0.")
      .def_static("from_bgr", &fromBgr, "bgr"_a,
                  "uint8 (H, W, 3) BGR, W even (as cv2.imread gives it) -> YUYV (full-range BT.601, the chroma "
                  "of each pixel pair averaged: image/YuyvConversion)")
      .def_static("from_yuyv", &fromYuyv, "yuyv"_a, "uint8 (H, W, 2) packed YUYV (Y0 U Y1 V per pixel pair)")
      .def_static("from_nv12", &fromNv12, "y"_a, "uv"_a,
                  "uint8 planes: y (H, W), uv (H / 2, W / 2, 2) interleaved U V (the Booster K1's layout)")
      .def_static("read", &readImage, "path"_a, "An image file read as the C++ tools read it (cv::imread)")
      .def_static("load", &loadRecordImage, "record"_a,
                  "The image of a frames.jsonl record (its file; a raw NV12 file where \"pixel_format\" is \"nv12\", "
                  "with width and height) as extract_candidates and run_perception load it")
      .def_property_readonly("layout", [](const NativeImage& i) { return i.image.isNv12() ? "nv12" : "yuyv"; })
      .def_property_readonly("width", [](const NativeImage& i) { return i.image.width(); })
      .def_property_readonly("height", [](const NativeImage& i) { return i.image.height(); })
      .def_property_readonly("yuyv", [](const NativeImage& i) {
             if(!i.image.isNv12())
               return matArray(i.image.yuyv, 2);
             cv::Mat packed;
             eeball::nv12ToYuyv(eeball::Nv12Planes{i.image.nv12Y, i.image.nv12UV}, packed);
             return matArray(packed, 2);
           }, "a copy of the pixels as YUYV, uint8 (H, W, 2) (an NV12 image converted)")
      .def("rgb", [](const NativeImage& i) {
             cv::Mat rgb;
             if(i.image.isNv12())
               eeball::nv12ToRgb(eeball::Nv12Planes{i.image.nv12Y, i.image.nv12UV}, rgb);
             else
               eeball::yuyvToRgb(i.image.yuyv, rgb);
             return matArray(rgb, 3);
           }, "The RGB the modules see (yuyvToRgb / nv12ToRgb), uint8 (H, W, 3)");

  py::class_<PatchExtractor>(m, "PatchExtractor",
                             "Square boxes around candidates, cut and resampled to 32x32 RGB patches "
                             "(perception/PatchExtractor: the robot's patches, bit for bit).")
      .def(py::init(&makeExtractor), "patch_scale"_a = PatchParams{}.patchScale,
           "min_box_size"_a = PatchParams{}.minBoxSize, "fill_value"_a = PatchParams{}.fillValue)
      .def_property_readonly("patch_scale", [](const PatchExtractor& e) { return e.params.patchScale; })
      .def_property_readonly("min_box_size", [](const PatchExtractor& e) { return e.params.minBoxSize; })
      .def_property_readonly("fill_value", [](const PatchExtractor& e) { return e.params.fillValue; })
      .def("boxes", &boxesOf, "candidates"_a,
           "(K, 3) [x, y, radius] (px) -> (K, 3) int boxes [x0, y0, side]: side = round(2 patch_scale radius) "
           "(>= min_box_size), origin = round(centre - side / 2)")
      .def("box", [](const PatchExtractor& e, double x, double y, double radius) {
             py::array_t<double> c({py::ssize_t(1), py::ssize_t(3)});
             c.mutable_at(0, 0) = x;
             c.mutable_at(0, 1) = y;
             c.mutable_at(0, 2) = radius;
             const auto b = boxesOf(e, c);
             return py::make_tuple(b.at(0, 0), b.at(0, 1), b.at(0, 2));
           }, "x"_a, "y"_a, "radius"_a, "One candidate's box (x0, y0, side)")
      .def("cut", &cutBoxes, "image"_a, "boxes"_a,
           "The patches of (K, 3) boxes [x0, y0, side] (whole px) of an Image: uint8 (K, 32, 32, 3) RGB; "
           "pixels outside the image are (fill_value, 128, 128) in YCbCr");

  py::class_<CandidateStage>(m, "CandidateStage",
                             "The perception process's candidate modules (field colour, scan lines, field "
                             "boundary, ball candidates, patches) on one image with its camera matrix.")
      .def(py::init<const std::optional<std::string>&>(), "config"_a = py::none(),
           "config: a TOML file whose [parameters.<Module>] of these modules apply (default: the modules' "
           "defaults); a bad file raises with the file and line")
      .def("run", &CandidateStage::run, "image"_a, "frame"_a, "repeat"_a = 1,
           "One image and its frame record (fx, fy, cx, cy, rotation[9] camera-to-robot row-major, "
           "translation[3], camera 0 top / 1 bottom, frame_id, utime) -> dict: candidates (x, y, radius, score, "
           "source, box), patches uint8 (N, 32, 32, 3), pose_valid, field_color, field_boundary_valid, raw_count, "
           "timing_us (each module's median of `repeat` runs)")
      .def("describe", &CandidateStage::describe, "The module graph, its order and parameters");
}
} // namespace eeball::python
