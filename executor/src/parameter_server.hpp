#pragma once
// Runtime parameters, the ROS 2 way (issue 17): every component node serves its declared
// parameters over the rcl_interfaces parameter services and announces accepted changes on
// /parameter_events. Not part of the component API (that is Context::allow_parameter_changes).
//
// Two layers:
//   - ParameterStore: middleware-free. The node's declarations (ComponentNode::declarations,
//     the single source of every value), which of them may change and who takes a change
//     (the component's handlers). get / list / describe / set as rclcpp's NodeParameters does,
//     with our tables' checks (type with int -> double promotion, range, choices, list size).
//   - ParameterServer: the six services `~/get_parameters`, `~/set_parameters`,
//     `~/set_parameters_atomically`, `~/list_parameters`, `~/describe_parameters`,
//     `~/get_parameter_types` and the /parameter_events publisher of one node, translating
//     rcl_interfaces messages to and from the store. Their callbacks run on the component's
//     strand, so a handler never runs beside the component's other callbacks.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "exabot/executor/context.hpp"

namespace rcl_interfaces::msg {
class ParameterValue;
class ParameterDescriptor;
}  // namespace rcl_interfaces::msg

namespace exabot::detail {

class ComponentNode;

// ParameterType codes of rcl_interfaces/msg/ParameterType.
enum class ParameterTypeCode : uint8_t {
  kNotSet = 0,
  kBool = 1,
  kInteger = 2,
  kDouble = 3,
  kString = 4,
  kByteArray = 5,
  kBoolArray = 6,
  kIntegerArray = 7,
  kDoubleArray = 8,
  kStringArray = 9,
};
ParameterTypeCode parameter_type_code(const ParamValue& v);
// "double", "integer_array", ... as ros2 param prints type names (for refusal reasons).
const char* parameter_type_text(ParameterTypeCode code);

struct ParameterList {
  std::vector<std::string> names;
  std::vector<std::string> prefixes;  // every name's part before its last '.', once each
};

class ParameterStore {
 public:
  // `declarations` is the node's list (it outlives the store; declarations may still be added
  // while the component is constructed). `node_name` names the node in reasons.
  ParameterStore(std::string node_name, std::vector<ParamDeclaration>& declarations);

  // Context::allow_parameter_changes: `names` (declared already, not yet dynamic) may change,
  // `handler` takes them. Throws ParameterError for an undeclared name or one given twice.
  // `read_only_reason` is what a client is told for every other parameter ("NAME" in it is
  // replaced by `<node>.<parameter>`, as --set writes it); the last call's reason holds.
  void allow_changes(std::vector<std::string> names, ParameterChangeHandler handler, std::string read_only_reason);

  const ParamDeclaration* find(const std::string& name) const;
  bool is_dynamic(const std::string& name) const;
  // The reason a set of `name` is refused for being read-only.
  std::string read_only_reason(const std::string& name) const;
  const std::vector<ParamDeclaration>& declarations() const { return declarations_; }

  // rcl_interfaces/srv/ListParameters: `depth` 0 (DEPTH_RECURSIVE) lists every name; else
  // without prefixes the names with fewer than `depth` dots, with prefixes each name equal to a
  // prefix or below it ("prefix." + rest) with fewer than `depth` dots in the rest. Declaration
  // order.
  ParameterList list(const std::vector<std::string>& prefixes, uint64_t depth) const;

  // "" when `value` may become the value of `name` (declared, dynamic, of the declared type -- an
  // int where a double is declared is the same number, as in the tables -- and within its
  // declaration), `out` then holding it as the declared type; else the reason, naming `name`.
  std::string check(const std::string& name, const ParamValue& value, ParamValue& out) const;

  // All or nothing (SetParametersAtomically): every change checked, then each handler gets its
  // parameters' changes (in the order given; a name given twice: the last value); when a handler
  // refuses, those that took theirs already get their previous values back and nothing changed.
  // On success the declarations hold the new values and `accepted` the changes as stored (one
  // per name). Returns "" or the reason.
  std::string set(const std::vector<ParameterChange>& changes, std::vector<ParameterChange>* accepted = nullptr);

 private:
  struct Group {
    std::vector<std::string> names;
    ParameterChangeHandler handler;
  };
  ParamDeclaration* find_mutable(const std::string& name);
  const Group* group_of(const std::string& name) const;

  std::string node_name_;
  std::vector<ParamDeclaration>& declarations_;
  std::vector<Group> groups_;
  std::string read_only_reason_;
};

// The node's store, created on first use (Context::allow_parameter_changes, the server).
ParameterStore& parameter_store(ComponentNode& node);

// rcl_interfaces/msg/ParameterValue <-> ParamValue. from_message returns "" or the reason
// (PARAMETER_NOT_SET: no parameter can be undeclared; byte and bool arrays: no parameter of ours
// has such a type).
void to_message(const ParamValue& v, rcl_interfaces::msg::ParameterValue& out);
std::string from_message(const rcl_interfaces::msg::ParameterValue& m, ParamValue& out);
// rcl_interfaces/msg/ParameterDescriptor of a declaration: description (+ unit), type,
// additional_constraints (range, choices, list size, path role), read_only, and a
// floating_point_range / integer_range for bounded numbers (an open bound becomes the next
// representable value inside it: integers +-1, doubles std::nextafter).
void describe(const ParamDeclaration& d, bool read_only, rcl_interfaces::msg::ParameterDescriptor& out);

// The services and the event publisher of one node; kept by the executor beside the component.
class ParameterServer {
 public:
  ParameterServer(Context& ctx, ComponentNode& node);
  ~ParameterServer();
  ParameterServer(const ParameterServer&) = delete;
  ParameterServer& operator=(const ParameterServer&) = delete;

  // One /parameter_events message listing every declared parameter as new (rclcpp announces
  // each declaration so); call once, after construction.
  void announce_declarations();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace exabot::detail
