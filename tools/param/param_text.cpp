#include "param_text.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "exabot/cli/flags.hpp"

namespace exabot::param {

namespace {

using rcl_interfaces::msg::ParameterValue;

enum class Scalar { boolean, integer, real, text };

bool is_bool_text(const std::string& s, bool& value) {
  static const char* kTrue[] = {"true", "True", "TRUE", "yes", "Yes", "YES", "on", "On", "ON"};
  static const char* kFalse[] = {"false", "False", "FALSE", "no", "No", "NO", "off", "Off", "OFF"};
  for (const char* t : kTrue) {
    if (s == t) return value = true, true;
  }
  for (const char* f : kFalse) {
    if (s == f) return value = false, true;
  }
  return false;
}

// What a plain YAML scalar reads as (quoted scalars are text).
Scalar classify(const YAML::Node& n, bool& b, int64_t& i, double& d) {
  if (n.Tag() == "!") return Scalar::text;  // quoted: '5' is a string
  const std::string& s = n.Scalar();
  if (is_bool_text(s, b)) return Scalar::boolean;
  if (auto v = cli::parse_number<int64_t>(s)) return i = *v, Scalar::integer;
  if (auto v = cli::parse_number<double>(s)) return d = *v, Scalar::real;
  return Scalar::text;
}

std::string python_bool(bool b) { return b ? "True" : "False"; }

std::string quote_python(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'' || c == '\\') out += '\\';
    out += c;
  }
  return out + "'";
}

template <class T, class F>
std::string join(const std::vector<T>& items, F f) {
  std::string out;
  for (std::size_t k = 0; k < items.size(); ++k) out += (k ? ", " : "") + f(items[k]);
  return out;
}

// A string as YAML flow text: plain where it reads back as that string, else double-quoted.
std::string yaml_string(const std::string& s) {
  bool b;
  const bool ambiguous = s.empty() || is_bool_text(s, b) || cli::parse_number<double>(s).has_value() ||
                         s == "~" || s == "null" || s == "Null" || s == "NULL";
  YAML::Emitter e;
  e.SetStringFormat(ambiguous ? YAML::DoubleQuoted : YAML::Auto);
  e << s;
  return e.c_str();
}

}  // namespace

std::string type_name(uint8_t type) {
  switch (type) {
    case kBool: return "boolean";
    case kInteger: return "integer";
    case kDouble: return "double";
    case kString: return "string";
    case kByteArray: return "byte array";
    case kBoolArray: return "boolean array";
    case kIntegerArray: return "integer array";
    case kDoubleArray: return "double array";
    case kStringArray: return "string array";
    default: return "not set";
  }
}

ParameterValue parse_value(const std::string& text) {
  ParameterValue v;
  v.type(kString);
  v.string_value(text);
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return v;
  }
  bool b = false;
  int64_t i = 0;
  double d = 0;
  if (n.IsScalar()) {
    switch (classify(n, b, i, d)) {
      case Scalar::boolean: v.type(kBool); v.bool_value(b); break;
      case Scalar::integer: v.type(kInteger); v.integer_value(i); break;
      case Scalar::real: v.type(kDouble); v.double_value(d); break;
      case Scalar::text: v.string_value(n.Scalar()); break;
    }
    return v;
  }
  if (!n.IsSequence() || n.size() == 0) return v;
  std::vector<bool> bools;
  std::vector<int64_t> ints;
  std::vector<double> reals;
  std::vector<std::string> texts;
  for (const auto& item : n) {
    if (!item.IsScalar()) return v;
    switch (classify(item, b, i, d)) {
      case Scalar::boolean: bools.push_back(b); break;
      case Scalar::integer: ints.push_back(i); break;
      case Scalar::real: reals.push_back(d); break;
      case Scalar::text: texts.push_back(item.Scalar()); break;
    }
  }
  if (bools.size() == n.size()) v.type(kBoolArray), v.bool_array_value(bools);
  else if (ints.size() == n.size()) v.type(kIntegerArray), v.integer_array_value(ints);
  else if (reals.size() == n.size()) v.type(kDoubleArray), v.double_array_value(reals);
  else if (texts.size() == n.size()) v.type(kStringArray), v.string_array_value(texts);
  return v;  // mixed: the text
}

ParameterValue fit_to(const ParameterValue& value, uint8_t declared) {
  ParameterValue out = value;
  if (declared == kDouble && value.type() == kInteger) {
    out.type(kDouble);
    out.double_value(static_cast<double>(value.integer_value()));
  } else if (declared == kDoubleArray && value.type() == kIntegerArray) {
    out.type(kDoubleArray);
    std::vector<double> d(value.integer_array_value().begin(), value.integer_array_value().end());
    out.double_array_value(d);
  }
  return out;
}

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string get_line(const ParameterValue& v) {
  switch (v.type()) {
    case kBool: return "Boolean value is: " + python_bool(v.bool_value());
    case kInteger: return "Integer value is: " + std::to_string(v.integer_value());
    case kDouble: return "Double value is: " + format_double(v.double_value());
    case kString: return "String value is: " + v.string_value();
    case kByteArray:
      return "Byte values are: [" + join(v.byte_array_value(), [](uint8_t x) { return std::to_string(x); }) + "]";
    case kBoolArray: return "Boolean values are: [" + join(v.bool_array_value(), python_bool) + "]";
    case kIntegerArray:
      return "Integer values are: array('q', [" +
             join(v.integer_array_value(), [](int64_t x) { return std::to_string(x); }) + "])";
    case kDoubleArray: return "Double values are: array('d', [" + join(v.double_array_value(), format_double) + "])";
    case kStringArray: return "String values are: [" + join(v.string_array_value(), quote_python) + "]";
    default: return "Parameter not set.";
  }
}

std::string describe_block(const rcl_interfaces::msg::ParameterDescriptor& d) {
  std::ostringstream out;
  out << "Parameter name: " << d.name() << "\n";
  out << "  Type: " << type_name(d.type()) << "\n";
  if (!d.description().empty()) out << "  Description: " << d.description() << "\n";
  if (d.read_only() || !d.additional_constraints().empty() || !d.floating_point_range().empty() ||
      !d.integer_range().empty()) {
    out << "  Constraints:\n";
    if (d.read_only()) out << "    Read only: true\n";
    if (!d.additional_constraints().empty()) out << "    Additional constraints: " << d.additional_constraints() << "\n";
    for (const auto& r : d.integer_range()) {
      out << "    Min value: " << r.from_value() << "\n    Max value: " << r.to_value() << "\n";
      if (r.step() != 0) out << "    Step: " << r.step() << "\n";
    }
    for (const auto& r : d.floating_point_range()) {
      out << "    Min value: " << format_double(r.from_value()) << "\n    Max value: " << format_double(r.to_value())
          << "\n";
      if (r.step() != 0) out << "    Step: " << format_double(r.step()) << "\n";
    }
  }
  return out.str();
}

std::optional<std::string> yaml_value(const ParameterValue& v) {
  const auto lower_bool = [](bool b) { return std::string(b ? "true" : "false"); };
  const auto int_text = [](int64_t x) { return std::to_string(x); };
  switch (v.type()) {
    case kBool: return lower_bool(v.bool_value());
    case kInteger: return int_text(v.integer_value());
    case kDouble: return format_double(v.double_value());
    case kString: return yaml_string(v.string_value());
    case kByteArray: return "[" + join(v.byte_array_value(), [](uint8_t x) { return std::to_string(x); }) + "]";
    case kBoolArray: return "[" + join(v.bool_array_value(), lower_bool) + "]";
    case kIntegerArray: return "[" + join(v.integer_array_value(), int_text) + "]";
    case kDoubleArray: return "[" + join(v.double_array_value(), format_double) + "]";
    case kStringArray: {
      std::string out = "[";
      for (std::size_t k = 0; k < v.string_array_value().size(); ++k) {
        YAML::Emitter e;
        e.SetStringFormat(YAML::DoubleQuoted);
        e << v.string_array_value()[k];
        out += (k ? ", " : "") + std::string(e.c_str());
      }
      return out + "]";
    }
    default: return std::nullopt;
  }
}

std::string dump_text(const std::string& node_full_name, const std::vector<NamedValue>& values, DumpFormat format) {
  const std::string component = node_full_name.substr(node_full_name.rfind('/') + 1);
  std::vector<NamedValue> sorted = values;
  std::sort(sorted.begin(), sorted.end(), [](const NamedValue& a, const NamedValue& b) { return a.name < b.name; });
  std::ostringstream out;
  if (format == DumpFormat::profile) out << component << ":\n";
  if (format == DumpFormat::ros2) out << node_full_name << ":\n  ros__parameters:\n";
  for (const auto& nv : sorted) {
    const auto text = yaml_value(nv.value);
    if (!text) continue;
    switch (format) {
      case DumpFormat::profile: out << "  " << nv.name << ": " << *text << "\n"; break;
      case DumpFormat::ros2: out << "    " << nv.name << ": " << *text << "\n"; break;
      case DumpFormat::set: out << "--set=" << component << "." << nv.name << "=" << *text << "\n"; break;
    }
  }
  return out.str();
}

}  // namespace exabot::param
