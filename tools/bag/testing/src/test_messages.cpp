#include "exabot/bag/testing/test_messages.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace exabot::bag::testing {
namespace {

// XCDR1 writer: alignment is relative to the first byte after the encapsulation header.
class Cdr {
 public:
  Cdr() { buf_ = {0x00, 0x01, 0x00, 0x00}; }
  void align(size_t n) {
    while ((buf_.size() - 4) % n != 0) buf_.push_back(0);
  }
  void u8(uint8_t v) { buf_.push_back(v); }
  void u32(uint32_t v) {
    align(4);
    for (int i = 0; i < 4; ++i) buf_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size() + 1));
    buf_.insert(buf_.end(), s.begin(), s.end());
    buf_.push_back(0);
  }
  void bytes(const uint8_t* p, size_t n) {
    u32(static_cast<uint32_t>(n));
    buf_.insert(buf_.end(), p, p + n);
  }
  std::vector<uint8_t> take() { return std::move(buf_); }

 private:
  std::vector<uint8_t> buf_;
};

}  // namespace

std::string default_frames_dir() { return std::string(EXABOT_SHARED_DIR) + "/data/season_pair/season_00"; }

std::vector<cv::Mat> load_frames(const std::string& dir, int count, int width, int height) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw std::runtime_error("frames directory '" + dir + "' does not exist");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const auto ext = e.path().extension().string();
    if (ext == ".jpg" || ext == ".png") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<cv::Mat> out;
  for (const auto& f : files) {
    if (static_cast<int>(out.size()) >= count) break;
    cv::Mat bgr = cv::imread(f.string(), cv::IMREAD_COLOR);
    if (bgr.empty()) continue;
    cv::Mat resized, rgb;
    cv::resize(bgr, resized, cv::Size(width, height), 0, 0, cv::INTER_AREA);
    cv::cvtColor(resized, rgb, cv::COLOR_BGR2RGB);
    out.push_back(rgb);
  }
  if (static_cast<int>(out.size()) < count) {
    throw std::runtime_error("frames directory '" + dir + "' has fewer than " + std::to_string(count) + " images");
  }
  return out;
}

std::vector<uint8_t> image_message(uint32_t seq, const std::vector<cv::Mat>& frames) {
  const cv::Mat& f = frames.at(seq % frames.size());
  Cdr c;
  c.u32(1000 + seq);
  c.u32(seq * 1000U);
  c.str("camera");
  c.u32(static_cast<uint32_t>(f.rows));
  c.u32(static_cast<uint32_t>(f.cols));
  c.str("rgb8");
  c.u8(0);
  c.u32(static_cast<uint32_t>(f.cols * 3));
  c.bytes(f.data, f.total() * f.elemSize());
  return c.take();
}

std::string string_text(uint32_t seq) { return "exabot test message " + std::to_string(seq); }

std::vector<uint8_t> string_message(uint32_t seq) {
  Cdr c;
  c.str(string_text(seq));
  return c.take();
}

int64_t image_seq(const std::vector<uint8_t>& b) {
  if (b.size() < 12 || b[1] != 1) return -1;
  uint32_t sec = 0;
  std::memcpy(&sec, b.data() + 4, 4);
  return sec >= 1000 ? static_cast<int64_t>(sec) - 1000 : -1;
}

}  // namespace exabot::bag::testing
