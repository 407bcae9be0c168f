#pragma once
// Parameters are declared once, in the component's constructor, with type, default, range, unit
// and description; the value comes from the composition YAML or `--set`, is checked against
// the declaration and returned typed. Unknown keys (given but never declared) are rejected
// after construction. Nothing is clamped or rewritten silently.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace exabot {

// The value types a parameter can have, as in ROS 2.
using ParamValue = std::variant<bool, int64_t, double, std::string, std::vector<double>,
                                std::vector<int64_t>, std::vector<std::string>>;

// Everything said about a parameter besides its name, type and default.
// E.g. {"Hz", "frames per second", 0.1, 240.0} or ParamInfo("", "encoding").one_of({"rgb8", "mono8"}).
struct ParamInfo {
  std::string unit;                  // "m", "ms", "rad/s", "px", "" for none
  std::string description;           // one sentence: what it does
  std::optional<double> min;         // inclusive bounds, for numbers (each element of a list)
  std::optional<double> max;
  std::vector<std::string> choices;  // allowed values, for strings (empty: any)

  ParamInfo() = default;
  ParamInfo(std::string unit_in, std::string description_in)
      : unit(std::move(unit_in)), description(std::move(description_in)) {}
  ParamInfo(std::string unit_in, std::string description_in, double min_in, double max_in)
      : unit(std::move(unit_in)), description(std::move(description_in)), min(min_in), max(max_in) {}
  ParamInfo& at_least(double lo) { min = lo; return *this; }
  ParamInfo& at_most(double hi) { max = hi; return *this; }
  ParamInfo& one_of(std::vector<std::string> allowed) { choices = std::move(allowed); return *this; }
};

// A declared parameter, as listed by `exabot_executor --describe` and in READMEs.
struct ParamDeclaration {
  std::string name;
  std::string type;  // "bool", "int", "double", "string", "double[]", "int[]", "string[]"
  ParamValue default_value;
  ParamValue value;
  ParamInfo info;
};

std::string param_type_name(const ParamValue& v);
std::string param_to_string(const ParamValue& v);

template <class T>
struct ParamTraits;
template <> struct ParamTraits<bool> { static constexpr const char* name = "bool"; };
template <> struct ParamTraits<int64_t> { static constexpr const char* name = "int"; };
template <> struct ParamTraits<double> { static constexpr const char* name = "double"; };
template <> struct ParamTraits<std::string> { static constexpr const char* name = "string"; };
template <> struct ParamTraits<std::vector<double>> { static constexpr const char* name = "double[]"; };
template <> struct ParamTraits<std::vector<int64_t>> { static constexpr const char* name = "int[]"; };
template <> struct ParamTraits<std::vector<std::string>> { static constexpr const char* name = "string[]"; };

}  // namespace exabot
