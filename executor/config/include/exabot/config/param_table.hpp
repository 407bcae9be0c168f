#pragma once
// One parameter table per core: each configuration field is declared once, with its key (the
// field path, e.g. "segmentation.graph_k"), type, default (the config struct's own initialiser),
// range, unit and a one-line description. From the table come
//   - the core's validation (validate(): ranges, choices, list sizes, then cross-field checks),
//   - the component shell's parameter declarations (Context::declare_table),
//   - every tool's `--set KEY=VALUE` and `--describe`,
//   - the README parameter tables (markdown_table(); a test compares them).
// Middleware-free: cores link exabot_config only.
//
// Usage, in the core:
//   const ParamTable<MyConfig>& my_table() {
//     static const auto t = ParamTable<MyConfig>()
//         .add("gain", [](auto& c) -> auto& { return c.gain; }, {"rad/s/px", "steering gain", 0.0, 1.0})
//         .add_enum("method", [](auto& c) -> auto& { return c.method; }, {{"graph", Method::kGraph}}, {"", "segmentation"})
//         .check([](const MyConfig& c) { if (...) throw ConfigError("gain", "why"); });
//     return t;
//   }
//   void MyConfig::validate() const { my_table().validate(*this); }
#include <array>
#include <functional>
#include <limits>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "exabot/config/config_error.hpp"
#include "exabot/config/param_value.hpp"

namespace exabot::config {

namespace detail {

template <class T> struct is_std_array : std::false_type {};
template <class E, std::size_t N> struct is_std_array<std::array<E, N>> : std::true_type {};
template <class T> struct is_std_vector : std::false_type {};
template <class E, class A> struct is_std_vector<std::vector<E, A>> : std::true_type {};

// The ParamValue alternative a field of type T is stored as.
template <class T>
ParamValue to_value(const T& field) {
  if constexpr (std::is_same_v<T, bool>) {
    return field;
  } else if constexpr (std::is_integral_v<T>) {
    return static_cast<int64_t>(field);
  } else if constexpr (std::is_floating_point_v<T>) {
    return static_cast<double>(field);
  } else if constexpr (std::is_same_v<T, std::string>) {
    return field;
  } else if constexpr (is_std_array<T>::value || is_std_vector<T>::value) {
    using E = typename T::value_type;
    if constexpr (std::is_same_v<E, std::string>) {
      return std::vector<std::string>(field.begin(), field.end());
    } else if constexpr (std::is_floating_point_v<E>) {
      return std::vector<double>(field.begin(), field.end());
    } else {
      static_assert(std::is_integral_v<E>, "unsupported list element type");
      return std::vector<int64_t>(field.begin(), field.end());
    }
  } else {
    static_assert(sizeof(T) == 0, "unsupported parameter field type (use add_enum for enums)");
  }
}

// Writes `v` into `field`; throws ConfigError(key, ...) when the type or the list size differs.
template <class T>
void from_value(const std::string& key, const ParamValue& v, T& field) {
  const ParamValue like = to_value(field);
  if (v.index() != like.index()) {
    // An int given where a double is declared is the same number (YAML "1" for 1.0).
    if (std::holds_alternative<int64_t>(v) && std::holds_alternative<double>(like)) {
      from_value(key, ParamValue(static_cast<double>(std::get<int64_t>(v))), field);
      return;
    }
    throw ConfigError(key, "expected " + param_type_name(like) + ", got " + param_type_name(v) + " " +
                               param_to_string(v));
  }
  if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string>) {
    field = std::get<T>(v);
  } else if constexpr (std::is_integral_v<T>) {
    const int64_t x = std::get<int64_t>(v);
    if (x < static_cast<int64_t>(std::numeric_limits<T>::min()) ||
        (x > 0 && static_cast<uint64_t>(x) > static_cast<uint64_t>(std::numeric_limits<T>::max()))) {
      throw ConfigError(key, "value " + std::to_string(x) + " does not fit the field");
    }
    field = static_cast<T>(x);
  } else if constexpr (std::is_floating_point_v<T>) {
    field = static_cast<T>(std::get<double>(v));
  } else {
    using E = typename T::value_type;
    using Stored = std::conditional_t<std::is_same_v<E, std::string>, std::string,
                   std::conditional_t<std::is_floating_point_v<E>, double, int64_t>>;
    const auto& list = std::get<std::vector<Stored>>(v);
    if constexpr (is_std_array<T>::value) {
      if (list.size() != field.size()) {
        throw ConfigError(key, "expected " + std::to_string(field.size()) + " values, got " +
                                   std::to_string(list.size()));
      }
      for (std::size_t i = 0; i < list.size(); ++i) field[i] = static_cast<E>(list[i]);
    } else {
      field.assign(list.begin(), list.end());
    }
  }
}

}  // namespace detail

// A markdown table of declarations: | parameter | type | default | range | unit | description |.
// Component READMEs hold this text between `<!-- parameters: CLASS -->` and
// `<!-- /parameters -->`; tests compare it with the tables.
std::string markdown_table(const std::vector<ParamDeclaration>& declarations);
// One line per parameter for `--describe`: "key (type) = value  [default d, range r, unit]  doc".
std::string describe_text(const std::vector<ParamDeclaration>& declarations);

template <class Config>
class ParamTable {
 public:
  struct Entry {
    std::string key;
    ParamInfo info;
    std::function<ParamValue(const Config&)> get;
    // Converts and stores; throws ConfigError(key, reason) on a type or list-size mismatch.
    std::function<void(Config&, const ParamValue&)> set;
  };

  // `access` is a generic lambda `[](auto& c) -> auto& { return c.field; }` (const and non-const).
  template <class Access>
  ParamTable& add(std::string key, Access access, ParamInfo info) {
    using Field = std::remove_cvref_t<decltype(access(std::declval<Config&>()))>;
    if constexpr (detail::is_std_array<Field>::value) info.size = std::tuple_size_v<Field>;
    Entry e;
    e.key = key;
    e.info = std::move(info);
    e.get = [access](const Config& c) { return detail::to_value(access(c)); };
    e.set = [access, key](Config& c, const ParamValue& v) { detail::from_value(key, v, access(c)); };
    entries_.push_back(std::move(e));
    return *this;
  }

  // An enum field, set and shown by name; `names` lists every allowed name with its value.
  template <class Access, class Enum>
  ParamTable& add_enum(std::string key, Access access, std::vector<std::pair<std::string, Enum>> names,
                       ParamInfo info) {
    info.choices.clear();
    for (const auto& n : names) info.choices.push_back(n.first);
    Entry e;
    e.key = key;
    e.info = std::move(info);
    e.get = [access, names](const Config& c) -> ParamValue {
      for (const auto& n : names) {
        if (n.second == access(c)) return n.first;
      }
      return std::string("<unnamed>");
    };
    e.set = [access, names, key](Config& c, const ParamValue& v) {
      const auto* s = std::get_if<std::string>(&v);
      if (s == nullptr) throw ConfigError(key, "expected string, got " + param_type_name(v));
      for (const auto& n : names) {
        if (n.first == *s) {
          access(c) = n.second;
          return;
        }
      }
      throw ConfigError(key, "value '" + *s + "' is not one of " + param_to_string(ParamValue(choices_of(names))));
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  // Every entry of `sub`, keyed `prefix + key`, reached through `access` (a nested config).
  template <class Sub, class Access>
  ParamTable& include(const std::string& prefix, const ParamTable<Sub>& sub, Access access) {
    for (const auto& se : sub.entries()) {
      Entry e;
      e.key = prefix + se.key;
      e.info = se.info;
      auto get = se.get;
      auto set = se.set;
      const std::string key = e.key;
      e.get = [access, get](const Config& c) { return get(access(c)); };
      e.set = [access, set, key](Config& c, const ParamValue& v) {
        try {
          set(access(c), v);
        } catch (const ConfigError& err) {
          throw ConfigError(key, err.reason());
        }
      };
      entries_.push_back(std::move(e));
    }
    for (const auto& chk : sub.checks_) {
      checks_.push_back([access, chk, prefix](const Config& c) {
        try {
          chk(access(c));
        } catch (const ConfigError& err) {
          throw ConfigError(prefix + err.field(), err.reason());
        }
      });
    }
    return *this;
  }

  // A rule across fields (or one a range cannot say, e.g. "odd"); throws ConfigError naming
  // the key.
  ParamTable& check(std::function<void(const Config&)> rule) {
    checks_.push_back(std::move(rule));
    return *this;
  }

  const std::vector<Entry>& entries() const { return entries_; }
  const Entry* find(const std::string& key) const {
    for (const auto& e : entries_) {
      if (e.key == key) return &e;
    }
    return nullptr;
  }

  // Every field within its declaration, then every rule; the first violation throws.
  void validate(const Config& c) const {
    for (const auto& e : entries_) {
      const std::string why = param_check(e.get(c), e.info);
      if (!why.empty()) throw ConfigError(e.key, why);
    }
    for (const auto& rule : checks_) rule(c);
  }

  // Sets one field from a typed value (checked against its declaration, not the rules: call
  // validate() once all fields are set).
  void set(Config& c, const std::string& key, const ParamValue& v) const {
    const Entry* e = find(key);
    if (e == nullptr) throw ConfigError(key, "unknown parameter");
    e->set(c, v);
    const std::string why = param_check(e->get(c), e->info);
    if (!why.empty()) throw ConfigError(key, why);
  }
  // Sets one field from text, e.g. a tool's `--set segmentation.graph_k=200`.
  void set_text(Config& c, const std::string& key, const std::string& text) const {
    const Entry* e = find(key);
    if (e == nullptr) throw ConfigError(key, "unknown parameter");
    ParamValue v;
    std::string why;
    if (!param_parse_text(text, e->get(c), v, why)) throw ConfigError(key, why);
    set(c, key, v);
  }
  // "KEY=VALUE" as given to `--set`.
  void set_assignment(Config& c, const std::string& assignment) const {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw ConfigError(assignment, "expected KEY=VALUE");
    }
    set_text(c, assignment.substr(0, eq), assignment.substr(eq + 1));
  }

  // Declarations with the defaults of Config{} and the values of `current`.
  std::vector<ParamDeclaration> describe(const Config& current = Config{}) const {
    const Config defaults{};
    std::vector<ParamDeclaration> out;
    for (const auto& e : entries_) {
      const ParamValue d = e.get(defaults);
      out.push_back(ParamDeclaration{e.key, param_type_name(d), d, e.get(current), e.info});
    }
    return out;
  }

 private:
  template <class S>
  friend class ParamTable;

  template <class Enum>
  static std::vector<std::string> choices_of(const std::vector<std::pair<std::string, Enum>>& names) {
    std::vector<std::string> out;
    for (const auto& n : names) out.push_back(n.first);
    return out;
  }

  std::vector<Entry> entries_;
  std::vector<std::function<void(const Config&)>> checks_;
};

}  // namespace exabot::config
