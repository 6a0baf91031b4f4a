// rockclump simulate SCENARIO.json -o OUTDIR [--threads T] [--resume CHECKPOINT]
#include <tbb/global_control.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "cli_common.h"
#include "commands.h"
#include "dem/dem_error.h"
#include "dem/run_scenario.h"
#include "json_params.h"
#include "meshio/load_mesh.h"
#include "meshio/mesh_error.h"
#include "run_folder.h"

namespace rockclump_cli {
namespace {

// A path written in the scenario, taken from the scenario's folder (as a user keeps a hopper's
// mesh or a library beside it) unless it is absolute.
std::string beside(const std::string& file, const std::string& scenario) {
  if (file.empty() || file[0] == '/') return file;
  const auto slash = scenario.find_last_of('/');
  return slash == std::string::npos ? file : scenario.substr(0, slash + 1) + file;
}

// The libraries of `insert`, from the scenario's folder as mesh walls' files are (they were taken
// from the working folder).
void place_insert_libraries(nlohmann::json& j, const std::string& scenario) {
  if (!j.contains("insert") || !j["insert"].is_array()) return;
  for (nlohmann::json& in : j["insert"])
    if (in.is_object() && in.contains("library") && in["library"].is_string())
      in["library"] = beside(in["library"].get<std::string>(), scenario);
}

// Mesh walls given by file are loaded here (tools may use meshio; dem takes plain triangles).
void load_mesh_walls(nlohmann::json& j, const std::string& scenario) {
  if (!j.contains("walls") || !j["walls"].is_array()) return;
  for (size_t i = 0; i < j["walls"].size(); ++i) {
    nlohmann::json& w = j["walls"][i];
    if (!w.is_object() || !w.contains("file")) continue;
    const std::string where = scenario + ": /walls/" + std::to_string(i);
    if (!w["file"].is_string()) throw dem::DemError(where + "/file: must be a path", "");
    const std::string file = beside(w["file"].get<std::string>(), scenario);
    meshio::Unit unit = meshio::Unit::mm;
    if (w.contains("unit") && !w["unit"].is_string())
      throw dem::DemError(where + "/unit: must be a name", "um, mm, cm, m or in");
    try {
      if (w.contains("unit")) unit = meshio::parse_unit(w["unit"].get<std::string>());
      const meshio::Mesh m = meshio::load_mesh(file, unit);
      nlohmann::json tris = nlohmann::json::array();
      for (int f = 0; f < m.F.rows(); ++f) {
        nlohmann::json t = nlohmann::json::array();
        for (int k = 0; k < 3; ++k)
          for (int d = 0; d < 3; ++d) t.push_back(m.V(m.F(f, k), d));
        tris.push_back(t);
      }
      w.erase("file");
      w.erase("unit");
      w["triangles_m"] = tris;
    } catch (const meshio::MeshError& e) {
      throw dem::DemError(where + "/file: " + file + ": " + e.what(), e.hint());
    }
  }
}

}  // namespace

Runner add_simulate(CLI::App& app) {
  struct Args {
    std::string scenario, out, resume;
    int threads = 0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("simulate", "Run a DEM scenario (docs/scenario.md)");
  sub->add_option("scenario", a->scenario, "scenario JSON")->required();
  sub->add_option("-o,--out", a->out, "output folder")->required();
  sub->add_option("--threads", a->threads, "worker threads (default: all cores)")
      ->check(CLI::Range(0, 4096));
  sub->add_option("--resume", a->resume, "continue from this checkpoint (OUTDIR/checkpoint.bin)");
  return [a]() {
    std::unique_ptr<tbb::global_control> limit;
    if (a->threads > 0)
      limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    a->threads);
    try {
      nlohmann::json j = read_json_file(a->scenario);
      load_mesh_walls(j, a->scenario);
      place_insert_libraries(j, a->scenario);
      const dem::Params p = json_to_params(j, a->scenario);
      dem::Scenario sc = dem::build_scenario(p);
      // One run at a time on a folder; holding it, the temporaries of a run killed mid-write
      // (a checkpoint, a snapshot) are taken away before this one writes.
      if (!output_folder_ready(a->out)) return kExitBadInput;
      std::optional<FolderLock> lock;
      if (!hold_output_folder(a->out, std::filesystem::path(a->out) / ".simulate.lock", lock))
        return kExitBadInput;
      dem::RunOptions o;
      o.out_dir = a->out;
      o.scenario_fingerprint = file_fingerprint(a->scenario);
      o.resume_checkpoint = a->resume;
      const bool tty = isatty(fileno(stderr));
      o.progress = [tty](double t, double T) {
        if (tty) std::fprintf(stderr, "\r  t = %.4g s of %.4g s (%.0f %%)", t, T, 100 * t / T);
      };
      const dem::RunSummary s = dem::run_scenario(sc, o);
      if (tty) std::fprintf(stderr, "\n");
      std::printf("%lld steps of %.3g s, %.3g s wall, %.3g sphere-steps/s -> %s\n",
                  static_cast<long long>(s.steps), s.time_step_s, s.wall_seconds,
                  s.sphere_steps_per_second, a->out.c_str());
    } catch (const dem::DemError& e) {
      std::string what = e.what();
      // Messages from the scenario already start with the file; runtime ones do not.
      if (what.rfind(a->scenario, 0) != 0 && what.rfind(a->out, 0) != 0 &&
          what.rfind(a->resume.empty() ? "\x01" : a->resume, 0) != 0)
        what = a->scenario + ": " + what;
      std::cerr << "error: " << what;
      if (!e.hint().empty()) std::cerr << " (" << e.hint() << ")";
      std::cerr << "\n";
      return kExitBadInput;
    }
    return kExitOk;
  };
}

}  // namespace rockclump_cli
