#pragma once
// Subscribing to a channel for the raw bytes, through LCM's C API: decoding
// is the receiver's job (so malformed messages are counted, not dropped by LCM).
// Also avoids lcm-cpp's member-pointer subscription template, which UBSan
// (GCC 12) reports as a null member access although the handler is valid.
#include <cstdint>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <string>
#include <vector>

namespace eeball::infrastructure
{
class RawSubscriptions
{
public:
  using Handler = std::function<void(const uint8_t* data, std::size_t size, const char* channel)>;

  explicit RawSubscriptions(lcm::LCM& lcm) : lcm_(lcm) {}
  ~RawSubscriptions()
  {
    for(auto& s : subs_)
      lcm_unsubscribe(lcm_.getUnderlyingLCM(), s->c);
  }
  RawSubscriptions(const RawSubscriptions&) = delete;
  RawSubscriptions& operator=(const RawSubscriptions&) = delete;

  /// Returns false when LCM refuses the subscription.
  bool subscribe(const std::string& channel, Handler handler)
  {
    auto s = std::make_unique<Sub>();
    s->handler = std::move(handler);
    s->c = lcm_subscribe(lcm_.getUnderlyingLCM(), channel.c_str(), &RawSubscriptions::dispatch, s.get());
    if(!s->c)
      return false;
    subs_.push_back(std::move(s));
    return true;
  }

private:
  struct Sub
  {
    Handler handler;
    lcm_subscription_t* c = nullptr;
  };
  static void dispatch(const lcm_recv_buf_t* rbuf, const char* channel, void* user)
  {
    static_cast<Sub*>(user)->handler(static_cast<const uint8_t*>(rbuf->data), rbuf->data_size, channel);
  }
  lcm::LCM& lcm_;
  std::vector<std::unique_ptr<Sub>> subs_;
};
} // namespace eeball::infrastructure
