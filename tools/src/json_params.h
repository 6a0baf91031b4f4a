// JSON to dem::Params: every value remembers where it came from ("FILE: /contact/kn_N_m").
#pragma once
#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>

#include "dem/params.h"

namespace rockclump_cli {

// Throws dem::DemError naming the place for a value that is not a number, string, boolean,
// list or object (null).
dem::Params json_to_params(const nlohmann::json& j, const std::string& where);

// Reads a JSON file; throws dem::DemError with `FILE: line L, column C: ...` for invalid JSON.
nlohmann::json read_json_file(const std::string& path);

// Eigen values as JSON lists: [x, y, z] and [[row], [row], [row]].
nlohmann::json json_vec(const Eigen::Vector3d& v);
nlohmann::json json_mat(const Eigen::Matrix3d& m);

// FNV-1a of a file's bytes (0 if unreadable), and of a string (h continues a fingerprint).
uint64_t file_fingerprint(const std::string& path);
uint64_t fingerprint(const std::string& bytes, uint64_t h = 1469598103934665603ull);
// 16 hex digits.
std::string hex_digits(uint64_t v);

}  // namespace rockclump_cli
