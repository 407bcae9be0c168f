#include "exabot/cdr_text/cdr_text.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <system_error>

namespace exabot::cdr_text {

namespace {

// ---------------------------------------------------------------- the definitions

struct Field {
  std::string base;  // "uint8", "string", "std_msgs/msg/Header"
  std::string name;
  bool sequence = false;           // T[] or T[<=N]
  std::size_t sequence_bound = 0;  // N of T[<=N]; 0: unbounded
  std::size_t array = 0;           // N of T[N]; 0: not a fixed array
  std::size_t string_bound = 0;    // N of string<=N; 0: unbounded
};

const std::map<std::string, std::size_t>& primitive_sizes() {
  static const std::map<std::string, std::size_t> sizes{{"bool", 1},    {"byte", 1},    {"char", 1},  {"octet", 1},
                                                        {"int8", 1},    {"uint8", 1},   {"int16", 2}, {"uint16", 2},
                                                        {"int32", 4},   {"uint32", 4},  {"int64", 8}, {"uint64", 8},
                                                        {"float32", 4}, {"float64", 8}, {"float", 4}, {"double", 8}};
  return sizes;
}
bool is_primitive(const std::string& t) { return primitive_sizes().count(t) != 0; }
bool is_string(const std::string& t) { return t == "string" || t == "wstring"; }

std::size_t parse_size(const std::string& text, const std::string& what) {
  std::size_t v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size())
    throw CdrTextError("bad bound '" + text + "' in " + what);
  return v;
}

// The fields of each struct, parsed once from its .msg lines ("type name"; constants "type NAME=value").
class Schema {
 public:
  explicit Schema(const bag::MsgDefinitions& defs) : defs_(defs) {}

  const std::vector<Field>& fields(const std::string& type) {
    auto it = cache_.find(type);
    if (it != cache_.end()) return it->second;
    std::vector<Field> fields;
    std::istringstream in(defs_.own_text(type));  // throws std::out_of_range naming the type
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ls(line);
      std::string t, name, rest;
      ls >> t >> name >> rest;
      // A constant is "type NAME=value" (or "NAME = value"); '=' inside the type is a bound.
      if (t.empty() || name.empty() || name.find('=') != std::string::npos || rest.rfind("=", 0) == 0) continue;
      Field f;
      f.name = name;
      const auto br = t.find('[');
      if (br != std::string::npos) {
        const std::string inside = t.substr(br + 1, t.size() - br - 2);
        t = t.substr(0, br);
        if (inside.empty()) {
          f.sequence = true;
        } else if (inside.rfind("<=", 0) == 0) {
          f.sequence = true;
          f.sequence_bound = parse_size(inside.substr(2), type + "." + name);
        } else {
          f.array = parse_size(inside, type + "." + name);
        }
      }
      const auto le = t.find("<=");
      if (le != std::string::npos) {
        f.string_bound = parse_size(t.substr(le + 2), type + "." + name);
        t = t.substr(0, le);
      }
      f.base = t;
      fields.push_back(f);
    }
    return cache_.emplace(type, std::move(fields)).first->second;
  }

 private:
  const bag::MsgDefinitions& defs_;
  std::map<std::string, std::vector<Field>> cache_;
};

// ---------------------------------------------------------------- decoded values

struct Value {
  enum class Kind { number, boolean, text, record, list };
  Kind kind = Kind::record;
  std::string type;  // record: its full type; list: the item type; scalar: the primitive
  std::string text;  // number, boolean: formatted; text: the string itself
  std::vector<std::pair<std::string, Value>> members;
  std::vector<Value> items;  // list: the first items (all unless shortened)
  std::size_t total = 0;     // list: items on the wire
};

template <class T>
std::string float_text(T v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back the same
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";  // 0 -> 0.0 as rclpy prints floats
  return s;
}

class Reader {
 public:
  explicit Reader(const std::vector<uint8_t>& b) : b_(b) {}
  bool align(std::size_t n) {
    const std::size_t rel = pos_ - 4;
    pos_ += (n - rel % n) % n;
    return pos_ <= b_.size();
  }
  bool read(void* dst, std::size_t n) {
    if (pos_ + n > b_.size()) return false;
    std::memcpy(dst, b_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  bool skip(std::size_t n) {
    if (pos_ + n > b_.size()) return false;
    pos_ += n;
    return true;
  }

 private:
  const std::vector<uint8_t>& b_;
  std::size_t pos_ = 4;  // after the encapsulation header
};

class Decoder {
 public:
  Decoder(Schema& schema, Reader& r, std::size_t max_items) : schema_(schema), r_(r), max_items_(max_items) {}

  bool record(const std::string& type, Value& out) {
    out.kind = Value::Kind::record;
    out.type = type;
    for (const Field& f : schema_.fields(type)) {
      out.members.emplace_back(f.name, Value{});
      if (!field(f, out.members.back().second)) return false;
    }
    return true;
  }

 private:
  bool field(const Field& f, Value& out) {
    if (!f.sequence && f.array == 0) return single(f.base, out);
    uint32_t count = static_cast<uint32_t>(f.array);
    if (f.sequence && (!r_.align(4) || !r_.read(&count, 4))) return false;
    out.kind = Value::Kind::list;
    out.type = f.base;
    out.total = count;
    const bool records = !is_primitive(f.base) && !is_string(f.base);
    for (uint32_t i = 0; i < count; ++i) {
      if (i >= max_items_ && is_primitive(f.base)) {  // large primitive arrays (image data): skip unformatted
        const std::size_t size = primitive_sizes().at(f.base);
        return r_.align(size) && r_.skip(size * (count - i));
      }
      Value item;
      if (!single(f.base, item)) return false;
      if (records || i < max_items_) out.items.push_back(std::move(item));
    }
    return true;
  }

  bool single(const std::string& base, Value& out) {
    if (is_string(base)) return string_value(base, out);
    if (!is_primitive(base)) return record(base, out);
    const std::size_t size = primitive_sizes().at(base);
    uint8_t buf[8];
    if (!r_.align(size) || !r_.read(buf, size)) return false;
    out.type = base;
    out.kind = Value::Kind::number;
    std::ostringstream os;
    if (base == "bool") {
      out.kind = Value::Kind::boolean;
      os << (buf[0] ? "true" : "false");
    } else if (base == "int8") {
      os << static_cast<int>(static_cast<int8_t>(buf[0]));
    } else if (size == 1) {
      os << static_cast<int>(buf[0]);
    } else if (base == "int16") {
      int16_t v;
      std::memcpy(&v, buf, 2);
      os << v;
    } else if (base == "uint16") {
      uint16_t v;
      std::memcpy(&v, buf, 2);
      os << v;
    } else if (base == "int32") {
      int32_t v;
      std::memcpy(&v, buf, 4);
      os << v;
    } else if (base == "uint32") {
      uint32_t v;
      std::memcpy(&v, buf, 4);
      os << v;
    } else if (base == "int64") {
      int64_t v;
      std::memcpy(&v, buf, 8);
      os << v;
    } else if (base == "uint64") {
      uint64_t v;
      std::memcpy(&v, buf, 8);
      os << v;
    } else if (size == 4) {
      float v;
      std::memcpy(&v, buf, 4);
      os << float_text(v);
    } else {
      double v;
      std::memcpy(&v, buf, 8);
      os << float_text(v);
    }
    out.text = os.str();
    return true;
  }

  bool string_value(const std::string& base, Value& out) {
    uint32_t len = 0;
    if (!r_.align(4) || !r_.read(&len, 4)) return false;
    out.kind = Value::Kind::text;
    out.type = base;
    if (base == "wstring") {  // 4-byte characters, no terminator (Fast DDS); kept when ASCII
      for (uint32_t i = 0; i < len; ++i) {
        uint32_t c = 0;
        if (!r_.read(&c, 4)) return false;
        out.text += c < 128 ? static_cast<char>(c) : '?';
      }
      return true;
    }
    out.text.assign(len, '\0');
    if (len > 0 && !r_.read(out.text.data(), len)) return false;
    if (!out.text.empty() && out.text.back() == '\0') out.text.pop_back();
    return true;
  }

  Schema& schema_;
  Reader& r_;
  std::size_t max_items_;
};

// ---------------------------------------------------------------- text

std::string quoted(const std::string& s) {
  bool plain = true;
  for (unsigned char c : s) plain = plain && c >= 0x20 && c != 0x7f;
  if (plain) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
    return q + "'";
  }
  std::string q = "\"";  // control characters: a double-quoted YAML string with escapes
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      q += '\\';
      q += static_cast<char>(c);
    } else if (c == '\n') {
      q += "\\n";
    } else if (c == '\t') {
      q += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      q += buf;
    } else {
      q += static_cast<char>(c);
    }
  }
  return q + "\"";
}

std::string scalar_text(const Value& v) { return v.kind == Value::Kind::text ? quoted(v.text) : v.text; }

void print_members(const Value& rec, const std::string& pad, std::ostream& out);

// " [1, 2, ... (N items)]" for a list of scalars; "\n- a: 1\n  b: 2" for a list of records.
void print_list(const Value& list, const std::string& pad, std::ostream& out) {
  if (list.total == 0) {
    out << " []\n";
    return;
  }
  if (!list.items.empty() && list.items.front().kind == Value::Kind::record) {
    out << "\n";
    for (const Value& item : list.items) {
      std::ostringstream inner;
      print_members(item, "", inner);
      std::istringstream lines(inner.str());
      std::string line;
      bool first = true;
      while (std::getline(lines, line)) {
        out << pad << (first ? "- " : "  ") << line << "\n";
        first = false;
      }
      if (first) out << pad << "- {}\n";
    }
    return;
  }
  out << " [";
  for (std::size_t i = 0; i < list.items.size(); ++i) out << (i ? ", " : "") << scalar_text(list.items[i]);
  if (list.items.size() < list.total) out << ", ... (" << list.total << " items)";
  out << "]\n";
}

void print_members(const Value& rec, const std::string& pad, std::ostream& out) {
  for (const auto& [name, v] : rec.members) {
    out << pad << name << ":";
    if (v.kind == Value::Kind::record) {
      if (v.members.empty()) {
        out << " {}\n";
      } else {
        out << "\n";
        print_members(v, pad + "  ", out);
      }
    } else if (v.kind == Value::Kind::list) {
      print_list(v, pad, out);
    } else {
      out << " " << scalar_text(v) << "\n";
    }
  }
}

// "geometry_msgs/msg/Twist" -> "geometry_msgs.msg.Twist", as rclpy names classes.
std::string python_name(const std::string& type) {
  std::string s = type;
  for (char& c : s) c = c == '/' ? '.' : c;
  return s;
}

std::string python_repr(const Value& v) {
  switch (v.kind) {
    case Value::Kind::boolean:
      return v.text == "true" ? "True" : "False";
    case Value::Kind::number:
      return v.text;
    case Value::Kind::text: {
      std::string q = "'";
      for (char c : v.text) {
        if (c == '\'' || c == '\\') q += '\\';
        q += c;
      }
      return q + "'";
    }
    case Value::Kind::list: {
      std::string s = "[";
      for (std::size_t i = 0; i < v.items.size(); ++i) s += (i ? ", " : "") + python_repr(v.items[i]);
      if (v.items.size() < v.total) s += ", ...";
      return s + "]";
    }
    case Value::Kind::record: {
      std::string s = python_name(v.type) + "(";
      for (std::size_t i = 0; i < v.members.size(); ++i) {
        s += (i ? ", " : "") + v.members[i].first + "=" + python_repr(v.members[i].second);
      }
      return s + ")";
    }
  }
  return {};
}

YAML::Node to_yaml(const Value& v) {
  YAML::Node n;
  switch (v.kind) {
    case Value::Kind::number:
    case Value::Kind::boolean:
    case Value::Kind::text:
      n = v.text;
      break;
    case Value::Kind::list:
      n = YAML::Node(YAML::NodeType::Sequence);
      for (const Value& item : v.items) n.push_back(to_yaml(item));
      break;
    case Value::Kind::record:
      n = YAML::Node(YAML::NodeType::Map);
      for (const auto& [name, m] : v.members) n[name] = to_yaml(m);
      break;
  }
  return n;
}

bool decode(const bag::MsgDefinitions& defs, const std::string& type, const std::vector<uint8_t>& bytes,
            std::size_t max_items, Value& out) {
  Schema schema(defs);
  schema.fields(type);  // std::out_of_range for an unknown type, before the length check
  if (bytes.size() < 4) return false;
  Reader r(bytes);
  Decoder d(schema, r, max_items);
  return d.record(type, out);
}

// ---------------------------------------------------------------- encoding

class Writer {
 public:
  Writer() : b_{0x00, 0x01, 0x00, 0x00} {}  // CDR little endian, no options
  void align(std::size_t n) {
    while ((b_.size() - 4) % n != 0) b_.push_back(0);
  }
  void put(const void* src, std::size_t n) {
    align(n);
    const auto* p = static_cast<const uint8_t*>(src);
    b_.insert(b_.end(), p, p + n);
  }
  void put_u32(uint32_t v) { put(&v, 4); }
  void put_bytes(const void* src, std::size_t n) {
    const auto* p = static_cast<const uint8_t*>(src);
    b_.insert(b_.end(), p, p + n);
  }
  std::vector<uint8_t> take() { return std::move(b_); }

 private:
  std::vector<uint8_t> b_;
};

std::string describe(const YAML::Node& n) {
  if (n.IsMap()) return "a map";
  if (n.IsSequence()) return "a list";
  if (n.IsNull()) return "nothing";
  return "'" + n.Scalar() + "'";
}

template <class T>
bool parse_integer(const std::string& text, T& v) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;
  const auto r = std::from_chars(begin, end, v);
  return r.ec == std::errc() && r.ptr == end && begin != end;
}

class Encoder {
 public:
  Encoder(Schema& schema, Writer& w) : schema_(schema), w_(w) {}

  void record(const std::string& type, const YAML::Node& node, const std::string& path) {
    const std::vector<Field>& fields = schema_.fields(type);
    if (node && !node.IsNull() && !node.IsMap()) {
      throw CdrTextError(where(path) + "expected a map of " + type + "'s fields, got " + describe(node));
    }
    if (node && node.IsMap()) {
      for (const auto& kv : node) {
        const std::string key = kv.first.Scalar();
        bool known = false;
        for (const Field& f : fields) known = known || f.name == key;
        if (!known) {
          std::string names;
          for (const Field& f : fields) names += (names.empty() ? "" : ", ") + f.name;
          throw CdrTextError(join(path, key) + ": " + type + " has no field '" + key + "' (its fields: " + names + ")");
        }
      }
    }
    for (const Field& f : fields) {
      const YAML::Node sub = node && node.IsMap() ? node[f.name] : YAML::Node();
      field(f, sub, join(path, f.name));
    }
  }

 private:
  static std::string join(const std::string& path, const std::string& name) {
    return path.empty() ? name : path + "." + name;
  }
  static std::string where(const std::string& path) { return path.empty() ? "" : path + ": "; }
  static bool absent(const YAML::Node& n) { return !n || n.IsNull(); }

  void field(const Field& f, const YAML::Node& node, const std::string& path) {
    if (!f.sequence && f.array == 0) {
      single(f, node, path);
      return;
    }
    if (!absent(node) && !node.IsSequence()) throw CdrTextError(path + ": expected a list, got " + describe(node));
    const std::size_t given = absent(node) ? 0 : node.size();
    std::size_t count = given;
    if (f.array > 0) {
      if (given != 0 && given != f.array) {
        throw CdrTextError(path + ": a fixed array of " + std::to_string(f.array) + " items, got " +
                           std::to_string(given));
      }
      count = f.array;
    } else {
      if (f.sequence_bound > 0 && given > f.sequence_bound) {
        throw CdrTextError(path + ": at most " + std::to_string(f.sequence_bound) + " items, got " +
                           std::to_string(given));
      }
      w_.put_u32(static_cast<uint32_t>(given));
    }
    for (std::size_t i = 0; i < count; ++i) {
      single(f, i < given ? node[i] : YAML::Node(), path + "[" + std::to_string(i) + "]");
    }
  }

  void single(const Field& f, const YAML::Node& node, const std::string& path) {
    if (is_string(f.base)) {
      string_value(f, node, path);
    } else if (is_primitive(f.base)) {
      primitive(f.base, node, path);
    } else {
      record(f.base, node, path);
    }
  }

  void string_value(const Field& f, const YAML::Node& node, const std::string& path) {
    if (!absent(node) && !node.IsScalar()) throw CdrTextError(path + ": expected text, got " + describe(node));
    const std::string s = absent(node) ? std::string() : node.Scalar();
    if (f.string_bound > 0 && s.size() > f.string_bound) {
      throw CdrTextError(path + ": at most " + std::to_string(f.string_bound) + " characters, got " +
                         std::to_string(s.size()));
    }
    if (f.base == "wstring") {
      w_.put_u32(static_cast<uint32_t>(s.size()));
      for (unsigned char c : s) {
        const uint32_t wc = c;
        w_.put_bytes(&wc, 4);
      }
      return;
    }
    w_.put_u32(static_cast<uint32_t>(s.size() + 1));
    w_.put_bytes(s.data(), s.size());
    const char nul = '\0';
    w_.put_bytes(&nul, 1);
  }

  template <class T>
  void integer(const std::string& text, const std::string& base, const std::string& path) {
    T v{};
    if (!text.empty() && !parse_integer(text, v)) {
      long long wide_signed = 0;
      unsigned long long wide_unsigned = 0;
      const bool integral = parse_integer(text, wide_signed) || parse_integer(text, wide_unsigned);
      throw CdrTextError(path + ": '" + text + "' is " +
                         (integral ? "outside the range of " : "not an integer, the field is ") + base);
    }
    w_.put(&v, sizeof v);
  }

  void primitive(const std::string& base, const YAML::Node& node, const std::string& path) {
    if (!absent(node) && !node.IsScalar())
      throw CdrTextError(path + ": expected a " + base + ", got " + describe(node));
    const std::string text = absent(node) ? std::string() : node.Scalar();
    if (base == "bool") {
      bool v = false;
      if (!text.empty()) {
        if (text == "true" || text == "True" || text == "TRUE")
          v = true;
        else if (text == "false" || text == "False" || text == "FALSE")
          v = false;
        else
          throw CdrTextError(path + ": '" + text + "' is not true or false");
      }
      const uint8_t b = v ? 1 : 0;
      w_.put(&b, 1);
    } else if (base == "int8") {
      integer<int8_t>(text, base, path);
    } else if (base == "uint8" || base == "byte" || base == "char" || base == "octet") {
      integer<uint8_t>(text, base, path);
    } else if (base == "int16") {
      integer<int16_t>(text, base, path);
    } else if (base == "uint16") {
      integer<uint16_t>(text, base, path);
    } else if (base == "int32") {
      integer<int32_t>(text, base, path);
    } else if (base == "uint32") {
      integer<uint32_t>(text, base, path);
    } else if (base == "int64") {
      integer<int64_t>(text, base, path);
    } else if (base == "uint64") {
      integer<uint64_t>(text, base, path);
    } else {
      double v = 0.0;
      if (!text.empty() && !float_value(text, v)) throw CdrTextError(path + ": '" + text + "' is not a number");
      if (primitive_sizes().at(base) == 4) {
        if (std::isfinite(v) && std::fabs(v) > std::numeric_limits<float>::max()) {
          throw CdrTextError(path + ": " + text + " does not fit a float32");
        }
        const float f = static_cast<float>(v);
        w_.put(&f, 4);
      } else {
        w_.put(&v, 8);
      }
    }
  }

  static bool float_value(const std::string& text, double& v) {
    static const std::map<std::string, double> special{
        {".nan", std::numeric_limits<double>::quiet_NaN()},  {"nan", std::numeric_limits<double>::quiet_NaN()},
        {".inf", std::numeric_limits<double>::infinity()},   {"inf", std::numeric_limits<double>::infinity()},
        {"-.inf", -std::numeric_limits<double>::infinity()}, {"-inf", -std::numeric_limits<double>::infinity()},
        {"+.inf", std::numeric_limits<double>::infinity()}};
    auto it = special.find(text);
    if (it != special.end()) {
      v = it->second;
      return true;
    }
    const char* begin = text.data();
    const char* end = text.data() + text.size();
    if (begin != end && *begin == '+') ++begin;
    const auto r = std::from_chars(begin, end, v);
    return r.ec == std::errc() && r.ptr == end && begin != end;
  }

  Schema& schema_;
  Writer& w_;
};

}  // namespace

bool print_cdr(const bag::MsgDefinitions& defs, const std::string& type, const std::vector<uint8_t>& bytes,
               std::ostream& out, const PrintOptions& options) {
  Value root;
  if (!decode(defs, type, bytes, options.max_array_items, root)) return false;
  const Value* v = &root;
  for (const std::string& name : options.field) {
    const Value* next = nullptr;
    for (const auto& [n, m] : v->members) {
      if (n == name) next = &m;
    }
    if (next == nullptr) throw CdrTextError("field '" + name + "': not a member of " + v->type);
    v = next;
  }
  if (v->kind == Value::Kind::record) {
    print_members(*v, "", out);
  } else if (v->kind == Value::Kind::list) {
    std::ostringstream os;
    print_list(*v, "", os);
    out << os.str().substr(1);  // drop the space or newline that follows "name:" in a mapping
  } else {
    out << scalar_text(*v) << "\n";
  }
  return true;
}

YAML::Node decode_cdr(const bag::MsgDefinitions& defs, const std::string& type, const std::vector<uint8_t>& bytes) {
  Value root;
  if (!decode(defs, type, bytes, std::numeric_limits<std::size_t>::max(), root)) {
    throw CdrTextError(std::to_string(bytes.size()) + " bytes are too few for a " + type);
  }
  return to_yaml(root);
}

std::string repr_cdr(const bag::MsgDefinitions& defs, const std::string& type, const std::vector<uint8_t>& bytes) {
  Value root;
  if (!decode(defs, type, bytes, std::numeric_limits<std::size_t>::max(), root)) {
    throw CdrTextError(std::to_string(bytes.size()) + " bytes are too few for a " + type);
  }
  return python_repr(root);
}

std::vector<uint8_t> encode_cdr(const bag::MsgDefinitions& defs, const std::string& type, const YAML::Node& values) {
  Schema schema(defs);
  Writer w;
  Encoder e(schema, w);
  e.record(type, values, "");
  return w.take();
}

std::vector<uint8_t> encode_cdr(const bag::MsgDefinitions& defs, const std::string& type,
                                const std::string& yaml_text) {
  YAML::Node values;
  try {
    values = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw CdrTextError("'" + yaml_text + "' is not YAML: " + e.msg);
  }
  return encode_cdr(defs, type, values);
}

std::vector<std::string> field_path(const bag::MsgDefinitions& defs, const std::string& type,
                                    const std::string& dotted) {
  Schema schema(defs);
  std::vector<std::string> path;
  std::string current = type;
  std::size_t start = 0;
  bool last_is_record = true;
  while (true) {
    const std::size_t dot = dotted.find('.', start);
    const std::string name = dotted.substr(start, dot == std::string::npos ? dot : dot - start);
    if (name.empty()) throw CdrTextError("field '" + dotted + "': an empty name between dots");
    if (!last_is_record) {
      throw CdrTextError("field '" + dotted + "': '" + path.back() + "' is not a message, it has no member '" + name +
                         "'");
    }
    const Field* found = nullptr;
    for (const Field& f : schema.fields(current)) {
      if (f.name == name) found = &f;
    }
    if (found == nullptr) throw CdrTextError("field '" + dotted + "': " + current + " has no member '" + name + "'");
    path.push_back(name);
    last_is_record = !found->sequence && found->array == 0 && !is_primitive(found->base) && !is_string(found->base);
    current = found->base;
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return path;
}

bool starts_with_header(const bag::MsgDefinitions& defs, const std::string& type) {
  Schema schema(defs);
  const std::vector<Field>& fields = schema.fields(type);
  return !fields.empty() && fields.front().base == "std_msgs/msg/Header" && !fields.front().sequence &&
         fields.front().array == 0;
}

}  // namespace exabot::cdr_text
