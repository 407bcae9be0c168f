// ExaBot wire protocol: 4-byte host->robot commands and the 18-byte robot->host telemetry.
// Byte-level specification: robot_io/PROTOCOL.md. Facts: shared/EXABOT_PROTOCOL.md, thesis Ch. 3.
//
// Contract of this header: no allocation, no exceptions. Every decoder returns a DecodeStatus
// naming why a packet was rejected; DecodeCounters counts them per reason.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace exabot::robot_io {

inline constexpr std::size_t kCommandSize = 4;     // bytes of every host->robot command
inline constexpr std::size_t kTelemetrySize = 18;  // bytes of every robot->host telemetry packet
inline constexpr int kMaxSpeedPulses = 30;         // |speed| limit, pulses per PID period (thesis 3.7.2)
inline constexpr std::uint8_t kValidFlag = 240;    // telemetry byte 0/2: "next byte is valid"
inline constexpr int kIrChannels = 8;              // IR rangefinders AN0..AN7
inline constexpr std::uint8_t kIrRawMax = 159;     // largest raw IR reading the sensor PIC reports

using CommandBytes = std::array<std::uint8_t, kCommandSize>;
using TelemetryBytes = std::array<std::uint8_t, kTelemetrySize>;

// How a negative motor speed is written into one byte (PROTOCOL.md, parameter
// `negative_speed_encoding`). The 2010 command reference says "255 minus the value" (one's
// complement, -10 -> 245); the lab's client code sends two's complement (-10 -> 246).
enum class NegativeSpeedEncoding : std::uint8_t {
  twos_complement,  // default: -10 -> 0xF6 (246)
  ones_complement,  // -10 -> 0xF5 (245); 0xFF decodes as 0 ("minus zero")
};

enum class Opcode : std::uint8_t {
  right_motor = 0x00,
  left_motor = 0x01,
  sensor_power = 0x02,
  both_motors = 0x03,
};

// Sensor power groups (cmd[2] of opcode 0x02).
enum class SensorGroup : std::uint8_t {
  ir_an0_2 = 0x00,
  ir_an3_5 = 0x01,
  ir_an6_7 = 0x02,
  sonar = 0x03,
  line_followers = 0x04,
  bumpers = 0x05,
};
inline constexpr int kSensorGroupCount = 6;

// Why a packet or frame was accepted or rejected. Values are stable (they index counters).
enum class DecodeStatus : std::uint8_t {
  ok = 0,
  wrong_length,          // datagram/payload size is not 4 (command) or 18 (telemetry)
  bad_valid_flag_right,  // telemetry byte 0 is not 240
  bad_valid_flag_left,   // telemetry byte 2 is not 240
  unknown_opcode,        // command byte 0 is not 0x00..0x03
  speed_out_of_range,    // decoded speed outside -30..30
  bad_power_argument,    // sensor power: cmd[1] not 1/2 or cmd[2] not a group 0..5
  nonzero_padding,       // an unused command byte is not 0
  bad_sync,              // RS232: byte discarded while hunting for the sync byte
  bad_length_field,      // RS232: length byte is not the expected payload size
  bad_crc,               // RS232: CRC-16 mismatch
  count_                 // number of reasons (not a status)
};
inline constexpr std::size_t kDecodeStatusCount = static_cast<std::size_t>(DecodeStatus::count_);

// Stable lowercase name of a status, e.g. "bad_crc" (for logs and events).
std::string_view to_string(DecodeStatus status) noexcept;

// Per-reason counters. Plain value type; counting never allocates.
struct DecodeCounters {
  std::array<std::uint64_t, kDecodeStatusCount> by_status{};
  void count(DecodeStatus status) noexcept { ++by_status[static_cast<std::size_t>(status)]; }
  std::uint64_t operator[](DecodeStatus status) const noexcept {
    return by_status[static_cast<std::size_t>(status)];
  }
  std::uint64_t rejected() const noexcept;  // every status except ok
};

// ---- speed byte -----------------------------------------------------------------------------

// Byte for a speed in -30..30 pulses/period. Out-of-range input is clamped to +-30 (callers that
// must not clamp check is_valid_speed first).
std::uint8_t encode_speed(int speed_pulses, NegativeSpeedEncoding encoding) noexcept;
// Speed from a byte; returns speed_out_of_range when |speed| > 30 (out untouched then).
DecodeStatus decode_speed(std::uint8_t byte, NegativeSpeedEncoding encoding, int& out) noexcept;
constexpr bool is_valid_speed(int speed_pulses) noexcept {
  return speed_pulses >= -kMaxSpeedPulses && speed_pulses <= kMaxSpeedPulses;
}

// ---- commands (host -> robot) ---------------------------------------------------------------

// Motor speeds here are *motor* speeds (what goes on the wire), already carrying the per-wheel
// sign (PROTOCOL.md `right_wheel_sign`, `left_wheel_sign`); see drive/ for m/s -> pulses.
CommandBytes encode_right_motor(int speed_pulses, NegativeSpeedEncoding encoding) noexcept;
CommandBytes encode_left_motor(int speed_pulses, NegativeSpeedEncoding encoding) noexcept;
CommandBytes encode_both_motors(int right_pulses, int left_pulses,
                                NegativeSpeedEncoding encoding) noexcept;
CommandBytes encode_sensor_power(SensorGroup group, bool on) noexcept;

// A decoded command (what the robot firmware understood).
struct Command {
  Opcode opcode = Opcode::both_motors;
  int right_pulses = 0;  // valid for right_motor and both_motors
  int left_pulses = 0;   // valid for left_motor and both_motors
  SensorGroup group = SensorGroup::ir_an0_2;  // valid for sensor_power
  bool power_on = false;                      // valid for sensor_power
};

// Strict decoder (used by the firmware emulator and the tests): size must be 4, unused bytes 0.
DecodeStatus decode_command(std::span<const std::uint8_t> bytes, NegativeSpeedEncoding encoding,
                            Command& out) noexcept;

// ---- telemetry (robot -> host) --------------------------------------------------------------

// Every raw value of one telemetry packet (PROTOCOL.md table). No unit conversion here.
struct Telemetry {
  std::uint8_t right_encoder = 0;  // raw byte; meaning set by `encoder_meaning` (drive/)
  std::uint8_t left_encoder = 0;
  std::array<std::uint8_t, kIrChannels> ir_raw{};  // 0..159, 159 ~ 60 mm, 0 ~ 800 mm
  std::uint16_t sonar_raw = 0;                     // echo time, 125 = 1 cm ... 31250 = 400 cm
  std::array<std::uint8_t, 2> line{};  // RB2, RB3: 1 = line now, 2..255 ticks since (255 never)
  std::array<std::uint8_t, 2> bumper{};  // 0 free, 255 pressed (any non-zero counts as pressed)

  bool bumper_pressed(int index) const noexcept { return bumper[static_cast<std::size_t>(index)] != 0; }
  bool any_bumper_pressed() const noexcept { return bumper[0] != 0 || bumper[1] != 0; }
};

// Decoder for one datagram / deframed payload. Rejects wrong size and valid flags != 240.
// IR values above 159 are kept raw (the conversion reports them out of range).
DecodeStatus decode_telemetry(std::span<const std::uint8_t> bytes, Telemetry& out) noexcept;
TelemetryBytes encode_telemetry(const Telemetry& telemetry) noexcept;

// Encoder byte helpers: signed pulse delta <-> byte (two's complement, saturating at -128..127).
std::uint8_t encode_encoder_delta(int delta_pulses) noexcept;
int decode_encoder_delta(std::uint8_t byte) noexcept;

}  // namespace exabot::robot_io
