#pragma once
// The WebSocket side of the bridge: a Foxglove WebSocket server (websocketpp on standalone
// Asio, no TLS) that also answers plain HTTP GETs on the same port with embedded files (the
// operator page). No DDS: the shell adds channels, publishes bytes into them and answers the
// requests the handler gets.
//
// Threading: one I/O thread of its own runs every socket operation and every handler callback.
// publish() and the other public calls may come from any thread (DDS listener threads): they
// only copy a pointer into each subscribed client's bounded queue (client_queue.hpp) and wake
// the I/O thread. The I/O thread moves a client's queue into its socket only while the socket
// has less than send_window_bytes buffered, so a slow client fills (and drops from) its own
// queue while DDS and the other clients go on; a client that disconnects, mid-frame or not,
// just has its queue freed.
//
// C++17 header (websocketpp 0.8 compiles only as C++17): the implementation is hidden.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "exabot/foxglove_bridge/protocol.hpp"

namespace exabot::foxglove_bridge {

using ClientId = uint64_t;

// Listening failed (address not an IP address, port taken): the reason and the URL.
class ServerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct HttpFile {
  std::string content_type;
  std::string body;
};
// "text/html; charset=utf-8" for .html, and the same for .js, .css, .svg, .png, .jpg, .json,
// .ico, .txt; "application/octet-stream" for anything else.
std::string content_type_for(const std::string& path);

struct ChannelSpec {
  std::string topic, schema_name, schema;
  std::string encoding = "cdr", schema_encoding = "ros2msg";
  // The last message is kept and sent to each new subscriber (transient-local topics such as
  // the mission map: a client subscribing after the reader exists gets it too).
  bool latched = false;
};

struct ServerOptions {
  std::string name = "exabot foxglove_bridge";
  std::string address = "127.0.0.1";
  uint16_t port = 8765;  // 0: a free port (port() tells which)
  // "clientPublish", "parameters", "parametersSubscribe", "time"
  std::vector<std::string> capabilities;
  std::vector<std::string> supported_encodings{"cdr"};
  std::map<std::string, std::string> metadata;
  std::size_t queue_messages = 64;
  std::size_t queue_bytes = std::size_t{16} << 20;
  // What may wait in a client's socket buffer before its queue keeps the rest: ~1 raw
  // 640x480 rgb8 frame.
  std::size_t send_window_bytes = std::size_t{1} << 20;
  // Incoming messages beyond this are refused by websocketpp (closes the connection).
  std::size_t max_incoming_bytes = std::size_t{16} << 20;
  // Path ("/index.html") -> file; "/" serves "/index.html".
  std::map<std::string, HttpFile> files;
  // How often a client that keeps dropping messages is logged.
  std::chrono::milliseconds drop_log_period{10000};
  // A client whose TCP connection died without a close (Wi-Fi gone) is found by a ping it does
  // not answer (browsers and ws libraries answer by themselves) within pong_timeout: then it is
  // closed and its queue freed. pong_timeout < ping_period (websocketpp restarts the pong timer
  // with each ping), and long enough for a slow link to drain its send window first.
  std::chrono::milliseconds ping_period{30000};
  std::chrono::milliseconds pong_timeout{20000};
};

// Called on the server's I/O thread; keep them short (hand slow work to another thread).
class ServerHandler {
 public:
  virtual ~ServerHandler() = default;
  virtual void on_log(StatusLevel /*level*/, const std::string& /*message*/) {}
  // The first subscription of a channel (wanted = true) or the last one ending (false).
  virtual void on_channel_wanted(ChannelId /*channel*/, bool /*wanted*/) {}
  // "" accepts the client channel, else the reason it is refused (sent as a status error).
  virtual std::string on_client_advertise(ClientId /*client*/, const ClientChannel& /*channel*/) {
    return "client publishing is not supported";
  }
  // After unadvertise, and for every channel left when the client goes.
  virtual void on_client_unadvertise(ClientId /*client*/, ClientChannelId /*channel*/) {}
  // A message on an accepted client channel (bytes valid during the call).
  virtual void on_client_message(ClientId /*client*/, ClientChannelId /*channel*/, const uint8_t* /*data*/,
                                 std::size_t /*size*/) {}
  virtual void on_get_parameters(ClientId /*client*/, const GetParametersRequest& /*request*/) {}
  virtual void on_set_parameters(ClientId /*client*/, const SetParametersRequest& /*request*/) {}
};

struct ClientStats {
  ClientId id = 0;
  std::string remote;          // "127.0.0.1:54321"
  uint64_t sent = 0;           // messages handed to the socket
  uint64_t dropped = 0;        // all channels
  std::map<std::string, uint64_t> dropped_by_topic;
  std::size_t queued = 0;      // messages waiting now
};

class Server {
 public:
  Server(ServerOptions options, ServerHandler& handler);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Listens and starts the I/O thread. Throws ServerError with the reason.
  void start();
  // Closes every connection and stops the I/O thread (logs each client's drops). Idempotent.
  void stop();
  uint16_t port() const;

  // Advertised to every client, now and on connect.
  ChannelId add_channel(const ChannelSpec& spec);
  // Unadvertised; its subscriptions end without on_channel_wanted.
  void remove_channel(ChannelId channel);
  // To every subscriber of `channel` (nothing when there is none). Thread-safe, never blocks
  // on a socket.
  void publish(ChannelId channel, uint64_t timestamp_ns, std::shared_ptr<const std::vector<uint8_t>> payload);
  bool has_subscribers(ChannelId channel) const;
  // The newest time goes to every client with the next flush (capability "time").
  void broadcast_time(uint64_t timestamp_ns);

  void send_status(ClientId client, StatusLevel level, const std::string& message);
  void send_parameter_values(ClientId client, const std::vector<Parameter>& parameters, const std::string& id);
  // To each client that subscribed to (some of) these names, only those it subscribed to.
  void publish_parameter_updates(const std::vector<Parameter>& parameters);

  std::vector<ClientStats> clients() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace exabot::foxglove_bridge
