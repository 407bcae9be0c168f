#pragma once
// Typed errors of the component runtime. Configuration and loading problems throw one of these;
// the executor catches them once, prints one line naming the component, the key and the
// reason, and exits non-zero. Components throw them too (e.g. a missing camera in start()).
#include <stdexcept>
#include <string>

namespace exabot {

// Base of every runtime error: "<where>: <reason>".
class RuntimeError : public std::runtime_error {
 public:
  RuntimeError(std::string where, std::string reason)
      : std::runtime_error(where.empty() ? reason : where + ": " + reason),
        where_(std::move(where)),
        reason_(std::move(reason)) {}
  const std::string& where() const { return where_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string where_;
  std::string reason_;
};

// The composition file itself is wrong (malformed YAML, unknown key, wrong type of a key).
class CompositionError : public RuntimeError {
 public:
  using RuntimeError::RuntimeError;
};

// A component library or class could not be found or loaded.
class LoadError : public RuntimeError {
 public:
  using RuntimeError::RuntimeError;
};

// A parameter is unknown, of the wrong type, or out of range (from YAML or --set).
class ParameterError : public RuntimeError {
 public:
  ParameterError(const std::string& component, const std::string& key, const std::string& reason)
      : RuntimeError("component '" + component + "': parameter '" + key + "'", reason),
        component_(component),
        key_(key) {}
  const std::string& component() const { return component_; }
  const std::string& key() const { return key_; }

 private:
  std::string component_;
  std::string key_;
};

// A topic name (in a remapping, a QoS override or a component's request) is not a valid ROS name.
class TopicNameError : public RuntimeError {
 public:
  using RuntimeError::RuntimeError;
};

// A component failed while configuring or starting (missing device, unreadable file, ...).
class ComponentError : public RuntimeError {
 public:
  using RuntimeError::RuntimeError;
};

}  // namespace exabot
