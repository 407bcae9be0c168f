#include "exabot/cli/param_aliases.hpp"

#include "exabot/cli/flags.hpp"

namespace exabot::cli {

CLI::Option* ParamAliases::add(CLI::App& app, const std::string& flag, const std::string& value_name,
                               const std::string& key, const std::string& help, int group, const std::string& owner) {
  Alias& a = add_custom(key, group);
  a.option = app.add_option(flag, a.text, help + " (" + (owner.empty() ? "" : owner + " ") + "parameter " + key + ")")
                 ->type_name(value_name);
  if (value_name == "N") a.option->check(number_check<long long>());
  else if (value_name != "NAME") a.option->check(number_check<double>());
  return a.option;
}

CLI::Option* ParamAliases::add_switch(CLI::App& app, const std::string& flag, const std::string& key,
                                      const std::string& value, const std::string& help, int group) {
  Alias& a = add_custom(key, group);
  a.switch_value = value;
  const std::string description = help + " (parameter " + key + "=" + value + ")";
  a.option = app.add_flag(flag, description);
  return a.option;
}

ParamAliases::Alias& ParamAliases::add_custom(const std::string& key, int group) {
  Alias& a = aliases_.emplace_back();
  a.key = key;
  a.group = group;
  return a;
}

void ParamAliases::apply(const std::function<void(const Alias&, const std::string&)>& set) const {
  for (const Alias& a : aliases_) {
    if (a.option == nullptr || a.option->count() == 0) continue;
    set(a, a.switch_value.empty() ? a.text : a.switch_value);
  }
}

}  // namespace exabot::cli
