#pragma once
// The component's logger: "[LEVEL] [seconds] [component]: message" on stderr. Throttled and
// once-only variants keep loops from flooding the log.
#include <chrono>
#include <mutex>
#include <sstream>
#include <string>
#include <unordered_map>

namespace exabot {

enum class LogLevel { Debug = 0, Info = 1, Warn = 2, Error = 3 };

class Logger {
 public:
  explicit Logger(std::string name = "exabot");
  const std::string& name() const { return name_; }

  void debug(const std::string& msg) const { log(LogLevel::Debug, msg); }
  void info(const std::string& msg) const { log(LogLevel::Info, msg); }
  void warn(const std::string& msg) const { log(LogLevel::Warn, msg); }
  void error(const std::string& msg) const { log(LogLevel::Error, msg); }
  void log(LogLevel level, const std::string& msg) const;

  // Logs at most once per `period` for each `key` (e.g. the call site).
  void throttled(LogLevel level, const std::string& key, std::chrono::milliseconds period,
                 const std::string& msg) const;
  // Logs only the first time `key` is seen.
  void once(LogLevel level, const std::string& key, const std::string& msg) const;

  // Global threshold (EXABOT_LOG_LEVEL=debug|info|warn|error).
  static void set_level(LogLevel level);
  static LogLevel level();

 private:
  std::string name_;
  mutable std::mutex mutex_;
  mutable std::unordered_map<std::string, std::chrono::steady_clock::time_point> last_;
};

}  // namespace exabot

// Stream-style helpers: EXABOT_INFO(ctx.logger(), "x = " << x);
#define EXABOT_LOG_STREAM_(logger_, lvl_, expr)       \
  do {                                                \
    if ((lvl_) >= ::exabot::Logger::level()) {        \
      std::ostringstream exabot_log_os_;              \
      exabot_log_os_ << expr;                         \
      (logger_).log((lvl_), exabot_log_os_.str());    \
    }                                                 \
  } while (0)
#define EXABOT_DEBUG(logger, expr) EXABOT_LOG_STREAM_(logger, ::exabot::LogLevel::Debug, expr)
#define EXABOT_INFO(logger, expr) EXABOT_LOG_STREAM_(logger, ::exabot::LogLevel::Info, expr)
#define EXABOT_WARN(logger, expr) EXABOT_LOG_STREAM_(logger, ::exabot::LogLevel::Warn, expr)
#define EXABOT_ERROR(logger, expr) EXABOT_LOG_STREAM_(logger, ::exabot::LogLevel::Error, expr)
