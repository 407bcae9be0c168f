#include "cdr_printer.hpp"

#include <cstring>
#include <map>
#include <sstream>

namespace exabot::topic {

namespace {

struct Field {
  std::string base;       // "uint8", "string", "std_msgs/msg/Header"
  bool sequence = false;  // T[] or T[<=N]
  int array = 0;          // T[N]
  std::string name;
};

const std::map<std::string, int> kPrimitiveSize{
    {"bool", 1},    {"byte", 1},   {"char", 1},    {"int8", 1},    {"uint8", 1},  {"int16", 2},
    {"uint16", 2},  {"int32", 4},  {"uint32", 4},  {"int64", 8},   {"uint64", 8}, {"float32", 4},
    {"float64", 8}, {"float", 4},  {"double", 8}};

// Parses the struct's own .msg lines ("type name", constants have '=').
std::vector<Field> fields_of(const bag::MsgDefinitions& defs, const std::string& full_type) {
  std::vector<Field> fields;
  std::istringstream in(defs.own_text(full_type));
  std::string line;
  std::string pkg = full_type.substr(0, full_type.find('/'));
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.find('=') != std::string::npos) continue;
    std::istringstream ls(line);
    std::string type, name;
    ls >> type >> name;
    if (type.empty() || name.empty()) continue;
    Field f;
    f.name = name;
    auto br = type.find('[');
    if (br != std::string::npos) {
      std::string inside = type.substr(br + 1, type.size() - br - 2);
      type = type.substr(0, br);
      if (inside.empty() || inside[0] == '<') f.sequence = true;
      else f.array = std::stoi(inside);
    }
    auto lt = type.find("<=");  // bounded string
    if (lt != std::string::npos) type = type.substr(0, lt);
    if (kPrimitiveSize.count(type) == 0 && type != "string" && type != "wstring") {
      if (type.find('/') == std::string::npos) type = pkg + "/" + type;
      auto slash = type.find('/');
      if (type.find("/msg/") == std::string::npos) type = type.substr(0, slash) + "/msg/" + type.substr(slash + 1);
    }
    f.base = type;
    fields.push_back(f);
  }
  return fields;
}

class Reader {
 public:
  Reader(const std::vector<uint8_t>& b) : b_(b), pos_(4) {}
  bool align(std::size_t n) {
    std::size_t rel = pos_ - 4;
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
  std::size_t pos_;
};

class Printer {
 public:
  Printer(const bag::MsgDefinitions& defs, Reader& r, std::ostream& out, const PrintOptions& o)
      : defs_(defs), r_(r), out_(out), o_(o) {}

  bool primitive(const std::string& t, std::string& text) {
    int size = kPrimitiveSize.at(t);
    if (!r_.align(static_cast<std::size_t>(size))) return false;
    uint8_t buf[8];
    if (!r_.read(buf, static_cast<std::size_t>(size))) return false;
    std::ostringstream os;
    if (t == "bool") os << (buf[0] ? "true" : "false");
    else if (t == "int8") os << static_cast<int>(static_cast<int8_t>(buf[0]));
    else if (size == 1) os << static_cast<int>(buf[0]);
    else if (t == "int16") { int16_t v; std::memcpy(&v, buf, 2); os << v; }
    else if (t == "uint16") { uint16_t v; std::memcpy(&v, buf, 2); os << v; }
    else if (t == "int32") { int32_t v; std::memcpy(&v, buf, 4); os << v; }
    else if (t == "uint32") { uint32_t v; std::memcpy(&v, buf, 4); os << v; }
    else if (t == "int64") { int64_t v; std::memcpy(&v, buf, 8); os << v; }
    else if (t == "uint64") { uint64_t v; std::memcpy(&v, buf, 8); os << v; }
    else if (size == 4) { float v; std::memcpy(&v, buf, 4); os << v; }
    else { double v; std::memcpy(&v, buf, 8); os << v; }
    text = os.str();
    return true;
  }

  bool string_value(std::string& text) {
    uint32_t len = 0;
    if (!r_.align(4) || !r_.read(&len, 4)) return false;
    std::string s(len, '\0');
    if (len > 0 && !r_.read(s.data(), len)) return false;
    if (!s.empty() && s.back() == '\0') s.pop_back();
    text = "'" + s + "'";
    return true;
  }

  bool scalar(const std::string& base, std::string& text) {
    if (base == "string" || base == "wstring") return string_value(text);
    return primitive(base, text);
  }

  bool value(const Field& f, int indent) {
    std::string pad(static_cast<std::size_t>(indent), ' ');
    bool complex = kPrimitiveSize.count(f.base) == 0 && f.base != "string" && f.base != "wstring";
    uint32_t count = 1;
    if (f.sequence) {
      if (!r_.align(4) || !r_.read(&count, 4)) return false;
    } else if (f.array > 0) {
      count = static_cast<uint32_t>(f.array);
    }
    if (!f.sequence && f.array == 0) {
      if (complex) {
        out_ << pad << f.name << ":\n";
        return message(f.base, indent + 2);
      }
      std::string t;
      if (!scalar(f.base, t)) return false;
      out_ << pad << f.name << ": " << t << "\n";
      return true;
    }
    if (complex) {
      out_ << pad << f.name << ":" << (count == 0 ? " []" : "") << "\n";
      for (uint32_t i = 0; i < count; ++i) {
        out_ << pad << "-\n";
        if (!message(f.base, indent + 2)) return false;
      }
      return true;
    }
    out_ << pad << f.name << ": [";
    for (uint32_t i = 0; i < count; ++i) {
      std::string t;
      // Large primitive arrays (image data): skip without formatting.
      if (i >= o_.max_array_items && kPrimitiveSize.count(f.base) != 0) {
        int size = kPrimitiveSize.at(f.base);
        if (!r_.align(static_cast<std::size_t>(size)) ||
            !r_.skip(static_cast<std::size_t>(size) * (count - i)))
          return false;
        out_ << ", ... (" << count << " items)";
        break;
      }
      if (!scalar(f.base, t)) return false;
      if (i < o_.max_array_items) out_ << (i ? ", " : "") << t;
    }
    out_ << "]\n";
    return true;
  }

  bool message(const std::string& full_type, int indent) {
    for (const Field& f : fields_of(defs_, full_type)) {
      if (!value(f, indent)) return false;
    }
    return true;
  }

 private:
  const bag::MsgDefinitions& defs_;
  Reader& r_;
  std::ostream& out_;
  const PrintOptions& o_;
};

}  // namespace

bool print_cdr(const bag::MsgDefinitions& defs, const std::string& full_type, const std::vector<uint8_t>& bytes,
               std::ostream& out, const PrintOptions& options) {
  if (bytes.size() < 4) return false;
  Reader r(bytes);
  Printer p(defs, r, out, options);
  return p.message(full_type, 0);
}

}  // namespace exabot::topic
