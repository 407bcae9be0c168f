// Runtime parameters (issue 17): the middleware-free ParameterStore (get, list with prefixes and
// depth as rclcpp, set with the declarations' checks, read-only refusals with the reason, all or
// nothing across handlers), the rcl_interfaces conversions, and the six parameter services and
// /parameter_events of a running node, called by clients in another executor over real Fast DDS.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <future>
#include <limits>
#include <mutex>

#include "exabot/executor/component.hpp"
#include "exabot/executor/executor.hpp"
#include "exabot/executor/service.hpp"
#include "exabot/testkit/service_call.hpp"
#include "exabot/testkit/eventually.hpp"
#include "exabot/testkit/test_domain.hpp"
#include "parameter_server.hpp"

using namespace exabot;
using namespace std::chrono_literals;
using detail::ParameterStore;
using exabot::testing::eventually;
namespace PT = rcl_interfaces::msg::ParameterType_Constants;

namespace {

std::vector<ParamDeclaration> declarations() {
  auto decl = [](std::string name, ParamValue v, ParamInfo info) {
    return ParamDeclaration{std::move(name), param_type_name(v), v, v, std::move(info)};
  };
  return {decl("gain", 0.5, {"1/s", "proportional gain", 0.0, 1.0}),
          decl("count", int64_t{3}, ParamInfo("", "how many").at_least(0).below(100)),
          decl("mode", std::string("fast"), ParamInfo("", "speed mode").one_of({"fast", "slow"})),
          decl("map_path", std::string("/maps/a"), {"", "map folder"}),
          decl("weights", std::vector<double>{1.0, 2.0}, ParamInfo("", "weights", 0.0, 10.0).elements(2)),
          decl("limits.linear_mps", 0.3, ParamInfo("m/s", "linear limit").above(0.0).at_most(1.3)),
          decl("limits.angular.max_radps", 0.8, {"rad/s", "angular limit", 0.0, 6.0})};
}

// What a handler was given, and whether it takes it.
struct Recorder {
  std::vector<std::vector<ParameterChange>> calls;
  std::string refuse;  // non-empty: refuse every call with this reason
  ParameterChangeHandler handler() {
    return [this](const std::vector<ParameterChange>& c) {
      calls.push_back(c);
      return refuse;
    };
  }
};

double value_of(const ParameterStore& s, const std::string& name) { return std::get<double>(s.find(name)->value); }

}  // namespace

TEST(ParameterStore, GivenADynamicDouble_WhenSetInRange_ThenTheHandlerGetsItAndTheDeclarationHoldsIt) {
  auto decls = declarations();
  ParameterStore store("nav", decls);
  Recorder r;
  store.allow_changes({"gain", "count"}, r.handler(), "read once at start: restart with --set NAME=VALUE");
  std::vector<ParameterChange> accepted;
  EXPECT_EQ(store.set({{"gain", 0.25}}, &accepted), "");
  ASSERT_EQ(r.calls.size(), 1u);
  ASSERT_EQ(r.calls[0].size(), 1u);
  EXPECT_EQ(r.calls[0][0].name, "gain");
  EXPECT_EQ(std::get<double>(r.calls[0][0].value), 0.25);
  EXPECT_EQ(value_of(store, "gain"), 0.25) << "describe / get see the new value";
  ASSERT_EQ(accepted.size(), 1u);
  // An integer where a double is declared is the same number (ros2 param set /nav gain 1).
  EXPECT_EQ(store.set({{"gain", int64_t{1}}}), "");
  EXPECT_TRUE(std::holds_alternative<double>(store.find("gain")->value));
  EXPECT_EQ(value_of(store, "gain"), 1.0);
}

TEST(ParameterStore, GivenBadValues_ThenEachIsRefusedWithItsReasonAndNothingChanges) {
  auto decls = declarations();
  ParameterStore store("nav", decls);
  Recorder r;
  store.allow_changes({"gain", "count", "mode", "weights"}, r.handler(), "read once at start: restart with --set NAME=VALUE");
  struct Case {
    ParameterChange change;
    std::string reason_part;
  };
  const std::vector<Case> cases{
      {{"gain", 1.5}, "parameter 'gain': value 1.5 is out of range [0, 1]"},
      {{"gain", -0.1}, "out of range"},
      {{"gain", std::string("high")}, "parameter 'gain' is a double, got a string (high)"},
      {{"count", 2.5}, "parameter 'count' is an integer, got a double"},
      {{"count", int64_t{100}}, "out of range [0, 100)"},
      {{"mode", std::string("medium")}, "medium"},
      {{"weights", std::vector<double>{1.0}}, "parameter 'weights'"},
      {{"weights", std::vector<double>{1.0, 11.0}}, "out of range"},
      {{"map_path", std::string("/maps/b")},
       "parameter 'map_path' is read-only: read once at start: restart with --set nav.map_path=VALUE"},
      {{"no_such", 1.0}, "parameter 'no_such' is not declared by node 'nav'"},
  };
  for (const auto& c : cases) {
    const ParamValue before = store.find("gain")->value;
    const std::string why = store.set({c.change});
    EXPECT_NE(why.find(c.reason_part), std::string::npos) << c.change.name << ": " << why;
    EXPECT_EQ(store.find("gain")->value, before);
  }
  EXPECT_TRUE(r.calls.empty()) << "a value refused by its declaration never reaches the component";
  EXPECT_EQ(std::get<std::string>(store.find("map_path")->value), "/maps/a");
}

TEST(ParameterStore, GivenTwoHandlers_WhenTheSecondRefuses_ThenTheFirstGetsItsPreviousValuesBackAndNothingChanges) {
  auto decls = declarations();
  ParameterStore store("nav", decls);
  Recorder first, second;
  store.allow_changes({"gain"}, first.handler(), "r");
  store.allow_changes({"count"}, second.handler(), "r");
  second.refuse = "count 7 is unlucky";
  EXPECT_EQ(store.set({{"gain", 0.1}, {"count", int64_t{7}}}), "count 7 is unlucky");
  ASSERT_EQ(first.calls.size(), 2u) << "took 0.1, then got 0.5 back";
  EXPECT_EQ(std::get<double>(first.calls[0][0].value), 0.1);
  EXPECT_EQ(std::get<double>(first.calls[1][0].value), 0.5);
  EXPECT_EQ(value_of(store, "gain"), 0.5);
  EXPECT_EQ(std::get<int64_t>(store.find("count")->value), 3);

  // One bad value in an atomic set: no handler is called at all.
  first.calls.clear();
  second.calls.clear();
  second.refuse.clear();
  EXPECT_NE(store.set({{"gain", 0.2}, {"count", int64_t{-1}}}), "");
  EXPECT_TRUE(first.calls.empty());
  EXPECT_TRUE(second.calls.empty());

  // A name given twice: the last value, once.
  EXPECT_EQ(store.set({{"gain", 0.2}, {"count", int64_t{4}}, {"gain", 0.3}}), "");
  ASSERT_EQ(first.calls.size(), 1u);
  ASSERT_EQ(first.calls[0].size(), 1u);
  EXPECT_EQ(std::get<double>(first.calls[0][0].value), 0.3);
  EXPECT_EQ(value_of(store, "gain"), 0.3);
}

TEST(ParameterStore, GivenAHandlerThatThrows_ThenTheChangeIsRefusedWithTheMessage) {
  auto decls = declarations();
  ParameterStore store("nav", decls);
  store.allow_changes({"gain"}, [](const std::vector<ParameterChange>&) -> std::string { throw std::runtime_error("core says no"); }, "r");
  EXPECT_EQ(store.set({{"gain", 0.1}}), "core says no");
  EXPECT_EQ(value_of(store, "gain"), 0.5);
}

TEST(ParameterStore, GivenAllowChangesOfAnUndeclaredOrRepeatedName_ThenItIsAParameterError) {
  auto decls = declarations();
  ParameterStore store("nav", decls);
  Recorder r;
  EXPECT_THROW(store.allow_changes({"nope"}, r.handler(), "r"), ParameterError);
  EXPECT_THROW(store.allow_changes({"gain", "gain"}, r.handler(), "r"), ParameterError);
  store.allow_changes({"gain"}, r.handler(), "r");
  EXPECT_THROW(store.allow_changes({"gain"}, r.handler(), "r"), ParameterError);
  EXPECT_TRUE(store.is_dynamic("gain"));
  EXPECT_FALSE(store.is_dynamic("count"));
}

TEST(ParameterStore, ListByPrefixAndDepth_AsRclcpp) {
  auto decls = declarations();
  const ParameterStore store("nav", decls);
  using Names = std::vector<std::string>;
  struct Case {
    Names prefixes;
    uint64_t depth;
    Names names;
  };
  const std::vector<Case> cases{
      {{}, 0, {"gain", "count", "mode", "map_path", "weights", "limits.linear_mps", "limits.angular.max_radps"}},
      {{}, 1, {"gain", "count", "mode", "map_path", "weights"}},
      {{}, 2, {"gain", "count", "mode", "map_path", "weights", "limits.linear_mps"}},
      {{"limits"}, 0, {"limits.linear_mps", "limits.angular.max_radps"}},
      {{"limits"}, 1, {"limits.linear_mps"}},
      {{"limits.angular"}, 1, {"limits.angular.max_radps"}},
      {{"lim"}, 0, {}},
      {{"gain", "limits.angular"}, 0, {"gain", "limits.angular.max_radps"}},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(store.list(c.prefixes, c.depth).names, c.names) << "depth " << c.depth;
  }
  EXPECT_EQ(store.list({}, 0).prefixes, (Names{"limits", "limits.angular"}));
}

TEST(ParameterMessages, EveryValueTypeRoundTripsAndTheOthersAreRefusedWithTheReason) {
  const std::vector<ParamValue> values{true, int64_t{-7}, 0.125, std::string("star"), std::vector<double>{1.5, -2.0},
                                       std::vector<int64_t>{3, 4}, std::vector<std::string>{"a", "b"}};
  const std::vector<uint8_t> codes{PT::PARAMETER_BOOL,         PT::PARAMETER_INTEGER,       PT::PARAMETER_DOUBLE,
                                   PT::PARAMETER_STRING,       PT::PARAMETER_DOUBLE_ARRAY,  PT::PARAMETER_INTEGER_ARRAY,
                                   PT::PARAMETER_STRING_ARRAY};
  for (std::size_t i = 0; i < values.size(); ++i) {
    rcl_interfaces::msg::ParameterValue m;
    detail::to_message(values[i], m);
    EXPECT_EQ(m.type(), codes[i]) << param_type_name(values[i]);
    ParamValue back;
    EXPECT_EQ(detail::from_message(m, back), "");
    EXPECT_EQ(back, values[i]);
  }
  rcl_interfaces::msg::ParameterValue m;
  ParamValue out;
  m.type(PT::PARAMETER_NOT_SET);
  EXPECT_NE(detail::from_message(m, out).find("cannot be undeclared"), std::string::npos);
  m.type(PT::PARAMETER_BYTE_ARRAY);
  EXPECT_NE(detail::from_message(m, out).find("byte_array"), std::string::npos);
  m.type(PT::PARAMETER_BOOL_ARRAY);
  EXPECT_NE(detail::from_message(m, out).find("not supported"), std::string::npos);
  m.type(42);
  EXPECT_NE(detail::from_message(m, out).find("42"), std::string::npos);
}

TEST(ParameterMessages, DescriptorsCarryDescriptionUnitConstraintsAndExactRanges) {
  const auto decls = declarations();
  auto find = [&](const std::string& n) -> const ParamDeclaration& {
    for (const auto& d : decls) if (d.name == n) return d;
    throw std::logic_error(n);
  };
  rcl_interfaces::msg::ParameterDescriptor d;
  detail::describe(find("gain"), false, d);
  EXPECT_EQ(d.name(), "gain");
  EXPECT_EQ(d.type(), PT::PARAMETER_DOUBLE);
  EXPECT_EQ(d.description(), "proportional gain [1/s]");
  EXPECT_EQ(d.additional_constraints(), "range [0, 1]");
  EXPECT_FALSE(d.read_only());
  ASSERT_EQ(d.floating_point_range().size(), 1u);
  EXPECT_EQ(d.floating_point_range()[0].from_value(), 0.0);
  EXPECT_EQ(d.floating_point_range()[0].to_value(), 1.0);
  EXPECT_TRUE(d.integer_range().empty());

  // (0, 1.3]: the open bound is the next double above 0.
  detail::describe(find("limits.linear_mps"), true, d);
  EXPECT_TRUE(d.read_only());
  ASSERT_EQ(d.floating_point_range().size(), 1u);
  EXPECT_GT(d.floating_point_range()[0].from_value(), 0.0);
  EXPECT_EQ(d.floating_point_range()[0].from_value(), std::nextafter(0.0, 1.0));
  EXPECT_EQ(d.floating_point_range()[0].to_value(), 1.3);

  // [0, 100) of an integer: 0..99.
  detail::describe(find("count"), true, d);
  EXPECT_EQ(d.type(), PT::PARAMETER_INTEGER);
  ASSERT_EQ(d.integer_range().size(), 1u);
  EXPECT_EQ(d.integer_range()[0].from_value(), 0);
  EXPECT_EQ(d.integer_range()[0].to_value(), 99);
  EXPECT_TRUE(d.floating_point_range().empty());

  detail::describe(find("mode"), true, d);
  EXPECT_EQ(d.additional_constraints(), "one of [fast, slow]");
  EXPECT_TRUE(d.floating_point_range().empty() && d.integer_range().empty());
  detail::describe(find("weights"), true, d);
  EXPECT_EQ(d.type(), PT::PARAMETER_DOUBLE_ARRAY);
  EXPECT_EQ(d.additional_constraints(), "range [0, 10]; exactly 2 elements");
}

// ---------------------------------------------------------------- over DDS

namespace exabot::param_test {

struct TunableConfig {
  double gain = 0.5;
  std::vector<double> weights{1.0, 2.0};
  std::string map_path = "/maps/a";
};

const config::ParamTable<TunableConfig>& tunable_table() {
  static const auto t = config::ParamTable<TunableConfig>()
                            .add("gain", [](auto& c) -> auto& { return c.gain; }, {"1/s", "proportional gain", 0.0, 1.0})
                            .add("weights", [](auto& c) -> auto& { return c.weights; },
                                 ParamInfo("", "weights", 0.0, 10.0).elements(2))
                            .add("map_path", [](auto& c) -> auto& { return c.map_path; }, {"", "map folder"})
                            .check([](const TunableConfig& c) {
                              if (c.weights[0] + c.weights[1] <= 0.0) throw config::ConfigError("weights", "sum must be > 0");
                            });
  return t;
}

// gain and weights change through its table; count through a handler of its own that refuses 13.
class Tunable : public Component {
 public:
  explicit Tunable(Context& ctx) {
    config_ = ctx.declare_table(tunable_table());
    count_ = ctx.declare<int64_t>("count", 3, ParamInfo("", "how many").at_least(0).below(100));
    ctx.allow_table_changes(tunable_table(), config_, {"gain", "weights"},
                            [this](const TunableConfig& c) { applied_gain = c.gain; });
    ctx.allow_parameter_changes({"count"}, [this](const std::vector<ParameterChange>& changes) -> std::string {
      const int64_t n = std::get<int64_t>(changes.front().value);
      if (n == 13) return "count 13 is unlucky";
      count_ = n;
      return "";
    });
  }
  std::atomic<double> applied_gain{0.5};

 private:
  TunableConfig config_;
  int64_t count_ = 0;
};

// Clients of the six services of /tunable and a reader of /parameter_events.
class ParamClient : public Component {
 public:
  explicit ParamClient(Context& ctx)
      : get(ctx.create_client<rcl_interfaces::srv::GetParameters>("/tunable/get_parameters")),
        types(ctx.create_client<rcl_interfaces::srv::GetParameterTypes>("/tunable/get_parameter_types")),
        set(ctx.create_client<rcl_interfaces::srv::SetParameters>("/tunable/set_parameters")),
        set_atomically(ctx.create_client<rcl_interfaces::srv::SetParametersAtomically>("/tunable/set_parameters_atomically")),
        list(ctx.create_client<rcl_interfaces::srv::ListParameters>("/tunable/list_parameters")),
        describe(ctx.create_client<rcl_interfaces::srv::DescribeParameters>("/tunable/describe_parameters")) {
    QoS q = QoS::default_profile();
    q.reliability = QoS::Reliability::Reliable;
    q.depth = 1000;
    events_sub_ = ctx.create_subscription<rcl_interfaces::msg::ParameterEvent>(
        "/parameter_events", q, [this](std::shared_ptr<const rcl_interfaces::msg::ParameterEvent> e) {
          std::lock_guard<std::mutex> lock(mutex_);
          events_.push_back(std::move(e));
        });
  }
  std::vector<std::shared_ptr<const rcl_interfaces::msg::ParameterEvent>> events() {
    std::lock_guard<std::mutex> lock(mutex_);
    return events_;
  }
  std::size_t event_publishers() const { return events_sub_->publisher_count(); }

  Client<rcl_interfaces::srv::GetParameters>::SharedPtr get;
  Client<rcl_interfaces::srv::GetParameterTypes>::SharedPtr types;
  Client<rcl_interfaces::srv::SetParameters>::SharedPtr set;
  Client<rcl_interfaces::srv::SetParametersAtomically>::SharedPtr set_atomically;
  Client<rcl_interfaces::srv::ListParameters>::SharedPtr list;
  Client<rcl_interfaces::srv::DescribeParameters>::SharedPtr describe;

 private:
  Subscription<rcl_interfaces::msg::ParameterEvent>::SharedPtr events_sub_;
  std::mutex mutex_;
  std::vector<std::shared_ptr<const rcl_interfaces::msg::ParameterEvent>> events_;
};

}  // namespace exabot::param_test

EXABOT_REGISTER_TESTING_COMPONENT(exabot::param_test::Tunable)
EXABOT_REGISTER_TESTING_COMPONENT(exabot::param_test::ParamClient)

namespace {

CompositionSpec composition(const std::string& name, const std::string& cls) {
  return parse_composition("threads: 2\ntransport: default\ncomponents:\n  - name: " + name +
                               "\n    plugin: {library: builtin, class: exabot::param_test::" + cls + "}\n",
                           name + ".yaml");
}

using exabot::testing::call_service;

rcl_interfaces::msg::Parameter parameter(const std::string& name, const ParamValue& v) {
  rcl_interfaces::msg::Parameter p;
  p.name(name);
  detail::to_message(v, p.value());
  return p;
}

}  // namespace

TEST(ParameterServer, GivenARunningNode_ThenItsParametersAreListedGotDescribedAndSetOverTheServices) {
  exabot::testing::claim_domain();
  Executor server(composition("tunable", "Tunable"));
  Executor clients(composition("param_client", "ParamClient"));
  server.start();
  clients.start();
  auto* tunable = dynamic_cast<param_test::Tunable*>(server.component("tunable"));
  auto* c = dynamic_cast<param_test::ParamClient*>(clients.component("param_client"));
  ASSERT_NE(tunable, nullptr);
  ASSERT_NE(c, nullptr);
  ASSERT_TRUE(c->get->wait_for_service(10s) && c->types->wait_for_service(10s) && c->set->wait_for_service(10s) &&
              c->set_atomically->wait_for_service(10s) && c->list->wait_for_service(10s) &&
              c->describe->wait_for_service(10s));
  ASSERT_TRUE(eventually([&] { return c->event_publishers() > 0; }));

  // list_parameters (recursive): every declaration, in order.
  rcl_interfaces::srv::ListParameters_Request lrq;
  const auto l = call_service(*c->list, lrq);
  ASSERT_NE(l, nullptr);
  EXPECT_EQ(l->result().names(), (std::vector<std::string>{"gain", "weights", "map_path", "count"}));

  // get_parameters / get_parameter_types: values and types; an undeclared name: empty answer (rclcpp).
  rcl_interfaces::srv::GetParameters_Request grq;
  grq.names({"gain", "count", "map_path"});
  auto g = call_service(*c->get, grq);
  ASSERT_NE(g, nullptr);
  ASSERT_EQ(g->values().size(), 3u);
  EXPECT_EQ(g->values()[0].type(), PT::PARAMETER_DOUBLE);
  EXPECT_EQ(g->values()[0].double_value(), 0.5);
  EXPECT_EQ(g->values()[1].integer_value(), 3);
  EXPECT_EQ(g->values()[2].string_value(), "/maps/a");
  grq.names({"gain", "nope"});
  g = call_service(*c->get, grq);
  ASSERT_NE(g, nullptr);
  EXPECT_TRUE(g->values().empty());
  rcl_interfaces::srv::GetParameterTypes_Request trq;
  trq.names({"weights", "count"});
  const auto t = call_service(*c->types, trq);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->types(), (std::vector<uint8_t>{PT::PARAMETER_DOUBLE_ARRAY, PT::PARAMETER_INTEGER}));

  // describe_parameters: read_only says which may change.
  rcl_interfaces::srv::DescribeParameters_Request drq;
  drq.names({"gain", "map_path"});
  const auto d = call_service(*c->describe, drq);
  ASSERT_NE(d, nullptr);
  ASSERT_EQ(d->descriptors().size(), 2u);
  EXPECT_FALSE(d->descriptors()[0].read_only());
  EXPECT_EQ(d->descriptors()[0].floating_point_range().at(0).to_value(), 1.0);
  EXPECT_TRUE(d->descriptors()[1].read_only());

  // set_parameters: each on its own; the accepted one reaches the component.
  rcl_interfaces::srv::SetParameters_Request srq;
  srq.parameters({parameter("gain", 0.25), parameter("gain", 2.0), parameter("map_path", std::string("/maps/b")),
                  parameter("count", 2.5), parameter("weights", std::vector<double>{0.0, 0.0})});
  const auto s = call_service(*c->set, srq);
  ASSERT_NE(s, nullptr);
  ASSERT_EQ(s->results().size(), 5u);
  EXPECT_TRUE(s->results()[0].successful()) << s->results()[0].reason();
  EXPECT_FALSE(s->results()[1].successful());
  EXPECT_EQ(s->results()[1].reason(), "parameter 'gain': value 2 is out of range [0, 1]");
  EXPECT_FALSE(s->results()[2].successful());
  EXPECT_NE(s->results()[2].reason().find("read-only"), std::string::npos) << s->results()[2].reason();
  EXPECT_NE(s->results()[3].reason().find("is an integer, got a double"), std::string::npos) << s->results()[3].reason();
  EXPECT_EQ(s->results()[4].reason(), "weights: sum must be > 0") << "the table's cross-field rule";
  EXPECT_EQ(tunable->applied_gain.load(), 0.25);
  grq.names({"gain"});
  g = call_service(*c->get, grq);
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->values().at(0).double_value(), 0.25);

  // /parameter_events: the change, from /tunable.
  ASSERT_TRUE(eventually([&] {
    for (const auto& e : c->events()) {
      if (e->node() == "/tunable" && !e->changed_parameters().empty() && e->changed_parameters()[0].name() == "gain" &&
          e->changed_parameters()[0].value().double_value() == 0.25) {
        return true;
      }
    }
    return false;
  })) << "no /parameter_events message for gain = 0.25";

  // set_parameters_atomically: the handler of count refuses 13, so gain stays as it was.
  rcl_interfaces::srv::SetParametersAtomically_Request arq;
  arq.parameters({parameter("gain", 0.75), parameter("count", int64_t{13})});
  auto a = call_service(*c->set_atomically, arq);
  ASSERT_NE(a, nullptr);
  EXPECT_FALSE(a->result().successful());
  EXPECT_EQ(a->result().reason(), "count 13 is unlucky");
  EXPECT_EQ(tunable->applied_gain.load(), 0.25) << "gain was taken, then given back";
  g = call_service(*c->get, grq);
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->values().at(0).double_value(), 0.25);
  arq.parameters({parameter("gain", int64_t{1}), parameter("count", int64_t{12})});
  a = call_service(*c->set_atomically, arq);
  ASSERT_NE(a, nullptr);
  EXPECT_TRUE(a->result().successful()) << a->result().reason();
  EXPECT_EQ(tunable->applied_gain.load(), 1.0);

  // Measured, not asserted: round trips of get_parameters and set_parameters (one parameter).
  std::vector<double> get_ms, set_ms;
  for (int i = 0; i < 50; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    ASSERT_NE(call_service(*c->get, grq), nullptr);
    get_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    srq.parameters({parameter("gain", 0.01 * i)});
    t0 = std::chrono::steady_clock::now();
    ASSERT_NE(call_service(*c->set, srq), nullptr);
    set_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(get_ms.begin(), get_ms.end());
  std::sort(set_ms.begin(), set_ms.end());
  std::fprintf(stderr, "round trip over DDS (two executors, one process): get_parameters median %.2f ms, max %.2f ms; "
               "set_parameters median %.2f ms, max %.2f ms\n", get_ms[25], get_ms.back(), set_ms[25], set_ms.back());

  clients.shutdown();
  server.shutdown();
}
