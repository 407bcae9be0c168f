// The tools' command line: a CLI11 app with the project's conventions.
//   exit status 0 = ok, 1 = the run failed, 2 = bad usage;
//   --help prints the help on stdout and exits 0;
//   a usage error prints one line on stderr, "<program>: <flag>: <reason> (see --help)", exits 2.
#pragma once

#include <functional>
#include <iosfwd>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "exabot/cli/errors.hpp"

namespace exabot::cli {

class App {
 public:
  // `program` prefixes every message; `description` heads the help. Messages go to `out`
  // (help) and `err` (errors); tests pass string streams.
  App(std::string program, std::string description, std::ostream& out, std::ostream& err);
  App(std::string program, std::string description);

  App(const App&) = delete;
  App& operator=(const App&) = delete;

  // Add options, flags, positionals and subcommands here (or with the add_* helpers).
  CLI::App& root() { return app_; }
  const std::string& program() const { return program_; }

  // Text printed after the options in --help (examples, result fields, exit status).
  void footer(const std::string& text);

  // Parses argv. nullopt: go on. Otherwise the exit status to return at once: 0 after --help
  // (help printed), 2 after a parse error (one line printed).
  std::optional<int> parse(int argc, const char* const* argv);

  // Parses, then runs `body`; its return value is the exit status. UsageError -> 2 (one line
  // on stderr), any other std::exception -> 1 ("<program>: <what>" on stderr).
  int run(int argc, const char* const* argv, const std::function<int()>& body);

  // Prints "<program>: <message> (see --help)" on stderr; returns kExitUsage.
  int usage_error(const std::string& message) const;
  // Prints "<program>: <message>" on stderr; returns kExitFailed.
  int failure(const std::string& message) const;

  // The help text of the app (or of its selected subcommand after a parse).
  std::string help() const;

 private:
  std::string program_;
  std::ostream& out_;
  std::ostream& err_;
  CLI::App app_;
};

}  // namespace exabot::cli
