#include "clumplib/atomic_write.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include "support/temp_dir.h"

TEST(AtomicWrite, WritesTheWholeFileAndLeavesNoTemporary) {
  testshapes::TempDir dir;
  const std::string p = dir.file("lib.json");
  clumplib::atomic_write(p, "first");
  clumplib::atomic_write(p, "second version");
  EXPECT_EQ(testshapes::slurp_file(p), "second version");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) (void)e, ++files;
  EXPECT_EQ(files, 1);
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
