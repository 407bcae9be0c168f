// Which parameters of the shipped components may change at run time (issue 17), as their READMEs
// say: the four components loaded from their libraries, each node's list_parameters and
// describe_parameters called over DDS; exactly the documented ones are not read_only, and a set
// of one of them reaches the component (set_parameters succeeds, get_parameters shows it).
#include <gtest/gtest.h>

#include <stdlib.h>

#include <future>
#include <map>
#include <set>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "exabot/executor/component.hpp"
#include "exabot/executor/executor.hpp"
#include "exabot/executor/service.hpp"
#include "exabot/testkit/service_call.hpp"
#include "exabot/testkit/test_domain.hpp"

using namespace exabot;
using namespace std::chrono_literals;
namespace PT = rcl_interfaces::msg::ParameterType_Constants;

namespace exabot::runtime_parameters_test {

// Clients of the parameter services of the node named by parameter `node` ("/cmd_mux").
class NodeParams : public Component {
 public:
  explicit NodeParams(Context& ctx) {
    const std::string node = ctx.declare<std::string>("node", "", {"", "node whose parameters are asked"});
    list = ctx.create_client<rcl_interfaces::srv::ListParameters>(node + "/list_parameters");
    describe = ctx.create_client<rcl_interfaces::srv::DescribeParameters>(node + "/describe_parameters");
    set = ctx.create_client<rcl_interfaces::srv::SetParameters>(node + "/set_parameters");
    get = ctx.create_client<rcl_interfaces::srv::GetParameters>(node + "/get_parameters");
  }
  Client<rcl_interfaces::srv::ListParameters>::SharedPtr list;
  Client<rcl_interfaces::srv::DescribeParameters>::SharedPtr describe;
  Client<rcl_interfaces::srv::SetParameters>::SharedPtr set;
  Client<rcl_interfaces::srv::GetParameters>::SharedPtr get;
};

}  // namespace exabot::runtime_parameters_test

EXABOT_REGISTER_TESTING_COMPONENT(exabot::runtime_parameters_test::NodeParams)

namespace {

using exabot::testing::call_service;

std::string image_folder() {
  char tmpl[] = "/tmp/exabot_runtime_params_XXXXXX";
  const char* made = mkdtemp(tmpl);
  const std::string dir = made != nullptr ? made : "/tmp";
  cv::imwrite(dir + "/frame_0.png", cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3)));
  return dir;
}

std::string component(const std::string& name, const std::string& library, const std::string& cls,
                      const std::string& params) {
  return "  - name: " + name + "\n    plugin: {library: " + library + ", class: " + cls + "}\n    parameters: " + params +
         "\n";
}

}  // namespace

TEST(RuntimeParameters, GivenTheShippedComponents_ThenExactlyTheDocumentedParametersMayChangeAndASetReachesThem) {
  exabot::testing::claim_domain();
  // The dynamic parameters of each node, as its README says ("At run time").
  const std::map<std::string, std::set<std::string>> dynamic{
      {"image_source", {"rate_hz"}},
      {"cmd_mux", {"teleop_timeout_s", "primitive_timeout_s"}},
      {"path_follower", {"control.alpha", "control.beta", "max_linear_m_s", "max_angular_rad_s"}},
      {"landmark_navigator",
       {"forward_speed_mps", "steering_gain_radps_per_px", "max_angular_speed_radps", "turn_gain_per_s",
        "max_turn_speed_radps", "turn_tolerance_rad"}},
  };
  Executor robot(parse_composition(
      "threads: 2\ntransport: default\ncomponents:\n" +
          component("image_source", "exabot_image_source_component", "exabot::image_source::ImageSource",
                    "{path: " + image_folder() + "}") +
          component("cmd_mux", "exabot_cmd_mux_component", "exabot::cmd_mux::CmdMuxComponent", "{}") +
          component("path_follower", "exabot_path_follower_component", "exabot::path_follower::PathFollower", "{}") +
          component("landmark_navigator", "exabot_landmark_navigator_component",
                    "exabot::landmark_navigator::LandmarkNavigator", "{autostart: false}"),
      "robot.yaml"));
  std::string clients_yaml = "threads: 2\ntransport: default\ncomponents:\n";
  for (const auto& [node, names] : dynamic) {
    clients_yaml += component("params_of_" + node, "builtin", "exabot::runtime_parameters_test::NodeParams",
                              "{node: /" + node + "}");
  }
  Executor clients(parse_composition(clients_yaml, "clients.yaml"));
  robot.start();
  clients.start();

  for (const auto& [node, expected] : dynamic) {
    SCOPED_TRACE(node);
    auto& c = *dynamic_cast<runtime_parameters_test::NodeParams*>(clients.component("params_of_" + node));
    ASSERT_TRUE(c.list->wait_for_service(10s) && c.describe->wait_for_service(10s) && c.set->wait_for_service(10s) &&
                c.get->wait_for_service(10s));
    const auto listed = call_service(*c.list, rcl_interfaces::srv::ListParameters_Request());
    ASSERT_NE(listed, nullptr);
    EXPECT_GT(listed->result().names().size(), expected.size());
    rcl_interfaces::srv::DescribeParameters_Request drq;
    drq.names(listed->result().names());
    const auto described = call_service(*c.describe, drq);
    ASSERT_NE(described, nullptr);
    ASSERT_EQ(described->descriptors().size(), listed->result().names().size());
    std::set<std::string> changeable;
    for (const auto& d : described->descriptors()) {
      if (!d.read_only()) changeable.insert(d.name());
    }
    EXPECT_EQ(changeable, expected);

    // A value inside its range, for the first dynamic parameter: 1.1 x its value (a rate 11 Hz, a
    // timeout 0.55 s, a gain ...), accepted and then read back.
    const std::string name = *expected.begin();
    rcl_interfaces::srv::GetParameters_Request grq;
    grq.names({name});
    const auto before = call_service(*c.get, grq);
    ASSERT_NE(before, nullptr);
    ASSERT_EQ(before->values().size(), 1u);
    ASSERT_EQ(before->values()[0].type(), PT::PARAMETER_DOUBLE);
    const double next = before->values()[0].double_value() * 1.1;
    rcl_interfaces::srv::SetParameters_Request srq;
    rcl_interfaces::msg::Parameter p;
    p.name(name);
    p.value().type(PT::PARAMETER_DOUBLE);
    p.value().double_value(next);
    srq.parameters({p});
    const auto set = call_service(*c.set, srq);
    ASSERT_NE(set, nullptr);
    ASSERT_EQ(set->results().size(), 1u);
    EXPECT_TRUE(set->results()[0].successful()) << name << ": " << set->results()[0].reason();
    const auto after = call_service(*c.get, grq);
    ASSERT_NE(after, nullptr);
    EXPECT_EQ(after->values().at(0).double_value(), next) << name;
  }
  clients.shutdown();
  robot.shutdown();
}
