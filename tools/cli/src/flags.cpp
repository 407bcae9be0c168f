#include "exabot/cli/flags.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace exabot::cli {

namespace {

// from_chars rejects a leading '+'; the tools document "+1" (e.g. --right-sign), so accept one.
std::string_view without_plus(std::string_view text) {
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  return text;
}

template <class T>
std::optional<T> whole(std::string_view text) {
  text = without_plus(text);
  T value{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

}  // namespace

std::optional<long long> parse_signed(std::string_view text) { return whole<long long>(text); }

std::optional<unsigned long long> parse_unsigned(std::string_view text) {
  return whole<unsigned long long>(text);
}

std::optional<double> parse_double(std::string_view text) {
  const auto v = whole<double>(text);
  if (!v || !std::isfinite(*v)) return std::nullopt;
  return v;
}

CLI::Option* add_repeatable(CLI::App& app, const std::string& flags, std::vector<std::string>& target,
                            const std::string& value_name, const std::string& help) {
  return app.add_option(flags, target, help)
      ->type_name(value_name)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

CLI::Option* add_choice(CLI::App& app, const std::string& flags, std::string& target, const std::string& value_name,
                        const std::string& help, std::vector<std::string> choices) {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  CLI::Validator check(
      [choices = std::move(choices), list](std::string& text) -> std::string {
        for (const auto& c : choices) {
          if (c == text) return {};
        }
        return "'" + text + "' is not one of " + list;
      },
      "", "exabot_choice");
  return app.add_option(flags, target, help)->type_name(value_name)->check(check);
}

namespace {

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(',', start);
    items.push_back(text.substr(start, end == std::string::npos ? end : end - start));
    if (end == std::string::npos) return items;
    start = end + 1;
  }
}

}  // namespace

CLI::Option* add_choice_list(CLI::App& app, const std::string& flags, std::vector<std::string>& target,
                             const std::string& value_name, const std::string& help, std::vector<std::string> choices) {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  CLI::Validator check(
      [choices = std::move(choices), list](std::string& text) -> std::string {
        for (const std::string& item : split_list(text)) {
          if (std::find(choices.begin(), choices.end(), item) == choices.end()) {
            return "'" + item + "' is not one of " + list;
          }
        }
        return {};
      },
      "", "exabot_choice_list");
  return app
      .add_option_function<std::string>(
          flags, [&target](const std::string& text) { target = split_list(text); }, help)
      ->type_name(value_name)
      ->check(check);
}

}  // namespace exabot::cli
