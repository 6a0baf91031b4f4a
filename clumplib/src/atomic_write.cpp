#include "clumplib/atomic_write.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace clumplib {
namespace {

[[noreturn]] void fail(const std::string& path, int err) {
  const char* hint = err == ENOSPC || err == EFBIG || err == EDQUOT
                         ? "is the disk full? earlier outputs are intact"
                     : err == ENOENT ? "does the folder exist?"
                                     : "check the folder's permissions";
  throw WriteError(path, std::strerror(err), hint);
}

}  // namespace

void atomic_write(const std::string& path, const std::string& bytes) {
  // Unique per process and call, so threads writing the same path do not share a temporary.
  static std::atomic<unsigned long> calls{0};
  const std::string tmp =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(calls++);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, errno);
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;
      ::close(fd);
      std::remove(tmp.c_str());
      fail(path, err);
    }
    done += static_cast<size_t>(n);
  }
  // fsync before rename: after a crash the file is either the old one or the whole new one.
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    std::remove(tmp.c_str());
    fail(path, err);
  }
  if (::close(fd) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    fail(path, err);
  }
}

}  // namespace clumplib
