// Whether a path names a device, a pipe or a socket: something a reader must refuse before it
// opens it, as a pipe blocks the read and a device (/dev/zero) never ends it.
#pragma once
#include <string>

namespace clumplib {

// Inputs: path. Output: true when something is there and it is not a regular file (false for
// a regular file, for nothing there, and where its kind cannot be told).
bool is_special_file(const std::string& path);

}  // namespace clumplib
