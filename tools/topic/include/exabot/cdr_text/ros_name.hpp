#pragma once
// Names typed on the command line of the ros2-style tools, resolved as ROS 2 resolves them for a
// node in the root namespace: "/odom" stays, "odom" and "a/b" become "/odom" and "/a/b".
// "~" (private names) means nothing outside a node and is refused, as are empty names, "//",
// a trailing '/', a token starting with a digit and characters other than [A-Za-z0-9_/].
#include <optional>
#include <string>

namespace exabot::cdr_text {

// The absolute name, or nullopt with `reason` set ("'~/x' is private (~): there is no node to
// expand it for").
std::optional<std::string> resolve_cli_name(const std::string& text, std::string* reason = nullptr);

}  // namespace exabot::cdr_text
