#pragma once
// What the Node.js tests of the Foxglove bridge share: the bridge in an exabot_executor child
// process (its port read from its "listening on ws://..." log line), a Node.js script of the
// build tree's node_web folder in another child, and their output.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <regex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "exabot/testkit/child_process.hpp"
#include "exabot/testkit/eventually.hpp"
#include "exabot/testkit/free_port.hpp"

namespace exabot::foxglove_bridge::node_test {

namespace fs = std::filesystem;

inline const std::string kExecutor = EXABOT_BUILD_DIR "/bin/exabot_executor";
inline const std::string kNode = EXABOT_NODE_EXECUTABLE;                 // node, found at configure time
inline const fs::path kNodeWeb = EXABOT_BUILD_DIR "/node_web";            // node_modules + the scripts
inline const fs::path kCompositions = EXABOT_SOURCE_DIR "/tests/components/foxglove_bridge/node";

using testing::free_tcp_port;  // exabot/testkit/free_port.hpp
using testing::free_udp_port;

// A folder of its own under the temporary directory for one test's logs.
inline fs::path test_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("exabot_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The bridge's WebSocket URL from its log line "foxglove_bridge: listening on ws://HOST:PORT ...",
// nullopt until it appears.
inline std::optional<std::string> bridge_url(const std::string& log) {
  static const std::regex line("listening on (ws://[0-9A-Za-z.\\-]+:[0-9]+)");
  std::smatch m;
  if (std::regex_search(log, m, line)) return m[1].str();
  return std::nullopt;
}

// An exabot_executor running `composition` with `sets` ("C.P=V"), stdout and stderr in `log`,
// in the claimed domain (the test process's ROS_DOMAIN_ID is inherited).
inline testing::ChildProcess start_executor(const fs::path& composition, const std::vector<std::string>& sets,
                                            const fs::path& log) {
  std::vector<std::string> argv{kExecutor, composition.string()};
  for (const auto& s : sets) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  return testing::ChildProcess(argv, testing::ChildOptions{{}, log.string(), log.string(), "/dev/null"});
}

// Waits for the bridge's URL in the executor's log (or for the executor to end).
inline std::optional<std::string> wait_for_bridge(testing::ChildProcess& executor,
                                                  std::chrono::milliseconds timeout = std::chrono::milliseconds(30000)) {
  std::optional<std::string> url;
  testing::eventually([&] {
    url = bridge_url(executor.out());
    return url.has_value() || !executor.running();
  }, timeout, std::chrono::milliseconds(50));
  return url;
}

// `node SCRIPT args...` with the script in node_web (so its imports resolve there); stdout and
// stderr in files of `dir`.
inline testing::ChildProcess start_node(const std::string& script, const std::vector<std::string>& args,
                                        const fs::path& dir) {
  std::vector<std::string> argv{kNode, (kNodeWeb / script).string()};
  argv.insert(argv.end(), args.begin(), args.end());
  const std::string stem = fs::path(script).stem().string();
  return testing::ChildProcess(argv, testing::ChildOptions{{}, (dir / (stem + ".out")).string(),
                                                           (dir / (stem + ".err")).string(), "/dev/null"});
}

// The script's summary: the last line of its stdout that parses as a JSON object (null if none).
inline nlohmann::json summary_of(const std::string& out) {
  nlohmann::json last;
  std::size_t start = 0;
  while (start < out.size()) {
    std::size_t end = out.find('\n', start);
    if (end == std::string::npos) end = out.size();
    const std::string line = out.substr(start, end - start);
    if (!line.empty() && line.front() == '{') {
      auto j = nlohmann::json::parse(line, nullptr, false);
      if (!j.is_discarded()) last = j;
    }
    start = end + 1;
  }
  return last;
}

}  // namespace exabot::foxglove_bridge::node_test
