#include "exabot/cdr_text/ros_name.hpp"

#include <cctype>

namespace exabot::cdr_text {

std::optional<std::string> resolve_cli_name(const std::string& text, std::string* reason) {
  auto refuse = [&](const std::string& why) -> std::optional<std::string> {
    if (reason != nullptr) *reason = "'" + text + "' " + why;
    return std::nullopt;
  };
  if (text.empty()) return refuse("is empty");
  if (text[0] == '~') return refuse("is a private name (~): outside a node there is nothing to expand it to");
  const std::string name = text[0] == '/' ? text : "/" + text;
  if (name.size() > 1 && name.back() == '/') return refuse("ends with '/'");
  std::size_t start = 1;
  while (start <= name.size()) {
    const std::size_t slash = name.find('/', start);
    const std::string token = name.substr(start, slash == std::string::npos ? slash : slash - start);
    if (token.empty()) return refuse(name.size() == 1 ? "names no topic" : "has an empty token ('//')");
    if (std::isdigit(static_cast<unsigned char>(token[0])))
      return refuse("has a token starting with a digit ('" + token + "')");
    for (char c : token) {
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') {
        return refuse("has the character '" + std::string(1, c) +
                      "' (a ROS name is [A-Za-z0-9_] tokens joined by '/')");
      }
    }
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return name;
}

}  // namespace exabot::cdr_text
