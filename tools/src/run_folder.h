// The output folder of `rockclump run` or `simulate`, held by one run at a time. A run killed in
// the middle of a write leaves that write's temporary file behind (atomic_write's PATH.tmp.PID.N,
// save_mesh's PATH.tmp.PID, POV-Ray's STEM.tmp.png); the next run on the folder, holding it
// alone, takes them away, so a resumed run ends with exactly the files of an uninterrupted one.
// Orchestration only.
#pragma once
#include <filesystem>
#include <optional>
#include <string>

namespace rockclump_cli {

// An exclusive advisory lock (flock) on a file in the folder, held for the object's lifetime.
// The kernel drops it when the process ends, however it ends, so a killed run never leaves the
// folder locked.
class FolderLock {
 public:
  // Inputs: the lock file (its folder exists; it is made if missing). held() is false when
  // another process holds it, or it cannot be opened (reason() says which).
  explicit FolderLock(const std::filesystem::path& lock_file);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  bool held() const { return fd_ >= 0; }
  const std::string& reason() const { return reason_; }

 private:
  int fd_ = -1;
  std::string reason_;
};

// Inputs: the output folder as the user gave it, and its lock file. Holds the folder (`lock`
// made from lock_file), then removes, anywhere under it, the regular files named as a
// temporary of an interrupted write (NAME.tmp.DIGITS, NAME.tmp.DIGITS.DIGITS, NAME.tmp.png) and
// nothing else. Returns false, having printed the one error line, when the folder is held by
// another run or cannot be locked.
bool hold_output_folder(const std::string& out, const std::filesystem::path& lock_file,
                        std::optional<FolderLock>& lock);

}  // namespace rockclump_cli
