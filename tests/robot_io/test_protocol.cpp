// Specification tests of the ExaBot wire format: golden bytes, round trips, rejections.
#include <gtest/gtest.h>

#include <vector>

#include "exabot/robot_io/framing.hpp"
#include "exabot/robot_io/protocol.hpp"

using namespace exabot::robot_io;

namespace {
const NegativeSpeedEncoding kBoth[] = {NegativeSpeedEncoding::twos_complement,
                                       NegativeSpeedEncoding::ones_complement};
}

TEST(SpeedByte, GivenDocumentedExamples_WhenEncoded_ThenMatchGoldenBytes) {
  // EXABOT_PROTOCOL.md: -10 is 245 under "255 minus the value", 246 in two's complement.
  EXPECT_EQ(encode_speed(-10, NegativeSpeedEncoding::ones_complement), 245);
  EXPECT_EQ(encode_speed(-10, NegativeSpeedEncoding::twos_complement), 246);
  EXPECT_EQ(encode_speed(10, NegativeSpeedEncoding::ones_complement), 10);
  EXPECT_EQ(encode_speed(-30, NegativeSpeedEncoding::twos_complement), 226);
  EXPECT_EQ(encode_speed(-30, NegativeSpeedEncoding::ones_complement), 225);
  EXPECT_EQ(encode_speed(0, NegativeSpeedEncoding::ones_complement), 0);
}

TEST(SpeedByte, GivenEverySpeed_WhenRoundTripped_ThenIdenticalUnderEachEncoding) {
  for (auto enc : kBoth) {
    for (int v = -kMaxSpeedPulses; v <= kMaxSpeedPulses; ++v) {
      int back = 99;
      ASSERT_EQ(decode_speed(encode_speed(v, enc), enc, back), DecodeStatus::ok) << v;
      EXPECT_EQ(back, v);
    }
  }
}

TEST(SpeedByte, GivenOutOfRangeValues_WhenEncodedOrDecoded_ThenClampedOrRejected) {
  EXPECT_EQ(encode_speed(45, NegativeSpeedEncoding::twos_complement), 30);
  EXPECT_EQ(encode_speed(-45, NegativeSpeedEncoding::twos_complement), 226);
  for (auto enc : kBoth) {
    int out = 7;
    EXPECT_EQ(decode_speed(31, enc, out), DecodeStatus::speed_out_of_range);
    EXPECT_EQ(decode_speed(128, enc, out), DecodeStatus::speed_out_of_range);
    EXPECT_EQ(out, 7);  // untouched on rejection
  }
  int out = 0;
  EXPECT_EQ(decode_speed(225, NegativeSpeedEncoding::twos_complement, out), DecodeStatus::speed_out_of_range);
  EXPECT_EQ(decode_speed(225, NegativeSpeedEncoding::ones_complement, out), DecodeStatus::ok);
  EXPECT_EQ(out, -30);
  EXPECT_EQ(decode_speed(0xFF, NegativeSpeedEncoding::ones_complement, out), DecodeStatus::ok);
  EXPECT_EQ(out, 0);  // "minus zero"
}

TEST(Commands, GivenBothMotorsPlusMinus10_WhenEncoded_ThenGoldenBytesUnderEachEncoding) {
  EXPECT_EQ(encode_both_motors(10, -10, NegativeSpeedEncoding::twos_complement),
            (CommandBytes{0x03, 0x0A, 0xF6, 0x00}));
  EXPECT_EQ(encode_both_motors(10, -10, NegativeSpeedEncoding::ones_complement),
            (CommandBytes{0x03, 0x0A, 0xF5, 0x00}));
  EXPECT_EQ(encode_both_motors(-10, 10, NegativeSpeedEncoding::twos_complement),
            (CommandBytes{0x03, 0xF6, 0x0A, 0x00}));
  EXPECT_EQ(encode_both_motors(-10, 10, NegativeSpeedEncoding::ones_complement),
            (CommandBytes{0x03, 0xF5, 0x0A, 0x00}));
  EXPECT_EQ(encode_right_motor(-10, NegativeSpeedEncoding::twos_complement), (CommandBytes{0x00, 0xF6, 0, 0}));
  EXPECT_EQ(encode_left_motor(10, NegativeSpeedEncoding::ones_complement), (CommandBytes{0x01, 0x0A, 0, 0}));
}

TEST(Commands, GivenEverySensorGroup_WhenPowerEncoded_ThenGoldenBytesAndRoundTrip) {
  for (int g = 0; g < kSensorGroupCount; ++g) {
    for (bool on : {true, false}) {
      const auto bytes = encode_sensor_power(static_cast<SensorGroup>(g), on);
      EXPECT_EQ(bytes, (CommandBytes{0x02, static_cast<std::uint8_t>(on ? 1 : 2), static_cast<std::uint8_t>(g), 0}));
      Command c;
      ASSERT_EQ(decode_command(bytes, NegativeSpeedEncoding::twos_complement, c), DecodeStatus::ok);
      EXPECT_EQ(c.opcode, Opcode::sensor_power);
      EXPECT_EQ(static_cast<int>(c.group), g);
      EXPECT_EQ(c.power_on, on);
    }
  }
}

TEST(Commands, GivenEveryMotorPacket_WhenDecoded_ThenSpeedsRoundTrip) {
  for (auto enc : kBoth) {
    for (int r = -30; r <= 30; r += 5) {
      for (int l = -30; l <= 30; l += 7) {
        Command c;
        ASSERT_EQ(decode_command(encode_both_motors(r, l, enc), enc, c), DecodeStatus::ok);
        EXPECT_EQ(c.opcode, Opcode::both_motors);
        EXPECT_EQ(c.right_pulses, r);
        EXPECT_EQ(c.left_pulses, l);
      }
      Command c;
      ASSERT_EQ(decode_command(encode_right_motor(r, enc), enc, c), DecodeStatus::ok);
      EXPECT_EQ(c.opcode, Opcode::right_motor);
      EXPECT_EQ(c.right_pulses, r);
      ASSERT_EQ(decode_command(encode_left_motor(r, enc), enc, c), DecodeStatus::ok);
      EXPECT_EQ(c.opcode, Opcode::left_motor);
      EXPECT_EQ(c.left_pulses, r);
    }
  }
}

TEST(Commands, GivenMalformedPackets_WhenDecoded_ThenRejectedWithReason) {
  const auto enc = NegativeSpeedEncoding::twos_complement;
  Command c;
  const std::vector<std::pair<std::vector<std::uint8_t>, DecodeStatus>> cases = {
      {{0x03, 0, 0}, DecodeStatus::wrong_length},
      {{0x03, 0, 0, 0, 0}, DecodeStatus::wrong_length},
      {{0x04, 0, 0, 0}, DecodeStatus::unknown_opcode},
      {{0x03, 31, 0, 0}, DecodeStatus::speed_out_of_range},
      {{0x00, 5, 1, 0}, DecodeStatus::nonzero_padding},
      {{0x03, 5, 5, 9}, DecodeStatus::nonzero_padding},
      {{0x02, 0x03, 0x00, 0}, DecodeStatus::bad_power_argument},
      {{0x02, 0x01, 0x06, 0}, DecodeStatus::bad_power_argument},
  };
  DecodeCounters counters;
  for (const auto& [bytes, expected] : cases) {
    const DecodeStatus s = decode_command(bytes, enc, c);
    EXPECT_EQ(s, expected) << to_string(expected);
    counters.count(s);
  }
  EXPECT_EQ(counters.rejected(), cases.size());
  EXPECT_EQ(counters[DecodeStatus::nonzero_padding], 2u);
}

namespace {
Telemetry sample_telemetry() {
  Telemetry t;
  t.right_encoder = encode_encoder_delta(12);
  t.left_encoder = encode_encoder_delta(-12);
  t.ir_raw = {39, 60, 80, 100, 120, 140, 157, 159};
  t.sonar_raw = 10000;
  t.line = {1, 255};
  t.bumper = {0, 255};
  return t;
}
}  // namespace

TEST(TelemetryPacket, GivenKnownValues_WhenEncoded_ThenGoldenBytes) {
  const TelemetryBytes expected = {240, 12, 240, 244, 39, 60, 80, 100, 120, 140, 157, 159,
                                   0x10, 0x27, 1, 255, 0, 255};
  EXPECT_EQ(encode_telemetry(sample_telemetry()), expected);
}

TEST(TelemetryPacket, GivenEncodedPacket_WhenDecoded_ThenEveryFieldRoundTrips) {
  const Telemetry t = sample_telemetry();
  Telemetry back;
  ASSERT_EQ(decode_telemetry(encode_telemetry(t), back), DecodeStatus::ok);
  EXPECT_EQ(decode_encoder_delta(back.right_encoder), 12);
  EXPECT_EQ(decode_encoder_delta(back.left_encoder), -12);
  EXPECT_EQ(back.ir_raw, t.ir_raw);
  EXPECT_EQ(back.sonar_raw, 10000);
  EXPECT_EQ(back.line, t.line);
  EXPECT_FALSE(back.bumper_pressed(0));
  EXPECT_TRUE(back.bumper_pressed(1));
  EXPECT_TRUE(back.any_bumper_pressed());
}

TEST(TelemetryPacket, GivenMalformedDatagrams_WhenDecoded_ThenRejectedAndOutputUntouched) {
  TelemetryBytes good = encode_telemetry(sample_telemetry());
  Telemetry out;
  out.sonar_raw = 4242;
  EXPECT_EQ(decode_telemetry(std::span<const std::uint8_t>(good.data(), 17), out), DecodeStatus::wrong_length);
  std::vector<std::uint8_t> longer(good.begin(), good.end());
  longer.push_back(0);
  EXPECT_EQ(decode_telemetry(longer, out), DecodeStatus::wrong_length);
  auto bad_right = good;
  bad_right[0] = 0;
  EXPECT_EQ(decode_telemetry(bad_right, out), DecodeStatus::bad_valid_flag_right);
  auto bad_left = good;
  bad_left[2] = 241;
  EXPECT_EQ(decode_telemetry(bad_left, out), DecodeStatus::bad_valid_flag_left);
  EXPECT_EQ(out.sonar_raw, 4242);
}

TEST(EncoderDelta, GivenRange_WhenRoundTripped_ThenSaturatesOutsideInt8) {
  for (int d = -128; d <= 127; ++d) EXPECT_EQ(decode_encoder_delta(encode_encoder_delta(d)), d);
  EXPECT_EQ(decode_encoder_delta(encode_encoder_delta(300)), 127);
  EXPECT_EQ(decode_encoder_delta(encode_encoder_delta(-300)), -128);
}

TEST(Crc16, GivenCheckString_WhenComputed_ThenMatchesCcittFalseCheckValue) {
  const std::string check = "123456789";
  EXPECT_EQ(crc16_ccitt(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(check.data()), check.size())),
            0x29B1);
}

TEST(Framing, GivenCommand_WhenFramed_ThenGoldenBytes) {
  const CommandBytes cmd = encode_both_motors(10, -10, NegativeSpeedEncoding::twos_complement);
  const auto frame = make_frame(cmd);
  ASSERT_EQ(frame.size(), 8u);
  EXPECT_EQ(frame[0], 0xA5);
  EXPECT_EQ(frame[1], 4);
  EXPECT_EQ(frame[2], 0x03);
  EXPECT_EQ(frame[5], 0x00);
  // Golden CRC computed independently of this code (CRC-16/CCITT-FALSE over 04 03 0A F6 00).
  EXPECT_EQ(frame, (std::array<std::uint8_t, 8>{0xA5, 0x04, 0x03, 0x0A, 0xF6, 0x00, 0x7D, 0x70}));
  std::array<std::uint8_t, 4> too_small{};
  EXPECT_EQ(encode_frame(cmd, too_small), 0u);
}

namespace {
std::vector<std::vector<std::uint8_t>> deframe(Deframer& d, const std::vector<std::uint8_t>& stream) {
  std::vector<std::vector<std::uint8_t>> out;
  d.feed(stream, [&](std::span<const std::uint8_t> p) { out.emplace_back(p.begin(), p.end()); });
  return out;
}
}  // namespace

TEST(Deframer, GivenGarbageFalseSyncsAndCorruptFrames_WhenFed_ThenOnlyGoodFramesDeliveredAndCounted) {
  const TelemetryBytes t = encode_telemetry(sample_telemetry());
  const auto frame = make_frame(t);
  std::vector<std::uint8_t> stream = {0x00, 0x13, 0xA5, 0x07, 0xA5};  // garbage with false syncs
  stream.insert(stream.end(), frame.begin(), frame.end());
  auto corrupt = frame;
  corrupt[10] ^= 0x40;  // payload bit flip -> CRC mismatch
  stream.insert(stream.end(), corrupt.begin(), corrupt.end());
  stream.insert(stream.end(), frame.begin(), frame.end());
  Deframer d(kTelemetrySize);
  const auto got = deframe(d, stream);
  ASSERT_EQ(got.size(), 2u);
  for (const auto& p : got) EXPECT_TRUE(std::equal(p.begin(), p.end(), t.begin()));
  EXPECT_EQ(d.frames(), 2u);
  EXPECT_GE(d.counters()[DecodeStatus::bad_crc], 1u);
  EXPECT_GE(d.counters()[DecodeStatus::bad_length_field], 2u);
  EXPECT_GE(d.counters()[DecodeStatus::bad_sync], 2u);
}

TEST(Deframer, GivenFrameSplitIntoSingleBytes_WhenFed_ThenDeliveredOnce) {
  const auto frame = make_frame(encode_both_motors(-5, 5, NegativeSpeedEncoding::twos_complement));
  Deframer d(kCommandSize);
  int count = 0;
  for (std::uint8_t b : frame) {
    d.feed(std::span<const std::uint8_t>(&b, 1), [&](std::span<const std::uint8_t> p) {
      ++count;
      EXPECT_EQ(p.size(), kCommandSize);
    });
  }
  EXPECT_EQ(count, 1);
  EXPECT_EQ(d.counters().rejected(), 0u);
}

TEST(Deframer, GivenFalseFrameHeaderSwallowingARealFrame_WhenCrcFails_ThenRealFrameRecovered) {
  // A stray "A5 04" right before a real frame makes the deframer read the real frame's first
  // bytes as payload; the CRC fails and the rescan must find the real sync inside the buffer.
  const auto frame = make_frame(encode_both_motors(7, -7, NegativeSpeedEncoding::twos_complement));
  std::vector<std::uint8_t> stream = {0xA5, 0x04, 0x01};
  stream.insert(stream.end(), frame.begin(), frame.end());
  Deframer d(kCommandSize);
  const auto got = deframe(d, stream);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0][1], 7);
  EXPECT_EQ(d.counters()[DecodeStatus::bad_crc], 1u);
}
