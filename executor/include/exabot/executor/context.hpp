#pragma once
// What a component sees of the runtime: its name and namespace, declared parameters,
// publishers, subscriptions, timers, a logger and a clock. Modelled on rclcpp::Node, reduced to
// what this project uses.
//
// Threading contract: every callback of one component (subscriptions, timers, posted work) runs
// on an executor thread, one at a time (a mutually exclusive callback group per component, as
// rclcpp's default), never on a Fast DDS listener thread. Different components run in parallel.
//
// Intra-process contract: a message published as std::shared_ptr<const Msg> reaches every
// subscriber of the same executor as that very pointer (no serialization, no copy); readers in
// other processes get it over DDS. Do not modify a message after publishing it.
#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "exabot/config/param_table.hpp"
#include "exabot/executor/errors.hpp"
#include "exabot/executor/logger.hpp"
#include "exabot/executor/parameters.hpp"
#include "exabot/executor/qos.hpp"
#include "exabot/executor/time.hpp"

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace exabot {

// Maps a generated message class to its Fast DDS type support (specialised in messages.hpp).
template <class Msg>
struct MessageTraits;

// Maps a service tag (e.g. std_srvs::srv::SetBool) to its Request, Response and ROS type name
// (generated: exabot/service_traits.hpp, included by exabot/executor/service.hpp).
template <class Srv>
struct ServiceTraits;
// A served service (exabot/executor/service.hpp); the component keeps it for as long as it runs.
template <class Srv>
class Service;
// A client of a service (exabot/executor/service.hpp): call_async(request, callback), with the
// callback given std::shared_ptr<const Response>; service_is_ready().
template <class Srv>
class Client;

namespace detail {
class ComponentNode;
class PublisherImpl;
class SubscriptionImpl;
class TimerImpl;
class ServiceImpl;
class ClientImpl;

// Type-erased description of a message type.
struct TypeOps {
  std::string type_name;  // DDS type name, e.g. sensor_msgs::msg::dds_::Image_
  std::function<eprosima::fastdds::dds::TopicDataType*()> make_type_support;
  std::function<std::shared_ptr<void>()> make_message;
};

// Type-erased description of a service type: its two messages and its ROS type name.
struct ServiceOps {
  TypeOps request;
  TypeOps response;
  std::string type;  // "std_srvs/srv/SetBool"
};
// Fills `response` (a Response) from `request` (a Request).
using ServiceCallback = std::function<void(const void* request, void* response)>;

template <class Msg>
TypeOps type_ops() {
  using PubSub = typename MessageTraits<Msg>::PubSubType;
  return TypeOps{PubSub().getName(),
                 [] { return static_cast<eprosima::fastdds::dds::TopicDataType*>(new PubSub()); },
                 [] { return std::static_pointer_cast<void>(std::make_shared<Msg>()); }};
}
}  // namespace detail

template <class Msg>
class Publisher {
 public:
  using SharedPtr = std::shared_ptr<Publisher<Msg>>;
  explicit Publisher(std::shared_ptr<detail::PublisherImpl> impl) : impl_(std::move(impl)) {}

  // Zero-copy to subscribers in this process; serialized once for remote readers, if any.
  void publish(std::shared_ptr<const Msg> msg);
  void publish(const Msg& msg) { publish(std::make_shared<const Msg>(msg)); }
  void publish(Msg&& msg) { publish(std::make_shared<const Msg>(std::move(msg))); }

  // Subscribers in this process plus matched readers elsewhere (e.g. to publish debug images
  // only while someone looks).
  std::size_t subscription_count() const;
  const std::string& topic() const;

 private:
  std::shared_ptr<detail::PublisherImpl> impl_;
};

template <class Msg>
class Subscription {
 public:
  using SharedPtr = std::shared_ptr<Subscription<Msg>>;
  explicit Subscription(std::shared_ptr<detail::SubscriptionImpl> impl) : impl_(std::move(impl)) {}
  const std::string& topic() const;
  std::size_t publisher_count() const;

 private:
  std::shared_ptr<detail::SubscriptionImpl> impl_;
};

class Timer {
 public:
  using SharedPtr = std::shared_ptr<Timer>;
  explicit Timer(std::shared_ptr<detail::TimerImpl> impl) : impl_(std::move(impl)) {}
  void cancel();
  void reset();  // restart the period from now

 private:
  std::shared_ptr<detail::TimerImpl> impl_;
};

// A new value for a parameter that may change while the component runs (see
// Context::allow_parameter_changes).
struct ParameterChange {
  std::string name;
  ParamValue value;
};
// Returns "" when it took the values, else the reason it refused them (all or nothing).
using ParameterChangeHandler = std::function<std::string(const std::vector<ParameterChange>&)>;

class Context {
 public:
  explicit Context(detail::ComponentNode& node) : node_(node) {}
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  const std::string& name() const;
  const std::string& namespace_() const;
  // "/namespace/name"
  std::string fully_qualified_name() const;

  // Declares a parameter and returns its value (the composition's, or the default). Throws
  // ParameterError when the given value has the wrong type or is out of range. Declare each
  // name once, in the constructor.
  template <class T>
  T declare(const std::string& name, T default_value, ParamInfo info = {}) {
    using Stored = std::conditional_t<std::is_same_v<T, bool>, bool,
                   std::conditional_t<std::is_integral_v<T>, int64_t,
                   std::conditional_t<std::is_floating_point_v<T>, double, T>>>;
    ParamValue v = declare_value(name, ParamValue(Stored(default_value)), info);
    return static_cast<T>(std::get<Stored>(v));
  }
  std::string declare(const std::string& name, const char* default_value, ParamInfo info = {}) {
    return declare<std::string>(name, std::string(default_value), std::move(info));
  }
  // Declares a parameter of the type of `default_value` (any ParamValue alternative).
  ParamValue declare_value(const std::string& name, ParamValue default_value, const ParamInfo& info);

  // Declares every entry of a core's parameter table as `prefix + key`, starting from
  // `defaults`, and returns the configuration the composition gives, validated by the table
  // (ranges, then its cross-field rules). Every problem throws ParameterError naming the
  // parameter key and the table's reason.
  template <class Config>
  Config declare_table(const config::ParamTable<Config>& table, Config defaults = Config{},
                       const std::string& prefix = "") {
    Config c = std::move(defaults);
    for (const auto& e : table.entries()) {
      ParamValue v = declare_value(prefix + e.key, e.get(c), e.info);
      try {
        e.set(c, v);
      } catch (const config::ConfigError& err) {
        throw ParameterError(name(), prefix + e.key, err.reason());
      }
    }
    try {
      table.validate(c);
    } catch (const config::ConfigError& err) {
      throw ParameterError(name(), prefix + err.field(), err.reason());
    }
    return c;
  }

  // Every parameter declared so far, in order.
  const std::vector<ParamDeclaration>& parameters() const;

  // `topic` is relative ("cmd_vel": under the namespace), absolute ("/cmd_vel") or private
  // ("~/debug_image": under the component's name), then remapped by the composition. The
  // composition's per-topic QoS overrides `qos`.
  template <class Msg>
  typename Publisher<Msg>::SharedPtr create_publisher(const std::string& topic,
                                                      QoS qos = QoS::default_profile()) {
    return std::make_shared<Publisher<Msg>>(make_publisher(topic, qos, detail::type_ops<Msg>()));
  }

  template <class Msg, class Callback>
  typename Subscription<Msg>::SharedPtr create_subscription(const std::string& topic, QoS qos,
                                                            Callback&& callback) {
    std::function<void(std::shared_ptr<const Msg>)> typed(std::forward<Callback>(callback));
    auto erased = [typed](const std::shared_ptr<const void>& m) {
      typed(std::static_pointer_cast<const Msg>(m));
    };
    return std::make_shared<Subscription<Msg>>(
        make_subscription(topic, qos, detail::type_ops<Msg>(), std::move(erased)));
  }

  // Periodic callback on the context clock (simulated time when use_sim_time is on).
  Timer::SharedPtr create_timer(std::chrono::nanoseconds period, std::function<void()> callback);
  // Periodic callback on the steady wall clock, whatever the time source.
  Timer::SharedPtr create_wall_timer(std::chrono::nanoseconds period, std::function<void()> callback);

  // Runs `work` on this component's executor strand (e.g. from a component-owned I/O thread).
  void post(std::function<void()> work);

  Time now() const;
  const Clock& clock() const;
  const Logger& logger() const;

  // The resolved, remapped name of `topic` for this component.
  std::string resolve_topic(const std::string& topic) const;

  // Serves `name` (resolved and remapped like a topic: "~/save_map" -> "/<ns>/<node>/save_map")
  // with the ROS 2 service type Srv (a tag of exabot/service_traits.hpp, e.g.
  // std_srvs::srv::SetBool; include exabot/executor/service.hpp). `callback(const Request&,
  // Response&)` runs on this component's strand, like every other callback; the reply is sent
  // when it returns. Wire mapping: rmw_fastrtps' (executor/README.md, "Services").
  template <class Srv, class Callback>
  typename Service<Srv>::SharedPtr create_service(const std::string& name, Callback&& callback) {
    return Service<Srv>::create(*this, name, std::forward<Callback>(callback));
  }
  // A client of the service `name` (resolved like a topic). Response callbacks run on this
  // component's strand.
  template <class Srv>
  typename Client<Srv>::SharedPtr create_client(const std::string& name) {
    return Client<Srv>::create(*this, name);
  }

  // Runtime parameters, served over the ROS 2 parameter services of this component's node
  // (get_parameters, set_parameters, ...; changes announced on /parameter_events).
  // `names` (declared already) may change while the component runs; new values reach `handler`
  // already checked against their declarations (type, range, choices), on the component's
  // strand; it returns "" when it took them, else the reason it refused (all or nothing). Every
  // other parameter is read-only, and a client asking to change one is told `read_only_reason`.
  void allow_parameter_changes(std::vector<std::string> names, ParameterChangeHandler handler,
                               std::string read_only_reason = "read once at start: restart with --set NAME=VALUE");

  // The same for a configuration declared with declare_table: `keys` (table keys, without
  // `prefix`) may change. A change is applied to a copy of `config`, the table's cross-field
  // rules run on it (table.validate), and only then is `config` assigned and `applied(config)`
  // called; a ConfigError becomes the refusal reason, and so does an exception from `applied`
  // (then `config` gets its old values back). `config` must outlive the component's
  // callbacks (a member of the component).
  template <class Config>
  void allow_table_changes(const config::ParamTable<Config>& table, Config& config, std::vector<std::string> keys,
                           std::function<void(const std::type_identity_t<Config>&)> applied = {},
                           const std::string& prefix = "") {
    std::vector<std::string> names;
    names.reserve(keys.size());
    for (const auto& k : keys) names.push_back(prefix + k);
    const config::ParamTable<Config>* t = &table;
    Config* target = &config;
    allow_parameter_changes(
        std::move(names), [t, target, applied = std::move(applied), prefix](const std::vector<ParameterChange>& changes) {
          Config copy = *target;
          try {
            for (const auto& c : changes) {
              const std::string key = c.name.compare(0, prefix.size(), prefix) == 0 ? c.name.substr(prefix.size()) : c.name;
              t->set(copy, key, c.value);
            }
            t->validate(copy);
          } catch (const config::ConfigError& e) {
            return e.field().empty() ? e.reason() : prefix + e.field() + ": " + e.reason();
          }
          Config previous = std::exchange(*target, std::move(copy));
          try {
            if (applied) applied(*target);
          } catch (const std::exception& e) {
            *target = std::move(previous);  // the component refused it: the old values stay
            return std::string(e.what());
          }
          return std::string();
        });
  }

  // Asks the executor to shut down (e.g. a scripted experiment has finished). Non-blocking.
  void request_shutdown(const std::string& reason, int exit_code = 0);
  // The component's job has failed (e.g. the map it was asked to save was not written): logged
  // as an error, and the executor exits with status 1 however the run ends (also on Ctrl-C, or
  // when the failure is reported from stop()). Non-blocking; the run goes on.
  void report_failure(const std::string& reason);

 private:
  std::shared_ptr<detail::PublisherImpl> make_publisher(const std::string& topic, const QoS& qos,
                                                        detail::TypeOps ops);
  std::shared_ptr<detail::SubscriptionImpl> make_subscription(
      const std::string& topic, const QoS& qos, detail::TypeOps ops,
      std::function<void(const std::shared_ptr<const void>&)> callback);

  template <class Srv>
  friend class Service;
  template <class Srv>
  friend class Client;
  std::shared_ptr<detail::ServiceImpl> make_service(const std::string& name, detail::ServiceOps ops,
                                                    detail::ServiceCallback callback);
  std::shared_ptr<detail::ClientImpl> make_client(const std::string& name, detail::ServiceOps ops);

  detail::ComponentNode& node_;
};

// Base of every component. Contract:
// - constructor(Context&): declare parameters, create publishers/subscriptions/timers; no
//   hardware or file access (so that `exabot_executor --check` can construct it safely);
// - start(): open devices/files, begin work; throw ComponentError with the reason on failure;
// - stop(): called in reverse load order on shutdown, while publishing still works (e.g. send a
//   last zero-speed command); callbacks have stopped when it is called.
class Component {
 public:
  virtual ~Component() = default;
  virtual void start() {}
  virtual void stop() {}
};

namespace detail {
using ComponentFactory = std::function<std::unique_ptr<Component>(Context&)>;
// Called by EXABOT_REGISTER_COMPONENT when a component library is loaded.
bool register_component(const std::string& class_name, ComponentFactory factory);
// Called by EXABOT_REGISTER_TESTING_COMPONENT: `testing` marks a class for tests, benchmarks and
// experiments (loadable like any other; `exabot_executor --list` shows it apart).
bool register_component(const std::string& class_name, ComponentFactory factory, bool testing);
std::vector<std::string> registered_components();
bool is_testing_component(const std::string& class_name);
const ComponentFactory* find_component(const std::string& class_name);

void publish_erased(PublisherImpl& impl, std::shared_ptr<const void> msg);
std::size_t publisher_subscription_count(const PublisherImpl& impl);
const std::string& publisher_topic(const PublisherImpl& impl);
const std::string& subscription_topic(const SubscriptionImpl& impl);
std::size_t subscription_publisher_count(const SubscriptionImpl& impl);
}  // namespace detail

template <class Msg>
void Publisher<Msg>::publish(std::shared_ptr<const Msg> msg) {
  detail::publish_erased(*impl_, std::static_pointer_cast<const void>(std::move(msg)));
}
template <class Msg>
std::size_t Publisher<Msg>::subscription_count() const {
  return detail::publisher_subscription_count(*impl_);
}
template <class Msg>
const std::string& Publisher<Msg>::topic() const {
  return detail::publisher_topic(*impl_);
}
template <class Msg>
const std::string& Subscription<Msg>::topic() const {
  return detail::subscription_topic(*impl_);
}
template <class Msg>
std::size_t Subscription<Msg>::publisher_count() const {
  return detail::subscription_publisher_count(*impl_);
}

}  // namespace exabot

// One line at the bottom of a component's .cpp:  EXABOT_REGISTER_COMPONENT(exabot::foo::Foo)
// The class is then loadable by its fully qualified name, as written here.
#define EXABOT_CONCAT_INNER_(a, b) a##b
#define EXABOT_CONCAT_(a, b) EXABOT_CONCAT_INNER_(a, b)
#define EXABOT_REGISTER_COMPONENT(Class)                                                       \
  namespace {                                                                                  \
  const bool EXABOT_CONCAT_(exabot_component_registered_, __LINE__) =                          \
      ::exabot::detail::register_component(                                                    \
          #Class, [](::exabot::Context& ctx) -> std::unique_ptr<::exabot::Component> {         \
            return std::make_unique<Class>(ctx);                                               \
          });                                                                                  \
  }

// The same for a class of tests, benchmarks and experiments (probes, scorers, scripted
// operators): `exabot_executor --list` lists it apart from the robot's components, under --all.
#define EXABOT_REGISTER_TESTING_COMPONENT(Class)                                               \
  namespace {                                                                                  \
  const bool EXABOT_CONCAT_(exabot_component_registered_, __LINE__) =                          \
      ::exabot::detail::register_component(                                                    \
          #Class,                                                                              \
          [](::exabot::Context& ctx) -> std::unique_ptr<::exabot::Component> {                 \
            return std::make_unique<Class>(ctx);                                               \
          },                                                                                   \
          true);                                                                               \
  }
