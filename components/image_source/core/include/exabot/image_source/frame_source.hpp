#pragma once
// Where camera frames come from, without any middleware: a V4L2 camera (OpenCV VideoCapture),
// a video file, or a folder of images played in name order.
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <stdexcept>
#include <string>
#include <vector>

#include "exabot/config/param_table.hpp"

namespace exabot::image_source {

using ConfigError = exabot::config::ConfigError;

// What to play and at what size; ranges and units in source_table().
struct SourceConfig {
  std::string path;  // folder of images, video file, camera device (/dev/video0) or index ("0")
  bool loop = true;  // start again at the end of a folder or video
  int width = 0;     // resize to width x height when both are > 0 (else the source's size)
  int height = 0;
  void validate() const;  // source_table().validate(*this): throws ConfigError naming the key
};

const config::ParamTable<SourceConfig>& source_table();

class SourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class SourceKind { Folder, VideoFile, Camera };

class FrameSource {
 public:
  // `path`: a folder of .png/.jpg/.jpeg/.bmp/.ppm files, a video file, a device such as
  // /dev/video0, or a camera index ("0"). Throws SourceError naming the path and the reason.
  FrameSource(const std::string& path, bool loop);
  // The same, then every frame resized to config.width x config.height when both are > 0.
  // Throws ConfigError for an invalid config, SourceError as above.
  explicit FrameSource(const SourceConfig& config);

  // Next frame as BGR (or grey for single-channel files), resized as configured. Returns false
  // at the end (no loop) or on a read error; `error()` then says why. Does not throw.
  bool next(cv::Mat& bgr);

  SourceKind kind() const { return kind_; }
  std::size_t frame_count() const { return files_.size(); }  // folders only
  const std::string& error() const { return error_; }
  std::string current_name() const;
  // Folder files dropped so far because they could not be read whole (a truncated JPEG, a file
  // that does not decode), and the last one with its reason ("'a/b.jpg': truncated JPEG ...").
  std::size_t dropped_files() const { return dropped_; }
  const std::string& last_dropped() const { return last_dropped_; }

 private:
  bool read(cv::Mat& bgr);

  std::string path_;
  bool loop_;
  SourceKind kind_ = SourceKind::Folder;
  std::vector<std::string> files_;
  std::size_t index_ = 0;
  cv::VideoCapture capture_;
  std::string error_;
  std::size_t dropped_ = 0;
  std::string last_dropped_;
  cv::Size size_;  // 0 x 0: keep the source's size
};

// Reads one image file whole: false (with `why`) for a file that cannot be opened, is empty, is a
// JPEG without its end-of-image marker (cut short) or does not decode.
bool read_image_file(const std::string& file, cv::Mat& image, std::string& why);

// Lists the image files of a folder in name order (throws SourceError when it has none).
std::vector<std::string> list_images(const std::string& folder);

}  // namespace exabot::image_source
