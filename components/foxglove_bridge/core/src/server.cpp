// Compiled as C++17 (websocketpp 0.8's headers do not compile as C++20): see CMakeLists.txt.
#include "exabot/foxglove_bridge/server.hpp"

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <future>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "exabot/foxglove_bridge/client_queue.hpp"

namespace exabot::foxglove_bridge {

namespace {

using WsServer = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;
using Clock = std::chrono::steady_clock;

bool ends_with(const std::string& s, const std::string& t) {
  return s.size() >= t.size() && std::equal(t.rbegin(), t.rend(), s.rbegin(),
                                            [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

// How often the I/O thread looks at clients whose socket was full (websocketpp has no "drained"
// callback): bounds the added latency of a backed-up client. With no backlog it only wakes for
// the drop log.
constexpr auto kBacklogPoll = std::chrono::milliseconds(5);
constexpr auto kIdlePoll = std::chrono::milliseconds(500);


}  // namespace

std::string content_type_for(const std::string& path) {
  static const std::vector<std::pair<std::string, std::string>> types{
      {".html", "text/html; charset=utf-8"}, {".htm", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"}, {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"}, {".svg", "image/svg+xml"}, {".png", "image/png"},
      {".jpg", "image/jpeg"}, {".jpeg", "image/jpeg"}, {".json", "application/json"},
      {".ico", "image/x-icon"}, {".txt", "text/plain; charset=utf-8"}, {".wasm", "application/wasm"}};
  for (const auto& [ext, type] : types) {
    if (ends_with(path, ext)) return type;
  }
  return "application/octet-stream";
}

struct Server::Impl {
  struct Subscription {
    SubscriptionId id;
    ChannelId channel;
  };
  struct Client {
    ClientId id = 0;
    Hdl hdl;
    std::string remote;
    Clock::time_point connected;
    ClientQueue queue;
    std::deque<std::string> control;             // text messages: never dropped, sent first
    std::map<SubscriptionId, ChannelId> subscriptions;
    std::map<ChannelId, SubscriptionId> by_channel;
    std::map<ClientChannelId, std::string> client_channels;  // accepted: id -> topic
    std::set<std::string> parameter_names;       // parameter update subscriptions
    bool flush_posted = false;
    uint64_t sent = 0;
    uint64_t time_sent = 0;
    uint64_t drops_logged = 0;
    Client(std::size_t messages, std::size_t bytes) : queue(messages, bytes) {}
  };
  struct ChannelState {
    Channel channel;
    bool latched = false;
    std::size_t subscribers = 0;
    uint64_t last_timestamp_ns = 0;
    std::shared_ptr<const std::vector<uint8_t>> last;  // latched only
  };

  ServerOptions options;
  ServerHandler& handler;
  WsServer ws;
  std::thread io_thread;
  std::atomic<bool> running{false};
  uint16_t bound_port = 0;
  std::string session_id;
  std::unique_ptr<asio::steady_timer> backlog_timer;
  bool backlog_soon_ = false;  // I/O thread: a client's socket was full
  bool backlog_fast_ = false;  // I/O thread: the timer is armed for kBacklogPoll
  Clock::time_point last_drop_log = Clock::now();
  Clock::time_point last_ping = Clock::now();

  mutable std::mutex mutex;  // everything below
  std::map<ClientId, std::unique_ptr<Client>> clients;
  std::map<Hdl, ClientId, std::owner_less<Hdl>> by_hdl;
  std::map<ChannelId, ChannelState> channels;
  ClientId next_client = 1;
  ChannelId next_channel = 1;
  std::atomic<uint64_t> time_ns{0};
  bool has_time = false;

  Impl(ServerOptions o, ServerHandler& h) : options(std::move(o)), handler(h) {
    has_time = std::find(options.capabilities.begin(), options.capabilities.end(), "time") != options.capabilities.end();
    std::random_device rd;
    session_id = std::to_string(rd()) + std::to_string(rd());
  }

  void log(StatusLevel level, const std::string& m) { handler.on_log(level, m); }

  // ---- sending (I/O thread, except schedule which any thread calls with `mutex` held)

  void schedule_locked(Client& c) {
    if (c.flush_posted || !running.load()) return;
    c.flush_posted = true;
    const ClientId id = c.id;
    asio::post(ws.get_io_service(), [this, id] { flush(id); });
  }

  void enqueue_text_locked(Client& c, std::string text) {
    c.control.push_back(std::move(text));
    schedule_locked(c);
  }

  // Moves what the socket's window allows from the client's queues into its socket.
  void flush(ClientId id) {
    websocketpp::lib::error_code ec;
    Hdl hdl;
    {
      std::lock_guard<std::mutex> lk(mutex);
      auto it = clients.find(id);
      if (it == clients.end()) return;
      it->second->flush_posted = false;
      hdl = it->second->hdl;
    }
    WsServer::connection_ptr con = ws.get_con_from_hdl(hdl, ec);
    if (ec || con->get_state() != websocketpp::session::state::open) return;
    while (true) {
      std::string text;
      std::optional<QueuedMessage> m;
      uint64_t t = 0;
      {
        std::lock_guard<std::mutex> lk(mutex);
        auto it = clients.find(id);
        if (it == clients.end()) return;
        Client& c = *it->second;
        if (!c.control.empty()) {
          text = std::move(c.control.front());
          c.control.pop_front();
        } else if (has_time && time_ns.load() != c.time_sent) {
          t = c.time_sent = time_ns.load();
        } else if (!c.queue.empty() && con->get_buffered_amount() < options.send_window_bytes) {
          m = c.queue.pop();
          ++c.sent;
        } else {
          // Done, or the socket is full: then the backlog timer comes back soon.
          if (!c.queue.empty()) backlog_soon_ = true;
          break;
        }
      }
      if (!text.empty()) {
        con->send(text, websocketpp::frame::opcode::text);
      } else if (t != 0) {
        const auto frame = time_frame(t);
        con->send(frame.data(), frame.size(), websocketpp::frame::opcode::binary);
      } else if (m) {
        auto msg = con->get_message(websocketpp::frame::opcode::binary, m->bytes());
        uint8_t header[kMessageDataHeaderBytes];
        write_message_data_header(header, m->subscription, m->timestamp_ns);
        msg->append_payload(header, sizeof header);
        if (m->payload && !m->payload->empty()) msg->append_payload(m->payload->data(), m->payload->size());
        con->send(msg);
      }
    }
    if (backlog_soon_ && !backlog_fast_) arm_backlog_timer(kBacklogPoll);
  }

  // I/O thread only.
  void arm_backlog_timer(std::chrono::milliseconds after) {
    if (!running.load() || !backlog_timer) return;
    backlog_fast_ = after == kBacklogPoll;
    backlog_timer->expires_after(after);  // cancels a pending, longer wait
    backlog_timer->async_wait([this](const asio::error_code& e) {
      if (!e) backlog_tick();
    });
  }

  void backlog_tick() {
    std::vector<ClientId> backed_up;
    backlog_soon_ = false;
    {
      std::lock_guard<std::mutex> lk(mutex);
      for (auto& [id, c] : clients) {
        if (!c->queue.empty() || !c->control.empty()) backed_up.push_back(id);
      }
    }
    for (ClientId id : backed_up) flush(id);
    if (Clock::now() - last_drop_log >= options.drop_log_period) {
      last_drop_log = Clock::now();
      log_drops();
    }
    if (Clock::now() - last_ping >= options.ping_period) {
      last_ping = Clock::now();
      ping_all();
    }
    backlog_fast_ = false;
    arm_backlog_timer(backlog_soon_ ? kBacklogPoll : kIdlePoll);
  }

  void ping_all() {
    std::vector<Hdl> open;
    {
      std::lock_guard<std::mutex> lk(mutex);
      for (auto& [id, c] : clients) open.push_back(c->hdl);
    }
    for (auto& h : open) {
      websocketpp::lib::error_code ec;
      ws.ping(h, "", ec);
    }
  }

  void on_pong_timeout(Hdl hdl) {
    std::string remote;
    {
      std::lock_guard<std::mutex> lk(mutex);
      auto it = by_hdl.find(hdl);
      if (it == by_hdl.end()) return;
      remote = clients.at(it->second)->remote;
    }
    log(StatusLevel::warning, "client " + remote + " did not answer a ping in " + std::to_string(options.pong_timeout.count()) +
                                  " ms: closing its connection");
    websocketpp::lib::error_code ec;
    ws.close(hdl, websocketpp::close::status::going_away, "no pong", ec);
  }

  std::string drop_text_locked(const Client& c, uint64_t* total) const {
    std::string by;
    for (const auto& [ch, n] : c.queue.drops()) {
      auto it = channels.find(ch);
      by += (by.empty() ? "" : ", ") + (it != channels.end() ? it->second.channel.topic : "channel " + std::to_string(ch)) +
            ": " + std::to_string(n);
    }
    *total = c.queue.total_drops();
    return by;
  }

  // Every client that dropped messages since the last log, while it drops.
  void log_drops() {
    std::vector<std::string> lines;
    {
      std::lock_guard<std::mutex> lk(mutex);
      for (auto& [id, c] : clients) {
        if (c->queue.total_drops() == c->drops_logged) continue;
        uint64_t total = 0;
        const std::string by = drop_text_locked(*c, &total);
        lines.push_back("client " + c->remote + " is too slow: dropped " + std::to_string(total - c->drops_logged) +
                        " messages in the last " + std::to_string(options.drop_log_period.count() / 1000) +
                        " s (oldest first; so far " + by + ")");
        c->drops_logged = total;
      }
    }
    for (const auto& l : lines) log(StatusLevel::warning, l);
  }

  // ---- connections (I/O thread)

  bool on_validate(Hdl hdl) {
    websocketpp::lib::error_code ec;
    auto con = ws.get_con_from_hdl(hdl, ec);
    if (ec) return false;
    const auto& protocols = con->get_requested_subprotocols();
    if (std::find(protocols.begin(), protocols.end(), kSubprotocol) == protocols.end()) {
      con->set_status(websocketpp::http::status_code::bad_request);
      con->set_body(std::string("this server speaks the WebSocket subprotocol ") + kSubprotocol + " only\n");
      return false;
    }
    con->select_subprotocol(kSubprotocol, ec);
    return !ec;
  }

  void on_open(Hdl hdl) {
    websocketpp::lib::error_code ec;
    auto con = ws.get_con_from_hdl(hdl, ec);
    if (ec) return;
    std::string remote = con->get_remote_endpoint();
    {
      std::lock_guard<std::mutex> lk(mutex);
      auto c = std::make_unique<Client>(options.queue_messages, options.queue_bytes);
      c->id = next_client++;
      c->hdl = hdl;
      c->remote = remote;
      c->connected = Clock::now();
      c->control.push_back(server_info_json(options.name, options.capabilities, options.supported_encodings,
                                            options.metadata, session_id));
      std::vector<Channel> list;
      for (const auto& [id, ch] : channels) list.push_back(ch.channel);
      if (!list.empty()) c->control.push_back(advertise_json(list));
      by_hdl[hdl] = c->id;
      Client& ref = *c;
      clients[c->id] = std::move(c);
      schedule_locked(ref);
    }
    log(StatusLevel::info, "client " + remote + " connected");
  }

  void on_gone(Hdl hdl) {
    std::unique_ptr<Client> gone;
    std::vector<ChannelId> unwanted;
    {
      std::lock_guard<std::mutex> lk(mutex);
      auto it = by_hdl.find(hdl);
      if (it == by_hdl.end()) return;
      auto cit = clients.find(it->second);
      by_hdl.erase(it);
      if (cit == clients.end()) return;
      gone = std::move(cit->second);
      clients.erase(cit);
      for (const auto& [sub, ch] : gone->subscriptions) {
        if (release_locked(ch)) unwanted.push_back(ch);
      }
    }
    for (const auto& [id, topic] : gone->client_channels) handler.on_client_unadvertise(gone->id, id);
    for (ChannelId ch : unwanted) handler.on_channel_wanted(ch, false);
    uint64_t total = 0;
    std::string by;
    {
      std::lock_guard<std::mutex> lk(mutex);
      by = drop_text_locked(*gone, &total);
    }
    const auto secs = std::chrono::duration_cast<std::chrono::seconds>(Clock::now() - gone->connected).count();
    log(StatusLevel::info, "client " + gone->remote + " left after " + std::to_string(secs) + " s: sent " +
                               std::to_string(gone->sent) + " messages, dropped " + std::to_string(total) +
                               (by.empty() ? "" : " (" + by + ")"));
  }

  // One subscriber fewer; true when it was the last.
  bool release_locked(ChannelId ch) {
    auto it = channels.find(ch);
    if (it == channels.end() || it->second.subscribers == 0) return false;
    if (--it->second.subscribers > 0) return false;
    it->second.last.reset();  // a new reader brings the latched sample again
    return true;
  }

  void on_http(Hdl hdl) {
    websocketpp::lib::error_code ec;
    auto con = ws.get_con_from_hdl(hdl, ec);
    if (ec) return;
    std::string path = con->get_resource();
    const auto q = path.find_first_of("?#");
    if (q != std::string::npos) path.resize(q);
    if (path == "/") path = "/index.html";
    const std::string& method = con->get_request().get_method();
    if (method != "GET" && method != "HEAD") {
      con->set_status(websocketpp::http::status_code::method_not_allowed);
      con->append_header("Allow", "GET, HEAD");
      return;
    }
    auto it = options.files.find(path);
    if (it == options.files.end()) {
      con->set_status(websocketpp::http::status_code::not_found);
      con->append_header("Content-Type", "text/plain; charset=utf-8");
      con->set_body("not found: " + path + "\n");
      return;
    }
    con->set_status(websocketpp::http::status_code::ok);
    con->append_header("Content-Type", it->second.content_type);
    con->append_header("Cache-Control", "no-cache");
    if (method == "GET") con->set_body(it->second.body);
  }

  void on_message(Hdl hdl, WsServer::message_ptr msg) {
    ClientId id = 0;
    {
      std::lock_guard<std::mutex> lk(mutex);
      auto it = by_hdl.find(hdl);
      if (it == by_hdl.end()) return;
      id = it->second;
    }
    try {
      if (msg->get_opcode() == websocketpp::frame::opcode::binary) {
        const std::string& p = msg->get_payload();
        const ClientMessageData d = parse_client_binary(reinterpret_cast<const uint8_t*>(p.data()), p.size());
        bool known = false;
        {
          std::lock_guard<std::mutex> lk(mutex);
          auto it = clients.find(id);
          known = it != clients.end() && it->second->client_channels.count(d.channel) != 0;
        }
        if (!known) {
          throw ProtocolError("binary MESSAGE_DATA: channelId: client channel " + std::to_string(d.channel) +
                              " is not advertised (or was refused)");
        }
        handler.on_client_message(id, d.channel, d.data, d.size);
        return;
      }
      std::visit([&](auto&& r) { handle(id, r); }, parse_client_text(msg->get_payload()));
    } catch (const ProtocolError& e) {
      send_status(id, StatusLevel::error, e.what());
    }
  }

  void handle(ClientId id, const SubscribeRequest& r) {
    std::vector<ChannelId> wanted;
    std::vector<std::string> errors;
    {
      std::lock_guard<std::mutex> lk(mutex);
      auto it = clients.find(id);
      if (it == clients.end()) return;
      Client& c = *it->second;
      for (const auto& s : r.subscriptions) {
        auto ch = channels.find(s.channel);
        if (ch == channels.end()) {
          errors.push_back("subscribe: channelId " + std::to_string(s.channel) + ": no such channel");
        } else if (c.subscriptions.count(s.id) != 0) {
          errors.push_back("subscribe: id " + std::to_string(s.id) + ": subscription id already in use");
        } else if (c.by_channel.count(s.channel) != 0) {
          errors.push_back("subscribe: channelId " + std::to_string(s.channel) + " (" + ch->second.channel.topic +
                           "): already subscribed as subscription " + std::to_string(c.by_channel[s.channel]));
        } else {
          c.subscriptions[s.id] = s.channel;
          c.by_channel[s.channel] = s.id;
          if (ch->second.subscribers++ == 0) wanted.push_back(s.channel);
          if (ch->second.last) {
            c.queue.push({s.channel, s.id, ch->second.last_timestamp_ns, ch->second.last});
            schedule_locked(c);
          }
        }
      }
      for (auto& e : errors) enqueue_text_locked(c, status_json(StatusLevel::error, e));
    }
    for (ChannelId ch : wanted) handler.on_channel_wanted(ch, true);
  }

  void handle(ClientId id, const UnsubscribeRequest& r) {
    std::vector<ChannelId> unwanted;
    {
      std::lock_guard<std::mutex> lk(mutex);
      auto it = clients.find(id);
      if (it == clients.end()) return;
      Client& c = *it->second;
      for (SubscriptionId s : r.ids) {
        auto sub = c.subscriptions.find(s);
        if (sub == c.subscriptions.end()) {
          enqueue_text_locked(c, status_json(StatusLevel::warning,
                                             "unsubscribe: subscriptionIds: " + std::to_string(s) + " is not a subscription"));
          continue;
        }
        const ChannelId ch = sub->second;
        c.subscriptions.erase(sub);
        c.by_channel.erase(ch);
        c.queue.remove_subscription(s);
        if (release_locked(ch)) unwanted.push_back(ch);
      }
    }
    for (ChannelId ch : unwanted) handler.on_channel_wanted(ch, false);
  }

  void handle(ClientId id, const ClientAdvertiseRequest& r) {
    for (const auto& ch : r.channels) {
      {
        std::lock_guard<std::mutex> lk(mutex);
        auto it = clients.find(id);
        if (it == clients.end()) return;
        if (it->second->client_channels.count(ch.id) != 0) {
          enqueue_text_locked(*it->second, status_json(StatusLevel::error, "advertise: channels: client channel " +
                                                                               std::to_string(ch.id) + " is advertised already"));
          continue;
        }
      }
      const std::string why = handler.on_client_advertise(id, ch);
      std::lock_guard<std::mutex> lk(mutex);
      auto it = clients.find(id);
      if (it == clients.end()) return;
      if (why.empty()) {
        it->second->client_channels[ch.id] = ch.topic;
      } else {
        enqueue_text_locked(*it->second, status_json(StatusLevel::error, "advertise: " + why));
      }
    }
  }

  void handle(ClientId id, const ClientUnadvertiseRequest& r) {
    std::vector<ClientChannelId> removed;
    {
      std::lock_guard<std::mutex> lk(mutex);
      auto it = clients.find(id);
      if (it == clients.end()) return;
      for (ClientChannelId ch : r.ids) {
        if (it->second->client_channels.erase(ch) != 0) {
          removed.push_back(ch);
        } else {
          enqueue_text_locked(*it->second, status_json(StatusLevel::warning, "unadvertise: channelIds: " +
                                                                                 std::to_string(ch) + " is not advertised"));
        }
      }
    }
    for (ClientChannelId ch : removed) handler.on_client_unadvertise(id, ch);
  }

  void handle(ClientId id, const GetParametersRequest& r) { handler.on_get_parameters(id, r); }
  void handle(ClientId id, const SetParametersRequest& r) { handler.on_set_parameters(id, r); }
  void handle(ClientId id, const ParameterUpdatesRequest& r) {
    std::lock_guard<std::mutex> lk(mutex);
    auto it = clients.find(id);
    if (it == clients.end()) return;
    for (const auto& n : r.names) {
      if (r.subscribe) {
        it->second->parameter_names.insert(n);
      } else {
        it->second->parameter_names.erase(n);
      }
    }
  }

  void send_status(ClientId id, StatusLevel level, const std::string& message) {
    std::lock_guard<std::mutex> lk(mutex);
    auto it = clients.find(id);
    if (it != clients.end()) enqueue_text_locked(*it->second, status_json(level, message));
  }
};

Server::Server(ServerOptions options, ServerHandler& handler) : impl_(std::make_unique<Impl>(std::move(options), handler)) {
  if (impl_->options.queue_messages == 0 || impl_->options.queue_bytes == 0) {
    throw std::invalid_argument("ServerOptions: queue_messages and queue_bytes must be at least 1");
  }
}

Server::~Server() { stop(); }

void Server::start() {
  Impl& d = *impl_;
  if (d.running.load()) return;
  using websocketpp::lib::placeholders::_1;
  using websocketpp::lib::placeholders::_2;
  d.ws.clear_access_channels(websocketpp::log::alevel::all);
  d.ws.clear_error_channels(websocketpp::log::elevel::all);
  websocketpp::lib::error_code ec;
  d.ws.init_asio(ec);
  if (ec) throw ServerError("WebSocket server: " + ec.message());
  d.ws.set_reuse_addr(true);
  d.ws.set_max_message_size(d.options.max_incoming_bytes);
  d.ws.set_socket_init_handler([](Hdl, asio::ip::tcp::socket& s) {
    asio::error_code e;
    s.set_option(asio::ip::tcp::no_delay(true), e);  // frames go out now, not after Nagle's delay
  });
  d.ws.set_validate_handler([&d](Hdl h) { return d.on_validate(h); });
  d.ws.set_open_handler([&d](Hdl h) { d.on_open(h); });
  d.ws.set_close_handler([&d](Hdl h) { d.on_gone(h); });
  d.ws.set_fail_handler([&d](Hdl h) { d.on_gone(h); });
  d.ws.set_http_handler([&d](Hdl h) { d.on_http(h); });
  d.ws.set_pong_timeout(static_cast<long>(d.options.pong_timeout.count()));
  // A client that does not answer our close (a dead one) is cut after this.
  d.ws.set_close_handshake_timeout(2000);
  d.ws.set_pong_timeout_handler([&d](Hdl h, std::string) { d.on_pong_timeout(h); });
  d.ws.set_message_handler([&d](Hdl h, WsServer::message_ptr m) { d.on_message(h, std::move(m)); });

  std::string host = d.options.address == "localhost" ? "127.0.0.1" : d.options.address;
  const std::string url = "ws://" + d.options.address + ":" + std::to_string(d.options.port);
  asio::error_code aec;
  const auto ip = asio::ip::make_address(host, aec);
  if (aec) throw ServerError("cannot listen on " + url + ": address '" + d.options.address +
                             "' is not an IP address (127.0.0.1, 0.0.0.0, ::1)");
  d.ws.listen(asio::ip::tcp::endpoint(ip, d.options.port), ec);
  if (ec) throw ServerError("cannot listen on " + url + ": " + ec.message());
  d.ws.start_accept(ec);
  if (ec) throw ServerError("cannot accept on " + url + ": " + ec.message());
  d.bound_port = d.ws.get_local_endpoint(aec).port();
  d.running = true;
  d.backlog_timer = std::make_unique<asio::steady_timer>(d.ws.get_io_service());
  asio::post(d.ws.get_io_service(), [&d] { d.backlog_tick(); });
  d.io_thread = std::thread([&d] {
    try {
      d.ws.run();
    } catch (const std::exception& e) {
      d.log(StatusLevel::error, std::string("WebSocket I/O thread stopped: ") + e.what());
    }
  });
}

void Server::stop() {
  Impl& d = *impl_;
  if (!d.running.exchange(false)) return;
  // Close every connection on the I/O thread (each logs its drops), then stop it.
  std::promise<void> closed;
  asio::post(d.ws.get_io_service(), [&d, &closed] {
    websocketpp::lib::error_code ec;
    d.ws.stop_listening(ec);
    if (d.backlog_timer) d.backlog_timer->cancel();
    std::vector<Hdl> open;
    {
      std::lock_guard<std::mutex> lk(d.mutex);
      for (auto& [id, c] : d.clients) open.push_back(c->hdl);
    }
    for (auto& h : open) {
      d.ws.close(h, websocketpp::close::status::going_away, "bridge stopped", ec);
      d.on_gone(h);
    }
    closed.set_value();
  });
  closed.get_future().wait_for(std::chrono::seconds(2));
  d.ws.stop();
  if (d.io_thread.joinable()) d.io_thread.join();
}

uint16_t Server::port() const { return impl_->bound_port; }

ChannelId Server::add_channel(const ChannelSpec& spec) {
  Impl& d = *impl_;
  std::lock_guard<std::mutex> lk(d.mutex);
  Impl::ChannelState s;
  s.channel = Channel{d.next_channel++, spec.topic, spec.encoding, spec.schema_name, spec.schema, spec.schema_encoding};
  s.latched = spec.latched;
  const std::string ad = advertise_json({s.channel});
  const ChannelId id = s.channel.id;
  d.channels[id] = std::move(s);
  for (auto& [cid, c] : d.clients) d.enqueue_text_locked(*c, ad);
  return id;
}

void Server::remove_channel(ChannelId channel) {
  Impl& d = *impl_;
  std::lock_guard<std::mutex> lk(d.mutex);
  if (d.channels.erase(channel) == 0) return;
  const std::string un = unadvertise_json({channel});
  for (auto& [cid, c] : d.clients) {
    auto sub = c->by_channel.find(channel);
    if (sub != c->by_channel.end()) {
      c->queue.remove_subscription(sub->second);
      c->subscriptions.erase(sub->second);
      c->by_channel.erase(sub);
    }
    d.enqueue_text_locked(*c, un);
  }
}

void Server::publish(ChannelId channel, uint64_t timestamp_ns, std::shared_ptr<const std::vector<uint8_t>> payload) {
  Impl& d = *impl_;
  std::lock_guard<std::mutex> lk(d.mutex);
  auto ch = d.channels.find(channel);
  if (ch == d.channels.end()) return;
  // Nothing is kept while no one subscribes: the next subscriber's new reader brings the
  // latched sample itself.
  if (ch->second.subscribers == 0) return;
  if (ch->second.latched) {
    ch->second.last = payload;
    ch->second.last_timestamp_ns = timestamp_ns;
  }
  for (auto& [cid, c] : d.clients) {
    auto sub = c->by_channel.find(channel);
    if (sub == c->by_channel.end()) continue;
    c->queue.push({channel, sub->second, timestamp_ns, payload});
    d.schedule_locked(*c);
  }
}

bool Server::has_subscribers(ChannelId channel) const {
  std::lock_guard<std::mutex> lk(impl_->mutex);
  auto ch = impl_->channels.find(channel);
  return ch != impl_->channels.end() && ch->second.subscribers > 0;
}

void Server::broadcast_time(uint64_t timestamp_ns) {
  Impl& d = *impl_;
  if (!d.has_time) return;
  d.time_ns.store(timestamp_ns);
  std::lock_guard<std::mutex> lk(d.mutex);
  for (auto& [cid, c] : d.clients) d.schedule_locked(*c);
}

void Server::send_status(ClientId client, StatusLevel level, const std::string& message) {
  impl_->send_status(client, level, message);
}

void Server::send_parameter_values(ClientId client, const std::vector<Parameter>& parameters, const std::string& id) {
  Impl& d = *impl_;
  std::lock_guard<std::mutex> lk(d.mutex);
  auto it = d.clients.find(client);
  if (it != d.clients.end()) d.enqueue_text_locked(*it->second, parameter_values_json(parameters, id));
}

void Server::publish_parameter_updates(const std::vector<Parameter>& parameters) {
  Impl& d = *impl_;
  std::lock_guard<std::mutex> lk(d.mutex);
  for (auto& [cid, c] : d.clients) {
    std::vector<Parameter> mine;
    for (const auto& p : parameters) {
      if (c->parameter_names.count(p.name) != 0) mine.push_back(p);
    }
    if (!mine.empty()) d.enqueue_text_locked(*c, parameter_values_json(mine));
  }
}

std::vector<ClientStats> Server::clients() const {
  const Impl& d = *impl_;
  std::lock_guard<std::mutex> lk(d.mutex);
  std::vector<ClientStats> out;
  for (const auto& [id, c] : d.clients) {
    ClientStats s;
    s.id = id;
    s.remote = c->remote;
    s.sent = c->sent;
    s.dropped = c->queue.total_drops();
    s.queued = c->queue.size();
    for (const auto& [ch, n] : c->queue.drops()) {
      auto it = d.channels.find(ch);
      s.dropped_by_topic[it != d.channels.end() ? it->second.channel.topic : "channel " + std::to_string(ch)] += n;
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace exabot::foxglove_bridge
