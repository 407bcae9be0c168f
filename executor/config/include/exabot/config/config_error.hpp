#pragma once
// The one configuration error of every core: a field (the parameter key, e.g.
// "segmentation.graph_k") and the reason. Shells turn it into the runtime's ParameterError with
// the same key and reason; tools print it and exit 1 (or 2 when it came from a flag).
#include <stdexcept>
#include <string>

namespace exabot::config {

class ConfigError : public std::invalid_argument {
 public:
  ConfigError(std::string field, std::string reason)
      : std::invalid_argument(field.empty() ? reason : field + ": " + reason),
        field_(std::move(field)),
        reason_(std::move(reason)) {}
  const std::string& field() const noexcept { return field_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string field_;
  std::string reason_;
};

}  // namespace exabot::config
