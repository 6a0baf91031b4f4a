// Shared by the rockclump subcommands: error lines and exit codes. No physics, no geometry.
#pragma once
#include <iostream>
#include <string>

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

}  // namespace rockclump_cli
