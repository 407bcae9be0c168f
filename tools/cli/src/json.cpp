#include "exabot/cli/json.hpp"


namespace exabot::cli {

namespace {

template <class J>
std::string dump(const J& value) {
  return value.dump(2, ' ', false, J::error_handler_t::replace) + "\n";
}

}  // namespace

std::string to_text(const Json& value) { return dump(value); }
std::string to_text(const OrderedJson& value) { return dump(value); }

void write_json(const std::filesystem::path& path, const Json& value) {
  exabot::write_file_atomically(path, to_text(value));
}

void write_json(const std::filesystem::path& path, const OrderedJson& value) {
  exabot::write_file_atomically(path, to_text(value));
}

}  // namespace exabot::cli
