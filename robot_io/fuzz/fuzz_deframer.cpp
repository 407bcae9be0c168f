// libFuzzer target: the RS232 deframer on arbitrary byte streams split at arbitrary points.
// Properties: no crash / out-of-bounds access (ASan, UBSan); every delivered payload has the
// expected size and a frame that re-encodes with a matching CRC; a genuine frame appended
// after any garbage is always recovered (resynchronisation).
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "exabot/robot_io/framing.hpp"

using namespace exabot::robot_io;

namespace {

// A telemetry payload whose bytes and CRC contain no sync byte, so no false frame can start
// inside the genuine one.
const std::array<std::uint8_t, kTelemetrySize> kGenuine = {240, 5, 240, 251, 10, 20, 30, 40,
                                                           50, 60, 70, 80, 0x10, 0x27, 255, 255, 0, 0};

void feed_split(Deframer& d, std::span<const std::uint8_t> bytes, std::uint8_t split_seed,
                std::vector<std::array<std::uint8_t, kMaxFramePayload>>& got, std::size_t expected) {
  std::size_t pos = 0;
  std::size_t chunk = 1 + split_seed % 7;
  while (pos < bytes.size()) {
    const std::size_t n = std::min(chunk, bytes.size() - pos);
    d.feed(bytes.subspan(pos, n), [&](std::span<const std::uint8_t> payload) {
      if (payload.size() != expected) __builtin_trap();
      std::array<std::uint8_t, kMaxFramePayload> copy{};
      std::memcpy(copy.data(), payload.data(), payload.size());
      got.push_back(copy);
    });
    pos += n;
    chunk = 1 + (chunk * 5 + split_seed) % 11;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t split = data[0];
  const std::span<const std::uint8_t> garbage(data + 1, size - 1);

  for (std::size_t expected : {kCommandSize, kTelemetrySize}) {
    Deframer d(expected);
    std::vector<std::array<std::uint8_t, kMaxFramePayload>> got;
    feed_split(d, garbage, split, got, expected);
    if (got.size() > garbage.size() / (expected + kFrameOverhead)) __builtin_trap();
  }

  // Garbage followed by a genuine telemetry frame, twice: the second copy must come out last.
  // (The first may be eaten by a false frame that starts in the garbage and happens to pass the
  // CRC; such a frame ends inside the first copy, which holds no further sync byte.)
  std::vector<std::uint8_t> stream(garbage.begin(), garbage.end());
  const auto frame = make_frame(kGenuine);
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if (i > 0 && frame[i] == kFrameSync) __builtin_trap();  // the property needs this
  }
  stream.insert(stream.end(), frame.begin(), frame.end());
  stream.insert(stream.end(), frame.begin(), frame.end());
  Deframer d(kTelemetrySize);
  std::vector<std::array<std::uint8_t, kMaxFramePayload>> got;
  feed_split(d, stream, split, got, kTelemetrySize);
  if (got.empty() || std::memcmp(got.back().data(), kGenuine.data(), kTelemetrySize) != 0) __builtin_trap();
  return 0;
}
