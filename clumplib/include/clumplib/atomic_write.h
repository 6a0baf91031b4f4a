// Write a whole file or nothing: a temporary file beside the target, flushed, then renamed.
// An interrupted or failed write never leaves a partial file at path, and an existing file at
// path stays intact until the new one is complete.
#pragma once
#include <stdexcept>
#include <string>

namespace clumplib {

// A file that could not be written: what() is "PATH: cannot be written: REASON", hint() what to
// check (the disk, the folder's permissions).
class WriteError : public std::runtime_error {
 public:
  WriteError(const std::string& path, const std::string& reason, const std::string& hint)
      : std::runtime_error(path + ": cannot be written: " + reason), path_(path), hint_(hint) {}
  const std::string& path() const { return path_; }
  const std::string& hint() const { return hint_; }

 private:
  std::string path_, hint_;
};

// Inputs: path, the bytes. Throws WriteError naming the path and the reason (no such folder,
// permission, disk full) when the file could not be written; no temporary file is left behind.
void atomic_write(const std::string& path, const std::string& bytes);

}  // namespace clumplib
