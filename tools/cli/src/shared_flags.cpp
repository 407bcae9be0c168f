#include "exabot/cli/shared_flags.hpp"

#include <array>
#include <stdexcept>

#include "exabot/cli/errors.hpp"
#include "exabot/cli/flags.hpp"

namespace exabot::cli {

namespace {

// The one list of shared flags. tools/README.md's glossary repeats it for readers; a test
// (tests/tools/cli) fails when a name here is missing there.
constexpr std::array kShared{
    SharedFlag{"--json", "FILE", "write the result as JSON to FILE (atomically)", "-"},
    SharedFlag{"--threads", "N", "worker threads, 1..256 (1 = one core)", "threads"},
    SharedFlag{"--features", "N", "maximum features kept per image, 1..100000", "features"},
    SharedFlag{"--extractor", "NAME", "feature extractor (detector + descriptor) by name", "-"},
    SharedFlag{"--duration-s", "S", "stop after S seconds (0 = no limit where the tool allows it)", "s"},
    SharedFlag{"--rate-hz", "HZ", "messages or frames per second", "Hz"},
    SharedFlag{"--domain", "N", "DDS domain id 0..232 (default $ROS_DOMAIN_ID, else 0)", "-"},
    SharedFlag{"--seed", "N", "random seed (same seed, same run)", "-"},
    SharedFlag{"--passes", "N", "passes over the input (timing repeats), >= 1", "passes"},
    SharedFlag{"--check-rerun", "", "run twice and check that the second run equals the first", "-"},
    SharedFlag{"--repeat", "DIR", "folder of the repeat (replay) run's images", "-"},
    SharedFlag{"--profile", "NAME", "parameter profile: a name under params/profiles/ or a YAML file", "-"},
    SharedFlag{"--describe", "", "print every parameter (key, type, default, range, unit, doc) and exit", "-"},
    SharedFlag{"--set", "KEY=VALUE", "override one parameter (repeatable, applied in order)", "-"},
    SharedFlag{"--report", "DIR", "write the run report DIR/report.html: one self-contained HTML page", "-"},
};

std::string help_or_default(const std::string& help, std::string_view name) {
  return help.empty() ? std::string(shared_flag(name).meaning) : help;
}

template <class T>
CLI::Option* shared_number(CLI::App& app, std::string_view name, T& target, const std::string& help) {
  const SharedFlag& f = shared_flag(name);
  return add_number(app, std::string(f.name), target, std::string(f.value_name), help_or_default(help, name));
}

CLI::Option* shared_text(CLI::App& app, std::string_view name, std::string& target, const std::string& help) {
  const SharedFlag& f = shared_flag(name);
  return app.add_option(std::string(f.name), target, help_or_default(help, name))
      ->type_name(std::string(f.value_name));
}

CLI::Option* shared_switch(CLI::App& app, std::string_view name, bool& target, const std::string& help) {
  return app.add_flag(std::string(name), target, help_or_default(help, name));
}

}  // namespace

std::span<const SharedFlag> shared_flags() { return kShared; }

const SharedFlag& shared_flag(std::string_view name) {
  for (const SharedFlag& f : kShared) {
    if (f.name == name) return f;
  }
  throw std::out_of_range("not a shared flag: " + std::string(name));
}

CLI::Option* add_json_flag(CLI::App& app, std::string& path, const std::string& help) {
  return shared_text(app, "--json", path, help);
}

CLI::Option* add_report_flag(CLI::App& app, std::string& dir, const std::string& help) {
  return shared_text(app, "--report", dir, help);
}

CLI::Option* add_threads_flag(CLI::App& app, int& threads, const std::string& help) {
  return shared_number(app, "--threads", threads, help)->check(in_range(1, 256));
}

CLI::Option* add_features_flag(CLI::App& app, int& max_features, const std::string& help) {
  return shared_number(app, "--features", max_features, help)->check(in_range(1, 100000));
}

CLI::Option* add_extractor_flag(CLI::App& app, std::string& name, std::vector<std::string> choices,
                                const std::string& help) {
  const SharedFlag& f = shared_flag("--extractor");
  return add_choice(app, std::string(f.name), name, std::string(f.value_name), help_or_default(help, f.name),
                    std::move(choices));
}

CLI::Option* add_duration_flag(CLI::App& app, double& duration_s, const std::string& help) {
  return shared_number(app, "--duration-s", duration_s, help)->check(in_range(0.0, 1e9));
}

CLI::Option* add_rate_flag(CLI::App& app, double& rate_hz, const std::string& help) {
  return shared_number(app, "--rate-hz", rate_hz, help)->check(in_range(1e-3, 1e6));
}

CLI::Option* add_domain_flag(CLI::App& app, std::uint32_t& domain, const std::string& help) {
  return shared_number(app, "--domain", domain, help)->check(in_range<std::uint32_t>(0, 232));
}

CLI::Option* add_seed_flag(CLI::App& app, std::uint64_t& seed, const std::string& help) {
  return shared_number(app, "--seed", seed, help);
}

CLI::Option* add_passes_flag(CLI::App& app, int& passes, const std::string& help) {
  return shared_number(app, "--passes", passes, help)->check(in_range(1, 1000000));
}

CLI::Option* add_check_rerun_flag(CLI::App& app, bool& check, const std::string& help) {
  return shared_switch(app, "--check-rerun", check, help);
}

CLI::Option* add_repeat_dir_flag(CLI::App& app, std::string& dir, const std::string& help) {
  return shared_text(app, "--repeat", dir, help);
}

CLI::Option* add_profile_flag(CLI::App& app, std::string& name, const std::string& help) {
  return shared_text(app, "--profile", name, help);
}

CLI::Option* add_describe_flag(CLI::App& app, bool& describe, const std::string& help) {
  return shared_switch(app, "--describe", describe, help);
}

CLI::Option* add_set_flag(CLI::App& app, std::vector<std::string>& assignments, const std::string& help) {
  CLI::Validator shape(
      [](std::string& text) -> std::string {
        const auto eq = text.find('=');
        if (eq == std::string::npos || eq == 0) return "'" + text + "' is not KEY=VALUE";
        return {};
      },
      "", "exabot_assignment");
  const SharedFlag& f = shared_flag("--set");
  return add_repeatable(app, std::string(f.name), assignments, std::string(f.value_name),
                        help_or_default(help, f.name))
      ->check(shape);
}

std::vector<Assignment> parse_assignments(const std::vector<std::string>& texts) {
  std::vector<Assignment> out;
  out.reserve(texts.size());
  for (const std::string& t : texts) {
    const auto eq = t.find('=');
    if (eq == std::string::npos || eq == 0) throw UsageError("--set: '" + t + "' is not KEY=VALUE");
    out.push_back({t.substr(0, eq), t.substr(eq + 1)});
  }
  return out;
}

}  // namespace exabot::cli
