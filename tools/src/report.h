// The report of `rockclump run`: OUT/report.html (self-contained: images inline) plus a CSV and
// JSON file for every table and curve in it.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>

#include "clumplib/Library.h"
#include "dem/measured.h"

namespace rockclump_cli {

// Inputs: the run's folder (inspect.json, pictures.json, calibration.json, experiments.json and
// diagnosis.json are read when present), the library, the measured data. Writes report.html.
void write_report(const std::filesystem::path& out, const clumplib::Library& lib,
                  const dem::MeasuredData& measured);

}  // namespace rockclump_cli
