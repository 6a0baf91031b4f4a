#include "run_folder.h"

#include "cli_common.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <regex>

namespace rockclump_cli {

namespace fs = std::filesystem;

FolderLock::FolderLock(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    reason_ = std::string("cannot open ") + file.string() + ": " + std::strerror(errno);
    return;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    reason_ = errno == EWOULDBLOCK ? "another rockclump run is writing this folder"
                                   : std::string("cannot lock it: ") + std::strerror(errno);
    ::close(fd);
    return;
  }
  fd_ = fd;
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // (closing the descriptor releases the lock)
}

bool hold_output_folder(const std::string& out, const fs::path& lock_file,
                        std::optional<FolderLock>& lock) {
  lock.emplace(lock_file);
  if (!lock->held()) {
    print_error(out, lock->reason(), "wait for the other run to end, or give another -o");
    return false;
  }
  static const std::regex temporary(R"(.+\.tmp\.([0-9]+(\.[0-9]+)?|png))");
  std::error_code ec;
  // (A folder that cannot be read is skipped: what it holds is not this run's to judge.)
  for (auto it =
           fs::recursive_directory_iterator(out, fs::directory_options::skip_permission_denied, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    std::error_code type_ec;
    if (it->symlink_status(type_ec).type() != fs::file_type::regular ||
        !std::regex_match(it->path().filename().string(), temporary))
      continue;
    std::error_code rm_ec;
    fs::remove(it->path(), rm_ec);
  }
  return true;
}

}  // namespace rockclump_cli
