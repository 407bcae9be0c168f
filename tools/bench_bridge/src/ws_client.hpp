#pragma once
// One Foxglove WebSocket client of the benchmark (websocketpp on standalone Asio, its own thread):
// connects with subprotocol foxglove.websocket.v1, subscribes to `topic` as soon as the bridge
// advertises it, and records for every message of that subscription the receive time (system
// clock, taken first thing in the handler) against the message's header.stamp.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace exabot::bench_bridge {

struct ClientRecord {
  uint64_t seq = 0;        // header.frame_id of the frame
  int64_t latency_ns = 0;  // receive system time - header.stamp
  std::size_t bytes = 0;   // CDR payload size
};

class WsClient {
 public:
  WsClient(std::string url, std::string topic, std::size_t expected_records);
  ~WsClient();
  WsClient(const WsClient&) = delete;
  WsClient& operator=(const WsClient&) = delete;

  // Closes the connection (close handshake) and joins the thread.
  void stop();

  bool subscribed() const { return subscribed_.load(); }
  std::size_t received() const { return received_.load(); }
  // A connection failure, a close by the bridge, a status message of level error (empty: none).
  std::string error() const;
  // Valid after stop().
  const std::vector<ClientRecord>& records() const { return records_; }
  std::size_t unparsed() const { return unparsed_; }

 private:
  struct Impl;
  void set_error(const std::string& e);
  std::unique_ptr<Impl> impl_;
  std::thread thread_;
  std::atomic<bool> subscribed_{false};
  std::atomic<std::size_t> received_{0};
  mutable std::mutex error_mutex_;
  std::string error_;
  std::vector<ClientRecord> records_;  // written on the client's thread until stop()
  std::size_t unparsed_ = 0;
  friend struct Impl;
};

}  // namespace exabot::bench_bridge
