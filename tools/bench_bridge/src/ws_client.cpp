#include "ws_client.hpp"

#include <chrono>

#include <nlohmann/json.hpp>
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include "foxglove_frame.hpp"

namespace exabot::bench_bridge {

// websocketpp's client reads its socket 16 KB at a time by default: ~57 reads and parser passes
// per 900 KB frame, which made three clients in one process the bottleneck (and the bridge's
// sockets full). A browser reads far bigger chunks; 1 MiB here.
struct ClientConfig : websocketpp::config::asio_client {
  typedef ClientConfig type;
  static const size_t connection_read_buffer_size = 1 << 20;
};
using Client = websocketpp::client<ClientConfig>;

struct WsClient::Impl {
  WsClient& owner;
  std::string url, topic;
  Client client;
  websocketpp::connection_hdl hdl;
  static constexpr uint32_t kSubscriptionId = 1;

  Impl(WsClient& o, std::string u, std::string t) : owner(o), url(std::move(u)), topic(std::move(t)) {
    client.clear_access_channels(websocketpp::log::alevel::all);
    client.clear_error_channels(websocketpp::log::elevel::all);
    client.init_asio();
    client.set_message_handler([this](websocketpp::connection_hdl, Client::message_ptr msg) { on_message(msg); });
    client.set_fail_handler([this](websocketpp::connection_hdl h) {
      const auto con = client.get_con_from_hdl(h);
      owner.set_error("cannot connect to " + url + ": " + con->get_ec().message());
    });
    client.set_close_handler([this](websocketpp::connection_hdl h) {
      const auto con = client.get_con_from_hdl(h);
      if (!closing) owner.set_error("the bridge closed the connection: " + con->get_remote_close_reason());
    });
    websocketpp::lib::error_code ec;
    const auto con = client.get_connection(url, ec);
    if (ec) throw std::runtime_error("websocket client: " + url + ": " + ec.message());
    con->add_subprotocol("foxglove.websocket.v1");
    hdl = con->get_handle();
    client.connect(con);
  }

  void on_message(const Client::message_ptr& msg) {
    const int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::system_clock::now().time_since_epoch()).count();
    const std::string& payload = msg->get_payload();
    if (msg->get_opcode() == websocketpp::frame::opcode::binary) {
      const auto h = parse_message_data(payload);
      if (!h || h->subscription_id != kSubscriptionId || !h->seq) {
        ++owner.unparsed_;
        return;
      }
      owner.records_.push_back(ClientRecord{*h->seq, now_ns - h->stamp_ns, h->payload_bytes});
      owner.received_.fetch_add(1);
      return;
    }
    const auto j = nlohmann::json::parse(payload, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return;
    const std::string op = j.value("op", "");
    if (op == "advertise" && !owner.subscribed_.load()) {
      for (const auto& c : j.value("channels", nlohmann::json::array())) {
        if (c.value("topic", "") != topic) continue;
        const nlohmann::json sub = {{"op", "subscribe"},
                                    {"subscriptions", {{{"id", kSubscriptionId}, {"channelId", c.value("id", -1)}}}}};
        websocketpp::lib::error_code ec;
        client.send(hdl, sub.dump(), websocketpp::frame::opcode::text, ec);
        if (ec) owner.set_error("subscribe: " + ec.message());
        else owner.subscribed_.store(true);
        break;
      }
    } else if (op == "status" && j.value("level", 0) >= 2) {
      owner.set_error("status from the bridge: " + j.value("message", ""));
    }
  }

  bool closing = false;
};

WsClient::WsClient(std::string url, std::string topic, std::size_t expected_records)
    : impl_(std::make_unique<Impl>(*this, std::move(url), std::move(topic))) {
  records_.reserve(expected_records);
  thread_ = std::thread([this] { impl_->client.run(); });
}

WsClient::~WsClient() { stop(); }

void WsClient::stop() {
  if (!thread_.joinable()) return;
  impl_->client.get_io_service().post([this] {
    impl_->closing = true;
    websocketpp::lib::error_code ec;
    impl_->client.close(impl_->hdl, websocketpp::close::status::going_away, "benchmark done", ec);
  });
  // The close handshake normally ends run(); a bridge that never answers it is cut off.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (!impl_->client.stopped() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  impl_->client.stop();
  thread_.join();
}

std::string WsClient::error() const {
  std::lock_guard<std::mutex> lock(error_mutex_);
  return error_;
}

void WsClient::set_error(const std::string& e) {
  std::lock_guard<std::mutex> lock(error_mutex_);
  if (error_.empty()) error_ = e;
}

}  // namespace exabot::bench_bridge
