#include "clumplib/is_special_file.h"

#include <filesystem>

namespace clumplib {

bool is_special_file(const std::string& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec);
}

}  // namespace clumplib
