#include "dexplore/daemon/transport.h"

namespace dexplore {

void MemoryBus::Subscribe(const std::string& pattern, Handler handler) {
  subscriptions_.push_back({std::regex(pattern), std::move(handler)});
}

void MemoryBus::Publish(const std::string& channel, const uint8_t* data, size_t size) {
  Message m{channel, std::vector<uint8_t>(data, data + size)};
  history_.push_back(m);
  queue_.push_back(std::move(m));
}

int MemoryBus::Deliver(int max_messages) {
  int delivered = 0;
  while (!queue_.empty() && delivered < max_messages) {
    const Message m = std::move(queue_.front());
    queue_.pop_front();
    for (const Subscription& s : subscriptions_)
      if (std::regex_match(m.channel, s.pattern)) s.handler(m.channel, m.data.data(), m.data.size());
    ++delivered;
  }
  return delivered;
}

}  // namespace dexplore
