#include "eeball/perception/EarlyExitBallDetector.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

#include <opencv2/core.hpp>

#include "eeball/framework/DataPaths.h"
#include "eeball/perception/geometry/CameraGeometry.h"

std::shared_ptr<const eeball::cnn::BallNetwork> EarlyExitBallDetector::sharedNetwork(const std::string& stage1,
                                                                              const std::string& stage2,
                                                                              const std::string& levelName)
{
  eeball::cnn::Level lv = eeball::cnn::bestAvailableLevel();
  if(levelName != "auto")
  {
    if(!eeball::cnn::levelFromName(levelName, lv))
      throw std::invalid_argument("EarlyExitBallDetector.level: unknown level '" + levelName +
                                  "' (expected auto, scalar, sse42, avx2 or neon)");
    if(!eeball::cnn::levelSupported(lv))
      throw std::invalid_argument("EarlyExitBallDetector.level: '" + levelName +
                                  "' is not available in this build on this CPU (best: " +
                                  eeball::cnn::levelName(eeball::cnn::bestAvailableLevel()) + ")");
  }
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const eeball::cnn::BallNetwork>> cache;
  const std::string key = stage1 + "|" + stage2 + "|" + eeball::cnn::levelName(lv);
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[key];
  if(!slot)
    slot = std::make_shared<const eeball::cnn::BallNetwork>(eeball::cnn::BallNetwork::load(stage1, stage2, lv));
  return slot;
}

void EarlyExitBallDetector::init()
{
  // relative model paths are taken from the data root, not the current directory
  network_ = sharedNetwork(eeball::framework::dataPath(stage1Model), eeball::framework::dataPath(stage2Model), level);
  accept_ = acceptThreshold >= 0 ? static_cast<float>(acceptThreshold) : network_->acceptThreshold();
  exit_ = exitThreshold >= 0 ? static_cast<float>(exitThreshold) : network_->exitThreshold();
  mirrorGate_ = static_cast<float>(mirrorGate);
  mirrorAccept_ = mirrorAcceptThreshold >= 0 ? static_cast<float>(mirrorAcceptThreshold) : accept_;
  predictionAccept_ = static_cast<float>(predictionAcceptThreshold);
}

void EarlyExitBallDetector::update(BallPercept& percept)
{
  using Decision = BallCandidateDecision::Decision;
  percept = BallPercept{};
  percept.utime = theImage.utime;
  percept.frameId = theImage.frameId;
  percept.camera = theImage.camera;
  const auto& candidates = theBallCandidates.candidates;
  const BallPatches& patches = theBallPatches;
  decisions_.decisions.assign(candidates.size(), BallCandidateDecision{});

  eeball::geometry::CameraModel camera;
  if(!theImage.valid || !camera.set(theCameraInfo, theCameraMatrix))
  {
    percept.status = BallPercept::Status::invalidFrame;
    return;
  }
  percept.candidates = static_cast<int>(candidates.size());
  percept.status = candidates.empty() ? BallPercept::Status::noCandidates : BallPercept::Status::allRejected;
  const std::size_t n = std::min(candidates.size(), patches.size());
  // Stage 1 runs on batches of candidates (1, 2, 4, ... up to maxBatch: the first candidates are the likeliest
  // balls, so little is spent behind an early accept), stage 2 in candidate order until the first ball.
  // The decisions are those of one candidate at a time: the batched path computes the same numbers.
  const int maxBatch = useEarlyExit ? std::clamp(stage1Batch, 1, batch_.capacity()) : 1;
  // inside a confirmed prediction: a lower threshold, as far as its weight goes
  const BallPrediction& pred = theBallPrediction;
  const bool lowering = pred.valid && pred.weight > 0.f && predictionAccept_ >= 0.f && std::isfinite(pred.gate);
  const float gate = predictionGateRadii > 0 && pred.radius > 0.f
                         ? std::min(pred.gate, static_cast<float>(predictionGateRadii) * pred.radius)
                         : pred.gate;
  auto insideGate = [&](float x, float y) {
    const float dx = x - pred.x, dy = y - pred.y;
    return lowering && dx * dx + dy * dy <= gate * gate;
  };
  std::size_t next = 0;
  for(int size = 1; next < n; size = std::min(2 * size, maxBatch))
  {
    const int m = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(size), n - next));
    if(useEarlyExit)
    {
      for(int k = 0; k < m; ++k)
        batchPatches_[k] = patches.pixels(next + k).data();
      network_->stage1Batch(batchPatches_.data(), m, batch_, scratch_);
    }
    for(int k = 0; k < m; ++k)
    {
      const std::size_t i = next + k;
      const BallPatch& patch = patches.patches[i];
      BallCandidateDecision& d = decisions_.decisions[i];
      ++percept.candidatesTried;
      eeball::cnn::Result r;
      if(useEarlyExit)
      {
        d.exitConfidence = batch_.exitConfidence(k);
        const bool keep = predictionSkipsExit && insideGate(candidates[i].x, candidates[i].y);
        if(!(d.exitConfidence >= exit_) && !keep)  // a NaN exit confidence exits too
        {
          d.decision = Decision::earlyExit;
          ++percept.earlyExits;
          continue;
        }
        r = network_->stage2(batch_, k, scratch_);
      }
      else
        r = network_->full(patches.pixels(i).data(), scratch_);
      // with mirrorCheck: the mean with the mirror image's confidence, from the gate on (below it, or
      // NaN, the candidate is rejected)
      float score = r.confidence;
      const bool looked = mirrorCheck && r.confidence >= mirrorGate_;
      if(looked)
      {
        constexpr int side = BallPatch::side;
        cv::flip(cv::Mat(side, side, CV_8UC3, const_cast<uint8_t*>(patches.pixels(i).data())),
                 cv::Mat(side, side, CV_8UC3, mirrored_.data()), 1);  // columns reversed
        // full() is stage 1's features + stage 2 bit for bit (without the exit head, not needed here), so
        // this is the number either path of the patch would give the mirror image
        score = 0.5f * (r.confidence + network_->full(mirrored_.data(), scratch_).confidence);
      }
      const float plain = mirrorCheck ? mirrorAccept_ : accept_;
      d.confidence = score;
      d.ballX = patch.toImageX(r.x);
      d.ballY = patch.toImageY(r.y);
      percept.confidence = std::max(percept.confidence, score);
      d.decision = Decision::rejected;
      float accept = plain;
      if(predictionAccept_ < plain && insideGate(candidates[i].x, candidates[i].y) && insideGate(d.ballX, d.ballY))
        accept = plain - pred.weight * (plain - predictionAccept_);
      if(!(score >= accept) || (mirrorCheck && !looked))  // also rejects a NaN confidence
        continue;
      // A ball must lie on the ground in front of the camera: above the horizon it cannot be one.
      const auto onGround = camera.imageToPlane(d.ballX, d.ballY, ballRadius);
      if(!onGround)
        continue;
      const auto radius = camera.sphereRadiusInImage(*onGround, ballRadius);
      d.decision = Decision::accepted;
      percept.seen = true;
      percept.byPrediction = !(score >= plain);
      percept.status = BallPercept::Status::seen;
      percept.confidence = score;
      percept.positionInImage = {d.ballX, d.ballY};
      percept.radiusInImage = radius ? static_cast<float>(*radius) : candidates[i].radius;
      percept.positionOnField = onGround->head<2>();
      return;  // one ball per frame
    }
    next += static_cast<std::size_t>(m);
  }
}

void EarlyExitBallDetector::update(BallCandidateDecisions& decisions)
{
  std::swap(decisions.decisions, decisions_.decisions);
}

MAKE_MODULE(EarlyExitBallDetector)
