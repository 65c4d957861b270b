#include "eeball/camera/FrameAcks.h"

#include <algorithm>
#include <stdexcept>

#include "spl/timing_t.hpp"

namespace eeball::camera
{
FrameAcks::FrameAcks(lcm::LCM& lcm, const std::string& channel) : subs_(lcm)
{
  if(!subs_.subscribe(channel, [this](const uint8_t* data, std::size_t size, const char*) {
       spl::timing_t t{};
       // a record that does not decode or names no camera is no acknowledgement
       if(t.decode(data, 0, int(size)) == int(size) && t.camera >= 0 && t.camera <= 1)
         acked_[t.camera] = std::max(acked_[t.camera], t.frame_id);
     }))
    throw std::runtime_error("cannot subscribe to " + channel);
}
} // namespace eeball::camera
