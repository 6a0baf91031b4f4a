// Many experiment runs at once (rockclump sweep and study): orchestration only, the physics is
// dem's.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "clumplib/Library.h"
#include "dem/experiment.h"

namespace rockclump_cli {

struct ExperimentJob {
  std::string experiment;  // fill, repose, ...
  dem::Properties props;
  std::string label;    // for the progress line
  std::string out_dir;  // curves and VTK snapshots (empty: none written)
  dem::ExperimentResult result;
  std::string error;              // empty when it ran
  dem::Params settings{"--set"};  // the experiment's own settings (the tunnel's bed, ...)
  bool done = false;              // result already known (kept from an earlier run): not run
};

// The experiments' names, comma-separated, for a command's help (from dem's registry).
std::string experiment_names_text();

// Whether `name` is an experiment; prints `error: NAME: unknown experiment (one of: ...)` when not.
bool known_experiment_or_report(const std::string& name);

// One experiment's result as JSON: its scalars by name, clumps, simulated and wall seconds.
nlohmann::json result_json(const dem::ExperimentResult& r);

// KEY=VALUE settings (--set) into a parameter dictionary: a value that reads as a number is
// one, else a name. Prints the error and returns false for an item without '='.
bool parse_settings(const std::vector<std::string>& items, dem::Params& out);

// Runs every job not done in parallel (at most `parallel` at once; 0: all cores), each with the
// given reduced size and seeds, printing "[k/n] label" as each ends. A job that fails keeps its
// error; the others go on.
void run_experiment_jobs(std::vector<ExperimentJob>& jobs, const clumplib::Library& lib,
                         int particles, int seeds, int parallel);

}  // namespace rockclump_cli
