// libFuzzer target over the JSON readers: the first byte picks the reader (clump library,
// scenario, properties, measured data), the rest is the file. Any input must end in a value or
// the reader's own error: never a crash, a hang, a huge allocation or another exception.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "clumplib/library_io.h"
#include "dem/dem_error.h"
#include "dem/properties.h"
#include "dem/scenario.h"
#include "json_params.h"
#include "measured_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const int reader = data[0] % 4;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    if (reader == 0) {
      (void)clumplib::library_from_json(text, "fuzz.json");
      return 0;
    }
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception&) {
      return 0;  // read_json_file turns these into its not-valid-JSON line
    }
    if (reader == 1) {
      (void)dem::build_scenario(rockclump_cli::json_to_params(j, "fuzz.json"));
    } else if (reader == 2) {
      (void)dem::read_properties(rockclump_cli::json_to_params(j, "fuzz.json"));
    } else {
      (void)rockclump_cli::measured_from_json(j, "fuzz.json");
    }
  } catch (const clumplib::LibraryError&) {
  } catch (const dem::DemError&) {
  }
  return 0;
}
