// Whole-file writes that a crash never leaves half done: the bytes go to a temporary file
// beside the target (unique per process), are fsync'ed, renamed over the target, and the
// directory is fsync'ed. Every result file the tools write (JSON, CSV, SVG) and the map store
// use this one function.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace exabot {

// Names the file and the reason ("cannot create: No such file or directory").
class FileWriteError : public std::runtime_error {
 public:
  FileWriteError(std::filesystem::path path, const std::string& reason)
      : std::runtime_error(describe(path, reason)), path_(std::move(path)), reason_(reason) {}
  const std::filesystem::path& path() const { return path_; }
  const std::string& reason() const { return reason_; }

 private:
  // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on "'" + string + ...
  static std::string describe(const std::filesystem::path& path, const std::string& reason) {
    std::string s = "'";
    s.append(path.string()).append("': ").append(reason);
    return s;
  }
  std::filesystem::path path_;
  std::string reason_;
};

// Throws FileWriteError; on failure the target keeps its old content and no temporary file
// is left behind.
void write_file_atomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);
void write_file_atomically(const std::filesystem::path& path, std::string_view text);

}  // namespace exabot
