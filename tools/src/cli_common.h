// Shared by the rockclump subcommands: error lines and exit codes. No physics, no geometry.
#pragma once
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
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

// A word for /bin/sh whatever it holds: single quotes, each ' inside closed, escaped and reopened
// (a folder named "O'Brien's scans" broke every plot and picture of the report).
inline std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Whether a file can be created in `folder` (a scratch file made and removed there); when not,
// prints `error: SUBJECT: WHAT: REASON (HINT)` and returns false.
inline bool folder_takes_files(const std::filesystem::path& folder, const std::string& subject,
                               const std::string& what, const std::string& hint) {
  const std::string probe =
      (folder / (".rockclump-write-check." + std::to_string(::getpid()))).string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) {
    print_error(subject, what + ": " + std::strerror(errno), hint);
    return false;
  }
  ::close(fd);
  ::unlink(probe.c_str());
  return true;
}

// Checked before the work that fills them, so that hours of runs do not end in "cannot be
// written": an output folder is made (with its parents) and written to; an output file's folder
// must exist and take a file. Each prints its one error line and returns false when not.
inline bool output_folder_ready(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    print_error(dir, "cannot create the output folder: " + ec.message(), "check permissions");
    return false;
  }
  return folder_takes_files(dir, dir, "cannot write in the output folder", "check permissions");
}
inline bool output_file_ready(const std::string& file) {
  std::filesystem::path folder = std::filesystem::path(file).parent_path();
  if (folder.empty()) folder = ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    print_error(file, "cannot be written: its folder " + folder.string() + " does not exist",
                "create it first");
    return false;
  }
  return folder_takes_files(folder, file, "cannot be written", "check the folder's permissions");
}

// Runs gnuplot on `script` inside `folder` (whose files the script names alone, so that no path
// of the user's, which may hold a quote, is inside a gnuplot string); `stderr_to` is the shell's
// redirection of its messages (e.g. "2>>gnuplot.log"). True when gnuplot succeeded.
inline bool run_gnuplot(const std::filesystem::path& folder, const std::string& script,
                        const std::string& stderr_to) {
  const std::string cmd = "cd " + shell_quoted(folder.string()) + " && gnuplot " +
                          shell_quoted(script) + " " + stderr_to;
  return std::system(cmd.c_str()) == 0;
}

// A particle density a library file can hold (clumplib's range); prints the error line when not.
inline bool particle_density_ok(double rho_kg_m3) {
  if (clumplib::particle_density_in_range(rho_kg_m3)) return true;
  print_error("--density", "must be " + std::string(clumplib::kParticleDensityRange),
              "check the unit; rock is about 2600");
  return false;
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
