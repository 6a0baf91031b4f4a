// What a reader refuses before opening: a device or a pipe, not a regular file or nothing.
#include "clumplib/is_special_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

TEST(IsSpecialFile, ADeviceAndAPipeAreSpecialAFileAndNothingAreNot) {
  const fs::path dir = fs::temp_directory_path() / ("rc_special_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "plain.json", pipe = dir / "pipe", none = dir / "none";
  std::ofstream(file) << "{}";
  ASSERT_EQ(::mkfifo(pipe.c_str(), 0600), 0);
  EXPECT_FALSE(clumplib::is_special_file(file.string()));
  EXPECT_FALSE(clumplib::is_special_file(none.string()));
  EXPECT_TRUE(clumplib::is_special_file(pipe.string()));
  EXPECT_TRUE(clumplib::is_special_file("/dev/null"));
  fs::remove_all(dir);
}
