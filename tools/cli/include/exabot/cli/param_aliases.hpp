#pragma once
// Flags that are short names of one parameter each (a key of a core's parameter table): the
// value given is handed to the table's setter by key (after a profile, before --set), so its
// type and range are the parameter's, declared once in the table. Used by the tools whose
// settings are component parameters (exabot_replay_eval, exabot_feature_eval).
#include <deque>
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace exabot::cli {

class ParamAliases {
 public:
  struct Alias {
    std::string key;           // the parameter's key
    int group = 0;             // which table the key belongs to (the tool's own numbering)
    std::string text;          // the value given on the command line
    std::string switch_value;  // a switch: the value it sets
    CLI::Option* option = nullptr;
  };

  // "--flag VALUE". value_name "N": a whole number is checked here, "NAME": nothing, anything
  // else: a number (the range is the table's). The help ends with " (<owner >parameter KEY)".
  CLI::Option* add(CLI::App& app, const std::string& flag, const std::string& value_name, const std::string& key,
                   const std::string& help, int group = 0, const std::string& owner = "");
  // "--flag" sets KEY to `value`; the help ends with " (parameter KEY=VALUE)".
  CLI::Option* add_switch(CLI::App& app, const std::string& flag, const std::string& key, const std::string& value,
                          const std::string& help, int group = 0);
  // An alias whose option the caller makes (a choice, a shared flag), bound to the returned
  // alias's `text`; set its `option`.
  Alias& add_custom(const std::string& key, int group = 0);

  // set(alias, value) for every alias given on the command line, in declaration order.
  void apply(const std::function<void(const Alias&, const std::string&)>& set) const;

 private:
  std::deque<Alias> aliases_;  // a deque: the options hold pointers to the texts
};

}  // namespace exabot::cli
