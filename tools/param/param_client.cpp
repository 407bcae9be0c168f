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

template <class PubSub, class Msg>
Msg decode(const std::vector<uint8_t>& bytes, const std::string& service) {
  auto m = service::from_bytes<PubSub, Msg>(bytes);
  if (!m) throw ParamServiceError(service + ": the reply is not the service's response type");
  return *m;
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

bool ParamClient::available() {
  return client("list_parameters", "rcl_interfaces/srv/ListParameters").wait_for_service(timeout_);
}

std::vector<std::string> ParamClient::list() {
  srv::ListParameters_Request req;
  req.depth(0);  // DEPTH_RECURSIVE
  const auto bytes = call("list_parameters", "rcl_interfaces/srv/ListParameters",
                          service::to_bytes<srv::ListParameters_RequestPubSubType>(req));
  auto names = decode<srv::ListParameters_ResponsePubSubType, srv::ListParameters_Response>(bytes, node_ + "/list_parameters")
                   .result()
                   .names();
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<rcl_interfaces::msg::ParameterValue> ParamClient::get(const std::vector<std::string>& names) {
  srv::GetParameters_Request req;
  req.names(names);
  const auto bytes = call("get_parameters", "rcl_interfaces/srv/GetParameters",
                          service::to_bytes<srv::GetParameters_RequestPubSubType>(req));
  auto values = decode<srv::GetParameters_ResponsePubSubType, srv::GetParameters_Response>(bytes, node_ + "/get_parameters")
                    .values();
  return values;
}

std::vector<uint8_t> ParamClient::types(const std::vector<std::string>& names) {
  srv::GetParameterTypes_Request req;
  req.names(names);
  const auto bytes = call("get_parameter_types", "rcl_interfaces/srv/GetParameterTypes",
                          service::to_bytes<srv::GetParameterTypes_RequestPubSubType>(req));
  auto types = decode<srv::GetParameterTypes_ResponsePubSubType, srv::GetParameterTypes_Response>(
                   bytes, node_ + "/get_parameter_types")
                   .types();
  if (types.size() != names.size()) throw ParamServiceError(node_ + "/get_parameter_types answered a wrong count");
  return types;
}

std::vector<rcl_interfaces::msg::SetParametersResult> ParamClient::set(
    const std::vector<rcl_interfaces::msg::Parameter>& params) {
  srv::SetParameters_Request req;
  req.parameters(params);
  const auto bytes = call("set_parameters", "rcl_interfaces/srv/SetParameters",
                          service::to_bytes<srv::SetParameters_RequestPubSubType>(req));
  auto results = decode<srv::SetParameters_ResponsePubSubType, srv::SetParameters_Response>(bytes, node_ + "/set_parameters")
                     .results();
  if (results.size() != params.size()) throw ParamServiceError(node_ + "/set_parameters answered a wrong count");
  return results;
}

std::vector<rcl_interfaces::msg::ParameterDescriptor> ParamClient::describe(const std::vector<std::string>& names) {
  srv::DescribeParameters_Request req;
  req.names(names);
  const auto bytes = call("describe_parameters", "rcl_interfaces/srv/DescribeParameters",
                          service::to_bytes<srv::DescribeParameters_RequestPubSubType>(req));
  auto d = decode<srv::DescribeParameters_ResponsePubSubType, srv::DescribeParameters_Response>(
               bytes, node_ + "/describe_parameters")
               .descriptors();
  if (d.size() != names.size()) throw ParamServiceError(node_ + "/describe_parameters answered a wrong count");
  return d;
}

}  // namespace exabot::param
