#include "exabot/foxglove_bridge/protocol.hpp"

#include <nlohmann/json.hpp>

#include <cstring>
#include <limits>

namespace exabot::foxglove_bridge {

using nlohmann::json;

namespace {

void put_u32(uint8_t* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<uint8_t>(v >> (8 * i));
}
void put_u64(uint8_t* out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out[i] = static_cast<uint8_t>(v >> (8 * i));
}
uint32_t get_u32(const uint8_t* in) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(in[i]) << (8 * i);
  return v;
}

// The short text of a JSON value for error messages (long values cut).
std::string shown(const json& v) {
  std::string s = v.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

const char* kind_of(const json& v) {
  switch (v.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return "a bool";
    case json::value_t::string: return "a string";
    case json::value_t::array: return "an array";
    case json::value_t::object: return "an object";
    case json::value_t::number_float: return "a fractional number";
    default: return "a number";
  }
}

// Field access that throws ProtocolError("<op>: <path>: <reason>").
class Reader {
 public:
  Reader(std::string op) : op_(std::move(op)) {}
  [[noreturn]] void fail(const std::string& path, const std::string& reason) const {
    throw ProtocolError(op_ + ": " + path + ": " + reason);
  }
  const json& member(const json& obj, const std::string& key, const std::string& path) const {
    auto it = obj.find(key);
    if (it == obj.end()) fail(path, "missing");
    return *it;
  }
  const json& array(const json& obj, const std::string& key, const std::string& path) const {
    const json& v = member(obj, key, path);
    if (!v.is_array()) fail(path, "expected an array, got " + std::string(kind_of(v)) + " " + shown(v));
    return v;
  }
  const json& object(const json& v, const std::string& path) const {
    if (!v.is_object()) fail(path, "expected an object, got " + std::string(kind_of(v)) + " " + shown(v));
    return v;
  }
  uint32_t u32(const json& v, const std::string& path) const {
    if (!v.is_number_integer() || (v.is_number_integer() && !v.is_number_unsigned() && v.get<int64_t>() < 0) ||
        v.get<uint64_t>() > std::numeric_limits<uint32_t>::max()) {
      fail(path, "expected an unsigned 32-bit integer, got " + std::string(kind_of(v)) + " " + shown(v));
    }
    return static_cast<uint32_t>(v.get<uint64_t>());
  }
  std::string string(const json& v, const std::string& path) const {
    if (!v.is_string()) fail(path, "expected a string, got " + std::string(kind_of(v)) + " " + shown(v));
    return v.get<std::string>();
  }
  std::string optional_string(const json& obj, const std::string& key, const std::string& path) const {
    auto it = obj.find(key);
    if (it == obj.end() || it->is_null()) return "";
    return string(*it, path);
  }
  std::vector<std::string> strings(const json& obj, const std::string& key) const {
    std::vector<std::string> out;
    const json& a = array(obj, key, key);
    for (std::size_t i = 0; i < a.size(); ++i) out.push_back(string(a[i], key + "[" + std::to_string(i) + "]"));
    return out;
  }
  std::vector<uint32_t> ids(const json& obj, const std::string& key) const {
    std::vector<uint32_t> out;
    const json& a = array(obj, key, key);
    for (std::size_t i = 0; i < a.size(); ++i) out.push_back(u32(a[i], key + "[" + std::to_string(i) + "]"));
    return out;
  }

 private:
  std::string op_;
};

json value_json(const ParameterValue& v, std::string& type) {
  type.clear();
  struct Visit {
    std::string& type;
    json operator()(std::monostate) const { return json(); }
    json operator()(bool b) const { return b; }
    json operator()(int64_t i) const { return i; }
    json operator()(double d) const {
      type = "float64";
      return d;
    }
    json operator()(const std::string& s) const { return s; }
    json operator()(const ByteArray& b) const {
      type = "byte_array";
      return base64_encode(b.bytes);
    }
    json operator()(const std::vector<bool>& a) const {
      json out = json::array();
      for (bool b : a) out.push_back(static_cast<bool>(b));
      return out;
    }
    json operator()(const std::vector<int64_t>& a) const { return a; }
    json operator()(const std::vector<double>& a) const {
      type = "float64_array";
      return a;
    }
    json operator()(const std::vector<std::string>& a) const { return a; }
  };
  return std::visit(Visit{type}, v);
}

ParameterValue value_from_json(const json& v, const std::string& type, const Reader& r, const std::string& path) {
  if (type == "byte_array") {
    return ByteArray{base64_decode(r.string(v, path), path)};
  }
  if (type == "float64") {
    if (!v.is_number()) r.fail(path, "type float64 needs a number, got " + std::string(kind_of(v)));
    return v.get<double>();
  }
  if (type == "float64_array") {
    if (!v.is_array()) r.fail(path, "type float64_array needs an array, got " + std::string(kind_of(v)));
    std::vector<double> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_number()) r.fail(path + "[" + std::to_string(i) + "]", "expected a number, got " + shown(v[i]));
      out.push_back(v[i].get<double>());
    }
    return out;
  }
  if (!type.empty()) r.fail(path, "type '" + type + "' is not byte_array, float64 or float64_array");
  switch (v.type()) {
    case json::value_t::null: return std::monostate{};
    case json::value_t::boolean: return v.get<bool>();
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
      if (v.is_number_unsigned() && v.get<uint64_t>() > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
        r.fail(path, "integer " + shown(v) + " does not fit a 64-bit parameter");
      }
      return v.get<int64_t>();
    case json::value_t::number_float: return v.get<double>();
    case json::value_t::string: return v.get<std::string>();
    case json::value_t::array: {
      // One kind for every element: bools, integers, numbers (some fractional: doubles), strings.
      bool all_bool = true, all_int = true, all_num = true, all_str = true;
      for (const auto& e : v) {
        all_bool = all_bool && e.is_boolean();
        all_int = all_int && e.is_number_integer();
        all_num = all_num && e.is_number();
        all_str = all_str && e.is_string();
      }
      if (v.empty() || all_int) {
        std::vector<int64_t> out;
        for (const auto& e : v) out.push_back(e.get<int64_t>());
        return out;
      }
      if (all_bool) {
        std::vector<bool> out;
        for (const auto& e : v) out.push_back(e.get<bool>());
        return out;
      }
      if (all_num) {
        std::vector<double> out;
        for (const auto& e : v) out.push_back(e.get<double>());
        return out;
      }
      if (all_str) return v.get<std::vector<std::string>>();
      r.fail(path, "an array parameter holds one kind of element (bools, numbers or strings), got " + shown(v));
    }
    default: r.fail(path, "objects are not parameter values");
  }
}

Parameter parameter_from_json(const json& p, const Reader& r, const std::string& path) {
  r.object(p, path);
  Parameter out;
  out.name = r.string(r.member(p, "name", path + ".name"), path + ".name");
  const std::string type = r.optional_string(p, "type", path + ".type");
  auto it = p.find("value");
  out.value = it == p.end() ? ParameterValue{std::monostate{}} : value_from_json(*it, type, r, path + ".value");
  return out;
}

const char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

}  // namespace

std::string server_info_json(const std::string& name, const std::vector<std::string>& capabilities,
                             const std::vector<std::string>& supported_encodings,
                             const std::map<std::string, std::string>& metadata, const std::string& session_id) {
  json j{{"op", "serverInfo"}, {"name", name}, {"capabilities", capabilities},
         {"supportedEncodings", supported_encodings}, {"metadata", metadata}, {"sessionId", session_id}};
  return j.dump();
}

std::string status_json(StatusLevel level, const std::string& message, const std::string& id) {
  json j{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}};
  if (!id.empty()) j["id"] = id;
  // A message quoting malformed input may hold invalid UTF-8: replaced, never thrown.
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string advertise_json(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const auto& c : channels) {
    list.push_back({{"id", c.id}, {"topic", c.topic}, {"encoding", c.encoding}, {"schemaName", c.schema_name},
                    {"schema", c.schema}, {"schemaEncoding", c.schema_encoding}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string unadvertise_json(const std::vector<ChannelId>& ids) {
  return json{{"op", "unadvertise"}, {"channelIds", ids}}.dump();
}

void write_message_data_header(uint8_t* out, SubscriptionId subscription, uint64_t timestamp_ns) {
  out[0] = static_cast<uint8_t>(BinaryOp::message_data);
  put_u32(out + 1, subscription);
  put_u64(out + 5, timestamp_ns);
}

std::vector<uint8_t> message_data_frame(SubscriptionId subscription, uint64_t timestamp_ns, const uint8_t* payload,
                                        std::size_t size) {
  std::vector<uint8_t> out(kMessageDataHeaderBytes + size);
  write_message_data_header(out.data(), subscription, timestamp_ns);
  if (size > 0) std::memcpy(out.data() + kMessageDataHeaderBytes, payload, size);
  return out;
}

std::vector<uint8_t> time_frame(uint64_t timestamp_ns) {
  std::vector<uint8_t> out(9);
  out[0] = static_cast<uint8_t>(BinaryOp::time);
  put_u64(out.data() + 1, timestamp_ns);
  return out;
}

std::optional<std::pair<std::string, std::string>> split_parameter_name(const std::string& name) {
  const auto dot = name.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == name.size() || name[0] != '/') return std::nullopt;
  return std::make_pair(name.substr(0, dot), name.substr(dot + 1));
}

std::string parameter_values_json(const std::vector<Parameter>& parameters, const std::string& id) {
  json list = json::array();
  for (const auto& p : parameters) {
    std::string type;
    json v = value_json(p.value, type);
    json e{{"name", p.name}};
    if (!v.is_null()) e["value"] = std::move(v);
    if (!type.empty()) e["type"] = type;
    list.push_back(std::move(e));
  }
  json j{{"op", "parameterValues"}, {"parameters", list}};
  if (!id.empty()) j["id"] = id;
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string base64_encode(const std::vector<uint8_t>& bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t b0 = bytes[i];
    const uint32_t b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0;
    const uint32_t b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const uint32_t n = (b0 << 16) | (b1 << 8) | b2;
    out += kBase64[(n >> 18) & 63];
    out += kBase64[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kBase64[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kBase64[n & 63] : '=';
  }
  return out;
}

std::vector<uint8_t> base64_decode(const std::string& text, const std::string& field) {
  if (text.size() % 4 != 0) throw ProtocolError(field + ": base64 text of " + std::to_string(text.size()) +
                                                " characters is not a multiple of 4");
  std::vector<uint8_t> out;
  out.reserve(text.size() / 4 * 3);
  for (std::size_t i = 0; i < text.size(); i += 4) {
    uint32_t n = 0;
    int pad = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = text[i + k];
      uint32_t d = 0;
      if (c == '=' && i + 4 == text.size() && k >= 2) {
        ++pad;
      } else {
        const char* p = c == '\0' || pad > 0 ? nullptr : std::strchr(kBase64, c);
        if (p == nullptr) throw ProtocolError(field + ": '" + std::string(1, c) + "' is not a base64 character");
        d = static_cast<uint32_t>(p - kBase64);
      }
      n = (n << 6) | d;
    }
    out.push_back(static_cast<uint8_t>(n >> 16));
    if (pad < 2) out.push_back(static_cast<uint8_t>(n >> 8));
    if (pad < 1) out.push_back(static_cast<uint8_t>(n));
  }
  return out;
}

ClientRequest parse_client_text(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw ProtocolError(std::string("message is not JSON: ") + e.what());
  }
  if (!j.is_object()) throw ProtocolError("message is not a JSON object but " + std::string(kind_of(j)));
  auto op_it = j.find("op");
  if (op_it == j.end()) throw ProtocolError("message has no 'op'");
  if (!op_it->is_string()) throw ProtocolError("op: expected a string, got " + shown(*op_it));
  const std::string op = op_it->get<std::string>();
  const Reader r(op);

  if (op == "subscribe") {
    SubscribeRequest out;
    const json& subs = r.array(j, "subscriptions", "subscriptions");
    for (std::size_t i = 0; i < subs.size(); ++i) {
      const std::string path = "subscriptions[" + std::to_string(i) + "]";
      r.object(subs[i], path);
      out.subscriptions.push_back({r.u32(r.member(subs[i], "id", path + ".id"), path + ".id"),
                                   r.u32(r.member(subs[i], "channelId", path + ".channelId"), path + ".channelId")});
    }
    return out;
  }
  if (op == "unsubscribe") return UnsubscribeRequest{r.ids(j, "subscriptionIds")};
  if (op == "advertise") {
    ClientAdvertiseRequest out;
    const json& chans = r.array(j, "channels", "channels");
    for (std::size_t i = 0; i < chans.size(); ++i) {
      const std::string path = "channels[" + std::to_string(i) + "]";
      const json& c = r.object(chans[i], path);
      ClientChannel ch;
      ch.id = r.u32(r.member(c, "id", path + ".id"), path + ".id");
      ch.topic = r.string(r.member(c, "topic", path + ".topic"), path + ".topic");
      ch.encoding = r.string(r.member(c, "encoding", path + ".encoding"), path + ".encoding");
      ch.schema_name = r.string(r.member(c, "schemaName", path + ".schemaName"), path + ".schemaName");
      ch.schema = r.optional_string(c, "schema", path + ".schema");
      ch.schema_encoding = r.optional_string(c, "schemaEncoding", path + ".schemaEncoding");
      out.channels.push_back(std::move(ch));
    }
    return out;
  }
  if (op == "unadvertise") return ClientUnadvertiseRequest{r.ids(j, "channelIds")};
  if (op == "getParameters") return GetParametersRequest{r.strings(j, "parameterNames"), r.optional_string(j, "id", "id")};
  if (op == "setParameters") {
    SetParametersRequest out;
    const json& params = r.array(j, "parameters", "parameters");
    for (std::size_t i = 0; i < params.size(); ++i) {
      out.parameters.push_back(parameter_from_json(params[i], r, "parameters[" + std::to_string(i) + "]"));
    }
    out.id = r.optional_string(j, "id", "id");
    return out;
  }
  if (op == "subscribeParameterUpdates") return ParameterUpdatesRequest{true, r.strings(j, "parameterNames")};
  if (op == "unsubscribeParameterUpdates") return ParameterUpdatesRequest{false, r.strings(j, "parameterNames")};
  throw ProtocolError("op '" + op + "' is not supported by this bridge");
}

ClientMessageData parse_client_binary(const uint8_t* data, std::size_t size) {
  if (size == 0) throw ProtocolError("binary message is empty (no op byte)");
  if (data[0] != 1) {
    throw ProtocolError("binary op " + std::to_string(data[0]) +
                        " is not supported by this bridge (only 1, MESSAGE_DATA; no services)");
  }
  if (size < 5) {
    throw ProtocolError("binary MESSAGE_DATA: channelId: " + std::to_string(size) +
                        " bytes are too short for op and a 4-byte channel id");
  }
  return ClientMessageData{get_u32(data + 1), data + 5, size - 5};
}

}  // namespace exabot::foxglove_bridge
