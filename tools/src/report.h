// The report of `rockclump run`: OUT/report.html (self-contained: images inline) plus a CSV and
// JSON file for every table and curve in it.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>

#include "clumplib/Library.h"

namespace rockclump_cli {

void write_report(const std::filesystem::path& out, const clumplib::Library& lib,
                  const nlohmann::json& inspect);

}  // namespace rockclump_cli
