// write_file_atomically: content lands whole, replaces the old file, leaves no temporary file,
// and a failure names the file and keeps the old content.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "exabot/executor/atomic_file.hpp"

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch() {
  fs::path d = fs::temp_directory_path() / ("exabot_atomic_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(AtomicFile, GivenNewAndExistingFile_WhenWritten_ThenContentReplacedAndNoTemporaryLeft) {
  const fs::path dir = scratch();
  const fs::path f = dir / "result.json";
  exabot::write_file_atomically(f, std::string_view("{\"a\": 1}\n"));
  EXPECT_EQ(slurp(f), "{\"a\": 1}\n");
  const std::string big(3 * 1024 * 1024 + 7, 'x');
  exabot::write_file_atomically(f, big);
  EXPECT_EQ(slurp(f), big);
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1) << "a temporary file was left beside the result";
  fs::remove_all(dir);
}

TEST(AtomicFile, GivenMissingDirectory_WhenWritten_ThenErrorNamesTheFile) {
  const fs::path f = "/proc/no_such_dir/result.json";
  try {
    exabot::write_file_atomically(f, std::string_view("x"));
    FAIL() << "no error for " << f;
  } catch (const exabot::FileWriteError& e) {
    EXPECT_EQ(e.path(), f);
    EXPECT_NE(std::string(e.what()).find("/proc/no_such_dir/result.json"), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find("cannot create"), std::string::npos) << e.reason();
  }
}

TEST(AtomicFile, GivenTargetIsADirectory_WhenWritten_ThenOldContentStaysAndNoTemporaryLeft) {
  const fs::path dir = scratch();
  fs::create_directories(dir / "taken" / "inner");
  EXPECT_THROW(exabot::write_file_atomically(dir / "taken", std::string_view("x")), exabot::FileWriteError);
  EXPECT_TRUE(fs::is_directory(dir / "taken" / "inner"));
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1) << "the temporary file of the failed rename was left";
  fs::remove_all(dir);
}

}  // namespace
