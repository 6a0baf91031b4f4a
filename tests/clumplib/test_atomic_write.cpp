#include "clumplib/atomic_write.h"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <thread>
#include <vector>

#include "support/temp_dir.h"

namespace {

int files_in(const std::filesystem::path& dir) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) (void)e, ++n;
  return n;
}

}  // namespace

TEST(AtomicWrite, WritesTheWholeFileAndLeavesNoTemporary) {
  testshapes::TempDir dir;
  const std::string p = dir.file("lib.json");
  clumplib::atomic_write(p, "first");
  clumplib::atomic_write(p, "second version");
  EXPECT_EQ(testshapes::slurp_file(p), "second version");
  EXPECT_EQ(files_in(dir.path()), 1);
}

TEST(AtomicWrite, FailureNamesThePathAndKeepsTheOldFile) {
  testshapes::TempDir dir;
  EXPECT_THROW(clumplib::atomic_write(dir.file("no/such/folder/x.json"), "x"), std::runtime_error);
  const std::string p = dir.file("keep.json");
  clumplib::atomic_write(p, "old");
  std::filesystem::permissions(
      dir.path(), std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  if (::geteuid() != 0) {  // root ignores permissions
    EXPECT_THROW(clumplib::atomic_write(p, "new"), std::runtime_error);
    EXPECT_EQ(testshapes::slurp_file(p), "old");
  }
  std::filesystem::permissions(dir.path(), std::filesystem::perms::owner_all);
}

// A disk that fills up mid-write (a file-size limit makes write() fail with EFBIG, as ENOSPC
// would on a full disk): the error names the file and the reason, the old file is whole and
// no temporary is left behind.
TEST(AtomicWrite, AFullDiskFailsWithTheFileAndReasonAndKeepsTheOldFileWhole) {
  testshapes::TempDir dir;
  const std::string p = dir.file("library.json");
  clumplib::atomic_write(p, "old and complete");
  rlimit before{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &before), 0);
  auto* old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = before;
  small.rlim_cur = 4096;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message, hint;
  try {
    clumplib::atomic_write(p, std::string(100000, 'x'));
  } catch (const clumplib::WriteError& e) {
    message = e.what();
    hint = e.hint();
  }
  setrlimit(RLIMIT_FSIZE, &before);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(message, p + ": cannot be written: File too large");
  EXPECT_NE(hint.find("disk full"), std::string::npos) << hint;
  EXPECT_EQ(testshapes::slurp_file(p), "old and complete");
  EXPECT_EQ(files_in(dir.path()), 1);
}

TEST(AtomicWrite, ThreadsWritingTheSamePathAllSucceedAndLeaveOneWholeFile) {
  testshapes::TempDir dir;
  const std::string p = dir.file("kept.json"), bytes(50000, 'k');
  std::vector<std::thread> threads;
  std::atomic<int> failed{0};
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&] {
      try {
        clumplib::atomic_write(p, bytes);
      } catch (const clumplib::WriteError&) {
        ++failed;
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(testshapes::slurp_file(p), bytes);
  EXPECT_EQ(files_in(dir.path()), 1);
}
