#pragma once
// Replays an MCAP file onto DDS with the recorded timing and QoS.
#include <atomic>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace exabot::bag {

struct PlayerOptions {
  std::string input_file;
  double rate = 1.0;                 // playback speed factor, (0, 1000]
  bool loop = false;                 // start again at the end until stopped
  std::vector<std::string> topics;   // ROS names to play (empty: all)
  std::map<std::string, std::string> remaps;  // ROS name -> ROS name
  bool clock = false;                // publish /clock (rosgraph_msgs/Clock) with the bag time
  double clock_hz = 40.0;            // /clock rate, [1, 1000] Hz
  uint32_t domain_id = 0;            // [0, 232]
  uint32_t shm_segment_bytes = 32U << 20;  // [1 MiB, 1 GiB]
  double wait_for_readers_s = 0.0;   // wait up to this long until every writer has a reader, [0, 600]
  double start_delay_s = 0.3;        // extra pause after creating writers (discovery), [0, 600]
  // Throws std::invalid_argument naming the field and the reason.
  void validate() const;
};

struct PlayStats {
  std::map<std::string, uint64_t> published;  // per played topic name (after remapping)
  uint64_t clock_messages = 0;
  double duration_s = 0.0;  // wall time spent playing
};

// Plays until the end (or, with loop, until stop becomes true). Throws mcap::IoError,
// std::runtime_error (DDS), std::invalid_argument (unknown --topics entry).
PlayStats play(const PlayerOptions& options, const std::atomic<bool>& stop);

// The CDR bytes of rosgraph_msgs/Clock {builtin_interfaces/Time clock}: encapsulation
// 00 01 00 00, int32 sec, uint32 nanosec.
std::vector<uint8_t> serialize_clock(uint64_t time_ns);

}  // namespace exabot::bag
