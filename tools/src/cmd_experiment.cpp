// rockclump experiment NAME --library LIB --props PROPS [--particles N] [--seeds K]
//   [--first-seed S] [--json] [-o DIR]: one of the study's lab tests on the built-in solver
//   (docs/experiments.md).
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "clumplib/atomic_write.h"
#include "clumplib/library_io.h"
#include "commands.h"
#include "dem/dem_error.h"
#include "dem/experiment.h"
#include "experiment_jobs.h"
#include "json_params.h"
#include "library_builder.h"

namespace rockclump_cli {

// Reads and validates a properties file; prints the error and returns false when it is bad.
bool load_properties(const std::string& file, dem::Properties& out) {
  try {
    out = dem::read_properties(json_to_params(read_json_file(file), file));
    return true;
  } catch (const dem::DemError& e) {
    print_located_error(e.what(), e.hint());
    return false;
  }
}

Runner add_experiment(CLI::App& app) {
  struct Args {
    std::string name, library, props, out;
    int particles = 0, seeds = 1;
    int64_t first_seed = 1;
    bool json = false;
    std::vector<std::string> settings;
  };
  auto a = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand("experiment", "Run one of the study's lab tests");
  c->add_option("name", a->name, experiment_names_text())->required();
  c->add_option("--library", a->library, "clump library (rockclump library build)")->required();
  c->add_option("--props", a->props, "properties file (docs/experiments.md)")->required();
  c->add_option("--particles", a->particles, "about this many clumps (default: full size)");
  c->add_option("--seeds", a->seeds, "repeats with different insertion seeds (default 1)");
  c->add_option("--first-seed", a->first_seed,
                "the first insertion seed: --seeds K runs S, S + 1, ..., S + K - 1 (default 1), "
                "so that more seeds can be added later or run side by side");
  c->add_option("--set", a->settings,
                "an experiment's own setting KEY=VALUE, e.g. tunnel: bed=layered method=tube "
                "axis=horizontal diameter_mm=15 (docs/experiments.md)");
  c->add_flag("--json", a->json, "print the result as JSON");
  c->add_option("-o,--out", a->out, "folder for curves (CSV), VTK snapshots and the result");
  return [a]() -> int {
    if (!known_experiment_or_report(a->name)) return kExitBadInput;
    dem::Properties props;
    if (!load_properties(a->props, props)) return kExitBadInput;
    clumplib::Library lib;
    if (!read_library_or_report(a->library, lib)) return kExitBadInput;
    if (a->particles < 0)
      return print_error("--particles", "must not be negative", "e.g. 200"), kExitBadInput;
    if (a->seeds < 1) return print_error("--seeds", "must be at least 1", ""), kExitBadInput;
    if (a->first_seed < 1)
      return print_error("--first-seed", "must be at least 1", "e.g. 3"), kExitBadInput;
    dem::ExperimentOptions o;
    o.particles = a->particles;
    o.seeds = a->seeds;
    o.seed = static_cast<uint64_t>(a->first_seed);
    o.out_dir = a->out;
    if (!parse_settings(a->settings, o.settings)) return kExitBadInput;
    try {
      dem::check_experiment_settings(a->name, o.settings);
    } catch (const dem::DemError& e) {
      return print_located_error(e.what(), e.hint()), kExitBadInput;
    }
    if (!a->out.empty() && !output_folder_ready(a->out)) return kExitBadInput;
    o.progress = [](const std::string& what) { std::fprintf(stderr, "%s\n", what.c_str()); };
    dem::ExperimentResult r;
    try {
      r = dem::run_experiment(a->name, lib, props, o);
    } catch (const dem::DemError& e) {
      // A contact too soft for the load is the properties' fault; the rest, the run's.
      print_error(e.source() == dem::DemError::Source::contact_law ? a->props : a->library,
                  e.what(), e.hint());
      return kExitBadInput;
    }
    const nlohmann::json j = result_json(r);
    if (!a->out.empty())
      clumplib::atomic_write(a->out + "/" + a->name + "_result.json", j.dump(1) + "\n");
    if (a->json) {
      std::cout << j.dump() << "\n";
    } else {
      std::printf("%s (%d clumps, %.2f s simulated in %.1f s)\n", a->name.c_str(), r.clumps,
                  r.simulated_s, r.wall_s);
      for (const auto& [k, v] : r.scalars) std::printf("  %-32s %g\n", k.c_str(), v);
    }
    return kExitOk;
  };
}

}  // namespace rockclump_cli
