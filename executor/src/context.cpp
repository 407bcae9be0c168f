#include <charconv>
#include <cmath>
#include <iostream>
#include <sstream>

#include "runtime.hpp"

namespace exabot {

// ---------------------------------------------------------------- Logger

namespace {
std::atomic<int> g_log_level{[] {
  const char* env = std::getenv("EXABOT_LOG_LEVEL");
  if (env == nullptr) return 1;
  std::string s(env);
  if (s == "debug") return 0;
  if (s == "warn") return 2;
  if (s == "error") return 3;
  return 1;
}()};
std::mutex g_log_mutex;
}  // namespace

Logger::Logger(std::string name) : name_(std::move(name)) {}
void Logger::set_level(LogLevel level) { g_log_level = static_cast<int>(level); }
LogLevel Logger::level() { return static_cast<LogLevel>(g_log_level.load()); }

void Logger::log(LogLevel level, const std::string& msg) const {
  if (static_cast<int>(level) < g_log_level.load()) return;
  static const char* names[] = {"DEBUG", "INFO", "WARN", "ERROR"};
  double t = system_now().seconds();
  std::lock_guard<std::mutex> lock(g_log_mutex);
  std::fprintf(stderr, "[%s] [%.3f] [%s]: %s\n", names[static_cast<int>(level)], t, name_.c_str(), msg.c_str());
}

void Logger::throttled(LogLevel level, const std::string& key, std::chrono::milliseconds period,
                       const std::string& msg) const {
  auto now = std::chrono::steady_clock::now();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = last_.find(key);
    if (it != last_.end() && now - it->second < period) return;
    last_[key] = now;
  }
  log(level, msg);
}

void Logger::once(LogLevel level, const std::string& key, const std::string& msg) const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (last_.count("once:" + key) != 0) return;
    last_["once:" + key] = std::chrono::steady_clock::now();
  }
  log(level, msg);
}

// ---------------------------------------------------------------- QoS

QoS QoS::from_preset(const std::string& name) {
  if (name == "default") return default_profile();
  if (name == "sensor_data") return sensor_data();
  if (name == "camera") return camera();
  if (name == "transient_local") return transient_local();
  throw std::invalid_argument("unknown QoS preset '" + name +
                              "' (expected default, sensor_data, camera or transient_local)");
}

std::string QoS::describe() const {
  std::ostringstream os;
  os << (reliability == Reliability::Reliable ? "reliable" : "best_effort") << ", "
     << (durability == Durability::Volatile ? "volatile" : "transient_local") << ", keep_last " << depth;
  if (best_effort_readers) os << ", best_effort readers";
  if (data_sharing) os << ", data sharing";
  return os.str();
}

// ---------------------------------------------------------------- parameters

namespace detail {
namespace {

std::string scalar_text(const YAML::Node& n) { return n.IsScalar() ? n.Scalar() : std::string("<") + (n.IsSequence() ? "list" : "map") + ">"; }

bool parse_bool(const YAML::Node& n, bool& out) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  if (s == "true" || s == "True" || s == "TRUE") { out = true; return true; }
  if (s == "false" || s == "False" || s == "FALSE") { out = false; return true; }
  return false;
}
bool parse_int(const YAML::Node& n, int64_t& out) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}
bool parse_double(const YAML::Node& n, double& out) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(out);
}

// Converts `node` to the type of `like`; returns false with `why` on a type mismatch.
bool convert(const YAML::Node& node, const ParamValue& like, ParamValue& out, std::string& why) {
  auto fail = [&](const std::string& expected) {
    why = "expected " + expected + ", got '" + scalar_text(node) + "'";
    return false;
  };
  switch (like.index()) {
    case 0: { bool b; if (!parse_bool(node, b)) return fail("bool (true/false)"); out = b; return true; }
    case 1: { int64_t i; if (!parse_int(node, i)) return fail("int"); out = i; return true; }
    case 2: { double d; if (!parse_double(node, d)) return fail("double"); out = d; return true; }
    case 3: { if (!node.IsScalar()) return fail("string"); out = node.Scalar(); return true; }
    case 4: case 5: case 6: {
      if (!node.IsSequence()) return fail(param_type_name(like) + " (a YAML list)");
      if (like.index() == 4) {
        std::vector<double> v;
        for (const auto& e : node) { double d; if (!parse_double(e, d)) return fail("a list of doubles"); v.push_back(d); }
        out = v;
      } else if (like.index() == 5) {
        std::vector<int64_t> v;
        for (const auto& e : node) { int64_t i; if (!parse_int(e, i)) return fail("a list of ints"); v.push_back(i); }
        out = v;
      } else {
        std::vector<std::string> v;
        for (const auto& e : node) { if (!e.IsScalar()) return fail("a list of strings"); v.push_back(e.Scalar()); }
        out = v;
      }
      return true;
    }
  }
  return false;
}

std::string check_range(const ParamValue& v, const ParamInfo& info) { return param_check(v, info); }

// Registry of component classes, filled by EXABOT_REGISTER_COMPONENT at library load.
struct Registry {
  std::mutex mutex;
  std::map<std::string, ComponentFactory> factories;
  std::set<std::string> testing;  // classes of tests, benchmarks and experiments
};
Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

bool register_component(const std::string& class_name, ComponentFactory factory) {
  return register_component(class_name, std::move(factory), false);
}

bool register_component(const std::string& class_name, ComponentFactory factory, bool testing) {
  auto& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.factories[class_name] = std::move(factory);
  if (testing) r.testing.insert(class_name);
  else r.testing.erase(class_name);
  return true;
}

bool is_testing_component(const std::string& class_name) {
  auto& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return r.testing.count(class_name) != 0;
}

std::vector<std::string> registered_components() {
  auto& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (auto& [k, v] : r.factories) names.push_back(k);
  return names;
}

const ComponentFactory* find_component(const std::string& class_name) {
  auto& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  auto it = r.factories.find(class_name);
  return it == r.factories.end() ? nullptr : &it->second;
}

void publish_erased(PublisherImpl& impl, std::shared_ptr<const void> msg) { impl.publish(std::move(msg)); }
std::size_t publisher_subscription_count(const PublisherImpl& impl) { return impl.subscription_count(); }
const std::string& publisher_topic(const PublisherImpl& impl) { return impl.topic_; }
const std::string& subscription_topic(const SubscriptionImpl& impl) { return impl.topic_; }
std::size_t subscription_publisher_count(const SubscriptionImpl& impl) {
  return static_cast<std::size_t>(std::max(0, impl.entry_->local_publishers.load()) +
                                  std::max(0, impl.matched_remote_.load()));
}

// ---------------------------------------------------------------- ComponentNode

ComponentNode::ComponentNode(Runtime& rt, std::string name_in, std::string ns_in, YAML::Node params,
                             std::map<std::string, std::string> remaps_in,
                             std::map<std::string, YAML::Node> qos)
    : name(std::move(name_in)),
      ns(ns_in.empty() ? "/" : std::move(ns_in)),
      logger(name),
      given_params(params ? params : YAML::Node(YAML::NodeType::Map)),
      remaps(std::move(remaps_in)),
      qos_overrides(std::move(qos)),
      strand(rt.dispatcher().make_strand()),
      rt_(rt) {}

std::string ComponentNode::origin_dir(const std::string& key, const YAML::Node& given) const {
  const auto it = param_origins.find(key);
  if (it == param_origins.end()) return "";
  return param_origin_text(given) == it->second.text ? it->second.dir : "";
}

std::string ComponentNode::resolve(const std::string& topic) const {
  std::string where = "component '" + name + "'";
  validate_topic_name(topic, where);
  // A remapping may name the topic as the component wrote it or as resolved.
  auto remapped = remaps.find(topic);
  std::string t = remapped != remaps.end() ? remapped->second : topic;
  std::string base = ns == "/" ? "" : ns;
  std::string resolved;
  if (t[0] == '/') resolved = t;
  else if (t[0] == '~') resolved = base + "/" + name + t.substr(1);
  else resolved = base + "/" + t;
  if (remapped == remaps.end()) {
    auto r2 = remaps.find(resolved);
    if (r2 != remaps.end()) resolved = r2->second[0] == '/' ? r2->second : base + "/" + r2->second;
  }
  validate_topic_name(resolved, where);
  return resolved;
}

QoS ComponentNode::effective_qos(const std::string& requested, const std::string& resolved, QoS qos) const {
  auto it = qos_overrides.find(requested);
  if (it == qos_overrides.end()) it = qos_overrides.find(resolved);
  if (it == qos_overrides.end()) return qos;
  const YAML::Node& o = it->second;
  std::string where = "component '" + name + "': qos '" + it->first + "'";
  try {
    if (o["preset"]) qos = QoS::from_preset(o["preset"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw CompositionError(where, e.what());
  }
  if (o["reliability"]) {
    auto r = o["reliability"].as<std::string>();
    if (r == "reliable") { qos.reliability = QoS::Reliability::Reliable; qos.best_effort_readers = false; }
    else if (r == "best_effort") qos.reliability = QoS::Reliability::BestEffort;
    else throw CompositionError(where, "reliability must be reliable or best_effort, got '" + r + "'");
  }
  if (o["durability"]) {
    auto d = o["durability"].as<std::string>();
    if (d == "volatile") qos.durability = QoS::Durability::Volatile;
    else if (d == "transient_local") qos.durability = QoS::Durability::TransientLocal;
    else throw CompositionError(where, "durability must be volatile or transient_local, got '" + d + "'");
  }
  if (o["depth"]) {
    int64_t depth = 0;
    if (!parse_int(o["depth"], depth) || depth < 1 || depth > 10000)
      throw CompositionError(where, "depth must be an int in [1, 10000], got '" + scalar_text(o["depth"]) + "'");
    qos.depth = static_cast<int32_t>(depth);
  }
  return qos;
}

}  // namespace detail

// ---------------------------------------------------------------- Context

const std::string& Context::name() const { return node_.name; }
const std::string& Context::namespace_() const { return node_.ns; }
std::string Context::fully_qualified_name() const {
  return (node_.ns == "/" ? "" : node_.ns) + "/" + node_.name;
}
const std::vector<ParamDeclaration>& Context::parameters() const { return node_.declarations; }

ParamValue Context::declare_value(const std::string& name, ParamValue default_value, const ParamInfo& info) {
  for (auto& d : node_.declarations) {
    if (d.name == name) throw ParameterError(node_.name, name, "declared twice");
  }
  ParamValue value = default_value;
  std::string reason = detail::check_range(default_value, info);
  if (!reason.empty()) throw ParameterError(node_.name, name, "default " + reason);
  const YAML::Node given = node_.given_params[name];
  if (given) {
    std::string why;
    if (!detail::convert(given, default_value, value, why)) throw ParameterError(node_.name, name, why);
    reason = detail::check_range(value, info);
    if (!reason.empty()) throw ParameterError(node_.name, name, reason);
    node_.consumed_params.insert(name);
    // A relative path given in a file is relative to that file's folder, so that a composition
    // runs from any working directory; a --set value is relative to the working directory.
    if (info.path != PathRole::kNone) {
      const std::string dir = node_.origin_dir(name, given);
      if (auto* s = std::get_if<std::string>(&value)) *s = resolve_path_value(*s, info.path, dir);
      if (auto* list = std::get_if<std::vector<std::string>>(&value)) {
        for (auto& s : *list) s = resolve_path_value(s, info.path, dir);
      }
    }
  }
  node_.declarations.push_back(ParamDeclaration{name, param_type_name(default_value), default_value, value, info});
  return value;
}

std::shared_ptr<detail::PublisherImpl> Context::make_publisher(const std::string& topic, const QoS& qos,
                                                               detail::TypeOps ops) {
  std::string resolved = node_.resolve(topic);
  QoS q = node_.effective_qos(topic, resolved, qos);
  auto impl = std::make_shared<detail::PublisherImpl>(node_.runtime(), resolved, std::move(ops), q);
  node_.publishers.push_back(impl);
  return impl;
}

std::shared_ptr<detail::SubscriptionImpl> Context::make_subscription(
    const std::string& topic, const QoS& qos, detail::TypeOps ops,
    std::function<void(const std::shared_ptr<const void>&)> callback) {
  std::string resolved = node_.resolve(topic);
  QoS q = node_.effective_qos(topic, resolved, qos);
  auto impl = std::make_shared<detail::SubscriptionImpl>(node_.runtime(), node_, resolved, std::move(ops), q,
                                                         std::move(callback));
  node_.subscriptions.push_back(impl);
  return impl;
}

namespace {
Timer::SharedPtr make_timer(detail::ComponentNode& node, std::chrono::nanoseconds period, bool sim,
                            std::function<void()> cb) {
  if (period.count() <= 0) throw ComponentError("component '" + node.name + "'", "timer period must be > 0");
  auto t = std::make_shared<detail::TimerImpl>();
  t->period = period;
  t->sim_time = sim;
  t->callback = std::move(cb);
  t->strand = node.strand;
  t->manager = &node.runtime().timers();
  node.timers.push_back(t);
  node.runtime().timers().add(t);
  return std::make_shared<Timer>(t);
}
}  // namespace

Timer::SharedPtr Context::create_timer(std::chrono::nanoseconds period, std::function<void()> callback) {
  return make_timer(node_, period, node_.runtime().clock().use_sim_time(), std::move(callback));
}
Timer::SharedPtr Context::create_wall_timer(std::chrono::nanoseconds period, std::function<void()> callback) {
  return make_timer(node_, period, false, std::move(callback));
}

void Timer::cancel() { impl_->cancelled = true; }
void Timer::reset() {
  impl_->cancelled = false;
  if (impl_->manager != nullptr) impl_->manager->reset(*impl_);
}

void Context::post(std::function<void()> work) { node_.runtime().dispatcher().post(node_.strand, std::move(work)); }
Time Context::now() const { return node_.runtime().clock().now(); }
const Clock& Context::clock() const { return node_.runtime().clock(); }
const Logger& Context::logger() const { return node_.logger; }
std::string Context::resolve_topic(const std::string& topic) const { return node_.resolve(topic); }
void Context::report_failure(const std::string& reason) { node_.runtime().report_failure(node_.name + ": " + reason); }

void Context::request_shutdown(const std::string& reason, int exit_code) {
  node_.runtime().request_shutdown(node_.name + ": " + reason, exit_code);
}

}  // namespace exabot
