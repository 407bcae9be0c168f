#include "exabot/bag/msg_definitions.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace exabot::bag {
namespace {

struct Token {
  std::string text;
  int line;
};

// Splits IDL into identifiers (with ::), numbers, string literals and single punctuation.
std::vector<Token> tokenize(const std::string& src, const std::string& file) {
  std::vector<Token> out;
  int line = 1;
  size_t i = 0;
  bool line_start = true;
  while (i < src.size()) {
    const char c = src[i];
    if (c == '\n') {
      ++line;
      ++i;
      line_start = true;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (line_start && c == '#') {  // preprocessor line
      while (i < src.size() && src[i] != '\n') ++i;
      continue;
    }
    line_start = false;
    if (c == '/' && i + 1 < src.size() && src[i + 1] == '/') {
      while (i < src.size() && src[i] != '\n') ++i;
      continue;
    }
    if (c == '/' && i + 1 < src.size() && src[i + 1] == '*') {
      const size_t end = src.find("*/", i + 2);
      if (end == std::string::npos) throw IdlParseError(file + ":" + std::to_string(line) + ": unterminated comment");
      for (size_t k = i; k < end; ++k) line += src[k] == '\n' ? 1 : 0;
      i = end + 2;
      continue;
    }
    if (c == '"') {
      size_t j = i + 1;
      while (j < src.size() && src[j] != '"') j += src[j] == '\\' ? 2 : 1;
      if (j >= src.size()) throw IdlParseError(file + ":" + std::to_string(line) + ": unterminated string");
      out.push_back({src.substr(i, j - i + 1), line});
      i = j + 1;
      continue;
    }
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-' || c == '+') {
      size_t j = i;
      while (j < src.size()) {
        const char d = src[j];
        if (std::isalnum(static_cast<unsigned char>(d)) || d == '_' || d == '.') {
          ++j;
        } else if (d == ':' && j + 1 < src.size() && src[j + 1] == ':') {
          j += 2;
        } else if ((d == '-' || d == '+') && j == i) {
          ++j;
        } else {
          break;
        }
      }
      out.push_back({src.substr(i, j - i), line});
      i = j;
      continue;
    }
    if (c == ':' && i + 1 < src.size() && src[i + 1] == ':') {  // leading ::name
      i += 2;
      continue;
    }
    out.push_back({std::string(1, c), line});
    ++i;
  }
  return out;
}

const std::map<std::string, std::string>& primitive_map() {
  static const std::map<std::string, std::string> m = {
      {"boolean", "bool"},       {"octet", "byte"},       {"char", "char"},         {"wchar", "wchar"},
      {"int8", "int8"},          {"uint8", "uint8"},      {"int16", "int16"},       {"uint16", "uint16"},
      {"int32", "int32"},        {"uint32", "uint32"},    {"int64", "int64"},       {"uint64", "uint64"},
      {"short", "int16"},        {"long", "int32"},       {"float", "float32"},     {"double", "float64"},
      {"string", "string"},      {"wstring", "wstring"},
  };
  return m;
}

struct TypeRef {
  std::string base;        // msg base type, e.g. "uint8", "std_msgs/Header", "string<=10"
  std::string depend;      // "pkg/msg/Type" if base is a struct
  std::string suffix;      // "[]", "[<=N]", "[N]" (sequence/array)
};

class Parser {
 public:
  Parser(std::vector<Token> toks, std::string file, std::map<std::string, MsgStruct>& out)
      : t_(std::move(toks)), file_(std::move(file)), out_(out) {}

  void parse() {
    while (pos_ < t_.size()) definition();
    // Attach constants collected from <Type>_Constants modules.
    for (auto& [name, consts] : constants_) {
      auto it = out_.find(name);
      if (it != out_.end()) it->second.constants = consts;
    }
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    const int line = pos_ < t_.size() ? t_[pos_].line : (t_.empty() ? 0 : t_.back().line);
    throw IdlParseError(file_ + ":" + std::to_string(line) + ": " + why);
  }
  const std::string& peek(size_t k = 0) const {
    static const std::string eof;
    return pos_ + k < t_.size() ? t_[pos_ + k].text : eof;
  }
  std::string next() {
    if (pos_ >= t_.size()) fail("unexpected end of file");
    return t_[pos_++].text;
  }
  void expect(const std::string& s) {
    if (peek() != s) fail("expected '" + s + "' but found '" + peek() + "'");
    ++pos_;
  }
  void skip_annotations() {
    while (peek() == "@") {
      ++pos_;
      next();  // annotation name
      if (peek() == "(") {
        int depth = 0;
        do {
          const std::string s = next();
          depth += s == "(" ? 1 : (s == ")" ? -1 : 0);
        } while (depth > 0);
      }
    }
  }
  std::string scope_path() const {
    std::string s;
    for (const auto& m : modules_) s += (s.empty() ? "" : "::") + m;
    return s;
  }

  void definition() {
    skip_annotations();
    const std::string kw = next();
    if (kw == "module") {
      modules_.push_back(next());
      expect("{");
      while (peek() != "}") definition();
      expect("}");
      expect(";");
      modules_.pop_back();
    } else if (kw == "struct") {
      struct_def();
    } else if (kw == "typedef") {
      TypeRef type = type_spec();
      const std::string name = next();
      std::string suffix = type.suffix;
      while (peek() == "[") {
        ++pos_;
        std::string dim = "[";  // appended piecewise: GCC 12 -Wrestrict false positive on "[" + x
        dim.append(next()).append("]");
        suffix.insert(0, dim);
        expect("]");
      }
      type.suffix = suffix;
      typedefs_[scope_path() + "::" + name] = type;
      expect(";");
    } else if (kw == "const") {
      TypeRef type = type_spec();
      const std::string name = next();
      expect("=");
      std::string value;
      while (peek() != ";") value += next();
      expect(";");
      // ROS puts the constants of Foo into module Foo_Constants next to struct Foo.
      if (modules_.empty()) fail("constant outside a module");
      std::string owner = modules_.back();
      const std::string tail = "_Constants";
      if (owner.size() > tail.size() && owner.compare(owner.size() - tail.size(), tail.size(), tail) == 0) {
        owner.resize(owner.size() - tail.size());
      }
      std::vector<std::string> outer(modules_.begin(), modules_.end() - 1);
      constants_[full_name(outer, owner)].push_back(type.base + " " + name + "=" + value);
    } else if (kw == ";") {
      // stray semicolon
    } else {
      --pos_;
      fail("unsupported IDL construct '" + kw + "'");
    }
  }

  static std::string full_name(const std::vector<std::string>& mods, const std::string& name) {
    // ROS layout: module pkg { module msg { struct Name }}; others keep their full path.
    std::string s;
    for (const auto& m : mods) s += m + "/";
    return s + name;
  }

  void struct_def() {
    const std::string name = next();
    if (peek() == ";") {  // forward declaration
      ++pos_;
      return;
    }
    expect("{");
    MsgStruct st;
    st.full_name = full_name(modules_, name);
    while (peek() != "}") {
      skip_annotations();
      if (peek() == "}") break;
      TypeRef type = type_spec();
      while (true) {
        MsgField f;
        f.name = next();
        std::string suffix = type.suffix;
        std::string dims;
        while (peek() == "[") {
          ++pos_;
          dims.append("[").append(next()).append("]");
          expect("]");
        }
        if (!dims.empty()) {
          if (!suffix.empty()) fail("arrays of sequences are not representable in .msg");
          suffix = dims;
        }
        f.type = type.base + suffix;
        if (!type.depend.empty()) f.depends.push_back(type.depend);
        st.fields.push_back(std::move(f));
        if (peek() == ",") {
          ++pos_;
          continue;
        }
        break;
      }
      expect(";");
    }
    expect("}");
    expect(";");
    out_[st.full_name] = std::move(st);
  }

  TypeRef type_spec() {
    std::string w = next();
    if (w == "sequence") {
      expect("<");
      TypeRef inner = type_spec();
      if (!inner.suffix.empty()) fail("nested sequences are not representable in .msg");
      std::string bound;
      if (peek() == ",") {
        ++pos_;
        bound = next();
      }
      expect(">");
      inner.suffix = bound.empty() ? "[]" : "[<=" + bound + "]";
      return inner;
    }
    if (w == "string" || w == "wstring") {
      TypeRef r{w, "", ""};
      if (peek() == "<") {
        ++pos_;
        r.base = w + "<=" + next();
        expect(">");
      }
      return r;
    }
    if (w == "unsigned") {
      const std::string a = next();
      if (a == "short") return {"uint16", "", ""};
      if (a == "long") {
        if (peek() == "long") {
          ++pos_;
          return {"uint64", "", ""};
        }
        return {"uint32", "", ""};
      }
      fail("unsupported type 'unsigned " + a + "'");
    }
    if (w == "long") {
      if (peek() == "long") {
        ++pos_;
        return {"int64", "", ""};
      }
      if (peek() == "double") {
        ++pos_;
        return {"float128", "", ""};
      }
      return {"int32", "", ""};
    }
    const auto& prim = primitive_map();
    if (auto it = prim.find(w); it != prim.end()) return {it->second, "", ""};
    return named_type(w);
  }

  // A scoped or relative name: a typedef or a struct.
  TypeRef named_type(const std::string& w) {
    // Typedefs: try the current scope outwards.
    for (size_t depth = modules_.size() + 1; depth-- > 0;) {
      std::string scope;
      for (size_t k = 0; k < depth; ++k) scope += (scope.empty() ? "" : "::") + modules_[k];
      const std::string key = scope.empty() ? w : scope + "::" + w;
      if (auto it = typedefs_.find(key); it != typedefs_.end()) return it->second;
      if (auto it = typedefs_.find("::" + key); it != typedefs_.end()) return it->second;
    }
    std::vector<std::string> parts;
    size_t start = 0;
    while (true) {
      const size_t p = w.find("::", start);
      parts.push_back(w.substr(start, p == std::string::npos ? std::string::npos : p - start));
      if (p == std::string::npos) break;
      start = p + 2;
    }
    if (parts.size() == 1) {
      // Relative name: same module as the current struct.
      std::vector<std::string> mods = modules_;
      const std::string full = full_name(mods, parts[0]);
      return {full, full, ""};
    }
    const std::string name = parts.back();
    parts.pop_back();
    const std::string full = full_name(parts, name);
    return {full, full, ""};
  }

  std::vector<Token> t_;
  std::string file_;
  std::map<std::string, MsgStruct>& out_;
  size_t pos_ = 0;
  std::vector<std::string> modules_;
  std::map<std::string, TypeRef> typedefs_;
  std::map<std::string, std::vector<std::string>> constants_;
};

}  // namespace

void MsgDefinitions::add_idl(const std::string& text, const std::string& file_name) {
  std::map<std::string, MsgStruct> parsed;
  Parser p(tokenize(text, file_name), file_name, parsed);
  p.parse();
  for (auto& [k, v] : parsed) structs_[k] = std::move(v);
}

void MsgDefinitions::add_directory(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw std::runtime_error("IDL directory '" + dir + "' does not exist");
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".idl") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::ifstream in(f);
    std::stringstream ss;
    ss << in.rdbuf();
    add_idl(ss.str(), f.string());
  }
}

void MsgDefinitions::add_embedded() {
  for (const auto& f : embedded_idl_files()) add_idl(f.text, f.path);
}

std::vector<std::string> MsgDefinitions::names() const {
  std::vector<std::string> v;
  for (const auto& [k, s] : structs_) v.push_back(k);
  return v;
}

std::string MsgDefinitions::own_text(const std::string& full_name) const {
  auto it = structs_.find(full_name);
  if (it == structs_.end()) throw std::out_of_range("no IDL definition for message type '" + full_name + "'");
  std::string s;
  for (const auto& c : it->second.constants) s += c + "\n";
  for (const auto& f : it->second.fields) s += f.type + " " + f.name + "\n";
  return s;
}

std::string MsgDefinitions::ros2msg(const std::string& full_name) const {
  std::string text = own_text(full_name);
  std::vector<std::string> order;
  std::set<std::string> seen{full_name};
  // Depth-first over dependencies, each once, in field order.
  std::vector<std::string> stack;
  auto visit = [&](auto&& self, const std::string& name) -> void {
    const auto& st = structs_.at(name);
    for (const auto& f : st.fields) {
      for (const auto& d : f.depends) {
        if (!seen.insert(d).second) continue;
        if (!has(d)) throw std::out_of_range("type '" + full_name + "' needs '" + d + "', which no IDL file defines");
        order.push_back(d);
        self(self, d);
      }
    }
  };
  visit(visit, full_name);
  for (const auto& d : order) {
    text += std::string(80, '=') + "\n";
    text += "MSG: " + d + "\n";
    text += own_text(d);
  }
  return text;
}

}  // namespace exabot::bag
