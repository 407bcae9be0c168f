// JSON results of the tools: built with nlohmann::json (strings escaped, NaN/inf written as
// null), written with the crash-safe writer (exabot/executor/atomic_file.hpp).
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "exabot/executor/atomic_file.hpp"  // FileWriteError

namespace exabot::cli {

using Json = nlohmann::json;
// Keeps the keys in the order they were inserted (reports read top-down as written).
using OrderedJson = nlohmann::ordered_json;

// Pretty text (2-space indent) ending in a newline; invalid UTF-8 in strings is replaced by
// U+FFFD instead of throwing.
std::string to_text(const Json& value);
std::string to_text(const OrderedJson& value);

// Writes to_text(value) to `path` atomically; throws exabot::FileWriteError naming the file.
void write_json(const std::filesystem::path& path, const Json& value);
void write_json(const std::filesystem::path& path, const OrderedJson& value);

}  // namespace exabot::cli
