#pragma once
// A table-driven check of a core's parameter table (exabot_config): the defaults validate, and
// for every entry each value just outside its declaration (below min, above max, a name not
// among the choices, a list of the wrong size) makes validate() throw ConfigError naming that
// entry's key. Used by the core tests of every component, so that a range written in the table
// is also a range enforced.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "exabot/config/param_table.hpp"

namespace exabot::testing {

namespace detail {

// Values of the type of `like` that violate `info`, one per violated rule.
inline std::vector<ParamValue> out_of_declaration(const ParamValue& like, const ParamInfo& info) {
  std::vector<double> numbers;
  // A margin the field type keeps (a float field would round a 1-ulp step back onto the bound).
  auto margin = [](double bound) { return std::max(1e-3, std::fabs(bound) * 1e-3); };
  const bool integer = std::holds_alternative<int64_t>(like) || std::holds_alternative<std::vector<int64_t>>(like);
  // Integers: the next one, or far enough that a large bound (a seed's 9e18) still differs.
  auto step = [](double bound) { return std::max(1.0, std::fabs(bound) * 1e-9); };
  if (info.min) numbers.push_back(info.min_open ? *info.min : (integer ? *info.min - step(*info.min) : *info.min - margin(*info.min)));
  if (info.max) numbers.push_back(info.max_open ? *info.max : (integer ? *info.max + step(*info.max) : *info.max + margin(*info.max)));
  std::vector<ParamValue> out;
  for (double x : numbers) {
    if (std::holds_alternative<int64_t>(like)) out.emplace_back(static_cast<int64_t>(x));
    if (std::holds_alternative<double>(like)) out.emplace_back(x);
    if (const auto* vd = std::get_if<std::vector<double>>(&like)) {
      std::vector<double> v = vd->empty() ? std::vector<double>{x} : *vd;
      v.back() = x;
      out.emplace_back(v);
    }
    if (const auto* vi = std::get_if<std::vector<int64_t>>(&like)) {
      std::vector<int64_t> v = vi->empty() ? std::vector<int64_t>{0} : *vi;
      v.back() = static_cast<int64_t>(x);
      out.emplace_back(v);
    }
  }
  if (!info.choices.empty()) {
    if (std::holds_alternative<std::string>(like)) out.emplace_back(std::string("not-a-choice"));
    if (std::holds_alternative<std::vector<std::string>>(like)) {
      out.emplace_back(std::vector<std::string>{"not-a-choice"});
    }
  }
  if (info.size) {
    if (const auto* vd = std::get_if<std::vector<double>>(&like)) {
      std::vector<double> v = *vd;
      v.push_back(v.empty() ? 0.0 : v.back());
      out.emplace_back(v);
    }
    if (const auto* vi = std::get_if<std::vector<int64_t>>(&like)) {
      std::vector<int64_t> v = *vi;
      v.push_back(v.empty() ? 0 : v.back());
      out.emplace_back(v);
    }
  }
  if (info.path != PathRole::kNone && !info.empty_allowed && std::holds_alternative<std::string>(like)) {
    out.emplace_back(std::string());
  }
  return out;
}

}  // namespace detail

// Returns the number of out-of-declaration values tried (so a test can require that the sweep
// did something). `base` must be valid.
template <class Config>
std::size_t expect_table_rejects_out_of_range(const config::ParamTable<Config>& table, const Config& base = Config{}) {
  EXPECT_NO_THROW(table.validate(base)) << "the base configuration must be valid";
  std::size_t tried = 0;
  for (const auto& e : table.entries()) {
    for (const ParamValue& bad : detail::out_of_declaration(e.get(base), e.info)) {
      ++tried;
      Config c = base;
      try {
        e.set(c, bad);  // converts only; a value the field type cannot hold is rejected here
        table.validate(c);
        ADD_FAILURE() << e.key << " = " << param_to_string(bad) << " was accepted";
      } catch (const config::ConfigError& err) {
        EXPECT_EQ(err.field(), e.key) << param_to_string(bad) << ": " << err.what();
      }
    }
  }
  return tried;
}

}  // namespace exabot::testing
