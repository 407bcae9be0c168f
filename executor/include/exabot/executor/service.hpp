#pragma once
// Typed ROS 2 services and clients of the component API (modelled on rclcpp::Service and
// rclcpp::Client), on the request/reply mapping of rmw_fastrtps, ROS 2's default middleware, so
// that `ros2 service call` reaches our servers and our clients reach ROS 2 servers
// (executor/README.md, "Services"):
//   ctx.create_service<std_srvs::srv::SetBool>("~/set_sensor_power",
//       [this](const std_srvs::srv::SetBool_Request& rq, std_srvs::srv::SetBool_Response& rs) {...});
//   auto client = ctx.create_client<exabot_msgs::srv::GoToPlace>("/mission/go_to_place");
//   client->call_async(request, [](std::shared_ptr<const exabot_msgs::srv::GoToPlace_Response> r) {...});
// Server callbacks and response callbacks run on the component's strand, one at a time with its
// other callbacks.
#include <chrono>
#include <exabot/service_traits.hpp>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#include "exabot/executor/context.hpp"
#include "exabot/executor/messages.hpp"

namespace exabot {

namespace detail {
struct DeferredReply;
// Inside a server callback (on the strand): the reply of the request being handled is sent
// later, by send_deferred_reply, instead of when the callback returns.
std::shared_ptr<DeferredReply> defer_current_reply();
// Sends a deferred reply (once; later calls do nothing). Any thread.
void send_deferred_reply(const std::shared_ptr<DeferredReply>& reply, const void* response);
using ResponseCallback = std::function<void(const std::shared_ptr<const void>& response)>;
const std::string& service_name(const ServiceImpl& impl);
const std::string& client_service_name(const ClientImpl& impl);
// Sends `request` (a Request); `callback` gets the Response on the client's component strand.
// Throws ComponentError when the request cannot be written.
void client_call(ClientImpl& impl, const void* request, ResponseCallback callback);
bool client_service_is_ready(const ClientImpl& impl);
// Blocks until the service is ready or `timeout` passes. Never call it from a callback of the
// same executor (the match is reported by Fast DDS threads, but a blocked strand stalls).
bool client_wait_for_service(const ClientImpl& impl, std::chrono::nanoseconds timeout);
// Requests sent whose response has not come (yet).
std::size_t client_pending(const ClientImpl& impl);

template <class Srv>
ServiceOps service_ops() {
  using T = ServiceTraits<Srv>;
  return ServiceOps{type_ops<typename T::Request>(), type_ops<typename T::Response>(), T::type};
}
}  // namespace detail

template <class Srv>
class Service {
 public:
  using SharedPtr = std::shared_ptr<Service<Srv>>;
  using Request = typename ServiceTraits<Srv>::Request;
  using Response = typename ServiceTraits<Srv>::Response;

  // The reply to one request, sent later (as rclcpp's deferred send_response): a server
  // callback written as (const Request&, Responder) keeps it and calls send() once, from any
  // callback or thread, e.g. when a save that takes a while has finished. Dropping it unsent
  // sends nothing (the client's call stays pending, as with a server that never answers).
  class Responder {
   public:
    Responder() = default;
    explicit Responder(std::shared_ptr<detail::DeferredReply> reply) : reply_(std::move(reply)) {}
    void send(const Response& response) {
      if (reply_) detail::send_deferred_reply(reply_, &response);
      reply_.reset();
    }
    // Not sent yet.
    explicit operator bool() const { return reply_ != nullptr; }

   private:
    std::shared_ptr<detail::DeferredReply> reply_;
  };

  explicit Service(std::shared_ptr<detail::ServiceImpl> impl) : impl_(std::move(impl)) {}
  // The resolved, remapped service name, e.g. "/mission/go_to_place".
  const std::string& service_name() const { return detail::service_name(*impl_); }

  // `callback`: (const Request&, Response&), the reply sent when it returns; or
  // (const Request&, Responder), the reply sent by the Responder.
  template <class Callback>
  static SharedPtr create(Context& ctx, const std::string& name, Callback&& callback) {
    detail::ServiceCallback erased;
    if constexpr (std::is_invocable_v<Callback&, const Request&, Response&>) {
      std::function<void(const Request&, Response&)> typed(std::forward<Callback>(callback));
      erased = [typed](const void* rq, void* rs) { typed(*static_cast<const Request*>(rq), *static_cast<Response*>(rs)); };
    } else {
      static_assert(std::is_invocable_v<Callback&, const Request&, Responder>,
                    "a service callback is (const Request&, Response&) or (const Request&, Service<Srv>::Responder)");
      std::function<void(const Request&, Responder)> typed(std::forward<Callback>(callback));
      erased = [typed](const void* rq, void*) {
        typed(*static_cast<const Request*>(rq), Responder(detail::defer_current_reply()));
      };
    }
    return std::make_shared<Service<Srv>>(ctx.make_service(name, detail::service_ops<Srv>(), std::move(erased)));
  }

 private:
  std::shared_ptr<detail::ServiceImpl> impl_;
};

template <class Srv>
class Client {
 public:
  using SharedPtr = std::shared_ptr<Client<Srv>>;
  using Request = typename ServiceTraits<Srv>::Request;
  using Response = typename ServiceTraits<Srv>::Response;

  explicit Client(std::shared_ptr<detail::ClientImpl> impl) : impl_(std::move(impl)) {}

  // Sends the request; `callback` gets the server's response on the component's strand. A
  // request sent while no server is there is lost, as in ROS 2: check service_is_ready() first.
  void call_async(const Request& request, std::function<void(std::shared_ptr<const Response>)> callback) {
    detail::client_call(*impl_, &request, [cb = std::move(callback)](const std::shared_ptr<const void>& r) {
      if (cb) cb(std::static_pointer_cast<const Response>(r));
    });
  }
  // A server is matched both ways (its request reader and its reply writer).
  bool service_is_ready() const { return detail::client_service_is_ready(*impl_); }
  // Blocks until service_is_ready() or `timeout` passes (tests, tools; never from a callback).
  template <class Rep, class Period>
  bool wait_for_service(std::chrono::duration<Rep, Period> timeout) const {
    return detail::client_wait_for_service(*impl_, std::chrono::duration_cast<std::chrono::nanoseconds>(timeout));
  }
  // Requests sent whose response has not come.
  std::size_t pending_requests() const { return detail::client_pending(*impl_); }
  const std::string& service_name() const { return detail::client_service_name(*impl_); }

  static SharedPtr create(Context& ctx, const std::string& name) {
    return std::make_shared<Client<Srv>>(ctx.make_client(name, detail::service_ops<Srv>()));
  }

 private:
  std::shared_ptr<detail::ClientImpl> impl_;
};

}  // namespace exabot
