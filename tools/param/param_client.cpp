#include "param_client.hpp"

#include <rcl_interfaces/srv/DescribeParametersPubSubTypes.h>
#include <rcl_interfaces/srv/GetParameterTypesPubSubTypes.h>
#include <rcl_interfaces/srv/GetParametersPubSubTypes.h>
#include <rcl_interfaces/srv/ListParametersPubSubTypes.h>
#include <rcl_interfaces/srv/SetParametersPubSubTypes.h>

#include <algorithm>

#include "typed_cdr.hpp"

namespace exabot::param {

namespace srv = rcl_interfaces::srv;

namespace {

// Throws unless a list answer has one entry per name asked for.
void expect_count(std::size_t got, std::size_t asked, const std::string& service) {
  if (got != asked) throw ParamServiceError(service + " answered a wrong count");
}

}  // namespace

ParamClient::ParamClient(eprosima::fastdds::dds::DomainParticipant* participant, std::string node,
                         std::chrono::milliseconds timeout)
    : participant_(participant), node_(std::move(node)), timeout_(timeout) {}

service::RawServiceClient& ParamClient::client(const std::string& service, const std::string& type) {
  auto& c = clients_[service];
  if (!c) c = std::make_unique<service::RawServiceClient>(participant_, node_ + "/" + service, type);
  return *c;
}

std::vector<uint8_t> ParamClient::call(const std::string& service, const std::string& type,
                                       const std::vector<uint8_t>& request) {
  auto& c = client(service, type);
  if (!c.wait_for_service(timeout_)) {
    throw ParamServiceError("node " + node_ + " has no service " + c.service() + " (is the node on the domain? " +
                            "`exabot_node list` shows the nodes)");
  }
  auto reply = c.call(request, timeout_);
  if (!reply) throw ParamServiceError(c.service() + " did not answer in time");
  return *reply;
}

template <class RequestPubSub, class ResponsePubSub, class Response, class Request>
Response ParamClient::exchange(const std::string& service, const std::string& type, const Request& request) {
  const auto bytes = call(service, type, service::to_bytes<RequestPubSub>(request));
  auto m = service::from_bytes<ResponsePubSub, Response>(bytes);
  if (!m) throw ParamServiceError(node_ + "/" + service + ": the reply is not the service's response type");
  return *m;
}

bool ParamClient::available() {
  return client("list_parameters", "rcl_interfaces/srv/ListParameters").wait_for_service(timeout_);
}

std::vector<std::string> ParamClient::list() {
  srv::ListParameters_Request req;
  req.depth(0);  // DEPTH_RECURSIVE
  auto names = exchange<srv::ListParameters_RequestPubSubType, srv::ListParameters_ResponsePubSubType,
                        srv::ListParameters_Response>("list_parameters", "rcl_interfaces/srv/ListParameters", req)
                   .result()
                   .names();
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<rcl_interfaces::msg::ParameterValue> ParamClient::get(const std::vector<std::string>& names) {
  srv::GetParameters_Request req;
  req.names(names);
  return exchange<srv::GetParameters_RequestPubSubType, srv::GetParameters_ResponsePubSubType,
                  srv::GetParameters_Response>("get_parameters", "rcl_interfaces/srv/GetParameters", req)
      .values();
}

std::vector<uint8_t> ParamClient::types(const std::vector<std::string>& names) {
  srv::GetParameterTypes_Request req;
  req.names(names);
  auto types = exchange<srv::GetParameterTypes_RequestPubSubType, srv::GetParameterTypes_ResponsePubSubType,
                        srv::GetParameterTypes_Response>("get_parameter_types", "rcl_interfaces/srv/GetParameterTypes", req)
                   .types();
  expect_count(types.size(), names.size(), node_ + "/get_parameter_types");
  return types;
}

std::vector<rcl_interfaces::msg::SetParametersResult> ParamClient::set(
    const std::vector<rcl_interfaces::msg::Parameter>& params) {
  srv::SetParameters_Request req;
  req.parameters(params);
  auto results = exchange<srv::SetParameters_RequestPubSubType, srv::SetParameters_ResponsePubSubType,
                          srv::SetParameters_Response>("set_parameters", "rcl_interfaces/srv/SetParameters", req)
                     .results();
  expect_count(results.size(), params.size(), node_ + "/set_parameters");
  return results;
}

std::vector<rcl_interfaces::msg::ParameterDescriptor> ParamClient::describe(const std::vector<std::string>& names) {
  srv::DescribeParameters_Request req;
  req.names(names);
  auto d = exchange<srv::DescribeParameters_RequestPubSubType, srv::DescribeParameters_ResponsePubSubType,
                    srv::DescribeParameters_Response>("describe_parameters", "rcl_interfaces/srv/DescribeParameters", req)
               .descriptors();
  expect_count(d.size(), names.size(), node_ + "/describe_parameters");
  return d;
}

}  // namespace exabot::param
