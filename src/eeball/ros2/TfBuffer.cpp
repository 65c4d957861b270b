#include "eeball/ros2/TfBuffer.h"

#include <algorithm>
#include <cmath>

namespace eeball::ros2
{
namespace
{
constexpr std::size_t maxChainLength = 64;       // deeper than any robot; also ends a cycle
constexpr std::size_t maxSamplesPerLink = 1024;  // 10 s at 100 Hz, 2 s at 500 Hz: bounded memory whatever is sent
}  // namespace

const char* TfBuffer::name(AddResult r)
{
  switch(r)
  {
    case AddResult::ok: return "ok";
    case AddResult::nonFinite: return "tf_nonfinite";
    case AddResult::badQuaternion: return "tf_bad_quaternion";
    case AddResult::badFrames: return "tf_bad_frames";
    case AddResult::tooManyFrames: return "tf_too_many_frames";
  }
  return "?";
}

const char* TfBuffer::name(LookupResult r)
{
  switch(r)
  {
    case LookupResult::ok: return "ok";
    case LookupResult::unknownFrame: return "tf_unknown_frame";
    case LookupResult::noPath: return "tf_no_path";
    case LookupResult::missing: return "tf_missing";
    case LookupResult::stale: return "tf_stale";
  }
  return "?";
}

TfBuffer::AddResult TfBuffer::add(const TransformStampedMsg& t, bool isStatic)
{
  for(double v : t.translation)
    if(!std::isfinite(v))
      return AddResult::nonFinite;
  for(double v : t.rotation)
    if(!std::isfinite(v))
      return AddResult::nonFinite;
  const std::string& parent = t.header.frameId;
  if(parent.empty() || t.childFrameId.empty() || parent == t.childFrameId)
    return AddResult::badFrames;
  Eigen::Quaterniond q(t.rotation[3], t.rotation[0], t.rotation[1], t.rotation[2]);
  const double norm = q.norm();
  if(!(std::abs(norm - 1.0) <= 0.01))
    return AddResult::badQuaternion;
  q.coeffs() /= norm;

  if(frames_.size() >= maxLinks_ && frames_.count(t.childFrameId) == 0)
    return AddResult::tooManyFrames;
  Link& link = frames_[t.childFrameId];
  if(link.parent != parent)  // new, or re-parented: the old history no longer applies
  {
    if(!link.parent.empty() && --parents_[link.parent] == 0)
      parents_.erase(link.parent);
    ++parents_[parent];
    link.parent = parent;
    link.samples.clear();
  }
  Sample s{t.header.stamp.nanos(), Eigen::Vector3d(t.translation[0], t.translation[1], t.translation[2]), q};
  if(isStatic || link.isStatic)
  {
    // a static transform is valid at every time; a dynamic one for a formerly static link replaces it
    link.isStatic = isStatic;
    link.samples.assign(1, s);
    return AddResult::ok;
  }
  auto& samples = link.samples;
  auto at = std::lower_bound(samples.begin(), samples.end(), s.stampNs,
                             [](const Sample& a, int64_t stamp) { return a.stampNs < stamp; });
  if(at != samples.end() && at->stampNs == s.stampNs)
    *at = s;
  else
    samples.insert(at, s);
  const int64_t newest = samples.back().stampNs;
  while(samples.size() > maxSamplesPerLink ||
        (samples.size() > 1 && newest - samples.front().stampNs > historyNs_))
    samples.pop_front();
  return AddResult::ok;
}

TfBuffer::LookupResult TfBuffer::linkAt(const Link& link, int64_t stampNs, Eigen::Isometry3d& parentFromChild) const
{
  const auto& s = link.samples;
  auto set = [&](const Eigen::Vector3d& t, const Eigen::Quaterniond& q) {
    parentFromChild.setIdentity();
    parentFromChild.linear() = q.toRotationMatrix();
    parentFromChild.translation() = t;
  };
  if(link.isStatic)
  {
    set(s.front().translation, s.front().rotation);
    return LookupResult::ok;
  }
  if(s.empty() || stampNs < s.front().stampNs)
    return LookupResult::missing;
  if(stampNs >= s.back().stampNs)
  {
    // differences as unsigned: stamps from the wire may be far apart
    if(static_cast<uint64_t>(stampNs) - static_cast<uint64_t>(s.back().stampNs) > static_cast<uint64_t>(maxAgeNs_))
      return LookupResult::stale;
    set(s.back().translation, s.back().rotation);
    return LookupResult::ok;
  }
  auto after = std::upper_bound(s.begin(), s.end(), stampNs,
                                [](int64_t stamp, const Sample& a) { return stamp < a.stampNs; });
  auto before = after - 1;
  if(before->stampNs == stampNs)
  {
    set(before->translation, before->rotation);
    return LookupResult::ok;
  }
  const int64_t gap = after->stampNs - before->stampNs;
  if(gap > maxAgeNs_)
    return LookupResult::stale;
  const double w = static_cast<double>(stampNs - before->stampNs) / static_cast<double>(gap);
  set(before->translation + w * (after->translation - before->translation), before->rotation.slerp(w, after->rotation));
  return LookupResult::ok;
}

TfBuffer::LookupResult TfBuffer::chain(const std::string& frame, std::deque<std::string>& frames) const
{
  frames.assign(1, frame);
  for(auto it = frames_.find(frame); it != frames_.end(); it = frames_.find(it->second.parent))
  {
    if(frames.size() > maxChainLength)
      return LookupResult::noPath;
    frames.push_back(it->second.parent);
  }
  return LookupResult::ok;
}

TfBuffer::LookupResult TfBuffer::lookup(const std::string& target, const std::string& source, int64_t stampNs,
                                        Eigen::Isometry3d& targetFromSource) const
{
  if(!knows(target) || !knows(source))
    return LookupResult::unknownFrame;
  std::deque<std::string> up, down;
  if(chain(source, up) != LookupResult::ok || chain(target, down) != LookupResult::ok)
    return LookupResult::noPath;
  // the first frame of the source's chain that the target's chain holds too
  std::size_t common = 0;
  auto inDown = down.end();
  for(; common < up.size(); ++common)
    if((inDown = std::find(down.begin(), down.end(), up[common])) != down.end())
      break;
  if(inDown == down.end())
    return LookupResult::noPath;
  // ancestor_T_frame for both chains, link by link
  auto compose = [&](const std::deque<std::string>& frames, std::size_t links, Eigen::Isometry3d& out) {
    out.setIdentity();
    for(std::size_t i = 0; i < links; ++i)
    {
      Eigen::Isometry3d parentFromChild;
      const LookupResult r = linkAt(frames_.at(frames[i]), stampNs, parentFromChild);
      if(r != LookupResult::ok)
        return r;
      out = parentFromChild * out;
    }
    return LookupResult::ok;
  };
  Eigen::Isometry3d ancestorFromSource, ancestorFromTarget;
  if(const LookupResult r = compose(up, common, ancestorFromSource); r != LookupResult::ok)
    return r;
  if(const LookupResult r = compose(down, static_cast<std::size_t>(inDown - down.begin()), ancestorFromTarget);
     r != LookupResult::ok)
    return r;
  targetFromSource = ancestorFromTarget.inverse() * ancestorFromSource;
  return LookupResult::ok;
}
}  // namespace eeball::ros2
