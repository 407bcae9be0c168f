#pragma once
// Prints a serialized (XCDR1) message as YAML, driven by its .msg definition, so that
// `exabot_topic echo` shows any message type of the project without compiled-in printers.
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "exabot/bag/msg_definitions.hpp"

namespace exabot::topic {

struct PrintOptions {
  std::size_t max_array_items = 16;  // longer arrays print their size and the first items
};

// `bytes` include the 4-byte encapsulation header. Returns false (and prints what it could) when
// the data is shorter than the definition says.
bool print_cdr(const bag::MsgDefinitions& defs, const std::string& full_type, const std::vector<uint8_t>& bytes,
               std::ostream& out, const PrintOptions& options = {});

}  // namespace exabot::topic
