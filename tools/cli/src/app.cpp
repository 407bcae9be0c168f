#include "exabot/cli/app.hpp"

#include <algorithm>
#include <iostream>

namespace exabot::cli {

namespace {

// CLI11's messages are one line already; keep them so when a reason holds a newline.
std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

}  // namespace

App::App(std::string program, std::string description, std::ostream& out, std::ostream& err)
    : program_(std::move(program)), out_(out), err_(err), app_(std::move(description), program_) {
  app_.set_help_flag("-h,--help", "print this help and exit");
  app_.get_formatter()->column_width(32);
}

App::App(std::string program, std::string description)
    : App(std::move(program), std::move(description), std::cout, std::cerr) {}

void App::footer(const std::string& text) { app_.footer(text); }

std::optional<int> App::parse(int argc, const char* const* argv) {
  try {
    app_.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    out_ << help();
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    out_ << app_.help("", CLI::AppFormatMode::All);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    return usage_error(one_line(e.what()));
  }
  return std::nullopt;
}

int App::run(int argc, const char* const* argv, const std::function<int()>& body) {
  if (const auto status = parse(argc, argv)) return *status;
  try {
    return body();
  } catch (const UsageError& e) {
    return usage_error(one_line(e.what()));
  } catch (const std::exception& e) {
    return failure(one_line(e.what()));
  }
}

int App::usage_error(const std::string& message) const {
  err_ << program_ << ": " << message << " (see --help)\n";
  return kExitUsage;
}

int App::failure(const std::string& message) const {
  err_ << program_ << ": " << message << "\n";
  return kExitFailed;
}

std::string App::help() const { return app_.help(); }

}  // namespace exabot::cli
