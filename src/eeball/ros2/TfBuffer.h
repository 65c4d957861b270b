#pragma once
// The transform tree of /tf and /tf_static, as tf2 keeps it: every child frame has one parent and
// either one static transform or a short, time-ordered history. A lookup composes the chain from
// one frame to another at a stamp, each link interpolated between its two samples around the stamp
// (translation linearly, rotation by slerp); nothing is extrapolated: a stamp after a link's newest
// sample by up to maxAge uses that sample, later ones and samples further apart are stale.
#include <cstdint>
#include <deque>
#include <map>
#include <string>

#include <Eigen/Geometry>

#include "eeball/ros2/RosMessages.h"

namespace eeball::ros2
{
class TfBuffer
{
public:
  enum class AddResult
  {
    ok,
    nonFinite,       ///< NaN or infinity in the translation or rotation
    badQuaternion,   ///< |q| not within 1 +- 0.01 (a near-unit one is normalised)
    badFrames,       ///< empty parent or child, or a frame its own parent
    tooManyFrames,   ///< a new child frame beyond maxLinks (a sender inventing names)
  };
  enum class LookupResult
  {
    ok,
    unknownFrame,   ///< a frame no transform names (neither as parent nor as child)
    noPath,         ///< both frames known, but in different trees
    missing,        ///< a link has no sample at or before the stamp
    stale,          ///< a link's samples are further from the stamp / apart than maxAge
  };
  static const char* name(AddResult r);     ///< "ok", "tf_nonfinite", "tf_bad_quaternion", "tf_bad_frames", "tf_too_many_frames"
  static const char* name(LookupResult r);  ///< "ok", "tf_unknown_frame", "tf_no_path", "tf_missing", "tf_stale"

  /// @param maxAgeNs   see the class comment
  /// @param historyNs  samples older than the newest of their link by more than this are dropped
  /// @param maxLinks   child frames kept at most
  explicit TfBuffer(int64_t maxAgeNs = 50'000'000, int64_t historyNs = 10'000'000'000LL, std::size_t maxLinks = 256)
    : maxAgeNs_(maxAgeNs), historyNs_(historyNs), maxLinks_(maxLinks) {}

  AddResult add(const TransformStampedMsg& t, bool isStatic);
  /// target_T_source at stampNs: maps points in `source` coordinates to `target` coordinates
  LookupResult lookup(const std::string& target, const std::string& source, int64_t stampNs,
                      Eigen::Isometry3d& targetFromSource) const;
  bool knows(const std::string& frame) const { return frames_.count(frame) != 0 || parents_.count(frame) != 0; }
  std::size_t frameCount() const { return frames_.size(); }

private:
  struct Sample
  {
    int64_t stampNs;
    Eigen::Vector3d translation;
    Eigen::Quaterniond rotation;
  };
  struct Link
  {
    std::string parent;
    bool isStatic = false;
    std::deque<Sample> samples;  ///< time order; a static link holds exactly one
  };
  LookupResult linkAt(const Link& link, int64_t stampNs, Eigen::Isometry3d& parentFromChild) const;
  /// the frames from `frame` up to the root of its tree, `frame` first
  LookupResult chain(const std::string& frame, std::deque<std::string>& frames) const;

  int64_t maxAgeNs_, historyNs_;
  std::size_t maxLinks_;
  std::map<std::string, Link> frames_;   ///< by child frame
  std::map<std::string, int> parents_;   ///< frames named as a parent (how many links)
};
}  // namespace eeball::ros2
