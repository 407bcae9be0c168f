// Flags that recur across tools: one name, one value name and one meaning each, so that the same
// thing is spelled the same in every tool (tools/README.md's glossary lists them; a test checks
// that it does). A tool adds them with these functions and may pass its own help sentence.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

namespace exabot::cli {

struct SharedFlag {
  std::string_view name;        // "--json"
  std::string_view value_name;  // "FILE"; empty for a switch
  std::string_view meaning;     // the default help sentence
  std::string_view unit;        // "s", "px", ...; "-" when it has none
};

// Every shared flag, in glossary order.
std::span<const SharedFlag> shared_flags();
// The entry named `name` ("--json"); throws std::out_of_range for a name that is not shared.
const SharedFlag& shared_flag(std::string_view name);

// Each adds the shared flag to `app` bound to `target`; an empty `help` uses the shared meaning.
// Values are checked as the glossary says (a number flag's bad value exits 2 naming the flag).
CLI::Option* add_json_flag(CLI::App& app, std::string& path, const std::string& help = {});
CLI::Option* add_report_flag(CLI::App& app, std::string& dir, const std::string& help = {});
CLI::Option* add_threads_flag(CLI::App& app, int& threads, const std::string& help = {});
CLI::Option* add_features_flag(CLI::App& app, int& max_features, const std::string& help = {});
CLI::Option* add_extractor_flag(CLI::App& app, std::string& name, std::vector<std::string> choices,
                                const std::string& help = {});
CLI::Option* add_duration_flag(CLI::App& app, double& duration_s, const std::string& help = {});
CLI::Option* add_rate_flag(CLI::App& app, double& rate_hz, const std::string& help = {});
CLI::Option* add_domain_flag(CLI::App& app, std::uint32_t& domain, const std::string& help = {});
CLI::Option* add_seed_flag(CLI::App& app, std::uint64_t& seed, const std::string& help = {});
CLI::Option* add_passes_flag(CLI::App& app, int& passes, const std::string& help = {});
CLI::Option* add_check_rerun_flag(CLI::App& app, bool& check, const std::string& help = {});
CLI::Option* add_repeat_dir_flag(CLI::App& app, std::string& dir, const std::string& help = {});
CLI::Option* add_profile_flag(CLI::App& app, std::string& name, const std::string& help = {});
CLI::Option* add_describe_flag(CLI::App& app, bool& describe, const std::string& help = {});
// --set KEY=VALUE, repeatable, in the order given; a text without '=' or with an empty KEY is a
// usage error. The tool hands the pairs (parse_assignments) to its own setter.
CLI::Option* add_set_flag(CLI::App& app, std::vector<std::string>& assignments, const std::string& help = {});

struct Assignment {
  std::string key, value;
};
// "a.b=1" -> {"a.b", "1"} (split at the first '='); throws UsageError for a bad text.
std::vector<Assignment> parse_assignments(const std::vector<std::string>& texts);

}  // namespace exabot::cli
