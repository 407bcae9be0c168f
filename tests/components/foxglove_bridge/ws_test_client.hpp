#pragma once
// A Foxglove WebSocket client for the bridge's C++ tests (websocketpp's client on standalone Asio,
// a thread of its own), and a plain HTTP GET. C++17 interface: the implementation compiles as
// C++17 (websocketpp 0.8), the tests as C++20.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace exabot::foxglove_bridge::testing {

class WsTestClient {
 public:
  WsTestClient();
  ~WsTestClient();
  WsTestClient(const WsTestClient&) = delete;
  WsTestClient& operator=(const WsTestClient&) = delete;

  // Connects to `url` ("ws://127.0.0.1:8765") offering `subprotocol` (none when empty); "" when
  // open, else why not (the HTTP status of a refused handshake included).
  std::string connect(const std::string& url, const std::string& subprotocol = "foxglove.websocket.v1",
                      std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));
  void send_text(const std::string& text);
  void send_binary(const std::vector<uint8_t>& bytes);
  void close();

  // The first text / binary message received (so far or within `timeout`) for which `pred`
  // holds, counting from the first not yet returned by the same call kind.
  std::optional<std::string> wait_text(const std::function<bool(const std::string&)>& pred,
                                       std::chrono::milliseconds timeout = std::chrono::milliseconds(10000));
  std::optional<std::vector<uint8_t>> wait_binary(const std::function<bool(const std::vector<uint8_t>&)>& pred,
                                                  std::chrono::milliseconds timeout = std::chrono::milliseconds(10000));
  std::vector<std::string> texts() const;
  std::size_t binary_count() const;
  std::string negotiated_subprotocol() const;

  // Stops reading the socket (the client's I/O thread waits) until resume(): a stalled viewer.
  void pause();
  void resume();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct HttpReply {
  int status = 0;  // 0: no answer
  std::string content_type;
  std::string body;
};
HttpReply http_get(const std::string& host, uint16_t port, const std::string& path);

}  // namespace exabot::foxglove_bridge::testing
