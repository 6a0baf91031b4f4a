// Finished work kept on disk so that a killed run loses only what was in flight: lab runs (the
// calibration's and the diagnosis's) and experiment results, one file per run in a folder,
// named by a fingerprint of every input of the run and holding that input's description, which
// is compared on reading. The runs are deterministic in their inputs, so a kept result equals a
// new run. Files are written atomically; a file that does not read back is ignored (the run is
// made again). Orchestration only.
#pragma once
#include <filesystem>
#include <string>

#include "dem/experiment.h"
#include "dem/virtual_lab.h"

namespace rockclump_cli {

// Inputs: lab options to fill, the folder, `context` (what else the runs depend on: the library
// file's fingerprint). Sets o.recall and o.remember to read and write that folder.
void keep_lab_runs(dem::LabOptions& o, const std::filesystem::path& dir,
                   const std::string& context);

// An experiment result under `key` (every input of the run, as text): recall fills `out` and
// returns true when the folder holds it; remember writes it (throws clumplib::WriteError).
bool recall_experiment(const std::filesystem::path& dir, const std::string& key,
                       dem::ExperimentResult& out);
void remember_experiment(const std::filesystem::path& dir, const std::string& key,
                         const dem::ExperimentResult& r);

}  // namespace rockclump_cli
