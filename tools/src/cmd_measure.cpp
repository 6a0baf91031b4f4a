// rockclump measure --library LIB --props PROPS [--particles N] [--seeds K] [--seed S]
//   [--noise-pct X] [--noise-seed S] [--responses K1,K2,...] [--jobs J] -o MEASURED.json:
// the virtual lab writes a measured-data file with a known truth (docs/calibration.md).
#include <cstdio>
#include <memory>

#include "cli_common.h"
#include "clumplib/atomic_write.h"
#include "commands.h"
#include "dem/dem_error.h"
#include "dem/virtual_lab.h"
#include "library_builder.h"
#include "measured_io.h"

namespace rockclump_cli {

// The responses measure writes by default: everything but the hopper (the costliest test).
std::vector<std::string> default_responses() {
  std::vector<std::string> k;
  for (const auto& r : dem::measurable_responses())
    if (r.rfind("hopper.", 0) != 0 && r != "roll-off.rolled_fraction") k.push_back(r);
  return k;
}

Runner add_measure(CLI::App& app) {
  struct Args {
    std::string library, props, out;
    int particles = 60, seeds = 3, jobs = 2;
    uint64_t seed = 1001, noise_seed = 1;
    double noise_pct = 0;
    std::vector<std::string> responses;
  };
  auto a = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand("measure", "Virtual lab: measured data with a known truth");
  c->add_option("--library", a->library, "clump library")->required();
  c->add_option("--props", a->props, "the true properties (docs/experiments.md)")->required();
  c->add_option("--particles", a->particles, "clumps per test (default 60; 0: full size)");
  c->add_option("--seeds", a->seeds, "repeats per test (default 3)");
  c->add_option("--seed", a->seed, "first insertion seed (default 1001, apart from calibrate's)")
      ->check(seed_range());
  c->add_option("--noise-pct", a->noise_pct, "measurement noise, % of each value (default 0)");
  c->add_option("--noise-seed", a->noise_seed, "seed of the noise (default 1)")
      ->check(seed_range());
  c->add_option("--responses", a->responses, "experiment.quantity keys (default: all but hopper)")
      ->delimiter(',');
  c->add_option("--jobs", a->jobs, "tests run side by side (default 2)");
  c->add_option("-o,--out", a->out, "measured-data file to write")->required();
  return [a]() -> int {
    dem::Microproperties m;
    try {
      m = read_microproperties(a->props);
    } catch (const dem::DemError& e) {
      print_located_error(e.what(), e.hint());
      return kExitBadInput;
    }
    clumplib::Library lib;
    if (!read_library_or_report(a->library, lib)) return kExitBadInput;
    if (a->particles < 0) return print_error("--particles", "must not be negative", ""), 2;
    if (a->seeds < 1) return print_error("--seeds", "must be at least 1", ""), kExitBadInput;
    if (a->jobs < 1) return print_error("--jobs", "must be at least 1", ""), kExitBadInput;
    dem::LabOptions o;
    o.particles = a->particles;
    o.seeds = a->seeds;
    o.seed = a->seed;
    o.jobs = a->jobs;
    o.progress = [](const std::string& s) { std::fprintf(stderr, "%s\n", s.c_str()); };
    const std::vector<std::string> keys = a->responses.empty() ? default_responses() : a->responses;
    if (!output_file_ready(a->out)) return kExitBadInput;
    try {
      const dem::MeasuredData d = dem::measure(lib, m, keys, o, a->noise_pct, a->noise_seed);
      clumplib::atomic_write(a->out, measured_json(d, a->particles).dump(1) + "\n");
      for (const auto& r : d.responses)
        std::printf("  %-44s %12.5g +- %.3g\n", r.key().c_str(), r.value, r.uncertainty);
    } catch (const dem::DemError& e) {
      print_error(a->props, e.what(), e.hint());
      return kExitBadInput;
    }
    return kExitOk;
  };
}

}  // namespace rockclump_cli
