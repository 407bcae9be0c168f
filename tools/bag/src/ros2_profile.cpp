#include "exabot/bag/ros2_profile.hpp"

#include <yaml-cpp/yaml.h>

#include <sstream>

namespace exabot::bag {

std::optional<std::string> ros_topic_from_dds(const std::string& dds_topic) {
  if (dds_topic.rfind("rt/", 0) != 0) return std::nullopt;
  return dds_topic.substr(2);
}

std::string dds_topic_from_ros(const std::string& ros_topic) {
  if (ros_topic.empty()) throw std::invalid_argument("empty ROS topic name");
  std::string out = ros_topic[0] == '/' ? "rt" : "rt/";
  out.append(ros_topic);
  return out;
}

std::optional<std::string> ros_type_from_dds(const std::string& dds_type) {
  // pkg::msg::dds_::Name_  (also srv/action namespaces)
  const std::string marker = "::dds_::";
  const auto m = dds_type.find(marker);
  if (m == std::string::npos || dds_type.size() < m + marker.size() + 2 || dds_type.back() != '_') return std::nullopt;
  std::string head = dds_type.substr(0, m);
  std::string name = dds_type.substr(m + marker.size());
  name.pop_back();
  std::string out;
  size_t start = 0;
  while (true) {
    const auto p = head.find("::", start);
    out.append(head, start, p == std::string::npos ? std::string::npos : p - start);
    out.push_back('/');
    if (p == std::string::npos) break;
    start = p + 2;
  }
  return out + name;
}

std::string dds_type_from_ros(const std::string& ros_type) {
  const auto last = ros_type.rfind('/');
  if (last == std::string::npos || last == 0 || last + 1 == ros_type.size()) {
    throw std::invalid_argument("'" + ros_type + "' is not a ROS type name like pkg/msg/Type");
  }
  std::string head = ros_type.substr(0, last);
  std::string out;
  for (char c : head) {
    if (c == '/') {
      out += "::";
    } else {
      out += c;
    }
  }
  return out + "::dds_::" + ros_type.substr(last + 1) + "_";
}

namespace {

void emit_duration(YAML::Emitter& e, const char* key, const QosDuration& d) {
  e << YAML::Key << key << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "sec" << YAML::Value << d.sec;
  e << YAML::Key << "nsec" << YAML::Value << d.nsec;
  e << YAML::EndMap;
}

template <typename E>
E parse_enum(const YAML::Node& n, const char* key, const std::vector<std::pair<std::string, E>>& names) {
  if (!n[key]) return names.front().second;
  const std::string v = n[key].as<std::string>();
  for (const auto& [name, value] : names) {
    if (v == name || v == std::to_string(static_cast<int>(value))) return value;
  }
  throw QosParseError("offered_qos_profiles: '" + std::string(key) + "' has unknown value '" + v + "'");
}

QosDuration parse_duration(const YAML::Node& n, const char* key) {
  QosDuration d;
  if (!n[key]) return d;
  const YAML::Node v = n[key];
  if (!v.IsMap() || !v["sec"] || !v["nsec"]) {
    throw QosParseError("offered_qos_profiles: '" + std::string(key) + "' must be a map with sec and nsec");
  }
  d.sec = v["sec"].as<int64_t>();
  d.nsec = v["nsec"].as<uint32_t>();
  return d;
}

}  // namespace

std::string qos_profiles_to_yaml(const std::vector<QosProfile>& profiles) {
  YAML::Emitter e;
  e << YAML::BeginSeq;
  for (const auto& p : profiles) {
    e << YAML::BeginMap;
    e << YAML::Key << "history" << YAML::Value << static_cast<int>(p.history);
    e << YAML::Key << "depth" << YAML::Value << p.depth;
    e << YAML::Key << "reliability" << YAML::Value << static_cast<int>(p.reliability);
    e << YAML::Key << "durability" << YAML::Value << static_cast<int>(p.durability);
    emit_duration(e, "deadline", p.deadline);
    emit_duration(e, "lifespan", p.lifespan);
    e << YAML::Key << "liveliness" << YAML::Value << static_cast<int>(p.liveliness);
    emit_duration(e, "liveliness_lease_duration", p.liveliness_lease_duration);
    e << YAML::Key << "avoid_ros_namespace_conventions" << YAML::Value << p.avoid_ros_namespace_conventions;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  return e.c_str();
}

std::vector<QosProfile> qos_profiles_from_yaml(const std::string& yaml) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& ex) {
    throw QosParseError(std::string("offered_qos_profiles is not YAML: ") + ex.what());
  }
  if (!root.IsSequence()) throw QosParseError("offered_qos_profiles must be a YAML list");
  std::vector<QosProfile> out;
  try {
    for (const auto& n : root) {
      QosProfile p;
      p.history = parse_enum<QosHistory>(n, "history",
                                         {{"unknown", QosHistory::unknown},
                                          {"system_default", QosHistory::system_default},
                                          {"keep_last", QosHistory::keep_last},
                                          {"keep_all", QosHistory::keep_all}});
      p.depth = n["depth"] ? n["depth"].as<uint32_t>() : 0;
      p.reliability = parse_enum<QosReliability>(n, "reliability",
                                                 {{"reliable", QosReliability::reliable},
                                                  {"system_default", QosReliability::system_default},
                                                  {"best_effort", QosReliability::best_effort},
                                                  {"unknown", QosReliability::unknown}});
      p.durability = parse_enum<QosDurability>(n, "durability",
                                               {{"volatile", QosDurability::volatile_},
                                                {"system_default", QosDurability::system_default},
                                                {"transient_local", QosDurability::transient_local},
                                                {"unknown", QosDurability::unknown}});
      p.deadline = parse_duration(n, "deadline");
      p.lifespan = parse_duration(n, "lifespan");
      p.liveliness = parse_enum<QosLiveliness>(n, "liveliness",
                                               {{"automatic", QosLiveliness::automatic},
                                                {"system_default", QosLiveliness::system_default},
                                                {"manual_by_topic", QosLiveliness::manual_by_topic},
                                                {"unknown", QosLiveliness::unknown}});
      p.liveliness_lease_duration = parse_duration(n, "liveliness_lease_duration");
      p.avoid_ros_namespace_conventions =
          n["avoid_ros_namespace_conventions"] ? n["avoid_ros_namespace_conventions"].as<bool>() : false;
      out.push_back(p);
    }
  } catch (const YAML::Exception& ex) {
    throw QosParseError(std::string("offered_qos_profiles has a bad value: ") + ex.what());
  }
  return out;
}

}  // namespace exabot::bag
