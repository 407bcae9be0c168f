#include "parameter_server.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <exabot/message_traits.hpp>
#include "exabot/executor/service.hpp"

#include "runtime.hpp"

namespace exabot {

namespace detail {

namespace {
namespace PT = rcl_interfaces::msg::ParameterType_Constants;

std::size_t count_dots(const std::string& s, std::size_t from = 0) {
  return static_cast<std::size_t>(std::count(s.begin() + static_cast<std::ptrdiff_t>(from), s.end(), '.'));
}

std::string replace_all(std::string text, const std::string& what, const std::string& with) {
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + with.size())) {
    text.replace(at, what.size(), with);
  }
  return text;
}

// `v` as the type of `like`, with the tables' one promotion (an int, or a list of ints, where
// doubles are declared: the same numbers); false when the types differ otherwise.
bool as_declared_type(const ParamValue& v, const ParamValue& like, ParamValue& out) {
  if (v.index() == like.index()) {
    out = v;
    return true;
  }
  if (std::holds_alternative<double>(like) && std::holds_alternative<int64_t>(v)) {
    out = static_cast<double>(std::get<int64_t>(v));
    return true;
  }
  if (std::holds_alternative<std::vector<double>>(like) && std::holds_alternative<std::vector<int64_t>>(v)) {
    const auto& ints = std::get<std::vector<int64_t>>(v);
    out = std::vector<double>(ints.begin(), ints.end());
    return true;
  }
  return false;
}

const char* article(ParameterTypeCode code) {
  return code == ParameterTypeCode::kInteger || code == ParameterTypeCode::kIntegerArray ? "an" : "a";
}
}  // namespace

ParameterTypeCode parameter_type_code(const ParamValue& v) {
  switch (v.index()) {
    case 0: return ParameterTypeCode::kBool;
    case 1: return ParameterTypeCode::kInteger;
    case 2: return ParameterTypeCode::kDouble;
    case 3: return ParameterTypeCode::kString;
    case 4: return ParameterTypeCode::kDoubleArray;
    case 5: return ParameterTypeCode::kIntegerArray;
    case 6: return ParameterTypeCode::kStringArray;
  }
  return ParameterTypeCode::kNotSet;
}

const char* parameter_type_text(ParameterTypeCode code) {
  switch (code) {
    case ParameterTypeCode::kNotSet: return "not set";
    case ParameterTypeCode::kBool: return "boolean";
    case ParameterTypeCode::kInteger: return "integer";
    case ParameterTypeCode::kDouble: return "double";
    case ParameterTypeCode::kString: return "string";
    case ParameterTypeCode::kByteArray: return "byte_array";
    case ParameterTypeCode::kBoolArray: return "boolean_array";
    case ParameterTypeCode::kIntegerArray: return "integer_array";
    case ParameterTypeCode::kDoubleArray: return "double_array";
    case ParameterTypeCode::kStringArray: return "string_array";
  }
  return "unknown";
}

// ---------------------------------------------------------------- ParameterStore

ParameterStore::ParameterStore(std::string node_name, std::vector<ParamDeclaration>& declarations)
    : node_name_(std::move(node_name)),
      declarations_(declarations),
      read_only_reason_("read once at start: restart with --set NAME=VALUE") {}

void ParameterStore::allow_changes(std::vector<std::string> names, ParameterChangeHandler handler,
                                   std::string read_only_reason) {
  if (!handler) throw ParameterError(node_name_, names.empty() ? "" : names.front(), "allow_parameter_changes without a handler");
  std::set<std::string> seen;
  for (const auto& n : names) {
    if (find(n) == nullptr) throw ParameterError(node_name_, n, "allow_parameter_changes: not declared");
    if (is_dynamic(n) || !seen.insert(n).second) {
      throw ParameterError(node_name_, n, "allow_parameter_changes: named twice");
    }
  }
  groups_.push_back(Group{std::move(names), std::move(handler)});
  read_only_reason_ = std::move(read_only_reason);
}

const ParamDeclaration* ParameterStore::find(const std::string& name) const {
  for (const auto& d : declarations_) {
    if (d.name == name) return &d;
  }
  return nullptr;
}

ParamDeclaration* ParameterStore::find_mutable(const std::string& name) {
  for (auto& d : declarations_) {
    if (d.name == name) return &d;
  }
  return nullptr;
}

const ParameterStore::Group* ParameterStore::group_of(const std::string& name) const {
  for (const auto& g : groups_) {
    if (std::find(g.names.begin(), g.names.end(), name) != g.names.end()) return &g;
  }
  return nullptr;
}

bool ParameterStore::is_dynamic(const std::string& name) const { return group_of(name) != nullptr; }

std::string ParameterStore::read_only_reason(const std::string& name) const {
  return "parameter '" + name + "' is read-only: " + replace_all(read_only_reason_, "NAME", node_name_ + "." + name);
}

ParameterList ParameterStore::list(const std::vector<std::string>& prefixes, uint64_t depth) const {
  ParameterList out;
  for (const auto& d : declarations_) {
    const std::string& n = d.name;
    bool listed = false;
    if (prefixes.empty()) {
      listed = depth == 0 || count_dots(n) < depth;
    } else {
      for (const auto& p : prefixes) {
        if (n == p) {
          listed = true;
        } else if (n.size() > p.size() + 1 && n.compare(0, p.size(), p) == 0 && n[p.size()] == '.') {
          listed = depth == 0 || count_dots(n, p.size() + 1) < depth;
        }
        if (listed) break;
      }
    }
    if (!listed) continue;
    out.names.push_back(n);
    const auto last_dot = n.rfind('.');
    if (last_dot != std::string::npos) {
      std::string prefix = n.substr(0, last_dot);
      if (std::find(out.prefixes.begin(), out.prefixes.end(), prefix) == out.prefixes.end()) {
        out.prefixes.push_back(std::move(prefix));
      }
    }
  }
  return out;
}

std::string ParameterStore::check(const std::string& name, const ParamValue& value, ParamValue& out) const {
  const ParamDeclaration* d = find(name);
  if (d == nullptr) return "parameter '" + name + "' is not declared by node '" + node_name_ + "'";
  if (!is_dynamic(name)) return read_only_reason(name);
  if (!as_declared_type(value, d->value, out)) {
    const ParameterTypeCode want = parameter_type_code(d->value);
    const ParameterTypeCode got = parameter_type_code(value);
    return "parameter '" + name + "' is " + article(want) + " " + parameter_type_text(want) + ", got " + article(got) +
           " " + parameter_type_text(got) + " (" + param_to_string(value) + ")";
  }
  const std::string why = param_check(out, d->info);
  if (!why.empty()) return "parameter '" + name + "': " + why;
  return "";
}

std::string ParameterStore::set(const std::vector<ParameterChange>& changes, std::vector<ParameterChange>* accepted) {
  // Checked, one per name (the last value given), in the order of first mention.
  std::vector<ParameterChange> checked;
  for (const auto& c : changes) {
    ParamValue v;
    const std::string why = check(c.name, c.value, v);
    if (!why.empty()) return why;
    auto same = std::find_if(checked.begin(), checked.end(), [&](const ParameterChange& x) { return x.name == c.name; });
    if (same != checked.end()) same->value = std::move(v);
    else checked.push_back(ParameterChange{c.name, std::move(v)});
  }
  // Each group's share; handlers that took theirs are rolled back when a later one refuses.
  struct Share {
    const Group* group;
    std::vector<ParameterChange> next, previous;
  };
  std::vector<Share> shares;
  for (const auto& c : checked) {
    const Group* g = group_of(c.name);
    auto s = std::find_if(shares.begin(), shares.end(), [&](const Share& x) { return x.group == g; });
    if (s == shares.end()) {
      shares.push_back(Share{g, {}, {}});
      s = shares.end() - 1;
    }
    s->next.push_back(c);
    s->previous.push_back(ParameterChange{c.name, find(c.name)->value});
  }
  auto run = [](const Group& g, const std::vector<ParameterChange>& values) -> std::string {
    try {
      return g.handler(values);
    } catch (const std::exception& e) {
      return e.what();
    }
  };
  for (std::size_t i = 0; i < shares.size(); ++i) {
    const std::string why = run(*shares[i].group, shares[i].next);
    if (why.empty()) continue;
    for (std::size_t j = i; j-- > 0;) {
      // The previous values were accepted before: taking them back cannot be refused unless
      // the component's state changed meanwhile; nothing more can be done then.
      (void)run(*shares[j].group, shares[j].previous);
    }
    return why;
  }
  for (const auto& c : checked) find_mutable(c.name)->value = c.value;
  if (accepted != nullptr) *accepted = std::move(checked);
  return "";
}

ParameterStore& parameter_store(ComponentNode& node) {
  if (!node.parameter_store) node.parameter_store = std::make_shared<ParameterStore>(node.name, node.declarations);
  return *node.parameter_store;
}

// ---------------------------------------------------------------- messages

void to_message(const ParamValue& v, rcl_interfaces::msg::ParameterValue& out) {
  out = rcl_interfaces::msg::ParameterValue();
  out.type(static_cast<uint8_t>(parameter_type_code(v)));
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>) out.bool_value(x);
        else if constexpr (std::is_same_v<T, int64_t>) out.integer_value(x);
        else if constexpr (std::is_same_v<T, double>) out.double_value(x);
        else if constexpr (std::is_same_v<T, std::string>) out.string_value(x);
        else if constexpr (std::is_same_v<T, std::vector<double>>) out.double_array_value(x);
        else if constexpr (std::is_same_v<T, std::vector<int64_t>>) out.integer_array_value(x);
        else out.string_array_value(x);
      },
      v);
}

std::string from_message(const rcl_interfaces::msg::ParameterValue& m, ParamValue& out) {
  switch (m.type()) {
    case PT::PARAMETER_BOOL: out = m.bool_value(); return "";
    case PT::PARAMETER_INTEGER: out = static_cast<int64_t>(m.integer_value()); return "";
    case PT::PARAMETER_DOUBLE: out = m.double_value(); return "";
    case PT::PARAMETER_STRING: out = m.string_value(); return "";
    case PT::PARAMETER_INTEGER_ARRAY:
      out = std::vector<int64_t>(m.integer_array_value().begin(), m.integer_array_value().end());
      return "";
    case PT::PARAMETER_DOUBLE_ARRAY: out = m.double_array_value(); return "";
    case PT::PARAMETER_STRING_ARRAY: out = m.string_array_value(); return "";
    case PT::PARAMETER_NOT_SET: return "a value of type not set would undeclare it: parameters cannot be undeclared";
    case PT::PARAMETER_BYTE_ARRAY:
    case PT::PARAMETER_BOOL_ARRAY:
      return std::string("values of type ") + parameter_type_text(static_cast<ParameterTypeCode>(m.type())) +
             " are not supported (no parameter has that type)";
  }
  return "unknown parameter type code " + std::to_string(static_cast<int>(m.type()));
}

void describe(const ParamDeclaration& d, bool read_only, rcl_interfaces::msg::ParameterDescriptor& out) {
  out = rcl_interfaces::msg::ParameterDescriptor();
  out.name(d.name);
  const ParameterTypeCode type = parameter_type_code(d.value);
  out.type(static_cast<uint8_t>(type));
  const ParamInfo& info = d.info;
  out.description(info.description + (info.unit.empty() ? "" : " [" + info.unit + "]"));
  const bool integer = type == ParameterTypeCode::kInteger || type == ParameterTypeCode::kIntegerArray;
  const bool number = integer || type == ParameterTypeCode::kDouble || type == ParameterTypeCode::kDoubleArray;
  std::vector<std::string> constraints;
  if (number && (info.min || info.max)) constraints.push_back("range " + param_range_text(info, integer));
  if (!info.choices.empty()) constraints.push_back("one of " + param_to_string(ParamValue(info.choices)));
  if (info.size) constraints.push_back("exactly " + std::to_string(*info.size) + " elements");
  switch (info.path) {
    case PathRole::kNone: break;
    case PathRole::kInputDir: constraints.push_back("an existing folder"); break;
    case PathRole::kInputFile: constraints.push_back("an existing file"); break;
    case PathRole::kOutput: constraints.push_back("a path whose folder exists"); break;
    case PathRole::kDevice: constraints.push_back("a device node"); break;
    case PathRole::kInputOrDevice: constraints.push_back("an existing file or folder, a device node or a device index"); break;
  }
  std::string text;
  for (const auto& c : constraints) text += (text.empty() ? "" : "; ") + c;
  out.additional_constraints(text);
  out.read_only(read_only);
  out.dynamic_typing(false);
  if (!number || !(info.min || info.max)) return;
  if (integer) {
    // Integer bounds as the tables print them (param_range_text rounds inwards too).
    constexpr auto lo_limit = std::numeric_limits<int64_t>::min();
    constexpr auto hi_limit = std::numeric_limits<int64_t>::max();
    rcl_interfaces::msg::IntegerRange r;
    int64_t lo = lo_limit, hi = hi_limit;
    if (info.min) {
      const double m = std::ceil(*info.min);
      lo = static_cast<int64_t>(m) + (info.min_open && m == *info.min ? 1 : 0);
    }
    if (info.max) {
      const double m = std::floor(*info.max);
      hi = static_cast<int64_t>(m) - (info.max_open && m == *info.max ? 1 : 0);
    }
    r.from_value(lo);
    r.to_value(hi);
    r.step(0);
    out.integer_range({r});
  } else {
    constexpr double inf = std::numeric_limits<double>::infinity();
    rcl_interfaces::msg::FloatingPointRange r;
    double lo = std::numeric_limits<double>::lowest(), hi = std::numeric_limits<double>::max();
    if (info.min) lo = info.min_open ? std::nextafter(*info.min, inf) : *info.min;
    if (info.max) hi = info.max_open ? std::nextafter(*info.max, -inf) : *info.max;
    r.from_value(lo);
    r.to_value(hi);
    r.step(0.0);
    out.floating_point_range({r});
  }
}

// ---------------------------------------------------------------- ParameterServer

namespace {
using rcl_interfaces::msg::Parameter;
using rcl_interfaces::msg::ParameterEvent;
using rcl_interfaces::msg::SetParametersResult;

// rclcpp's parameter events QoS: reliable, volatile, keep_last 1000.
QoS parameter_events_qos() {
  QoS q = QoS::default_profile();
  q.reliability = QoS::Reliability::Reliable;
  q.durability = QoS::Durability::Volatile;
  q.depth = 1000;
  return q;
}

Parameter to_parameter(const std::string& name, const ParamValue& v) {
  Parameter p;
  p.name(name);
  to_message(v, p.value());
  return p;
}
}  // namespace

struct ParameterServer::Impl {
  Context& ctx;
  ParameterStore& store;
  Publisher<ParameterEvent>::SharedPtr events;
  Service<rcl_interfaces::srv::GetParameters>::SharedPtr get;
  Service<rcl_interfaces::srv::GetParameterTypes>::SharedPtr get_types;
  Service<rcl_interfaces::srv::SetParameters>::SharedPtr set;
  Service<rcl_interfaces::srv::SetParametersAtomically>::SharedPtr set_atomically;
  Service<rcl_interfaces::srv::ListParameters>::SharedPtr list;
  Service<rcl_interfaces::srv::DescribeParameters>::SharedPtr describe;

  Impl(Context& c, ParameterStore& s) : ctx(c), store(s) {}

  void publish_event(std::vector<Parameter> new_parameters, std::vector<Parameter> changed) {
    ParameterEvent e;
    e.stamp(ctx.now().to_msg());
    e.node(ctx.fully_qualified_name());
    e.new_parameters(std::move(new_parameters));
    e.changed_parameters(std::move(changed));
    events->publish(std::move(e));
  }

  // One SetParametersResult for `params` set all or nothing; an accepted change is logged and
  // announced on /parameter_events.
  SetParametersResult apply(const std::vector<Parameter>& params) {
    SetParametersResult result;
    std::vector<ParameterChange> changes;
    for (const auto& p : params) {
      ParamValue v;
      std::string why;
      if (store.find(p.name()) == nullptr) {
        why = "parameter '" + p.name() + "' is not declared by node '" + ctx.name() + "'";
      } else {
        why = from_message(p.value(), v);
        if (!why.empty()) why = "parameter '" + p.name() + "': " + why;
      }
      if (!why.empty()) {
        result.successful(false);
        result.reason(why);
        return result;
      }
      changes.push_back(ParameterChange{p.name(), std::move(v)});
    }
    std::vector<ParameterChange> accepted;
    const std::string why = store.set(changes, &accepted);
    result.successful(why.empty());
    result.reason(why);
    if (!why.empty()) {
      ctx.logger().warn("parameter change refused: " + why);
      return result;
    }
    std::vector<Parameter> changed;
    std::string text;
    for (const auto& c : accepted) {
      changed.push_back(to_parameter(c.name, c.value));
      text += (text.empty() ? "" : ", ") + c.name + " = " + param_to_string(c.value);
    }
    ctx.logger().info("parameters set: " + text);
    publish_event({}, std::move(changed));
    return result;
  }
};

ParameterServer::ParameterServer(Context& ctx, ComponentNode& node)
    : impl_(std::make_unique<Impl>(ctx, parameter_store(node))) {
  using namespace rcl_interfaces::srv;
  Impl& s = *impl_;
  s.events = ctx.create_publisher<ParameterEvent>("/parameter_events", parameter_events_qos());
  // rclcpp answers get_parameters, get_parameter_types and describe_parameters with an empty
  // list when a name is not declared; so do we.
  s.get = ctx.create_service<GetParameters>(
      "~/get_parameters", [&s](const GetParameters_Request& rq, GetParameters_Response& rs) {
        std::vector<rcl_interfaces::msg::ParameterValue> values;
        for (const auto& n : rq.names()) {
          const ParamDeclaration* d = s.store.find(n);
          if (d == nullptr) return;
          values.emplace_back();
          to_message(d->value, values.back());
        }
        rs.values(std::move(values));
      });
  s.get_types = ctx.create_service<GetParameterTypes>(
      "~/get_parameter_types", [&s](const GetParameterTypes_Request& rq, GetParameterTypes_Response& rs) {
        std::vector<uint8_t> types;
        for (const auto& n : rq.names()) {
          const ParamDeclaration* d = s.store.find(n);
          if (d == nullptr) return;
          types.push_back(static_cast<uint8_t>(parameter_type_code(d->value)));
        }
        rs.types(std::move(types));
      });
  s.describe = ctx.create_service<DescribeParameters>(
      "~/describe_parameters", [&s](const DescribeParameters_Request& rq, DescribeParameters_Response& rs) {
        std::vector<rcl_interfaces::msg::ParameterDescriptor> out;
        for (const auto& n : rq.names()) {
          const ParamDeclaration* d = s.store.find(n);
          if (d == nullptr) return;
          out.emplace_back();
          detail::describe(*d, !s.store.is_dynamic(n), out.back());
        }
        rs.descriptors(std::move(out));
      });
  s.list = ctx.create_service<ListParameters>(
      "~/list_parameters", [&s](const ListParameters_Request& rq, ListParameters_Response& rs) {
        ParameterList l = s.store.list(rq.prefixes(), rq.depth());
        rs.result().names(std::move(l.names));
        rs.result().prefixes(std::move(l.prefixes));
      });
  // set_parameters: each parameter on its own (one result each), as rclcpp does.
  s.set = ctx.create_service<SetParameters>(
      "~/set_parameters", [&s](const SetParameters_Request& rq, SetParameters_Response& rs) {
        std::vector<SetParametersResult> results;
        for (const auto& p : rq.parameters()) results.push_back(s.apply({p}));
        rs.results(std::move(results));
      });
  s.set_atomically = ctx.create_service<SetParametersAtomically>(
      "~/set_parameters_atomically",
      [&s](const SetParametersAtomically_Request& rq, SetParametersAtomically_Response& rs) {
        rs.result(s.apply(rq.parameters()));
      });
}

ParameterServer::~ParameterServer() = default;

void ParameterServer::announce_declarations() {
  std::vector<Parameter> declared;
  for (const auto& d : impl_->store.declarations()) declared.push_back(to_parameter(d.name, d.value));
  impl_->publish_event(std::move(declared), {});
}

}  // namespace detail

// ---------------------------------------------------------------- Context

void Context::allow_parameter_changes(std::vector<std::string> names, ParameterChangeHandler handler,
                                      std::string read_only_reason) {
  detail::parameter_store(node_).allow_changes(std::move(names), std::move(handler), std::move(read_only_reason));
}

}  // namespace exabot
