#include "exabot/foxglove_bridge/client_queue.hpp"

#include <algorithm>
#include <stdexcept>

namespace exabot::foxglove_bridge {

ClientQueue::ClientQueue(std::size_t max_messages, std::size_t max_bytes)
    : max_messages_(max_messages), max_bytes_(max_bytes) {
  if (max_messages == 0) throw std::invalid_argument("ClientQueue: max_messages must be at least 1");
  if (max_bytes == 0) throw std::invalid_argument("ClientQueue: max_bytes must be at least 1");
}

void ClientQueue::drop_front() {
  const QueuedMessage& m = queue_.front();
  bytes_ -= m.bytes();
  ++drops_[m.channel];
  ++total_drops_;
  queue_.pop_front();
}

std::size_t ClientQueue::push(QueuedMessage m) {
  const std::size_t n = m.bytes();
  if (n > max_bytes_) {
    ++drops_[m.channel];
    ++total_drops_;
    return 1;
  }
  std::size_t dropped = 0;
  while (!queue_.empty() && (queue_.size() + 1 > max_messages_ || bytes_ + n > max_bytes_)) {
    drop_front();
    ++dropped;
  }
  bytes_ += n;
  queue_.push_back(std::move(m));
  return dropped;
}

std::optional<QueuedMessage> ClientQueue::pop() {
  if (queue_.empty()) return std::nullopt;
  QueuedMessage m = std::move(queue_.front());
  queue_.pop_front();
  bytes_ -= m.bytes();
  return m;
}

void ClientQueue::remove_subscription(SubscriptionId subscription) {
  auto it = std::remove_if(queue_.begin(), queue_.end(), [&](const QueuedMessage& m) {
    if (m.subscription != subscription) return false;
    bytes_ -= m.bytes();
    return true;
  });
  queue_.erase(it, queue_.end());
}

}  // namespace exabot::foxglove_bridge
