#pragma once
// A blocking service call for tests: send one request from the test thread and wait for its
// response. Never from a component callback (it would block the component's strand, on which
// the response is delivered).
#include <chrono>
#include <future>
#include <memory>

#include "exabot/executor/service.hpp"

namespace exabot::testing {

// The response to `request`, or nullptr when none came within `timeout`.
template <class Srv>
std::shared_ptr<const typename Client<Srv>::Response> call_service(
    Client<Srv>& client, const typename Client<Srv>::Request& request,
    std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
  using Response = typename Client<Srv>::Response;
  auto promise = std::make_shared<std::promise<std::shared_ptr<const Response>>>();
  auto future = promise->get_future();
  client.call_async(request, [promise](std::shared_ptr<const Response> r) { promise->set_value(std::move(r)); });
  if (future.wait_for(timeout) != std::future_status::ready) return nullptr;
  return future.get();
}

}  // namespace exabot::testing
