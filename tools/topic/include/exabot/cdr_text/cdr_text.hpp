#pragma once
// The CDR text layer of the ros2-style tools (library exabot_cdr_text): serialized messages to
// text and text to serialized messages, driven by the .msg definitions generated from idl/
// (exabot/bag/msg_definitions.hpp), so that no tool needs compiled-in printers or parsers.
//
// Wire format: XCDR1 little endian as Fast DDS with -typeros2 and rmw_fastrtps write it: the 4-byte
// encapsulation header 00 01 00 00, then the fields in order, each primitive aligned to its size
// (8 bytes at most) counted from the end of the header; strings and sequences are a uint32 length
// then the items (a string's length counts its terminating NUL).
//
// Types are full ROS names, "geometry_msgs/msg/Twist", "rcl_interfaces/srv/GetParameters_Request".
// Every function throws CdrTextError (naming the field and the reason) and std::out_of_range
// (naming the type) for a type that no definition has.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "exabot/bag/msg_definitions.hpp"

namespace exabot::cdr_text {

class CdrTextError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PrintOptions {
  std::size_t max_array_items = 16;  // longer arrays print their first items and "... (N items)"
  std::vector<std::string> field;    // print only this member (field_path()); empty: the whole message
};

// Prints `bytes` as YAML in the shape of `ros2 topic echo` (mappings in field order, floats with a
// decimal point, strings in single quotes, arrays of records as block sequences). Returns false
// when the data is shorter than the definition says (what could be decoded is not printed).
bool print_cdr(const bag::MsgDefinitions& defs, const std::string& type, const std::vector<uint8_t>& bytes,
               std::ostream& out, const PrintOptions& options = {});

// The whole message as a YAML tree (a map per struct, in field order; sequences and arrays as
// YAML sequences). Throws CdrTextError when the data is shorter than the definition says.
YAML::Node decode_cdr(const bag::MsgDefinitions& defs, const std::string& type, const std::vector<uint8_t>& bytes);

// One line in the shape rclpy prints a message (`ros2 topic pub`, `ros2 service call`):
// "geometry_msgs.msg.Twist(linear=geometry_msgs.msg.Vector3(x=0.5, y=0.0, z=0.0), ...)".
std::string repr_cdr(const bag::MsgDefinitions& defs, const std::string& type, const std::vector<uint8_t>& bytes);

// Serializes `values` (a YAML map as `ros2 topic pub` takes it: "{linear: {x: 0.5}}"; null or an
// empty map for all defaults). Missing fields take their defaults: 0, false, '', empty sequences,
// zero-filled fixed arrays. A key the type does not have, a value of the wrong kind (text for a
// number, 1.5 or 300 for a uint8), a fixed array of the wrong length or a bound exceeded throws
// CdrTextError naming the field path ("linear.x: 'fast' is not a number").
std::vector<uint8_t> encode_cdr(const bag::MsgDefinitions& defs, const std::string& type, const YAML::Node& values);
// The same from YAML text; text that is not YAML throws CdrTextError.
std::vector<uint8_t> encode_cdr(const bag::MsgDefinitions& defs, const std::string& type, const std::string& yaml_text);

// "linear.x" -> {"linear", "x"}, checked against `type` (each name but the last a struct member);
// throws CdrTextError ("field 'linear.q': geometry_msgs/msg/Vector3 has no member 'q'").
std::vector<std::string> field_path(const bag::MsgDefinitions& defs, const std::string& type,
                                    const std::string& dotted);

// True when `type`'s first field is a std_msgs/msg/Header: its stamp (int32 sec, uint32 nanosec)
// then is the first 8 bytes after the encapsulation header.
bool starts_with_header(const bag::MsgDefinitions& defs, const std::string& type);

}  // namespace exabot::cdr_text
