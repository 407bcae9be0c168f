#pragma once
// Deterministic ROS 2 messages, serialized by hand as XCDR1 little-endian with the 4-byte
// encapsulation header, for the test publisher, the tests and the benchmark. The same seq
// always gives the same bytes, so a test can rebuild what a publisher process sent.
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace exabot::bag::testing {

// Loads the first `count` images of dir (sorted by name), converted to RGB and resized to
// width x height. Throws std::runtime_error if dir has fewer readable images.
std::vector<cv::Mat> load_frames(const std::string& dir, int count, int width, int height);

// The default frames: /work/shared/data/season_pair/season_00 (real robot camera frames).
std::string default_frames_dir();

// sensor_msgs/msg/Image, rgb8: header.stamp = {1000 + seq, seq * 1000 ns}, frame_id "camera",
// pixels of frames[seq % frames.size()].
std::vector<uint8_t> image_message(uint32_t seq, const std::vector<cv::Mat>& frames);
// std_msgs/msg/String with data "exabot test message <seq>".
std::vector<uint8_t> string_message(uint32_t seq);
std::string string_text(uint32_t seq);

// Recovers seq from an image_message (its stamp); -1 if the bytes are not one.
int64_t image_seq(const std::vector<uint8_t>& bytes);

}  // namespace exabot::bag::testing
