#include "exabot/robot_io/protocol.hpp"

namespace exabot::robot_io {

std::string_view to_string(DecodeStatus status) noexcept {
  switch (status) {
    case DecodeStatus::ok: return "ok";
    case DecodeStatus::wrong_length: return "wrong_length";
    case DecodeStatus::bad_valid_flag_right: return "bad_valid_flag_right";
    case DecodeStatus::bad_valid_flag_left: return "bad_valid_flag_left";
    case DecodeStatus::unknown_opcode: return "unknown_opcode";
    case DecodeStatus::speed_out_of_range: return "speed_out_of_range";
    case DecodeStatus::bad_power_argument: return "bad_power_argument";
    case DecodeStatus::nonzero_padding: return "nonzero_padding";
    case DecodeStatus::bad_sync: return "bad_sync";
    case DecodeStatus::bad_length_field: return "bad_length_field";
    case DecodeStatus::bad_crc: return "bad_crc";
    case DecodeStatus::count_: break;
  }
  return "unknown";
}

std::uint64_t DecodeCounters::rejected() const noexcept {
  std::uint64_t total = 0;
  for (std::size_t i = 1; i < kDecodeStatusCount; ++i) total += by_status[i];
  return total;
}

std::uint8_t encode_speed(int speed_pulses, NegativeSpeedEncoding encoding) noexcept {
  if (speed_pulses > kMaxSpeedPulses) speed_pulses = kMaxSpeedPulses;
  if (speed_pulses < -kMaxSpeedPulses) speed_pulses = -kMaxSpeedPulses;
  if (speed_pulses >= 0) return static_cast<std::uint8_t>(speed_pulses);
  if (encoding == NegativeSpeedEncoding::ones_complement) {
    return static_cast<std::uint8_t>(255 + speed_pulses);  // "255 minus the value"
  }
  return static_cast<std::uint8_t>(256 + speed_pulses);
}

DecodeStatus decode_speed(std::uint8_t byte, NegativeSpeedEncoding encoding, int& out) noexcept {
  int value = byte;
  if (byte > 127) {
    value = encoding == NegativeSpeedEncoding::ones_complement ? -(255 - value) : value - 256;
  }
  if (!is_valid_speed(value)) return DecodeStatus::speed_out_of_range;
  out = value;
  return DecodeStatus::ok;
}

CommandBytes encode_right_motor(int speed_pulses, NegativeSpeedEncoding encoding) noexcept {
  return {static_cast<std::uint8_t>(Opcode::right_motor), encode_speed(speed_pulses, encoding), 0, 0};
}

CommandBytes encode_left_motor(int speed_pulses, NegativeSpeedEncoding encoding) noexcept {
  return {static_cast<std::uint8_t>(Opcode::left_motor), encode_speed(speed_pulses, encoding), 0, 0};
}

CommandBytes encode_both_motors(int right_pulses, int left_pulses,
                                NegativeSpeedEncoding encoding) noexcept {
  return {static_cast<std::uint8_t>(Opcode::both_motors), encode_speed(right_pulses, encoding),
          encode_speed(left_pulses, encoding), 0};
}

CommandBytes encode_sensor_power(SensorGroup group, bool on) noexcept {
  return {static_cast<std::uint8_t>(Opcode::sensor_power), static_cast<std::uint8_t>(on ? 0x01 : 0x02),
          static_cast<std::uint8_t>(group), 0};
}

DecodeStatus decode_command(std::span<const std::uint8_t> bytes, NegativeSpeedEncoding encoding,
                            Command& out) noexcept {
  if (bytes.size() != kCommandSize) return DecodeStatus::wrong_length;
  Command cmd;
  switch (bytes[0]) {
    case 0x00:
    case 0x01: {
      if (bytes[2] != 0 || bytes[3] != 0) return DecodeStatus::nonzero_padding;
      int speed = 0;
      if (decode_speed(bytes[1], encoding, speed) != DecodeStatus::ok) {
        return DecodeStatus::speed_out_of_range;
      }
      cmd.opcode = bytes[0] == 0x00 ? Opcode::right_motor : Opcode::left_motor;
      (bytes[0] == 0x00 ? cmd.right_pulses : cmd.left_pulses) = speed;
      break;
    }
    case 0x03: {
      if (bytes[3] != 0) return DecodeStatus::nonzero_padding;
      if (decode_speed(bytes[1], encoding, cmd.right_pulses) != DecodeStatus::ok ||
          decode_speed(bytes[2], encoding, cmd.left_pulses) != DecodeStatus::ok) {
        return DecodeStatus::speed_out_of_range;
      }
      cmd.opcode = Opcode::both_motors;
      break;
    }
    case 0x02: {
      if (bytes[3] != 0) return DecodeStatus::nonzero_padding;
      if ((bytes[1] != 0x01 && bytes[1] != 0x02) || bytes[2] >= kSensorGroupCount) {
        return DecodeStatus::bad_power_argument;
      }
      cmd.opcode = Opcode::sensor_power;
      cmd.power_on = bytes[1] == 0x01;
      cmd.group = static_cast<SensorGroup>(bytes[2]);
      break;
    }
    default:
      return DecodeStatus::unknown_opcode;
  }
  out = cmd;
  return DecodeStatus::ok;
}

DecodeStatus decode_telemetry(std::span<const std::uint8_t> bytes, Telemetry& out) noexcept {
  if (bytes.size() != kTelemetrySize) return DecodeStatus::wrong_length;
  if (bytes[0] != kValidFlag) return DecodeStatus::bad_valid_flag_right;
  if (bytes[2] != kValidFlag) return DecodeStatus::bad_valid_flag_left;
  Telemetry t;
  t.right_encoder = bytes[1];
  t.left_encoder = bytes[3];
  for (int i = 0; i < kIrChannels; ++i) {
    t.ir_raw[static_cast<std::size_t>(i)] = bytes[4 + static_cast<std::size_t>(i)];
  }
  t.sonar_raw = static_cast<std::uint16_t>(bytes[12] | (bytes[13] << 8));
  t.line = {bytes[14], bytes[15]};
  t.bumper = {bytes[16], bytes[17]};
  out = t;
  return DecodeStatus::ok;
}

TelemetryBytes encode_telemetry(const Telemetry& t) noexcept {
  TelemetryBytes b{};
  b[0] = kValidFlag;
  b[1] = t.right_encoder;
  b[2] = kValidFlag;
  b[3] = t.left_encoder;
  for (std::size_t i = 0; i < static_cast<std::size_t>(kIrChannels); ++i) b[4 + i] = t.ir_raw[i];
  b[12] = static_cast<std::uint8_t>(t.sonar_raw & 0xFF);
  b[13] = static_cast<std::uint8_t>(t.sonar_raw >> 8);
  b[14] = t.line[0];
  b[15] = t.line[1];
  b[16] = t.bumper[0];
  b[17] = t.bumper[1];
  return b;
}

std::uint8_t encode_encoder_delta(int delta_pulses) noexcept {
  if (delta_pulses > 127) delta_pulses = 127;
  if (delta_pulses < -128) delta_pulses = -128;
  return static_cast<std::uint8_t>(delta_pulses & 0xFF);
}

int decode_encoder_delta(std::uint8_t byte) noexcept { return byte > 127 ? byte - 256 : byte; }

}  // namespace exabot::robot_io
