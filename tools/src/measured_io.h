// The measured-data file (docs/calibration.md) and the microproperties a properties file
// holds, to and from JSON. Parsing only: the numbers are dem's.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "clumplib/Library.h"
#include "dem/measured.h"
#include "dem/microproperties.h"

namespace rockclump_cli {

// Reads and validates a measured-data file; particles_out (may be null) gets setup.particles
// (0: a full-size lab). Throws dem::DemError with `FILE: /pointer: what` for a bad file.
dem::MeasuredData read_measured(const std::string& path, int* particles_out = nullptr);

// The same from parsed JSON; `path` names the file in messages.
dem::MeasuredData measured_from_json(const nlohmann::json& j, const std::string& path,
                                     int* particles_out = nullptr);

// For calibrate and diagnose: reads both, printing the error line and returning false for a
// bad one; particles gets setup.particles.
bool read_measured_and_library(const std::string& measured_path, const std::string& library_path,
                               dem::MeasuredData& d, int& particles, clumplib::Library& lib);

// The file for measured data made by the virtual lab at `particles` clumps per test.
nlohmann::json measured_json(const dem::MeasuredData& d, int particles);

// A validated properties file as microproperties (ks must equal kn, as the calibration
// assumes). Throws dem::DemError naming the file for one it cannot represent.
dem::Microproperties read_microproperties(const std::string& path);

// Microproperties as a properties file (docs/experiments.md).
nlohmann::json properties_json(const dem::Microproperties& m);

}  // namespace rockclump_cli
