// Bad poses and images: no candidates, no crash.
#include <cmath>
#include <limits>

#include "../common/Check.h"
#include "SyntheticScene.h"
#include "eeball/perception/CandidatePipeline.h"

using namespace eeball;

namespace
{
void badPoses()
{
  synthetic::Scene s;
  s.balls.push_back({Eigen::Vector3d(2.0, 0.0, 0.05), 0.05});
  const CameraInfo ci = synthetic::info();
  const Image img = synthetic::render(s, ci, synthetic::pose(0.5, 0.12));
  BallPrediction pred;  // invalid
  CandidatePipeline p;
  p.run(img, ci, synthetic::pose(0.5, 0.12), &pred);
  CHECK(!p.candidates.candidates.empty());  // sanity: the good pose finds the ball

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::pair<const char*, CameraMatrix>> poses;
  CameraMatrix m = synthetic::pose(0.5, 0.12);
  m.cameraToRobot.linear()(1, 2) = nan;
  poses.push_back({"NaN rotation", m});
  m = synthetic::pose(0.5, 0.12);
  m.cameraToRobot.translation().z() = nan;
  poses.push_back({"NaN height", m});
  m = synthetic::pose(0.5, 0.12);
  m.cameraToRobot.translation().x() = inf;
  poses.push_back({"infinite translation", m});
  poses.push_back({"looking at the sky", synthetic::pose(0.5, -1.0)});
  poses.push_back({"looking straight up", synthetic::pose(0.5, -M_PI / 2)});
  poses.push_back({"below the ground", synthetic::pose(-0.2, 0.3)});
  m = synthetic::pose(0.5, 0.12);
  m.valid = false;
  poses.push_back({"flagged invalid", m});
  m = synthetic::pose(0.5, 0.12);
  m.cameraToRobot.linear() = Eigen::Matrix3d::Zero();
  poses.push_back({"zero rotation", m});
  for(auto& [name, pose] : poses)
  {
    CandidatePipeline q;
    q.run(img, ci, pose, &pred);
    if(!q.candidates.candidates.empty())
      testing_support::fail(__FILE__, __LINE__, std::string(name) + ": expected no candidates");
    ++testing_support::checks();
    CHECK(q.ballPatches.patches.empty());
    // a valid prediction does not bring candidates back when the pose is unusable
    BallPrediction good;
    good.valid = true;
    good.x = 320;
    good.y = 400;
    q.run(img, ci, pose, &good);
    CHECK(q.candidates.candidates.empty());
  }
  // bad intrinsics and images
  CameraInfo bad = ci;
  bad.fx = nan;
  p.run(img, bad, synthetic::pose(0.5, 0.12), &pred);
  CHECK(p.candidates.candidates.empty());
  bad = ci;
  bad.width = 320;  // does not match the image
  p.run(img, bad, synthetic::pose(0.5, 0.12), &pred);
  CHECK(p.candidates.candidates.empty());
  Image empty;
  p.run(empty, ci, synthetic::pose(0.5, 0.12), &pred);
  CHECK(p.candidates.candidates.empty());
  Image invalid = img;
  invalid.valid = false;
  p.run(invalid, ci, synthetic::pose(0.5, 0.12), &pred);
  CHECK(p.candidates.candidates.empty());
  // a black and a white image: no field, no candidates
  for(uint8_t v : {uint8_t(0), uint8_t(255)})
  {
    const Image flat = synthetic::toImage(cv::Mat(480, 640, CV_8UC3, cv::Scalar(v, v, v)));
    p.run(flat, ci, synthetic::pose(0.5, 0.12), &pred);
    CHECK(!p.color.valid);
    CHECK(p.candidates.candidates.empty());
  }
}
} // namespace

int main(int argc, char** argv) { return testing_support::runCases(argc, argv, {{"bad_poses", badPoses}}); }
