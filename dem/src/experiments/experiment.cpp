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

const std::vector<std::pair<std::string, Fn>>& registry() {
  static const std::vector<std::pair<std::string, Fn>> table = {
      {"fill", lab::fill},
      {"repose", lab::repose},
      {"compression", lab::compression},
      {"wall-friction", lab::wall_friction},
      {"hopper", lab::hopper},
      {"roll-off", lab::roll_off}};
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
  for (const auto& [k, f] : registry()) n.push_back(k);
  return n;
}

ExperimentResult run_experiment(const std::string& name, const clumplib::Library& lib,
                                const Properties& props, const ExperimentOptions& o) {
  Fn fn = nullptr;
  std::string names;
  for (const auto& [k, f] : registry()) {
    if (k == name) fn = f;
    names += (names.empty() ? "" : ", ") + k;
  }
  if (!fn) throw DemError("unknown experiment '" + name + "'", "one of: " + names);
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
