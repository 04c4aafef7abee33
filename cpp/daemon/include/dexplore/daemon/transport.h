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
  /// Messages the operating system dropped before this process could read
  /// them (a full socket receive buffer), or -1 if the transport cannot tell.
  virtual int64_t KernelDrops() const { return -1; }
};

/// The `drops` column of /proc/net/udp (or udp6) text, summed over the
/// sockets whose inode is in `inodes`; -1 if none of them is listed.
int64_t UdpDropsOf(const std::string& proc_net_udp, const std::vector<uint64_t>& inodes);
/// Kernel drops of every UDP socket this process has open (/proc/self/fd,
/// /proc/net/udp and udp6); -1 where /proc does not tell (not Linux).
int64_t UdpDropsOfThisProcess();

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
