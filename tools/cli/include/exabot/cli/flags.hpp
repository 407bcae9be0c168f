// Typed flags: checked number parsing for flags and --set values: the whole text must be one number of the
// target type (no trailing characters, no overflow, finite). No atof/atoi/stod anywhere.
#pragma once

#include <concepts>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "exabot/cli/errors.hpp"

namespace exabot::cli {

// nullopt when `text` is not exactly one value of T: integers are base 10 with an optional sign
// ('-' only for signed T, '+' always); floating point is decimal or exponent notation, finite.
std::optional<long long> parse_signed(std::string_view text);
std::optional<unsigned long long> parse_unsigned(std::string_view text);
std::optional<double> parse_double(std::string_view text);

template <class T>
  requires std::integral<T> || std::floating_point<T>
std::optional<T> parse_number(std::string_view text) {
  if constexpr (std::floating_point<T>) {
    const auto v = parse_double(text);
    if (!v) return std::nullopt;
    return static_cast<T>(*v);
  } else if constexpr (std::is_signed_v<T>) {
    const auto v = parse_signed(text);
    if (!v || *v < static_cast<long long>(std::numeric_limits<T>::min()) ||
        *v > static_cast<long long>(std::numeric_limits<T>::max())) {
      return std::nullopt;
    }
    return static_cast<T>(*v);
  } else {
    const auto v = parse_unsigned(text);
    if (!v || *v > static_cast<unsigned long long>(std::numeric_limits<T>::max())) return std::nullopt;
    return static_cast<T>(*v);
  }
}

// "an integer", "a non-negative integer", "a number": what the reason in a message calls T.
template <class T>
const char* kind_of_number() {
  if constexpr (std::floating_point<T>) return "a number";
  else if constexpr (std::is_signed_v<T>) return "an integer";
  else return "a non-negative integer";
}

// Parses or throws UsageError "<what>: '<text>' is not <kind>" (for values inside other text,
// e.g. the parts of --size WxH or of a --set value).
template <class T>
T parse_number_or_throw(const std::string& what, std::string_view text) {
  const auto v = parse_number<T>(text);
  if (!v) throw UsageError(what + ": '" + std::string(text) + "' is not " + kind_of_number<T>());
  return *v;
}

// Validator for a flag's value text: "'abc' is not an integer" (CLI11 prefixes the flag).
template <class T>
CLI::Validator number_check() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (parse_number<T>(text)) return {};
        return "'" + text + "' is not " + kind_of_number<T>();
      },
      "", "exabot_number");
}

// Validator: the value lies in [lo, hi] ("7 is outside 0..0.5"). Put after number_check.
template <class T>
CLI::Validator in_range(T lo, T hi) {
  std::ostringstream limits;
  limits << lo << ".." << hi;
  return CLI::Validator(
      [lo, hi, text_limits = limits.str()](std::string& text) -> std::string {
        const auto v = parse_number<T>(text);
        if (!v) return "'" + text + "' is not " + kind_of_number<T>();
        if (*v < lo || *v > hi) return text + " is outside " + text_limits;
        return {};
      },
      "", "exabot_range");
}

// Adds "--flag VALUE" bound to `target` (left unchanged when the flag is absent) with
// number_check<T>(): a non-number is a usage error naming the flag. `flags` may hold aliases
// ("-r,--rate"); `value_name` is what the help shows ("N", "S", "HZ").
template <class T>
CLI::Option* add_number(CLI::App& app, const std::string& flags, T& target, const std::string& value_name,
                        const std::string& help) {
  return app.add_option(flags, target, help)->type_name(value_name)->check(number_check<T>());
}

// Adds a repeatable "--flag VALUE": every occurrence appends one value to `target`, in order
// (a value never swallows the next positional argument).
CLI::Option* add_repeatable(CLI::App& app, const std::string& flags, std::vector<std::string>& target,
                            const std::string& value_name, const std::string& help);

// Adds a flag whose value is one of `choices` ("--reader: 'x' is not one of best_effort, reliable").
CLI::Option* add_choice(CLI::App& app, const std::string& flags, std::string& target, const std::string& value_name,
                        const std::string& help, std::vector<std::string> choices);

// Adds a flag taking one comma-separated list, each item one of `choices`; `target` gets the
// items in order ("--modes: 'x' is not one of in_process, inter_process").
CLI::Option* add_choice_list(CLI::App& app, const std::string& flags, std::vector<std::string>& target,
                             const std::string& value_name, const std::string& help, std::vector<std::string> choices);

// Splits "AxB" / "a,b,c" into exactly `count` numbers of T; throws UsageError naming `what`
// and the expected shape (e.g. what = "--size", shape = "WIDTHxHEIGHT").
template <class T>
std::vector<T> parse_number_list(const std::string& what, std::string_view text, char separator, std::size_t count,
                                 const std::string& shape) {
  std::vector<T> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(separator, start);
    const auto v = parse_number<T>(text.substr(start, end == std::string_view::npos ? end : end - start));
    if (!v || out.size() == count) throw UsageError(what + ": '" + std::string(text) + "' is not " + shape);
    out.push_back(*v);
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  if (out.size() != count) throw UsageError(what + ": '" + std::string(text) + "' is not " + shape);
  return out;
}

}  // namespace exabot::cli
