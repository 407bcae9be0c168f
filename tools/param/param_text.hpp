#pragma once
// Parameter values as `ros2 param` reads and prints them (no DDS): the value text of `set` read
// as YAML into an rcl_interfaces/msg/ParameterValue, the "<Kind> value is: ..." lines of `get`,
// `describe`'s block, and the YAML of `dump` in the shapes that exabot_executor reads back.
#include <rcl_interfaces/msg/ParameterDescriptor.h>
#include <rcl_interfaces/msg/ParameterValue.h>

#include <optional>
#include <string>
#include <vector>

namespace exabot::param {

// rcl_interfaces/msg/ParameterType.
enum ParameterType : uint8_t {
  kNotSet = 0, kBool = 1, kInteger = 2, kDouble = 3, kString = 4, kByteArray = 5,
  kBoolArray = 6, kIntegerArray = 7, kDoubleArray = 8, kStringArray = 9,
};

// "boolean", "integer", "double", "string", "byte array", ..., "not set" (as ros2param names them).
std::string type_name(uint8_t type);

// `ros2 param set`'s reading of VALUE: YAML; true/false (and YAML 1.1's yes/no/on/off) is a bool,
// a whole number an integer, a number with a point or exponent a double, a list of all-bool /
// all-integer / all-double / all-string items the array of that kind; anything else (a quoted
// scalar, a mixed list, a map) is the string VALUE itself.
rcl_interfaces::msg::ParameterValue parse_value(const std::string& text);
// `value` made to fit `declared` where that loses nothing: an integer for a double parameter
// becomes that double, an integer array for a double array too. Anything else is left as it is
// (the server refuses a wrong type with its reason).
rcl_interfaces::msg::ParameterValue fit_to(const rcl_interfaces::msg::ParameterValue& value, uint8_t declared);

// A double as Python prints it: shortest round-trip digits, always with a '.' or an exponent
// ("0.5", "1.0", "1e-05").
std::string format_double(double v);

// `ros2 param get`'s line: "Double value is: 0.5", "Integer values are: array('q', [1, 2])",
// "String value is: rgb8", "Boolean value is: True", "Parameter not set.".
std::string get_line(const rcl_interfaces::msg::ParameterValue& value);

// `ros2 param describe`'s block for one parameter ("Parameter name: x\n  Type: double\n ...").
std::string describe_block(const rcl_interfaces::msg::ParameterDescriptor& d);

// The value as one line of YAML flow text that reads back as the same type (strings that would
// read as a number, bool or null are quoted; doubles keep a '.'). nullopt for "not set".
std::optional<std::string> yaml_value(const rcl_interfaces::msg::ParameterValue& value);

enum class DumpFormat { profile, set, ros2 };
struct NamedValue {
  std::string name;
  rcl_interfaces::msg::ParameterValue value;
};
// The dump of one node (`node_full_name` "/ns/name"; the component's name is its last token):
//   profile: "<name>:\n  key: value\n..." -- an exabot_executor profile (--profile FILE)
//   set:     "--set=<name>.key=value\n..." -- one exabot_executor argument a line
//   ros2:    "/ns/name:\n  ros__parameters:\n    key: value\n" -- a ROS 2 params file
// Parameters that are not set are left out.
std::string dump_text(const std::string& node_full_name, const std::vector<NamedValue>& values, DumpFormat format);

}  // namespace exabot::param
