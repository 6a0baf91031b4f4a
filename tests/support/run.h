// Run the rockclump binary and capture its exit code, stdout and stderr.
#pragma once
#include <fcntl.h>
#include <grp.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <vector>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "support/temp_dir.h"

namespace testshapes {

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// args are passed through the shell: quote them as needed.
inline RunResult run_rockclump(const std::string& args) {
  TempDir dir;
  const std::string out = dir.file("out"), err = dir.file("err");
  const std::string cmd =
      std::string("'") + ROCKCLUMP_EXE + "' " + args + " >'" + out + "' 2>'" + err + "' </dev/null";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// What a run may not do: write files beyond a size (as on a full disk: writes fail with EFBIG),
// or write where only the owner may (run as the unprivileged user `nobody` when the tests run as
// root, who is allowed to write anywhere).
struct RunLimits {
  long long file_size_bytes = -1;  // -1: no limit
  bool unprivileged = false;
  unsigned seconds = 0;  // killed by SIGALRM (exit code 142) after this long; 0: no limit
};

// args are passed to the binary as they are (no shell).
inline RunResult run_rockclump_limited(const std::vector<std::string>& args,
                                       const RunLimits& limits) {
  TempDir dir;
  const std::string out = dir.file("out"), err = dir.file("err");
  const pid_t pid = fork();
  if (pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644),
              e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644),
              in = ::open("/dev/null", O_RDONLY);
    dup2(o, 1), dup2(e, 2), dup2(in, 0);
    if (limits.file_size_bytes >= 0) {
      std::signal(SIGXFSZ, SIG_IGN);  // a failing write, not a killed process
      rlimit r{};
      getrlimit(RLIMIT_FSIZE, &r);
      r.rlim_cur = static_cast<rlim_t>(limits.file_size_bytes);
      setrlimit(RLIMIT_FSIZE, &r);
    }
    if (limits.unprivileged && ::geteuid() == 0) {
      const gid_t nogroup = 65534;
      if (setgroups(1, &nogroup) != 0 || setgid(65534) != 0 || setuid(65534) != 0) _exit(126);
    }
    if (limits.seconds > 0) alarm(limits.seconds);  // (kept across exec)
    std::vector<char*> argv{const_cast<char*>(ROCKCLUMP_EXE)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(ROCKCLUMP_EXE, argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace testshapes
