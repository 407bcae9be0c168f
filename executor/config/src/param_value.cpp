#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "exabot/config/param_table.hpp"
#include "exabot/config/param_value.hpp"

namespace exabot {

namespace {

std::string number_text(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

template <class T>
std::string join(const std::vector<T>& v) {
  std::ostringstream os;
  os << "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) os << ", ";
    if constexpr (std::is_same_v<T, double>) os << number_text(v[i]);
    else os << v[i];
  }
  os << "]";
  return os.str();
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

bool parse_int_text(const std::string& s, int64_t& out) {
  if (s.empty()) return false;
  const char* first = s.data() + (s[0] == '+' ? 1 : 0);
  auto r = std::from_chars(first, s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool parse_double_text(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && errno != ERANGE && std::isfinite(out);
}

std::vector<std::string> split_list(const std::string& text) {
  std::string t = trim(text);
  if (!t.empty() && t.front() == '[') {
    t = t.substr(1, t.size() >= 2 && t.back() == ']' ? t.size() - 2 : t.size() - 1);
  }
  std::vector<std::string> items;
  if (trim(t).empty()) return items;
  std::stringstream ss(t);
  std::string item;
  while (std::getline(ss, item, ',')) items.push_back(trim(item));
  return items;
}

}  // namespace

std::string param_type_name(const ParamValue& v) {
  switch (v.index()) {
    case 0: return "bool";
    case 1: return "int";
    case 2: return "double";
    case 3: return "string";
    case 4: return "double[]";
    case 5: return "int[]";
    default: return "string[]";
  }
}

std::string param_to_string(const ParamValue& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>) return x ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) return x;
        else if constexpr (std::is_same_v<T, int64_t>) return std::to_string(x);
        else if constexpr (std::is_same_v<T, double>) return number_text(x);
        else return join(x);
      },
      v);
}

std::string param_range_text(const ParamInfo& info, bool integer) {
  auto num = [integer](double x) {
    return integer && std::floor(x) == x && std::fabs(x) < 9e15 ? std::to_string(static_cast<int64_t>(x))
                                                                 : number_text(x);
  };
  if (!info.min && !info.max) return "";
  if (info.min && !info.max) return std::string(info.min_open ? "> " : ">= ") + num(*info.min);
  if (!info.min && info.max) return std::string(info.max_open ? "< " : "<= ") + num(*info.max);
  return std::string(info.min_open ? "(" : "[") + num(*info.min) + ", " + num(*info.max) +
         (info.max_open ? ")" : "]");
}

std::string param_check(const ParamValue& v, const ParamInfo& info) {
  const bool integer = std::holds_alternative<int64_t>(v) || std::holds_alternative<std::vector<int64_t>>(v);
  auto in_range = [&](double x) {
    if (!std::isfinite(x)) return false;
    if (info.min && (info.min_open ? !(x > *info.min) : !(x >= *info.min))) return false;
    if (info.max && (info.max_open ? !(x < *info.max) : !(x <= *info.max))) return false;
    return true;
  };
  std::vector<double> nums;
  std::size_t count = 1;
  if (auto* i = std::get_if<int64_t>(&v)) nums.push_back(static_cast<double>(*i));
  if (auto* d = std::get_if<double>(&v)) nums.push_back(*d);
  if (auto* vd = std::get_if<std::vector<double>>(&v)) { nums = *vd; count = vd->size(); }
  if (auto* vi = std::get_if<std::vector<int64_t>>(&v)) {
    for (auto x : *vi) nums.push_back(static_cast<double>(x));
    count = vi->size();
  }
  if (auto* vs = std::get_if<std::vector<std::string>>(&v)) count = vs->size();
  if (info.size && count != *info.size) {
    return "expected " + std::to_string(*info.size) + " values, got " + std::to_string(count);
  }
  for (double x : nums) {
    if (!in_range(x)) {
      return "value " + param_to_string(v) + " is out of range " + param_range_text(info, integer);
    }
  }
  if (!info.choices.empty()) {
    std::vector<std::string> strs;
    if (auto* s = std::get_if<std::string>(&v)) strs.push_back(*s);
    if (auto* vs = std::get_if<std::vector<std::string>>(&v)) strs = *vs;
    for (const auto& s : strs) {
      if (std::find(info.choices.begin(), info.choices.end(), s) == info.choices.end()) {
        return "value '" + s + "' is not one of " + join(info.choices);
      }
    }
  }
  if (info.path != PathRole::kNone && !info.empty_allowed) {
    if (auto* s = std::get_if<std::string>(&v); s != nullptr && s->empty()) return "a path is required";
  }
  return "";
}

bool param_parse_text(const std::string& text_in, const ParamValue& like, ParamValue& out, std::string& why) {
  const std::string text = trim(text_in);
  auto fail = [&](const std::string& expected) {
    why = "expected " + expected + ", got '" + text + "'";
    return false;
  };
  switch (like.index()) {
    case 0:
      if (text == "true" || text == "True" || text == "1") { out = true; return true; }
      if (text == "false" || text == "False" || text == "0") { out = false; return true; }
      return fail("bool (true/false)");
    case 1: { int64_t i; if (!parse_int_text(text, i)) return fail("int"); out = i; return true; }
    case 2: { double d; if (!parse_double_text(text, d)) return fail("double"); out = d; return true; }
    case 3: out = text_in; return true;
    case 4: {
      std::vector<double> v;
      for (const auto& s : split_list(text)) { double d; if (!parse_double_text(s, d)) return fail("a list of doubles"); v.push_back(d); }
      out = v;
      return true;
    }
    case 5: {
      std::vector<int64_t> v;
      for (const auto& s : split_list(text)) { int64_t i; if (!parse_int_text(s, i)) return fail("a list of ints"); v.push_back(i); }
      out = v;
      return true;
    }
    default: out = split_list(text); return true;
  }
}

namespace config {

namespace {
std::string cell(std::string s) {
  for (std::size_t p = s.find('|'); p != std::string::npos; p = s.find('|', p + 2)) s.replace(p, 1, "\\|");
  return s;
}
bool is_integer_type(const std::string& type) { return type == "int" || type == "int[]"; }
std::string range_or_choices(const ParamDeclaration& d) {
  if (!d.info.choices.empty()) return param_to_string(ParamValue(d.info.choices));
  return param_range_text(d.info, is_integer_type(d.type));
}
}  // namespace

std::string markdown_table(const std::vector<ParamDeclaration>& declarations) {
  std::ostringstream os;
  os << "| parameter | type | default | range | unit | description |\n";
  os << "|---|---|---|---|---|---|\n";
  for (const auto& d : declarations) {
    const std::string def = param_to_string(d.default_value);
    os << "| `" << d.name << "` | " << d.type << " | " << (def.empty() ? "\"\"" : cell(def)) << " | "
       << cell(range_or_choices(d)) << " | " << cell(d.info.unit) << " | " << cell(d.info.description) << " |\n";
  }
  return os.str();
}

std::string describe_text(const std::vector<ParamDeclaration>& declarations) {
  std::ostringstream os;
  for (const auto& d : declarations) {
    os << "  " << d.name << " (" << d.type << ") = " << param_to_string(d.value) << "  [default "
       << param_to_string(d.default_value);
    const std::string r = range_or_choices(d);
    if (!r.empty()) os << ", range " << r;
    if (!d.info.unit.empty()) os << ", " << d.info.unit;
    os << "]  " << d.info.description << "\n";
  }
  return os.str();
}

}  // namespace config
}  // namespace exabot
