#include "json_params.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "clumplib/is_special_file.h"
#include "dem/dem_error.h"

namespace rockclump_cli {
namespace {

dem::ParamValue to_value(const nlohmann::json& j, const std::string& where) {
  dem::ParamValue v;
  v.where = where;
  if (j.is_boolean()) {
    v.value = j.get<bool>();
  } else if (j.is_number()) {
    v.value = j.get<double>();
  } else if (j.is_string()) {
    v.value = j.get<std::string>();
  } else if (j.is_array()) {
    dem::ParamValue::List list;
    for (size_t i = 0; i < j.size(); ++i)
      list.push_back(to_value(j[i], where + "/" + std::to_string(i)));
    v.value = std::move(list);
  } else if (j.is_object()) {
    v.value = std::make_shared<dem::Params>(json_to_params(j, where));
  } else {
    throw dem::DemError(where + ": null is not a value here",
                        "give a number, string, list or object");
  }
  return v;
}

}  // namespace

namespace {
// Values are named by JSON pointer after the file: "FILE: /contact/kn_N_m".
dem::Params object_params(const nlohmann::json& j, const std::string& where,
                          const std::string& child_prefix) {
  if (!j.is_object()) throw dem::DemError(where + ": must be a JSON object", "{ ... }");
  dem::Params p(where);
  for (auto it = j.begin(); it != j.end(); ++it)
    p.set(it.key(), to_value(it.value(), child_prefix + it.key()));
  return p;
}
}  // namespace

dem::Params json_to_params(const nlohmann::json& j, const std::string& where) {
  // The root is named by the file alone; a nested object by its pointer.
  const bool root = where.find(": /") == std::string::npos;
  return object_params(j, where, root ? where + ": /" : where + "/");
}

nlohmann::json read_json_file(const std::string& path) {
  if (clumplib::is_special_file(path))
    throw dem::DemError(path + ": is not a regular file (a device, a pipe or a socket)",
                        "give a JSON file saved on disk");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw dem::DemError(path + ": cannot be opened", "check the path");
  std::ostringstream s;
  s << in.rdbuf();
  try {
    return nlohmann::json::parse(s.str());
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    std::string what = e.what();
    const size_t cut = what.find("] ");
    if (cut != std::string::npos) what = what.substr(cut + 2);
    throw dem::DemError(path + ": not valid JSON: " + what, "NaN, Inf and comments are not JSON");
  }
}

nlohmann::json json_vec(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }
nlohmann::json json_mat(const Eigen::Matrix3d& m) {
  return {{m(0, 0), m(0, 1), m(0, 2)}, {m(1, 0), m(1, 1), m(1, 2)}, {m(2, 0), m(2, 1), m(2, 2)}};
}

uint64_t fingerprint(const std::string& bytes, uint64_t h) {
  for (const unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

uint64_t file_fingerprint(const std::string& path) {
  // In chunks, so a large scan is not held in memory; an unreadable file, or one that is not a
  // regular file (a pipe would block, a device never end), reads as empty.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return fingerprint("");
  std::ifstream in(path, std::ios::binary);
  uint64_t h = fingerprint("");
  std::string chunk(1 << 16, '\0');
  while (in.read(&chunk[0], static_cast<std::streamsize>(chunk.size())) || in.gcount() > 0)
    h = fingerprint(chunk.substr(0, static_cast<size_t>(in.gcount())), h);
  return h;
}

std::string hex_digits(uint64_t v) {
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

}  // namespace rockclump_cli
