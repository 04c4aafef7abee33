#pragma once
/// @file transport.h
/// What the daemon logic publishes through, so it runs on real LCM (in
/// dexplored) or on an in-memory bus (tests), without linking liblcm.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <regex>
#include <string>
#include <vector>

namespace dexplore {

/// Publishes encoded messages on named channels.
class Transport {
 public:
  virtual ~Transport() = default;
  virtual void Publish(const std::string& channel, const uint8_t* data, size_t size) = 0;
  void Publish(const std::string& channel, const std::vector<uint8_t>& data) {
    Publish(channel, data.data(), data.size());
  }
};

/// An in-memory message bus for tests: Publish() queues, Deliver() hands
/// queued messages in FIFO order to every subscriber whose regex matches the
/// whole channel name (LCM's rule). Single-threaded.
class MemoryBus final : public Transport {
 public:
  using Handler = std::function<void(const std::string& channel, const uint8_t* data, size_t size)>;
  struct Message {
    std::string channel;
    std::vector<uint8_t> data;
  };

  /// @throws std::regex_error for an invalid pattern.
  void Subscribe(const std::string& pattern, Handler handler);
  using Transport::Publish;
  void Publish(const std::string& channel, const uint8_t* data, size_t size) override;
  /// Delivers queued messages (including ones published while delivering)
  /// until the queue is empty or `max_messages` were delivered. Returns the number delivered.
  int Deliver(int max_messages = 1000000);
  /// Every message ever published, in order.
  const std::vector<Message>& history() const { return history_; }
  void ClearHistory() { history_.clear(); }
  size_t pending() const { return queue_.size(); }

 private:
  struct Subscription {
    std::regex pattern;
    Handler handler;
  };
  std::vector<Subscription> subscriptions_;
  std::deque<Message> queue_;
  std::vector<Message> history_;
};

}  // namespace dexplore
