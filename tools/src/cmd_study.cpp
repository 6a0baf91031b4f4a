// rockclump study clump-accuracy --library LIB --props PROPS [--particles N] [--seeds K] [-j J]
//   [-o DIR]: the study's question of how clump accuracy shows in the bulk response: fill,
// repose and compression for 10, 35 and 75 spheres per clump under each mass model, beside the
// study's figures (Coetzee & Nel 2014, sec. 3.2.1, uncorrected mass).

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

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

Runner add_study(CLI::App& app) {
  struct Args {
    std::string which, library, props, out;
    int particles = 0, seeds = 1, jobs = 0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand("study", "The study's questions, as tables beside its figures");
  c->add_option("question", a->which, "clump-accuracy")->required();
  c->add_option("--library", a->library, "clump library with 10, 35 and 75 spheres")->required();
  c->add_option("--props", a->props, "properties file (mass model and N are varied)")->required();
  c->add_option("--particles", a->particles, "about this many clumps (default: full size)");
  c->add_option("--seeds", a->seeds, "insertion seeds per run (default 1)");
  c->add_option("-j,--jobs", a->jobs, "runs at once (default: all cores)")
      ->check(CLI::Range(0, 4096));
  c->add_option("-o,--out", a->out, "folder for clump_accuracy.csv and .json");
  return [a]() -> int {
    if (a->which != "clump-accuracy")
      return print_error(a->which, "unknown study", "clump-accuracy"), kExitBadInput;
    nlohmann::json base;
    try {
      base = read_json_file(a->props);
    } catch (const dem::DemError& e) {
      return print_located_error(e.what(), e.hint()), kExitBadInput;
    }
    clumplib::Library lib;
    if (!read_library_or_report(a->library, lib)) return kExitBadInput;
    if (a->particles < 0)
      return print_error("--particles", "must not be negative", "e.g. 200"), kExitBadInput;
    if (a->seeds < 1) return print_error("--seeds", "must be at least 1", ""), kExitBadInput;
    const std::vector<std::string> models = {"uncorrected", "union", "mesh"};
    const std::vector<int> Ns = {10, 35, 75};
    // Every template at every N, before anything runs (a library of other N ran all 27 tests
    // into errors and wrote a table of NaN).
    for (const auto& t : lib.templates)
      for (int n : Ns)
        if (!t.with_spheres(n))
          return print_error(a->library,
                             "template " + t.name + " has no clump of " + std::to_string(n) +
                                 " spheres: the study compares 10, 35 and 75",
                             "build the library with -n 10,35,75"),
                 kExitBadInput;
    const std::vector<std::string> tests = {"fill", "repose", "compression"};
    std::vector<ExperimentJob> jobs;
    for (const auto& m : models)
      for (int n : Ns)
        for (const auto& t : tests) {
          nlohmann::json j = base;
          j["mass_model"] = m;
          j["spheres_per_clump"] = n;
          ExperimentJob job;
          job.experiment = t;
          job.label = m + ", " + std::to_string(n) + " spheres, " + t;
          try {
            job.props = dem::read_properties(json_to_params(j, a->props));
          } catch (const dem::DemError& e) {
            return print_located_error(e.what(), e.hint()), kExitBadInput;
          }
          jobs.push_back(job);
        }
    if (!a->out.empty() && !output_folder_ready(a->out)) return kExitBadInput;
    run_experiment_jobs(jobs, lib, a->particles, a->seeds, a->jobs);
    // The study's uncorrected figures (FACTS.md).
    const std::map<int, std::array<double, 4>> study = {{10, {2117.1, 51.8, 38.4, 2.15}},
                                                        {35, {3228.8, 50.7, 38.4, 2.08}},
                                                        {75, {4290.8, 50.0, 37.6, 2.34}}};
    auto get = [&](const std::string& m, int n, const std::string& t, const std::string& key) {
      const std::string label = m + ", " + std::to_string(n) + " spheres, " + t;
      for (const auto& j : jobs)
        if (j.label == label && j.error.empty()) return j.result.scalar(key);
      return std::numeric_limits<double>::quiet_NaN();
    };
    std::ostringstream csv;
    csv << "mass_model,spheres_per_clump,bulk_density_kg_m3,porosity_pct,repose_angle_deg,"
           "bulk_stiffness_MN_m,bulk_stiffness_full_size_MN_m\n";
    nlohmann::json js = nlohmann::json::array();
    std::printf("%-12s %3s %12s %10s %10s %12s\n", "mass model", "N", "bulk kg/m3", "poros. %",
                "repose deg", "stiff. MN/m");
    for (const auto& m : models)
      for (int n : Ns) {
        const double rho = get(m, n, "fill", "bulk_density_kg_m3"),
                     por = 100 * get(m, n, "fill", "porosity"),
                     ang = get(m, n, "repose", "angle_deg"),
                     k = get(m, n, "compression", "bulk_stiffness_N_m") / 1e6,
                     kf = get(m, n, "compression", "bulk_stiffness_full_size_N_m") / 1e6;
        // A test that failed leaves its cell empty (and null in the JSON), not "nan".
        auto cell = [](const char* f, double v) {
          char b[32] = "";
          if (std::isfinite(v)) std::snprintf(b, sizeof b, f, v);
          return std::string(b);
        };
        csv << m << "," << n << "," << cell("%.1f", rho) << "," << cell("%.1f", por) << ","
            << cell("%.1f", ang) << "," << cell("%.4g", k) << "," << cell("%.4g", kf) << "\n";
        js.push_back({{"mass_model", m},
                      {"spheres_per_clump", n},
                      {"bulk_density_kg_m3", rho},
                      {"porosity_pct", por},
                      {"repose_angle_deg", ang},
                      {"bulk_stiffness_MN_m", k},
                      {"bulk_stiffness_full_size_MN_m", kf}});
        std::printf("%-12s %3d %12.0f %10.1f %10.1f %12.3g\n", m.c_str(), n, rho, por, ang, kf);
      }
    std::printf("\nthe study (uncorrected, PFC3D):\n");
    for (const auto& [n, v] : study) {
      std::printf("%-12s %3d %12.0f %10.1f %10.1f %12.3g\n", "uncorrected", n, v[0], v[1], v[2],
                  v[3]);
      js.push_back({{"source", "Coetzee and Nel 2014"},
                    {"mass_model", "uncorrected"},
                    {"spheres_per_clump", n},
                    {"bulk_density_kg_m3", v[0]},
                    {"porosity_pct", v[1]},
                    {"repose_angle_deg", v[2]},
                    {"bulk_stiffness_MN_m", v[3]}});
    }
    int failed = 0;
    for (const auto& j : jobs)
      if (!j.error.empty()) {
        ++failed;
        std::cerr << "error: " << a->library << ": " << j.label << ": " << j.error << "\n";
      }
    if (!a->out.empty()) {
      std::filesystem::create_directories(a->out);
      clumplib::atomic_write(a->out + "/clump_accuracy.csv", csv.str());
      clumplib::atomic_write(a->out + "/clump_accuracy.json", js.dump(1) + "\n");
    }
    return failed ? kExitPartial : kExitOk;
  };
}

}  // namespace rockclump_cli
