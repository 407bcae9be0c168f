#include "exabot/image_source/frame_source.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace exabot::image_source {

namespace fs = std::filesystem;

const config::ParamTable<SourceConfig>& source_table() {
  static const auto table =
      config::ParamTable<SourceConfig>()
          .add("path", [](auto& c) -> auto& { return c.path; },
               ParamInfo("", "folder of images, video file, or camera (/dev/video0 or 0)")
                   .names(PathRole::kInputOrDevice))
          .add("loop", [](auto& c) -> auto& { return c.loop; }, {"", "start again at the end of a folder or video"})
          .add("width", [](auto& c) -> auto& { return c.width; },
               {"px", "resize to this width (0: keep; resized only when width and height are > 0)", 0, 8192})
          .add("height", [](auto& c) -> auto& { return c.height; },
               {"px", "resize to this height (0: keep; resized only when width and height are > 0)", 0, 8192});
  return table;
}

void SourceConfig::validate() const { source_table().validate(*this); }

namespace {
const SourceConfig& validated(const SourceConfig& c) {
  c.validate();
  return c;
}
}  // namespace

FrameSource::FrameSource(const SourceConfig& config) : FrameSource(validated(config).path, config.loop) {
  if (config.width > 0 && config.height > 0) size_ = cv::Size(config.width, config.height);
}

std::vector<std::string> list_images(const std::string& folder) {
  static const std::vector<std::string> exts{".png", ".jpg", ".jpeg", ".bmp", ".ppm", ".pgm"};
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (std::find(exts.begin(), exts.end(), ext) != exts.end()) files.push_back(e.path().string());
  }
  if (ec) throw SourceError("folder '" + folder + "': " + ec.message());
  if (files.empty()) {
    throw SourceError("folder '" + folder + "' holds no image files (.png, .jpg, .jpeg, .bmp, .ppm, .pgm)");
  }
  std::sort(files.begin(), files.end());
  return files;
}

FrameSource::FrameSource(const std::string& path, bool loop) : path_(path), loop_(loop) {
  if (path.empty()) throw SourceError("no path given (a folder, a video file or a camera such as /dev/video0)");
  std::error_code ec;
  bool is_index = std::all_of(path.begin(), path.end(), [](unsigned char c) { return std::isdigit(c); });
  if (is_index || path.rfind("/dev/video", 0) == 0) {
    kind_ = SourceKind::Camera;
    if (!is_index && !fs::exists(path, ec)) throw SourceError("camera '" + path + "' does not exist");
    // An index n is the device /dev/video<n>: name it, so that a missing camera reads the same.
    const std::string device = is_index ? "/dev/video" + path : path;
    if (is_index && !fs::exists(device, ec)) throw SourceError("camera " + path + " (" + device + ") does not exist");
    bool ok = is_index ? capture_.open(std::stoi(path), cv::CAP_V4L2) : capture_.open(path, cv::CAP_V4L2);
    if (!ok || !capture_.isOpened()) throw SourceError("camera '" + device + "' could not be opened (V4L2)");
  } else if (fs::is_directory(path, ec)) {
    kind_ = SourceKind::Folder;
    files_ = list_images(path);
  } else if (fs::is_regular_file(path, ec)) {
    kind_ = SourceKind::VideoFile;
    if (!capture_.open(path) || !capture_.isOpened()) throw SourceError("video file '" + path + "' could not be opened");
  } else if (!fs::exists(path, ec)) {
    throw SourceError("'" + path + "' does not exist (expected a folder of images, a video file or a camera)");
  } else {
    throw SourceError("path '" + path + "' is neither a folder, a video file nor a camera device");
  }
}

std::string FrameSource::current_name() const {
  if (kind_ != SourceKind::Folder || files_.empty()) return path_;
  return files_[(index_ + files_.size() - 1) % files_.size()];
}

bool FrameSource::next(cv::Mat& bgr) {
  if (!read(bgr)) return false;
  if (size_.area() > 0 && bgr.size() != size_) cv::resize(bgr, bgr, size_, 0, 0, cv::INTER_AREA);
  return true;
}

bool read_image_file(const std::string& file, cv::Mat& image, std::string& why) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    why = "cannot open the file";
    return false;
  }
  std::vector<uchar> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) {
    why = "the file is empty";
    return false;
  }
  // A JPEG cut short still decodes (libjpeg fills the missing rows with grey and only warns), so
  // it is recognised by its missing end-of-image marker (FF D9). Inside the entropy-coded data an
  // FF byte is always followed by 00 or a restart marker, so FF D9 near the end is the EOI.
  if (bytes.size() >= 2 && bytes[0] == 0xFF && bytes[1] == 0xD8) {
    const std::size_t from = bytes.size() > 1024 ? bytes.size() - 1024 : 0;
    bool eoi = false;
    for (std::size_t i = bytes.size() - 1; i > from && !eoi; --i) eoi = bytes[i - 1] == 0xFF && bytes[i] == 0xD9;
    if (!eoi) {
      why = "truncated JPEG (no end-of-image marker)";
      return false;
    }
  }
  image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  if (image.empty()) {
    why = "not a readable image (decoding failed)";
    return false;
  }
  return true;
}

bool FrameSource::read(cv::Mat& bgr) {
  if (kind_ == SourceKind::Folder) {
    // A file that cannot be read whole is dropped, counted and named (dropped_files()), and the
    // next one is tried; only a pass over the folder in which every file fails is an error.
    for (std::size_t tries = 0; tries < files_.size(); ++tries) {
      if (index_ >= files_.size()) {
        if (!loop_) {
          error_ = "end of folder";
          return false;
        }
        index_ = 0;
      }
      const std::string& file = files_[index_++];
      std::string why;
      if (read_image_file(file, bgr, why)) {
        if (bgr.channels() == 4) cv::cvtColor(bgr, bgr, cv::COLOR_BGRA2BGR);
        return true;
      }
      ++dropped_;
      last_dropped_ = "'" + file + "': " + why;
    }
    error_ = "no image of folder '" + path_ + "' could be read (last: " + last_dropped_ + ")";
    return false;
  }
  if (!capture_.read(bgr) || bgr.empty()) {
    if (kind_ == SourceKind::VideoFile && loop_) {
      capture_.set(cv::CAP_PROP_POS_FRAMES, 0);
      if (capture_.read(bgr) && !bgr.empty()) return true;
    }
    error_ = kind_ == SourceKind::Camera ? "camera '" + path_ + "' stopped delivering frames" : "end of video";
    return false;
  }
  return true;
}

}  // namespace exabot::image_source
