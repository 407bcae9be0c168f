#include "exabot/executor/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace exabot {

namespace {

std::string errno_text() { return std::strerror(errno); }

// Closes on scope exit unless released.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

void write_file_atomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes) {
  const std::filesystem::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  {
    Fd out{::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)};
    if (out.fd < 0) throw FileWriteError(path, "cannot create " + tmp.filename().string() + ": " + errno_text());
    std::size_t written = 0;
    while (written < bytes.size()) {
      const ssize_t n = ::write(out.fd, bytes.data() + written, bytes.size() - written);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        const std::string why = errno_text();
        ::unlink(tmp.c_str());
        throw FileWriteError(path, "write failed: " + why);
      }
      written += static_cast<std::size_t>(n);
    }
    const bool synced = ::fsync(out.fd) == 0;
    const bool closed = ::close(out.fd) == 0;
    out.fd = -1;
    if (!synced || !closed) {
      const std::string why = errno_text();
      ::unlink(tmp.c_str());
      throw FileWriteError(path, std::string(synced ? "close" : "fsync") + " failed: " + why);
    }
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlink(tmp.c_str());
    throw FileWriteError(path, "rename from " + tmp.filename().string() + " failed: " + why);
  }
  // The rename itself is durable only once the directory entry is on disk.
  const std::filesystem::path dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  Fd d{::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)};
  if (d.fd < 0 || ::fsync(d.fd) != 0) throw FileWriteError(path, "fsync of the directory failed: " + errno_text());
}

void write_file_atomically(const std::filesystem::path& path, std::string_view text) {
  write_file_atomically(path, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

}  // namespace exabot
