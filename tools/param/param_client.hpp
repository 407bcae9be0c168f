#pragma once
// The parameter services of one ROS 2 node (/<node>/list_parameters, get_parameters,
// set_parameters, describe_parameters, get_parameter_types), called with the raw client of
// tools/service (rmw_fastrtps' request/reply mapping) and the generated rcl_interfaces types.
#include <rcl_interfaces/msg/Parameter.h>
#include <rcl_interfaces/msg/ParameterDescriptor.h>
#include <rcl_interfaces/msg/ParameterValue.h>
#include <rcl_interfaces/msg/SetParametersResult.h>

#include <chrono>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "service_client.hpp"

namespace exabot::param {

// A service that did not appear or did not answer in time, or answered with bytes that are not
// its response type; the message names the service.
class ParamServiceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ParamClient {
 public:
  // `node`: the node's full name ("/image_source"). `timeout` bounds the wait for each service
  // and again for each reply.
  ParamClient(eprosima::fastdds::dds::DomainParticipant* participant, std::string node,
              std::chrono::milliseconds timeout);

  // True when the node's list_parameters service is there within the timeout.
  bool available();

  std::vector<std::string> list();  // every name (depth: recursive), sorted
  // One value per name; fewer (rclcpp answers none) when a name is not declared.
  std::vector<rcl_interfaces::msg::ParameterValue> get(const std::vector<std::string>& names);
  std::vector<uint8_t> types(const std::vector<std::string>& names);
  std::vector<rcl_interfaces::msg::SetParametersResult> set(const std::vector<rcl_interfaces::msg::Parameter>& params);
  std::vector<rcl_interfaces::msg::ParameterDescriptor> describe(const std::vector<std::string>& names);

  const std::string& node() const { return node_; }

 private:
  service::RawServiceClient& client(const std::string& service, const std::string& type);
  std::vector<uint8_t> call(const std::string& service, const std::string& type, const std::vector<uint8_t>& request);
  // One call of `service` (ROS type `type`): the request serialized, sent, the reply decoded.
  template <class RequestPubSub, class ResponsePubSub, class Response, class Request>
  Response exchange(const std::string& service, const std::string& type, const Request& request);

  eprosima::fastdds::dds::DomainParticipant* participant_;
  std::string node_;
  std::chrono::milliseconds timeout_;
  std::map<std::string, std::unique_ptr<service::RawServiceClient>> clients_;
};

}  // namespace exabot::param
