// Compiled as C++17 (websocketpp 0.8): see CMakeLists.txt.
#include "ws_test_client.hpp"

#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

namespace exabot::foxglove_bridge::testing {

using WsClient = websocketpp::client<websocketpp::config::asio_client>;

struct WsTestClient::Impl {
  WsClient ws;
  std::thread thread;
  websocketpp::connection_hdl hdl;
  mutable std::mutex mutex;
  std::condition_variable cv;
  enum class State { idle, connecting, open, failed, closed } state = State::idle;
  std::string error, subprotocol;
  std::vector<std::string> texts;
  std::vector<std::vector<uint8_t>> binaries;
  std::size_t text_cursor = 0, binary_cursor = 0;
  bool paused = false;

  Impl() {
    ws.clear_access_channels(websocketpp::log::alevel::all);
    ws.clear_error_channels(websocketpp::log::elevel::all);
    ws.init_asio();
    ws.start_perpetual();
    ws.set_open_handler([this](websocketpp::connection_hdl h) {
      auto con = ws.get_con_from_hdl(h);
      std::lock_guard<std::mutex> lk(mutex);
      state = State::open;
      subprotocol = con->get_response_header("Sec-WebSocket-Protocol");
      cv.notify_all();
    });
    ws.set_fail_handler([this](websocketpp::connection_hdl h) {
      auto con = ws.get_con_from_hdl(h);
      std::lock_guard<std::mutex> lk(mutex);
      state = State::failed;
      error = con->get_ec().message() + " (HTTP " + std::to_string(con->get_response_code()) + ")";
      cv.notify_all();
    });
    ws.set_close_handler([this](websocketpp::connection_hdl) {
      std::lock_guard<std::mutex> lk(mutex);
      state = State::closed;
      cv.notify_all();
    });
    ws.set_message_handler([this](websocketpp::connection_hdl, WsClient::message_ptr m) {
      std::lock_guard<std::mutex> lk(mutex);
      if (m->get_opcode() == websocketpp::frame::opcode::text) {
        texts.push_back(m->get_payload());
      } else {
        const std::string& p = m->get_payload();
        binaries.emplace_back(p.begin(), p.end());
      }
      cv.notify_all();
    });
    thread = std::thread([this] { ws.run(); });
  }

  ~Impl() {
    resume();
    ws.stop_perpetual();
    websocketpp::lib::error_code ec;
    if (state == State::open) ws.close(hdl, websocketpp::close::status::normal, "test done", ec);
    ws.stop();
    if (thread.joinable()) thread.join();
  }

  void resume() {
    std::lock_guard<std::mutex> lk(mutex);
    paused = false;
    cv.notify_all();
  }
};

WsTestClient::WsTestClient() : impl_(std::make_unique<Impl>()) {}
WsTestClient::~WsTestClient() = default;

std::string WsTestClient::connect(const std::string& url, const std::string& subprotocol,
                                  std::chrono::milliseconds timeout) {
  Impl& d = *impl_;
  websocketpp::lib::error_code ec;
  auto con = d.ws.get_connection(url, ec);
  if (ec) return "bad url " + url + ": " + ec.message();
  if (!subprotocol.empty()) con->add_subprotocol(subprotocol);
  d.hdl = con->get_handle();
  {
    std::lock_guard<std::mutex> lk(d.mutex);
    d.state = Impl::State::connecting;
  }
  d.ws.connect(con);
  std::unique_lock<std::mutex> lk(d.mutex);
  if (!d.cv.wait_for(lk, timeout, [&] { return d.state != Impl::State::connecting; })) return "timed out";
  return d.state == Impl::State::open ? "" : "refused: " + d.error;
}

void WsTestClient::send_text(const std::string& text) {
  websocketpp::lib::error_code ec;
  impl_->ws.send(impl_->hdl, text, websocketpp::frame::opcode::text, ec);
}

void WsTestClient::send_binary(const std::vector<uint8_t>& bytes) {
  websocketpp::lib::error_code ec;
  impl_->ws.send(impl_->hdl, bytes.data(), bytes.size(), websocketpp::frame::opcode::binary, ec);
}

void WsTestClient::close() {
  websocketpp::lib::error_code ec;
  impl_->ws.close(impl_->hdl, websocketpp::close::status::normal, "bye", ec);
}

std::optional<std::string> WsTestClient::wait_text(const std::function<bool(const std::string&)>& pred,
                                                   std::chrono::milliseconds timeout) {
  Impl& d = *impl_;
  std::unique_lock<std::mutex> lk(d.mutex);
  std::optional<std::string> found;
  d.cv.wait_for(lk, timeout, [&] {
    for (; d.text_cursor < d.texts.size(); ++d.text_cursor) {
      if (pred(d.texts[d.text_cursor])) {
        found = d.texts[d.text_cursor++];
        return true;
      }
    }
    return false;
  });
  return found;
}

std::optional<std::vector<uint8_t>> WsTestClient::wait_binary(const std::function<bool(const std::vector<uint8_t>&)>& pred,
                                                              std::chrono::milliseconds timeout) {
  Impl& d = *impl_;
  std::unique_lock<std::mutex> lk(d.mutex);
  std::optional<std::vector<uint8_t>> found;
  d.cv.wait_for(lk, timeout, [&] {
    for (; d.binary_cursor < d.binaries.size(); ++d.binary_cursor) {
      if (pred(d.binaries[d.binary_cursor])) {
        found = d.binaries[d.binary_cursor++];
        return true;
      }
    }
    return false;
  });
  return found;
}

std::vector<std::string> WsTestClient::texts() const {
  std::lock_guard<std::mutex> lk(impl_->mutex);
  return impl_->texts;
}

std::size_t WsTestClient::binary_count() const {
  std::lock_guard<std::mutex> lk(impl_->mutex);
  return impl_->binaries.size();
}

std::string WsTestClient::negotiated_subprotocol() const {
  std::lock_guard<std::mutex> lk(impl_->mutex);
  return impl_->subprotocol;
}

void WsTestClient::pause() {
  Impl& d = *impl_;
  {
    std::lock_guard<std::mutex> lk(d.mutex);
    d.paused = true;
  }
  // The I/O thread itself waits: nothing is read from the socket meanwhile.
  asio::post(d.ws.get_io_service(), [&d] {
    std::unique_lock<std::mutex> lk(d.mutex);
    d.cv.wait(lk, [&] { return !d.paused; });
  });
}

void WsTestClient::resume() { impl_->resume(); }

HttpReply http_get(const std::string& host, uint16_t port, const std::string& path) {
  HttpReply out;
  asio::io_context io;
  asio::ip::tcp::socket s(io);
  asio::error_code ec;
  s.connect(asio::ip::tcp::endpoint(asio::ip::make_address(host, ec), port), ec);
  if (ec) return out;
  const std::string rq = "GET " + path + " HTTP/1.1\r\nHost: " + host + ":" + std::to_string(port) +
                         "\r\nConnection: close\r\n\r\n";
  asio::write(s, asio::buffer(rq), ec);
  if (ec) return out;
  std::string all;
  char buf[4096];
  while (true) {
    const std::size_t n = s.read_some(asio::buffer(buf), ec);
    all.append(buf, n);
    if (ec) break;
    // websocketpp may keep the connection: stop once the announced body is complete.
    const auto end = all.find("\r\n\r\n");
    if (end != std::string::npos) {
      const auto cl = all.find("Content-Length: ");
      if (cl != std::string::npos && cl < end) {
        const std::size_t len = std::stoul(all.substr(cl + 16));
        if (all.size() >= end + 4 + len) break;
      }
    }
  }
  const auto end = all.find("\r\n\r\n");
  if (all.rfind("HTTP/1.1 ", 0) != 0 || end == std::string::npos) return out;
  out.status = std::stoi(all.substr(9, 3));
  const std::string head = all.substr(0, end);
  const auto ct = head.find("Content-Type: ");
  if (ct != std::string::npos) out.content_type = head.substr(ct + 14, head.find("\r\n", ct) - ct - 14);
  out.body = all.substr(end + 4);
  return out;
}

}  // namespace exabot::foxglove_bridge::testing
