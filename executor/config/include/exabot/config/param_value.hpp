#pragma once
// Parameter values and what is said about them (type, range, unit, description), shared by the
// middleware-free parameter tables of the cores (param_table.hpp) and by the component runtime.
// No DDS, no YAML: cores link this and nothing else of the executor.
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace exabot {

// The value types a parameter can have, as in ROS 2.
using ParamValue = std::variant<bool, int64_t, double, std::string, std::vector<double>,
                                std::vector<int64_t>, std::vector<std::string>>;

// What a string parameter names on the host, so that the executor can resolve it against the
// composition's folder and `--check` can check it before anything starts.
enum class PathRole {
  kNone,        // not a path
  kInputDir,    // an existing folder (read)
  kInputFile,   // an existing file (read)
  kOutput,      // a file or folder written; its parent folder must exist
  kDevice,      // a device node (serial port, camera); checked to exist, never resolved
  // A file or folder read, or a device: a value under /dev/ is a device (checked to exist, never
  // resolved), a number is a device index the component maps itself (neither resolved nor
  // checked), anything else is a path that must exist (e.g. image_source.path: a folder of
  // images, a video file, /dev/video0 or 0).
  kInputOrDevice,
};

// Everything said about a parameter besides its name, type and default.
// E.g. {"Hz", "frames per second", 0.1, 240.0} or ParamInfo("", "encoding").one_of({"rgb8", "mono8"}).
struct ParamInfo {
  std::string unit;                  // "m", "ms", "rad/s", "px", "" for none
  std::string description;           // one sentence: what it does
  std::optional<double> min;         // bounds, for numbers (each element of a list)
  std::optional<double> max;
  bool min_open = false;             // true: min itself is not allowed, (min, ...
  bool max_open = false;             // true: max itself is not allowed, ..., max)
  std::vector<std::string> choices;  // allowed values, for strings (empty: any)
  std::optional<std::size_t> size;   // lists: exactly this many elements
  PathRole path = PathRole::kNone;   // strings: what the value names on the host
  bool empty_allowed = true;         // paths: "" means "none" (false: a value is required)

  ParamInfo() = default;
  ParamInfo(std::string unit_in, std::string description_in)
      : unit(std::move(unit_in)), description(std::move(description_in)) {}
  ParamInfo(std::string unit_in, std::string description_in, double min_in, double max_in)
      : unit(std::move(unit_in)), description(std::move(description_in)), min(min_in), max(max_in) {}
  ParamInfo& at_least(double lo) { min = lo; min_open = false; return *this; }
  ParamInfo& at_most(double hi) { max = hi; max_open = false; return *this; }
  ParamInfo& above(double lo) { min = lo; min_open = true; return *this; }   // (lo, ...
  ParamInfo& below(double hi) { max = hi; max_open = true; return *this; }   // ..., hi)
  ParamInfo& one_of(std::vector<std::string> allowed) { choices = std::move(allowed); return *this; }
  ParamInfo& elements(std::size_t n) { size = n; return *this; }
  ParamInfo& names(PathRole role, bool required = false) { path = role; empty_allowed = !required; return *this; }
};

// A declared parameter, as listed by `exabot_executor --describe`, tools' `--describe` and READMEs.
struct ParamDeclaration {
  std::string name;
  std::string type;  // "bool", "int", "double", "string", "double[]", "int[]", "string[]"
  ParamValue default_value;
  ParamValue value;
  ParamInfo info;
};

std::string param_type_name(const ParamValue& v);
// Numbers in their shortest exact-enough form (integers without a decimal point, doubles with
// up to 6 significant digits), lists as "[a, b]", strings as they are.
std::string param_to_string(const ParamValue& v);
// "[2, 100]", "(0, 1e+05]", ">= 0", "" (no bounds); integer types print integer bounds.
std::string param_range_text(const ParamInfo& info, bool integer);
// "" when `v` satisfies `info` (bounds, choices, list size), else the reason, e.g.
// "value 0 is out of range (0, 1]".
std::string param_check(const ParamValue& v, const ParamInfo& info);
// Parses `text` as a value of the same type as `like` (for `--set KEY=VALUE` in tools):
// bools true/false, numbers checked (no trailing characters, finite), lists "[1, 2]" or "1,2".
// false with `why` on a mistake.
bool param_parse_text(const std::string& text, const ParamValue& like, ParamValue& out, std::string& why);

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
