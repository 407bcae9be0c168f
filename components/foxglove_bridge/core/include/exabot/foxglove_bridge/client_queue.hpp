#pragma once
// The messages waiting for one client: bounded in count and in bytes. When a new message does
// not fit, the OLDEST ones are dropped until it does (a viewer wants the newest frame, not a
// backlog), each drop counted for the channel it belonged to. Not thread-safe: the server
// guards it. C++17 (included by the WebSocket server).
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "exabot/foxglove_bridge/protocol.hpp"

namespace exabot::foxglove_bridge {

struct QueuedMessage {
  ChannelId channel = 0;
  SubscriptionId subscription = 0;
  uint64_t timestamp_ns = 0;
  // The CDR bytes, shared by every client the message goes to.
  std::shared_ptr<const std::vector<uint8_t>> payload;
  std::size_t bytes() const { return kMessageDataHeaderBytes + (payload ? payload->size() : 0); }
};

class ClientQueue {
 public:
  // max_messages >= 1, max_bytes >= 1 (throws std::invalid_argument otherwise).
  ClientQueue(std::size_t max_messages, std::size_t max_bytes);

  // Appends `m`, first dropping the oldest messages until it fits. A message larger than
  // max_bytes on its own is dropped itself. Returns how many messages were dropped.
  std::size_t push(QueuedMessage m);
  std::optional<QueuedMessage> pop();
  // Forgets the queued messages of a subscription that ended (not counted as drops).
  void remove_subscription(SubscriptionId subscription);

  bool empty() const { return queue_.empty(); }
  std::size_t size() const { return queue_.size(); }
  std::size_t bytes() const { return bytes_; }
  // Drops so far, per channel, and in total.
  const std::map<ChannelId, uint64_t>& drops() const { return drops_; }
  uint64_t total_drops() const { return total_drops_; }

 private:
  void drop_front();

  std::size_t max_messages_, max_bytes_;
  std::deque<QueuedMessage> queue_;
  std::size_t bytes_ = 0;
  std::map<ChannelId, uint64_t> drops_;
  uint64_t total_drops_ = 0;
};

}  // namespace exabot::foxglove_bridge
