// The perception process: camera images (and the robot states for their camera pose) in over
// LCM, the module graph per frame (one blackboard per camera), ball percepts and timing out.
// The localization process's ball model (BALL_MODEL) comes back in, so that the graph can put the
// predicted ball first (BallPredictionProvider); the process notes which of its own accepts did not
// need the prediction (BallEvidence), the only ones that confirm a model.
//
//   build/bin/perception [--config config/perception.modules.toml] [--url URL]
//                        [--print-graph] [--max-frames N] [--realtime-priority P]
//
// Exits 2 with one message naming the file and line when the configuration or a
// model file is unusable, before subscribing to anything. SIGINT/SIGTERM stop it.
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <charconv>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <lcm/lcm-cpp.hpp>
#include <malloc.h>
#include <opencv2/core.hpp>

#include "eeball/framework/ModuleManager.h"
#include "eeball/framework/Stopwatch.h"
#include "eeball/infrastructure/FrameQueue.h"
#include "eeball/infrastructure/MessageConversion.h"
#include "eeball/infrastructure/RawSubscription.h"
#include "eeball/infrastructure/RobotStateReceiver.h"
#include "eeball/infrastructure/PerceptionCounters.h"
#include "eeball/infrastructure/TimingPublisher.h"
#include "eeball/processes/ProcessConfig.h"
#include "eeball/processes/ProcessMain.h"
#include "eeball/representations/BallCandidateDecisions.h"
#include "eeball/representations/BallCandidates.h"
#include "eeball/representations/BallPatches.h"
#include "eeball/representations/BallPercept.h"
#include "eeball/representations/CameraMatrix.h"
#include "eeball/representations/ImageStatus.h"
#include "eeball/representations/IncomingBallModel.h"
#include "eeball/representations/IncomingImage.h"
#include "eeball/representations/RobotStates.h"

namespace
{
/// One camera's module graph on its own blackboard.
struct CameraPipeline
{
  std::unique_ptr<eeball::framework::ModuleManager> modules;
  IncomingImage* incoming = nullptr;
  RobotStates* robotStates = nullptr;            ///< the recent ROBOT_STATEs, copied in before each frame
  IncomingBallModel* ballModel = nullptr;        ///< the newest BALL_MODEL and the evidence, copied in before each frame
  const ImageStatus* status = nullptr;
  const CameraMatrix* matrix = nullptr;          ///< an accepted image without a valid pose is rejected
  const BallPercept* percept = nullptr;           ///< when the graph detects balls
  const BallCandidates* candidates = nullptr;     ///< when it also provides the debug record
  const BallPatches* patches = nullptr;
  const BallCandidateDecisions* decisions = nullptr;
};

} // namespace

int main(int argc, char** argv)
{
  const eeball::processes::Options options = eeball::processes::parseOptions(
      argc, argv, "perception", "config/perception.modules.toml",
      {{"--max-frames", "stop after N frames", 1, LLONG_MAX},
       {"--realtime-priority", "0: normal priority; 1..99: SCHED_FIFO at that priority (overrides [process] realtime_priority)",
        0, 99}});
  const long long maxFrames = options.integers.count("--max-frames") ? options.integers.at("--max-frames") : -1;

  // Everything that can be wrong with the files is found here, before any subscription.
  std::string url, channelTop, channelBottom, timingChannel, perceptChannel, candidatesChannel, robotStateChannel,
      modelChannel;
  bool publishCandidates = true;
  int queueCapacity = 4;
  int realtimePriority = 0;
  CameraPipeline pipelines[2];
  try
  {
    const toml::table config = eeball::framework::parseConfigFile(options.config);
    eeball::processes::ProcessSection process(options.config, config);
    url = process.get<std::string>("lcm_url", "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608");
    queueCapacity = process.get<int>("queue_capacity", 4, true, 1, 1000);
    channelTop = process.get<std::string>("channel_top", "CAMERA_TOP");
    channelBottom = process.get<std::string>("channel_bottom", "CAMERA_BOTTOM");
    timingChannel = process.get<std::string>("timing_channel", "PERCEPTION_TIMING");
    perceptChannel = process.get<std::string>("percept_channel", "BALL_PERCEPT");
    candidatesChannel = process.get<std::string>("candidates_channel", "BALL_CANDIDATES");
    robotStateChannel = process.get<std::string>("robot_state_channel", "ROBOT_STATE");
    modelChannel = process.get<std::string>("model_channel", "BALL_MODEL");  // "": no ball model comes back
    publishCandidates = process.get<bool>("publish_candidates", true);
    // 0: the processing thread at normal priority; 1..99: SCHED_FIFO at that priority
    realtimePriority = process.get<int>("realtime_priority", 0, true, 0, 99);
    if(options.integers.count("--realtime-priority"))
      realtimePriority = int(options.integers.at("--realtime-priority"));
    process.rejectUnknownKeys();
    for(CameraPipeline& p : pipelines)
    {
      p.modules = std::make_unique<eeball::framework::ModuleManager>(options.config, config,
                                                                     std::set<std::string>{"IncomingImage", "RobotStates", "IncomingBallModel"});
      p.incoming = &p.modules->blackboard().get<IncomingImage>("IncomingImage");
      p.robotStates = &p.modules->blackboard().get<RobotStates>("RobotStates");
      p.ballModel = &p.modules->blackboard().get<IncomingBallModel>("IncomingBallModel");
      if(!p.modules->hasProvider("ImageStatus") || !p.modules->hasProvider("Image"))
        throw eeball::framework::ConfigError(options.config + ": [providers] must choose providers for ImageStatus and Image (ImageReceiver)");
      eeball::framework::Blackboard& bb = p.modules->blackboard();
      p.status = &bb.get<ImageStatus>("ImageStatus");
      if(p.modules->hasProvider("CameraMatrix"))
        p.matrix = &bb.get<CameraMatrix>("CameraMatrix");
      if(p.modules->hasProvider("BallPercept"))
        p.percept = &bb.get<BallPercept>("BallPercept");
      if(p.percept && p.modules->hasProvider("BallCandidates") && p.modules->hasProvider("BallPatches") &&
         p.modules->hasProvider("BallCandidateDecisions"))
      {
        p.candidates = &bb.get<BallCandidates>("BallCandidates");
        p.patches = &bb.get<BallPatches>("BallPatches");
        p.decisions = &bb.get<BallCandidateDecisions>("BallCandidateDecisions");
      }
    }
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "perception: %s\n", e.what());
    return 2;
  }
  if(!options.url.empty())
    url = options.url;
  if(options.printGraph)
  {
    std::printf("%s", pipelines[0].modules->describe().c_str());
    return 0;
  }

  eeball::processes::installStopHandlers();
  // Frame-sized buffers (LCM reassembles every fragmented message into a fresh one) always come from
  // mmap and go back on free: a fixed threshold stops glibc from moving them onto the heap, where
  // fragmentation makes resident memory drift.
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
  cv::setNumThreads(1);  // one frame at a time on one core: OpenCV's thread pool only adds latency

  lcm::LCM lcm(url);
  if(!lcm.good())
  {
    std::fprintf(stderr, "perception: cannot open LCM at %s\n", url.c_str());
    return 3;
  }
  eeball::infrastructure::FrameQueue queue(static_cast<std::size_t>(queueCapacity));
  eeball::infrastructure::PerceptionCounters counters;
  std::atomic<int64_t> received{0};
  eeball::infrastructure::RobotStateReceiver robotStates;
  eeball::infrastructure::RawSubscriptions subscriptions(lcm);
  // Robot states: decoded on the receive thread (small, fixed size), kept for the processing thread.
  if(!subscriptions.subscribe(robotStateChannel, [&robotStates](const uint8_t* data, std::size_t size, const char*) {
       std::string detail;
       if(robotStates.push(data, size, &detail) != eeball::infrastructure::RobotStateReceiver::Result::ok)
       {
         const int64_t n = robotStates.rejected();
         if(n <= 10 || n % 1000 == 0)  // a stream of garbage must not flood the log
           std::fprintf(stderr, "perception: robot state rejected (%lld so far): %s\n", static_cast<long long>(n),
                        detail.c_str());
       }
     }))
  {
    std::fprintf(stderr, "perception: cannot subscribe to %s\n", robotStateChannel.c_str());
    return 3;
  }
  // The ball model: decoded on the receive thread, the newest one kept for the processing thread.
  std::mutex modelMutex;
  IncomingBallModel incomingModel;  // guarded by modelMutex (model and counters; the evidence lives below)
  if(!modelChannel.empty() &&
     !subscriptions.subscribe(modelChannel, [&modelMutex, &incomingModel](const uint8_t* data, std::size_t size, const char*) {
       spl::ball_model_t m;
       const bool ok = eeball::infrastructure::decodeFixed(data, size, m);
       std::lock_guard<std::mutex> lock(modelMutex);
       if(!ok)
       {
         if(++incomingModel.rejected <= 10 || incomingModel.rejected % 1000 == 0)
           std::fprintf(stderr, "perception: ball model rejected (%lld so far): not a ball_model_t\n",
                        static_cast<long long>(incomingModel.rejected));
         return;
       }
       incomingModel.model = eeball::infrastructure::fromMessage(m);
       incomingModel.received = true;
       ++incomingModel.messages;
     }))
  {
    std::fprintf(stderr, "perception: cannot subscribe to %s\n", modelChannel.c_str());
    return 3;
  }
  for(const auto& [channel, camera] : {std::pair{channelTop, CameraId::top}, std::pair{channelBottom, CameraId::bottom}})
    if(!subscriptions.subscribe(channel, [&queue, &received, cam = camera](const uint8_t* data, std::size_t size, const char*) {
         ++received;
         queue.push(cam, eeball::framework::wallMicros(), data, size);
       }))
    {
      std::fprintf(stderr, "perception: cannot subscribe to %s\n", channel.c_str());
      return 3;
    }

  std::thread receiver([&] {
    while(!eeball::processes::stopRequested())
      if(lcm.handleTimeout(50) < 0 && !eeball::processes::stopRequested() && errno != EINTR)
      {
        std::fprintf(stderr, "perception: LCM receive failed\n");
        eeball::processes::requestStop();
      }
  });
  std::fprintf(stderr, "perception: listening on %s (%s, %s, %s, %s)\n", url.c_str(), channelTop.c_str(),
               channelBottom.c_str(), robotStateChannel.c_str(), modelChannel.empty() ? "no ball model" : modelChannel.c_str());

  if(realtimePriority > 0)
  {
    // the processing thread only: the receive thread and everything else stay at normal priority
    const std::string why = eeball::processes::setRealtimePriority(realtimePriority);
    if(why.empty())
      std::fprintf(stderr, "perception: processing thread SCHED_FIFO priority %d\n", realtimePriority);
    else
      std::fprintf(stderr, "perception: realtime priority %d refused (%s): processing at normal priority\n",
                   realtimePriority, why.c_str());
  }
  eeball::infrastructure::RawFrame frame;
  int64_t poseRejections = 0;
  BallEvidence evidence;  // both cameras' accepts at the plain threshold
  while(!eeball::processes::stopRequested())
  {
    if(!queue.pop(frame, std::chrono::milliseconds(50)))
      continue;
    CameraPipeline& p = pipelines[frame.camera == CameraId::top ? 0 : 1];
    *p.incoming = IncomingImage{frame.bytes.data(), frame.bytes.size(), frame.camera, frame.receiveUtime};
    robotStates.snapshot(*p.robotStates);  // copies only when states came in since this camera's last frame
    {
      std::lock_guard<std::mutex> lock(modelMutex);
      *p.ballModel = incomingModel;
    }
    p.ballModel->evidence = evidence;
    bool ran = true;
    try
    {
      p.modules->runFrame();
    }
    catch(const std::exception& e)
    {
      ran = false;
      ++counters.moduleErrors;
      std::fprintf(stderr, "perception: frame abandoned, a module failed: %s\n", e.what());
    }
    counters.framesReceived = received;
    counters.framesDropped = queue.dropped();
    counters.robotStatesReceived = robotStates.received();
    counters.robotStatesRejected = robotStates.rejected();
    eeball::infrastructure::FrameWork work;
    // an accepted image without a pose for its capture time (no usable robot state) is rejected too
    RejectReason rejected = p.status->accepted ? RejectReason::none : p.status->reason;
    if(ran && p.status->accepted && p.matrix && !p.matrix->valid)
    {
      rejected = p.matrix->reason != RejectReason::none ? p.matrix->reason : RejectReason::badPose;
      if(++poseRejections <= 10 || poseRejections % 1000 == 0)
        std::fprintf(stderr, "perception: frame %lld (%s) rejected, no camera pose: %s\n",
                     static_cast<long long>(p.status->frameId), cameraName(frame.camera), p.matrix->detail.c_str());
    }
    if(ran)
    {
      if(p.status->accepted && rejected == RejectReason::none)
      {
        ++counters.framesProcessed;
        counters.frameIdJumps += p.status->frameIdJump ? 1 : 0;
        if(p.percept)  // one percept per processed frame, seen or not
        {
          evidence.note(*p.percept);
          const spl::ball_percept_t percept = eeball::infrastructure::toMessage(*p.percept);
          lcm.publish(perceptChannel, &percept);
          // the process's own latency, apart from the publisher's and the network's
          const int64_t latency = eeball::framework::wallMicros() - frame.receiveUtime;
          work = {p.percept->candidates, p.percept->earlyExits, p.percept->candidatesTried - p.percept->earlyExits,
                  static_cast<int>(std::clamp<int64_t>(latency, 0, INT32_MAX))};
          if(publishCandidates && p.candidates)
          {
            const spl::ball_candidates_t debug =
                eeball::infrastructure::toMessage(*p.percept, *p.candidates, *p.patches, *p.decisions);
            lcm.publish(candidatesChannel, &debug);
          }
        }
      }
      else
        ++counters.rejected[static_cast<std::size_t>(rejected)];
    }
    const spl::timing_t timing = eeball::infrastructure::makeTiming("perception", p.status->frameId, frame.camera,
                                                            p.modules->timing(), counters, work);
    lcm.publish(timingChannel, &timing);
    if(maxFrames >= 0 && counters.framesProcessed >= maxFrames)
      eeball::processes::requestStop();
  }
  receiver.join();
  std::fprintf(stderr, "perception: stopped after %lld frames processed, %lld rejected, %lld dropped\n",
               static_cast<long long>(counters.framesProcessed), static_cast<long long>(counters.totalRejected()),
               static_cast<long long>(counters.framesDropped));
  return 0;
}
