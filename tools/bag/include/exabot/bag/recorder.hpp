#pragma once
// Records DDS topics of any vendor and type into an MCAP file with the ros2 profile.
//
// Writers are learned from discovery (participant listener, on_publisher_discovery): topic
// name, type name and offered QoS. For each wanted topic a RawType reader is created whose
// reliability/durability follow the offered QoS (reliable/transient_local only if every
// known writer offers it, as rosbag2 does). Samples are copied into a bounded queue in the
// DDS callback and written by a separate thread, so compression never blocks reception;
// samples that do not fit in the queue are counted as dropped, and samples DDS reports as
// lost are counted as lost.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "exabot/bag/mcap/writer.hpp"
#include "exabot/bag/msg_definitions.hpp"

namespace exabot::bag {

struct RecorderOptions {
  std::string output_file;             // the .mcap file to write (directory handling is the CLI's)
  std::vector<std::string> topics;     // ROS names ("/camera/image_raw") or DDS names ("rt/...")
  bool all = false;                    // record every discovered topic (topics must be empty)
  uint32_t domain_id = 0;              // [0, 232]
  uint32_t shm_segment_bytes = 32U << 20;  // shared-memory segment, [1 MiB, 1 GiB]
  uint64_t queue_limit_bytes = 512ULL << 20;  // samples waiting for the writer thread, [1 MiB, 16 GiB]
  int32_t reader_depth = 100;          // KEEP_LAST depth of each reader, [1, 10000]
  mcap::WriterOptions writer;
  // Throws std::invalid_argument naming the field and the reason.
  void validate() const;
};

struct TopicStats {
  std::string topic;      // ROS name (or DDS name for non-ROS topics)
  std::string type;       // ROS type name (or DDS type name)
  bool has_schema = false;
  uint64_t received = 0;  // samples taken from DDS
  uint64_t written = 0;   // messages in the file
  uint64_t dropped = 0;   // queue full
  uint64_t lost = 0;      // reported lost by DDS (SampleLostStatus)
  uint64_t bytes = 0;     // payload bytes received
};

class Recorder {
 public:
  // defs provides the .msg texts; a type it lacks is recorded with an empty schema.
  Recorder(RecorderOptions options, MsgDefinitions defs);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Opens the file and joins the domain. Throws mcap::IoError, std::runtime_error.
  void start();
  // Stops reception, writes what is queued and finishes the file. Idempotent.
  void stop();

  std::vector<TopicStats> stats() const;
  // Warnings collected so far (type without schema, type conflicts), for the CLI to print.
  std::vector<std::string> warnings() const;
  const mcap::WriterStats writer_stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace exabot::bag
