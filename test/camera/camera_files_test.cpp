// The camera files (config/camera/*.toml) and the recorded sources (folder, video).
//   camera_files_test <case>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "../common/Check.h"
#include "eeball/camera/CameraConfig.h"
#include "eeball/camera/FrameSources.h"
#include "eeball/framework/Config.h"

namespace
{
namespace fs = std::filesystem;
using namespace eeball::camera;

fs::path tempDir(const std::string& name)
{
  const fs::path d = fs::temp_directory_path() / ("eeball_camera_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text)
{
  std::ofstream(p) << text;
}

cv::Mat testImage(int w, int h, int seed)
{
  cv::Mat m(h, w, CV_8UC3);
  for(int y = 0; y < h; ++y)
    for(int x = 0; x < w; ++x)
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(uchar((x + seed) & 0xff), uchar((y * 2) & 0xff), uchar(seed * 40));
  return m;
}

void testShippedFiles()
{
  for(const char* cam : {"top", "bottom"})
  {
    const CameraConfig c = loadCameraConfig(std::string(EEBALL_SOURCE_DIR) + "/config/camera/" + cam + ".toml");
    // NAO V6 opening angles 56.3 x 43.7 degrees at 640x480
    const Intrinsics nominal = fromOpeningAngles(640, 480, 56.3, 43.7);
    CHECK(c.intrinsics.width == 640 && c.intrinsics.height == 480);
    CHECK_NEAR(c.intrinsics.fx, nominal.fx, 1e-9);
    CHECK_NEAR(c.intrinsics.fy, nominal.fy, 1e-9);
    CHECK_NEAR(c.intrinsics.fx, 598.050, 1e-3);   // (640/2) / tan(28.15 deg)
    CHECK_NEAR(c.intrinsics.fy, 598.527, 1e-3);   // (480/2) / tan(21.85 deg)
    CHECK(c.intrinsics.cx == 320 && c.intrinsics.cy == 240);
    CHECK(c.device.width == 640 && c.device.height == 480 && c.device.fps == 30);
    CHECK(c.device.controls.empty());
  }
}

void testScaling()
{
  const Intrinsics i = fromOpeningAngles(640, 480, 56.3, 43.7);
  const Intrinsics big = i.scaledTo(1280, 960);
  CHECK_NEAR(big.fx, 2 * i.fx, 1e-9);
  CHECK_NEAR(big.fy, 2 * i.fy, 1e-9);
  CHECK(big.cx == 640 && big.cy == 480 && big.width == 1280);
  const Intrinsics small = i.scaledTo(320, 240);
  CHECK_NEAR(small.fx, i.fx / 2, 1e-9);
  CHECK(small.cx == 160 && small.cy == 120);
  // the same opening angle at every size
  CHECK_NEAR(std::atan(big.width / 2.0 / big.fx) * 2 * 180 / M_PI, 56.3, 1e-9);
}

void testConfigErrors()
{
  const fs::path d = tempDir("config");
  const std::string good = "[intrinsics]\nwidth = 640\nheight = 480\nfx = 600.0\nfy = 600.0\ncx = 320.0\ncy = 240.0\n";
  write(d / "ok.toml", good + "[device]\nwidth = 1280\nheight = 960\nfps = 15\n[controls]\ngain = 40\n"
                             "\"White Balance Temperature, Auto\" = false\nexposure_auto = 1\nbrightness = -3\n");
  const CameraConfig c = loadCameraConfig((d / "ok.toml").string());
  CHECK(c.device.width == 1280 && c.device.fps == 15);
  // the automatic modes first, then the rest by name; labels are normalized
  CHECK(c.device.controls.size() == 4);
  CHECK(c.device.controls[0].first == "exposure_auto" && c.device.controls[0].second == 1);
  CHECK(c.device.controls[1].first == "white_balance_temperature_auto" && c.device.controls[1].second == 0);
  CHECK(c.device.controls[2].first == "brightness" && c.device.controls[2].second == -3);
  CHECK(c.device.controls[3].first == "gain");

  write(d / "typo.toml", good + "[device]\nfsp = 30\n");
  CHECK_THROWS_WITH(loadCameraConfig((d / "typo.toml").string()), "typo.toml:9", "unknown setting device.fsp");
  write(d / "nofx.toml", "[intrinsics]\nwidth = 640\nheight = 480\nfy = 600.0\ncx = 320.0\ncy = 240.0\n");
  CHECK_THROWS_WITH(loadCameraConfig((d / "nofx.toml").string()), "missing intrinsics.fx");
  write(d / "cx.toml", "[intrinsics]\nwidth = 640\nheight = 480\nfx = 600.0\nfy = 600.0\ncx = 700.0\ncy = 240.0\n");
  CHECK_THROWS_WITH(loadCameraConfig((d / "cx.toml").string()), "cx.toml:6", "intrinsics.cx must be in [0, 640]");
  write(d / "ctl.toml", good + "[controls]\ngain = 1.5\n");
  CHECK_THROWS_WITH(loadCameraConfig((d / "ctl.toml").string()), "ctl.toml:9", "controls.gain must be an integer");
  write(d / "odd.toml", good + "[device]\nwidth = 641\n");
  CHECK_THROWS_WITH(loadCameraConfig((d / "odd.toml").string()), "device.width must be even");
  write(d / "syntax.toml", "[intrinsics\n");
  CHECK_THROWS_WITH(loadCameraConfig((d / "syntax.toml").string()), "syntax.toml");
  CHECK_THROWS_WITH(loadCameraConfig((d / "missing.toml").string()), "missing.toml");
  write(d / "extra.toml", good + "[lens]\nk1 = 0.1\n");
  CHECK_THROWS_WITH(loadCameraConfig((d / "extra.toml").string()), "unknown table or key 'lens'");
  fs::remove_all(d);
}

void testFolderSidecars()
{
  const fs::path d = tempDir("folder");
  cv::imwrite((d / "b_0001.png").string(), testImage(64, 48, 1));
  cv::imwrite((d / "a_0000.jpg").string(), testImage(64, 48, 0));
  cv::imwrite((d / "c_0002.png").string(), testImage(65, 48, 2));  // odd width: the last column is cut
  write((d / "d_0003.png").string(), "not a png");                  // unreadable: skipped
  write((d / "notes.txt").string(), "ignored");
  write((d / "b_0001.json").string(),
        R"({"camera": "bottom", "utime": 1767225600000000, "fx": 100, "fy": 101, "cx": 32, "cy": 24,
            "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "translation": [0, 0, 0.5]})");
  write((d / "c_0002.json").string(), R"({"rotation": [1, 0, 0], "translation": [0, 0, 0.5]})");  // broken
  auto src = openFolder(d.string());
  SourceFrame f;
  std::string why;
  CHECK(src->next(f, why) == FrameSource::Next::frame);
  CHECK(f.name.find("a_0000.jpg") != std::string::npos && f.bgr.cols == 64 && f.bgr.rows == 48);
  CHECK(!f.jpeg.empty() && f.jpeg[0] == 0xff);  // a JPEG file's bytes pass on as MJPEG
  CHECK(!f.sidecar.camera && !f.sidecar.hasPose && !f.sidecar.hasIntrinsics);
  CHECK(src->next(f, why) == FrameSource::Next::frame);
  CHECK(f.name.find("b_0001.png") != std::string::npos && f.jpeg.empty());
  CHECK(f.sidecar.camera && *f.sidecar.camera == 1 && f.sidecar.utime && *f.sidecar.utime == 1767225600000000);
  CHECK(f.sidecar.hasIntrinsics && f.sidecar.fx == 100 && f.sidecar.cy == 24);
  CHECK(f.sidecar.hasPose && f.sidecar.rotation[0] == 1 && f.sidecar.rotation[4] == 1 && f.sidecar.translation[2] == 0.5);
  CHECK(f.bgr.at<cv::Vec3b>(10, 5) == testImage(64, 48, 1).at<cv::Vec3b>(10, 5));  // PNG: exact pixels
  CHECK(src->next(f, why) == FrameSource::Next::skipped);
  CHECK(why.find("c_0002.json") != std::string::npos && why.find("rotation") != std::string::npos);
  CHECK(src->next(f, why) == FrameSource::Next::skipped);
  CHECK(why.find("d_0003.png") != std::string::npos && why.find("not a readable") != std::string::npos);
  CHECK(src->next(f, why) == FrameSource::Next::end);
  src->rewind();
  CHECK(src->next(f, why) == FrameSource::Next::frame && f.name.find("a_0000.jpg") != std::string::npos);

  fs::remove(d / "c_0002.json");
  auto again = openFolder(d.string());
  again->next(f, why);
  again->next(f, why);
  CHECK(again->next(f, why) == FrameSource::Next::frame && f.bgr.cols == 64);  // 65 -> 64

  CHECK_THROWS_WITH(openFolder((d / "nothing").string()), "not a readable folder");
  const fs::path empty = tempDir("empty");
  CHECK_THROWS_WITH(openFolder(empty.string()), "no frames");
  fs::remove_all(d);
  fs::remove_all(empty);
}

void testFramesJsonl()
{
  const fs::path d = tempDir("jsonl");
  fs::create_directories(d / "images");
  cv::imwrite((d / "images/000000_top.png").string(), testImage(64, 48, 0));
  cv::imwrite((d / "images/000000_bottom.png").string(), testImage(32, 24, 1));
  cv::imwrite((d / "images/000001_top.png").string(), testImage(64, 48, 2));
  write(d / "frames.jsonl",
        R"({"file": "images/000000_top.png", "frame_id": 0, "utime": 5, "camera": 0, "fx": 60, "fy": 60, "cx": 32, "cy": 24, "rotation": [1,0,0,0,1,0,0,0,1], "translation": [0,0,0.5], "ground_truth": {"x": 1}})"
        "\n"
        R"({"file": "images/000000_bottom.png", "frame_id": 0, "utime": 5, "camera": 1})"
        "\n"
        "{not json\n"
        "\n"
        R"({"file": "images/missing.png", "frame_id": 1, "camera": 0})"
        "\n"
        R"({"file": "images/000001_top.png", "frame_id": 1, "camera": 0, "robot_state": {"joints": {"HeadPitch": 0.3}, "imu": {"pitch": 0.1}, "support": "left"}})"
        "\n");
  auto src = openFolder(d.string());
  SourceFrame f;
  std::string why;
  CHECK(src->next(f, why) == FrameSource::Next::frame);
  CHECK(f.sidecar.camera == 0 && f.sidecar.hasPose && f.sidecar.hasIntrinsics && f.group == "frame_id 0");
  CHECK(src->next(f, why) == FrameSource::Next::frame);
  CHECK(f.sidecar.camera == 1 && f.bgr.cols == 32 && !f.sidecar.hasPose && f.group == "frame_id 0");
  CHECK(src->next(f, why) == FrameSource::Next::skipped && why.find("frames.jsonl:3") != std::string::npos);
  CHECK(src->next(f, why) == FrameSource::Next::skipped && why.find("missing.png") != std::string::npos);
  CHECK(src->next(f, why) == FrameSource::Next::frame);
  CHECK(f.group == "frame_id 1" && f.sidecar.robotState);
  CHECK_NEAR(f.sidecar.robotState->joints[eeball::kinematics::headPitch], 0.3, 1e-12);
  CHECK_NEAR(f.sidecar.robotState->torsoPitch, 0.1, 1e-12);
  CHECK(f.sidecar.robotState->support == eeball::kinematics::Support::left);
  CHECK(src->next(f, why) == FrameSource::Next::end);

  CHECK_THROWS_WITH(parseSidecar(R"({"fx": 1})"), "all of fx, fy, cx, cy");
  CHECK_THROWS_WITH(parseSidecar(R"({"rotation": [1,2,3,4,5,6,7,8,9]})"), "both rotation and translation");
  CHECK_THROWS_WITH(parseSidecar(R"({"camera": 3})"), "camera must be");
  CHECK_THROWS_WITH(parseSidecar(R"({"robot_state": {"joints": {"Knee": 1}}})"), "unknown joint \"Knee\"");
  fs::remove_all(d);
}

void testVideo()
{
  const fs::path d = tempDir("video");
  const fs::path file = d / "clip.avi";
  {
    cv::VideoWriter w(file.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30, cv::Size(64, 48));
    CHECK(w.isOpened());
    for(int i = 0; i < 5; ++i)
      w.write(testImage(64, 48, i));
  }
  auto src = openVideo(file.string());
  SourceFrame f;
  std::string why;
  int n = 0;
  while(src->next(f, why) == FrameSource::Next::frame)
  {
    CHECK(f.bgr.cols == 64 && f.bgr.rows == 48 && f.group == std::to_string(n));
    ++n;
  }
  CHECK(n == 5);
  src->rewind();
  CHECK(src->next(f, why) == FrameSource::Next::frame && f.group == "0");

  write(d / "junk.avi", "RIFF but not really a video file at all");
  CHECK_THROWS_WITH(openVideo((d / "junk.avi").string()), "junk.avi");
  CHECK_THROWS_WITH(openVideo((d / "none.avi").string()), "no such file");
  fs::remove_all(d);
}
} // namespace

int main(int argc, char** argv)
{
  const testing_support::Cases cases = {
      {"shipped_files", testShippedFiles}, {"scaling", testScaling},   {"config_errors", testConfigErrors},
      {"folder_sidecars", testFolderSidecars}, {"frames_jsonl", testFramesJsonl}, {"video", testVideo}};
  return testing_support::runCases(argc, argv, cases);
}
