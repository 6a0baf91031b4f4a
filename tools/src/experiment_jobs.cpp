#include "experiment_jobs.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>

#include "cli_common.h"
#include "dem/dem_error.h"

namespace rockclump_cli {

std::string experiment_names_text() {
  std::string names;
  for (const auto& n : dem::experiment_names()) names += (names.empty() ? "" : ", ") + n;
  return names;
}

bool known_experiment_or_report(const std::string& name) {
  const auto names = dem::experiment_names();
  if (std::find(names.begin(), names.end(), name) != names.end()) return true;
  print_error(name, "unknown experiment", "one of: " + experiment_names_text());
  return false;
}

nlohmann::json result_json(const dem::ExperimentResult& r) {
  nlohmann::json j;
  j["experiment"] = r.experiment;
  for (const auto& [k, v] : r.scalars) j[k] = v;
  j["clumps"] = r.clumps;
  j["simulated_seconds"] = r.simulated_s;
  j["wall_seconds"] = r.wall_s;
  j["sphere_steps"] = r.sphere_steps;
  return j;
}

void run_experiment_jobs(std::vector<ExperimentJob>& jobs, const clumplib::Library& lib,
                         int particles, int seeds, int parallel) {
  std::unique_ptr<tbb::global_control> limit;
  if (parallel > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  parallel);
  std::mutex io;
  size_t done = 0;
  tbb::parallel_for(size_t(0), jobs.size(), [&](size_t i) {
    if (jobs[i].done) return;
    dem::ExperimentOptions o;
    o.particles = particles;
    o.seeds = seeds;
    o.out_dir = jobs[i].out_dir;
    o.settings = jobs[i].settings;
    try {
      jobs[i].result = dem::run_experiment(jobs[i].experiment, lib, jobs[i].props, o);
    } catch (const dem::DemError& e) {
      // (With its hint: a job's error is printed after the others have run, and alone.)
      jobs[i].error = e.hint().empty() ? e.what() : std::string(e.what()) + " (" + e.hint() + ")";
    }
    std::lock_guard<std::mutex> lock(io);
    std::fprintf(stderr, "[%zu/%zu] %s\n", ++done, jobs.size(), jobs[i].label.c_str());
  });
}

// KEY=VALUE settings into a parameter dictionary: a value that reads as a number is one, else
// a name. Prints the error and returns false for one without '='.
bool parse_settings(const std::vector<std::string>& items, dem::Params& out) {
  for (const std::string& item : items) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      print_error("--set " + item, "expected KEY=VALUE", "e.g. --set bed=layered");
      return false;
    }
    dem::ParamValue v;
    v.where = "--set " + item;
    const std::string value = item.substr(eq + 1);
    char* end = nullptr;
    const double x = std::strtod(value.c_str(), &end);
    if (!value.empty() && end == value.c_str() + value.size())
      v.value = x;
    else
      v.value = value;
    out.set(item.substr(0, eq), v);
  }
  return true;
}

}  // namespace rockclump_cli
