// libFuzzer target: telemetry and command decoders on arbitrary bytes.
// Properties: no crash / out-of-bounds read (ASan, UBSan); an accepted telemetry packet
// re-encodes to exactly the input bytes; an accepted command re-encodes to the input bytes.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "exabot/robot_io/protocol.hpp"

using namespace exabot::robot_io;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  Telemetry t;
  DecodeCounters counters;
  const DecodeStatus s = decode_telemetry(bytes, t);
  counters.count(s);
  if (s == DecodeStatus::ok) {
    const TelemetryBytes again = encode_telemetry(t);
    if (size != again.size() || std::memcmp(again.data(), data, size) != 0) __builtin_trap();
  } else if (size == kTelemetrySize && data[0] == kValidFlag && data[2] == kValidFlag) {
    __builtin_trap();  // a well-formed packet must not be rejected
  }
  for (auto enc : {NegativeSpeedEncoding::twos_complement, NegativeSpeedEncoding::ones_complement}) {
    Command c;
    if (decode_command(bytes, enc, c) == DecodeStatus::ok) {
      CommandBytes again{};
      switch (c.opcode) {
        case Opcode::right_motor: again = encode_right_motor(c.right_pulses, enc); break;
        case Opcode::left_motor: again = encode_left_motor(c.left_pulses, enc); break;
        case Opcode::both_motors: again = encode_both_motors(c.right_pulses, c.left_pulses, enc); break;
        case Opcode::sensor_power: again = encode_sensor_power(c.group, c.power_on); break;
      }
      // One's complement has two zeros (0x00 and 0xFF); both decode to 0 and re-encode to 0x00.
      const bool minus_zero = enc == NegativeSpeedEncoding::ones_complement &&
                              (c.opcode == Opcode::right_motor || c.opcode == Opcode::left_motor ||
                               c.opcode == Opcode::both_motors) &&
                              (data[1] == 0xFF || data[2] == 0xFF);
      if (!minus_zero && std::memcmp(again.data(), data, kCommandSize) != 0) __builtin_trap();
    }
  }
  return 0;
}
