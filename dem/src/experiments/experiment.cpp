#include "dem/experiment.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "clumplib/atomic_write.h"
#include "dem/dem_error.h"
#include "lab.h"

namespace dem {

namespace {

using Fn = ExperimentResult (*)(const clumplib::Library&, const Properties&,
                                const ExperimentOptions&, uint64_t);
// Reads an experiment's settings (marking them used), throwing DemError for a bad one.
using Check = void (*)(const Params&);

struct Entry {
  std::string name;
  Fn run;
  Check check;  // null: the experiment takes no settings
};

const std::vector<Entry>& registry() {
  static const std::vector<Entry> table = {
      {"fill", lab::fill, nullptr},
      {"repose", lab::repose, nullptr},
      {"compression", lab::compression, lab::check_compression_settings},
      {"wall-friction", lab::wall_friction, nullptr},
      {"hopper", lab::hopper, nullptr},
      {"roll-off", lab::roll_off, nullptr},
      {"platen", lab::platen, nullptr},
      {"tunnel", lab::tunnel, lab::check_tunnel_settings}};
  return table;
}

void write_curve(const std::string& dir, const std::string& experiment, const Curve& c) {
  std::ostringstream s;
  for (size_t i = 0; i < c.columns.size(); ++i) s << (i ? "," : "") << c.columns[i];
  s << "\n";
  for (const auto& row : c.rows) {
    for (size_t i = 0; i < row.size(); ++i) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.9g", row[i]);
      s << (i ? "," : "") << buf;
    }
    s << "\n";
  }
  clumplib::atomic_write(
      (std::filesystem::path(dir) / (experiment + "_" + c.name + ".csv")).string(), s.str());
}

}  // namespace

double ExperimentResult::scalar(const std::string& name) const {
  for (const auto& [k, v] : scalars)
    if (k == name) return v;
  throw DemError("experiment " + experiment + " has no result '" + name + "'", "");
}

std::vector<std::string> experiment_names() {
  std::vector<std::string> n;
  for (const Entry& e : registry()) n.push_back(e.name);
  return n;
}

static const Entry& find(const std::string& name) {
  std::string names;
  for (const Entry& e : registry()) {
    if (e.name == name) return e;
    names += (names.empty() ? "" : ", ") + e.name;
  }
  throw DemError("unknown experiment '" + name + "'", "one of: " + names);
}

void check_experiment_settings(const std::string& name, const Params& settings) {
  const Entry& e = find(name);
  if (e.check) e.check(settings);
  settings.reject_unused("docs/experiments.md");
}

ExperimentResult run_experiment(const std::string& name, const clumplib::Library& lib,
                                const Properties& props, const ExperimentOptions& o) {
  const Fn fn = find(name).run;
  // Settings are checked before anything runs, so a misspelt one costs no simulation.
  check_experiment_settings(name, o.settings);
  if (lib.templates.empty()) throw DemError("the library has no templates", "build one first");
  if (o.seeds < 1) throw DemError("seeds must be at least 1", "");
  if (o.particles < 0) throw DemError("particles must not be negative", "");
  if (!o.out_dir.empty()) std::filesystem::create_directories(o.out_dir);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<ExperimentResult> runs;
  for (int k = 0; k < o.seeds; ++k) {
    if (o.progress) o.progress(name + ": seed " + std::to_string(o.seed + k));
    runs.push_back(fn(lib, props, o, o.seed + k));
  }
  ExperimentResult r = runs[0];
  r.experiment = name;
  r.simulated_s = r.sphere_steps = 0;
  for (const auto& x : runs) r.simulated_s += x.simulated_s, r.sphere_steps += x.sphere_steps;
  r.scalars.clear();
  for (const auto& [key, v0] : runs[0].scalars) {
    (void)v0;
    std::vector<double> v;
    for (const auto& x : runs) v.push_back(x.scalar(key));
    r.scalars.push_back({key, lab::mean(v)});
    if (o.seeds > 1) r.scalars.push_back({key + "_spread", lab::stdev(v)});
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.out_dir.empty())
    for (const Curve& c : r.curves) write_curve(o.out_dir, name, c);
  return r;
}

}  // namespace dem
