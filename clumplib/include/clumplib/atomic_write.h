// Write a whole file or nothing: a temporary file beside the target, flushed, then renamed.
// An interrupted or failed write never leaves a partial file at path, and an existing file at
// path stays intact until the new one is complete.
#pragma once
#include <string>

namespace clumplib {

// Inputs: path, the bytes. Throws std::runtime_error naming the path and the reason (no such
// folder, permission, disk full) when the file could not be written.
void atomic_write(const std::string& path, const std::string& bytes);

}  // namespace clumplib
