// Shared by the rockclump subcommands: error lines and exit codes. No physics, no geometry.
#pragma once
#include <iostream>
#include <string>

#include "clumplib/library_io.h"

namespace rockclump_cli {

// Exit codes: 0 all inputs fine; 1 some inputs of a batch failed, the rest was written;
// 2 an input could not be used at all.
constexpr int kExitOk = 0;
constexpr int kExitPartial = 1;
constexpr int kExitBadInput = 2;

// The one format for bad input: `error: FILE: what is wrong (hint)`.
inline void print_error(const std::string& file, const std::string& what, const std::string& hint) {
  std::cerr << "error: " << file << ": " << what;
  if (!hint.empty()) std::cerr << " (" << hint << ")";
  std::cerr << "\n";
}

// The same for a message that already begins with its file (`FILE: /key: what`), as the JSON
// reader's and the parameter dictionaries' do.
inline void print_located_error(const std::string& what, const std::string& hint) {
  std::cerr << "error: " << what;
  if (!hint.empty()) std::cerr << " (" << hint << ")";
  std::cerr << "\n";
}

// Reads a library file; prints its one error line and returns false when it cannot be used.
inline bool read_library_or_report(const std::string& file, clumplib::Library& out) {
  try {
    out = clumplib::read_library(file);
    return true;
  } catch (const clumplib::LibraryError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return false;
  }
}

}  // namespace rockclump_cli
