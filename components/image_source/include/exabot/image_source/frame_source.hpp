#pragma once
// Where camera frames come from, without any middleware: a V4L2 camera (OpenCV VideoCapture),
// a video file, or a folder of images played in name order.
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace exabot::image_source {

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

  // Next frame as BGR (or grey for single-channel files). Returns false at the end (no loop)
  // or on a read error; `error()` then says why. Does not throw.
  bool next(cv::Mat& bgr);

  SourceKind kind() const { return kind_; }
  std::size_t frame_count() const { return files_.size(); }  // folders only
  const std::string& error() const { return error_; }
  std::string current_name() const;

 private:
  std::string path_;
  bool loop_;
  SourceKind kind_ = SourceKind::Folder;
  std::vector<std::string> files_;
  std::size_t index_ = 0;
  cv::VideoCapture capture_;
  std::string error_;
};

// Lists the image files of a folder in name order (throws SourceError when it has none).
std::vector<std::string> list_images(const std::string& folder);

}  // namespace exabot::image_source
