// rockclump run [SCANS_DIR] [--measured M] [-o OUT] [--unit U] [--quick] [--particles N]
// [--experiment-particles N] [-j J]: scans to a report. Stages (each skipped when its outputs
// are up to date with its inputs, so an interrupted run resumes at the stage it was in):
//   1 inspect      OUT/inspect.json         every scan checked and measured; bad scans reported
//   2 library      OUT/library.json         10, 35 and 75-sphere clumps of every good scan
//   3 exports      OUT/exports/<engine>_n<N>/ LIGGGHTS, LAMMPS, Yade, PFC3D (N = 10), VTK (all N)
//   4 pictures     OUT/pictures/*.png       POV-Ray: scans beside their clumps
//   5 calibrate    OUT/calibration.json, properties.json: the study's stepwise procedure, then
//                  the joint fit (Tables 2 and 3, the sweeps of Fig. 6)
//   6 experiments  OUT/experiments.json, OUT/experiments/<test>/: the lab tests with the
//                  calibrated properties (the hopper as the study's validation, tunnels)
//   7 diagnose     OUT/diagnosis.json       what the baseline gets wrong, the cause, the gain
//   8 report       OUT/report.html (+ csv, png)
// Orchestration only: every number comes from meshio, shapefit, clumplib and dem.
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "calibration_jobs.h"
#include "cli_common.h"
#include "clumplib/atomic_write.h"
#include "clumplib/library_io.h"
#include "commands.h"
#include "dem/dem_error.h"
#include "dem/experiment.h"
#include "experiment_jobs.h"
#include "json_params.h"
#include "library_builder.h"
#include "measured_io.h"
#include "meshio/check_mesh.h"
#include "meshio/load_mesh.h"
#include "meshio/mass_properties.h"
#include "meshio/mesh_error.h"
#include "pictures.h"
#include "report.h"
#include "run_cache.h"
#include "run_folder.h"
#include "shapefit/shape_descriptors.h"

namespace rockclump_cli {
namespace {

namespace fs = std::filesystem;

// A stage is up to date when its outputs exist and its stamp holds the same input fingerprint.
struct Stamps {
  fs::path dir;
  bool fresh(const std::string& stage, const std::string& key,
             const std::vector<fs::path>& outputs) const {
    for (const auto& o : outputs)
      if (!fs::exists(o)) return false;
    std::ifstream in(dir / stage);
    std::string have;
    std::getline(in, have);
    return have == key;
  }
  void mark(const std::string& stage, const std::string& key) const {
    clumplib::atomic_write((dir / stage).string(), key + "\n");
  }
};

std::string file_key(const fs::path& p) {
  return fs::exists(p) ? hex_digits(file_fingerprint(p.string())) : "-";
}

// The sizes of the lab work. The study's full-size tests hold thousands of clumps and take
// hours each on two cores; the main job runs them reduced (docs/experiments.md: the containers
// are scaled to hold about this many clumps), `rockclump experiment` without --particles at
// full size.
struct Sizes {
  int lab_particles;         // calibration and diagnosis runs
  int rounds;                // stepwise passes and joint verifications
  int experiment_particles;  // the validation experiments
  int noise_seeds;           // the diagnosis's noise estimate
  // The lab's bulk density corrected to the measured data's sample size (a full-size fill,
  // minutes): off for --quick, whose numbers are for a look, not a result.
  bool size_correction;
};
constexpr Sizes kFull{40, 3, 120, 3, true}, kQuick{20, 1, 30, 2, false};

// The tunnels the main job makes (horizontal, tube removal).
struct TunnelCase {
  std::string bed;
  int diameter_mm;
};
const std::vector<TunnelCase> kFullTunnels{{"real", 15}, {"layered", 15}, {"scaled", 30}},
    kQuickTunnels{{"scaled", 15}, {"scaled", 30}};

std::string tunnel_label(const TunnelCase& t) {
  return "tunnel_" + t.bed + "_" + std::to_string(t.diameter_mm) + "mm";
}

std::string sizes_key(const Sizes& s) {
  return " sizes " + std::to_string(s.lab_particles) + "," + std::to_string(s.rounds) + "," +
         std::to_string(s.experiment_particles) + "," + std::to_string(s.noise_seeds) +
         (s.size_correction ? " corrected" : "");
}

nlohmann::json pictures_json(const std::vector<ClumpPicture>& ps, const fs::path& out) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& p : ps) {
    nlohmann::json e = {{"template", p.template_name},
                        {"shape_class", p.shape_class},
                        {"spheres", p.spheres},
                        {"missing_plus_excess_pct", p.missing_plus_excess_pct}};
    if (!p.png.empty()) e["png"] = fs::relative(p.png, out).string();
    if (!p.error.empty()) e["error"] = p.error;
    j.push_back(e);
  }
  return j;
}

// The Fig. 6 form: each stepwise sweep of a microproperty (runs whose other microproperties
// are equal) with the response it was calibrated against.
nlohmann::json sweeps_json(const CalibrationOutcome& c) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& [param, key] : c.order) {
    std::map<std::string, nlohmann::json> groups;
    for (const auto& run : c.stepwise.runs) {
      std::string others;
      for (const auto& [p, k] : c.order)
        if (p != param) others += p + "=" + std::to_string(run.micro.get(p)) + ";";
      const auto v = run.lab.value.find(key);
      if (v == run.lab.value.end()) continue;
      groups[others].push_back({run.micro.get(param), v->second});
    }
    nlohmann::json sweeps = nlohmann::json::array();
    for (auto& [others, pts] : groups)
      if (pts.size() >= 2) sweeps.push_back(pts);
    j.push_back({{"parameter", param}, {"response", key}, {"sweeps", sweeps}});
  }
  return j;
}

nlohmann::json load_json_or_null(const fs::path& p) {
  try {
    return nlohmann::json::parse(std::ifstream(p));
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

// Whether the scans' median equivalent diameter (inspect's rows, in metres after `unit`) is
// within a factor of 5 of the measured particles' (when the data give it); else prints the
// error, naming the unit that would bring them nearest, and returns false. (Units differ by 10
// or more, and data for particles five times larger or smaller are not these particles' data.)
bool scans_fit_the_measured_size(const nlohmann::json& rows, meshio::Unit unit,
                                 const dem::MeasuredData& measured) {
  const double want_m = measured.equivalent_diameter_m;
  std::vector<double> d;
  for (const auto& r : rows)
    if (r.contains("equivalent_diameter_m")) d.push_back(r["equivalent_diameter_m"].get<double>());
  if (!(want_m > 0) || d.empty()) return true;
  std::sort(d.begin(), d.end());
  const double median_m = d[d.size() / 2];
  const double ratio = median_m / want_m;
  if (ratio >= 0.2 && ratio <= 5) return true;
  meshio::Unit best = unit;
  for (meshio::Unit u :
       {meshio::Unit::um, meshio::Unit::mm, meshio::Unit::cm, meshio::Unit::m, meshio::Unit::in}) {
    auto off = [&](meshio::Unit v) {
      return std::abs(std::log(ratio * meshio::metres_per_unit(v) / meshio::metres_per_unit(unit)));
    };
    if (off(u) < off(best)) best = u;
  }
  const double best_m = median_m * meshio::metres_per_unit(best) / meshio::metres_per_unit(unit);
  char what[256], hint[256];
  std::snprintf(what, sizeof what,
                "the scans' median equivalent diameter is %.3g mm in %s, %.3g times the measured "
                "particles' %.3g mm",
                1e3 * median_m, meshio::unit_name(unit).c_str(), ratio, 1e3 * want_m);
  if (best != unit && best_m / want_m >= 0.5 && best_m / want_m <= 2)
    std::snprintf(hint, sizeof hint, "--unit %s makes them %.3g mm",
                  meshio::unit_name(best).c_str(), 1e3 * best_m);
  else
    std::snprintf(hint, sizeof hint,
                  "the measured data are for other particles: give those of these with "
                  "--measured");
  print_error("--unit", what, hint);
  return false;
}

}  // namespace

Runner add_run(CLI::App& app) {
  struct Args {
    std::string scans = ROCKCLUMP_DEFAULT_SCANS, measured = ROCKCLUMP_DEFAULT_MEASURED,
                out = "rockclump-out", unit = "mm";
    bool quick = false;
    int jobs = 0, particles = 0, experiment_particles = 0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("run", "The main job: scans to clump library and report");
  sub->add_option("scans", a->scans, "folder of scans (default: the embedded default rocks)");
  sub->add_option("--measured", a->measured,
                  "measured bulk data to calibrate against (default: the study's, "
                  "scans/study/measured.json)");
  sub->add_option("-o,--out", a->out, "output folder (default rockclump-out)");
  sub->add_option("--unit", a->unit, "unit of the scans: um, mm, cm, m or in (default mm)");
  sub->add_flag("--quick", a->quick, "reduced particle counts for a quick look (minutes)");
  CLI::Option* particles =
      sub->add_option("--particles", a->particles,
                      "clumps per test in the calibration and diagnosis (default 40, --quick 20; "
                      "0: the study's full containers, a day or more on 2 cores)");
  CLI::Option* experiment_particles = sub->add_option(
      "--experiment-particles", a->experiment_particles,
      "clumps per lab test with the calibrated properties (default 120, --quick 30; "
      "0: full size)");
  sub->add_option("-j,--jobs", a->jobs, "parallel jobs (default: all cores)")
      ->check(CLI::Range(0, 4096));
  return [a, particles, experiment_particles]() -> int {
    const auto t0 = std::chrono::steady_clock::now();
    if (a->particles < 0 || a->experiment_particles < 0)
      return print_error(a->particles < 0 ? "--particles" : "--experiment-particles",
                         "must be 0 (full size) or more", "e.g. 40"),
             kExitBadInput;
    const int jobs = a->jobs > 0 ? a->jobs : static_cast<int>(tbb::info::default_concurrency());
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, jobs);
    meshio::Unit unit;
    try {
      unit = meshio::parse_unit(a->unit);
    } catch (const meshio::MeshError& e) {
      return print_error("--unit", e.what(), e.hint()), kExitBadInput;
    }
    dem::MeasuredData measured;
    int measured_particles = 0;  // the data's sample size (0: the study's full containers)
    try {
      measured = read_measured(a->measured, &measured_particles);
    } catch (const dem::DemError& e) {
      print_located_error(e.what(), e.hint());
      return kExitBadInput;
    }
    // A mistyped folder is one error, before an output folder is made for it (it was taken as
    // one scan that failed, after the output folder and its inspect.json were written).
    std::error_code exists_ec;
    if (!fs::exists(a->scans, exists_ec))
      return print_error(a->scans, "no such file or folder",
                         "name a folder of scans, or none for the default rocks"),
             kExitBadInput;
    const std::vector<std::string> files = expand_scan_paths({a->scans});
    if (files.empty())
      return print_error(a->scans, "no scan files found", ".stl, .ply, .obj or .off"),
             kExitBadInput;
    const fs::path out = a->out;
    // The output folder is made first (a folder that cannot be made is the first error); when a
    // check on the scans fails, what it made here is taken away again, so a refused run leaves
    // nothing behind.
    fs::path made;  // the outermost folder this run makes (empty: none)
    std::error_code ec;
    // (A path whose existence cannot be told is not taken for one this run makes.)
    for (fs::path p = out; !p.empty() && !fs::exists(p, ec) && !ec; p = p.parent_path()) made = p;
    fs::create_directories(out / ".stamps", ec);
    if (ec)
      return print_error(a->out, "cannot create the output folder: " + ec.message(),
                         "check permissions"),
             kExitBadInput;
    // One run at a time on a folder; holding it, the temporaries of a run killed mid-write are
    // taken away (they were left over after a resumed run, beside the files it wrote again).
    std::optional<FolderLock> lock;
    if (!hold_output_folder(a->out, out / ".stamps" / "run.lock", lock)) {
      if (!made.empty()) fs::remove_all(made, ec);
      return kExitBadInput;
    }
    const Stamps stamps{out / ".stamps"};
    Sizes sizes = a->quick ? kQuick : kFull;
    if (particles->count()) sizes.lab_particles = a->particles;
    if (experiment_particles->count()) sizes.experiment_particles = a->experiment_particles;
    std::string inputs = a->unit;
    for (const auto& f : files) inputs += "\n" + f + " " + hex_digits(file_fingerprint(f));
    const std::vector<int> Ns = {10, 35, 75};
    const int stages = 8;
    auto stage_line = [&](int k, const char* name, const std::string& what) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "[%d/%d] %-11s %s  (%.0f s)\n", k, stages, name, what.c_str(), s);
    };
    auto sub_progress = [](const std::string& s) { std::fprintf(stderr, "      %s\n", s.c_str()); };
    int bad_scans = 0, failures = 0;

    // 1. inspect
    const fs::path inspect_json = out / "inspect.json";
    const std::string k1 = hex_digits(fingerprint(inputs));
    nlohmann::json rows = nlohmann::json::array();
    const bool inspected = stamps.fresh("inspect", k1, {inspect_json});
    if (inspected) {
      stage_line(1, "inspect", "up to date");
      rows = nlohmann::json::parse(std::ifstream(inspect_json));
      for (const auto& r : rows)
        if (r.contains("error")) ++bad_scans;
    } else {
      stage_line(1, "inspect", "checking and measuring the scans");
      for (const auto& f : files) {
        nlohmann::json r = {{"file", f}};
        try {
          const meshio::Mesh m = meshio::load_mesh(f, unit);
          meshio::require_solid(meshio::check_mesh(m));
          const auto mp = meshio::mass_properties(m);
          const auto d = shapefit::shape_descriptors(m, mp);
          r["volume_m3"] = mp.volume_m3;
          r["equivalent_diameter_m"] = mp.equivalent_diameter_m;
          r["principal_dims_m"] = {mp.principal_dims_m[0], mp.principal_dims_m[1],
                                   mp.principal_dims_m[2]};
          r["shape_class"] = shapefit::shape_class_name(d.shape_class);
          r["elongation"] = d.elongation;
          r["flatness"] = d.flatness;
          r["sphericity"] = d.sphericity;
        } catch (const meshio::MeshError& e) {
          r["error"] = std::string(e.what()) + " (" + e.hint() + ")";
          print_error(f, e.what(), e.hint());
          ++bad_scans;
        }
        rows.push_back(r);
      }
    }
    // Before anything is written: a wrong --unit (rocks a thousand times too large or small)
    // showed only at stage 5, as a container with no room for the first clump.
    if (!scans_fit_the_measured_size(rows, unit, measured)) {
      if (!made.empty()) fs::remove_all(made, ec);
      return kExitBadInput;
    }
    if (!inspected) {
      clumplib::atomic_write(inspect_json.string(), rows.dump(1) + "\n");
      stamps.mark("inspect", k1);
    }

    // 2. library
    const fs::path lib_json = out / "library.json";
    const std::string k2 = hex_digits(fingerprint(inputs + "\nN 10,35,75 rho 2610"));
    if (stamps.fresh("library", k2, {lib_json})) {
      stage_line(2, "library", "up to date");
    } else {
      stage_line(2, "library", "fitting 10, 35 and 75-sphere clumps");
      std::vector<std::string> errors;
      const clumplib::Library L = build_library(files, unit, Ns, 2610, errors);
      if (L.templates.empty())
        return print_error(a->scans, "no scan could be fitted", "see the errors above"),
               kExitBadInput;
      clumplib::write_library(lib_json.string(), L);
      stamps.mark("library", k2);
    }
    const clumplib::Library lib = clumplib::read_library(lib_json.string());
    const std::string lib_key = k2 + file_key(lib_json);

    // 3. exports
    const fs::path exports = out / "exports";
    const std::string k3 = hex_digits(fingerprint(lib_key + " exports 1"));
    if (stamps.fresh("exports", k3, {exports})) {
      stage_line(3, "exports", "up to date");
    } else {
      stage_line(3, "exports", "LIGGGHTS, LAMMPS, Yade, PFC3D and VTK files");
      const int failed = static_cast<int>(write_exports(lib, exports.string()).size());
      failures += failed;
      if (!failed) stamps.mark("exports", k3);
    }

    // 4. pictures
    const fs::path pictures_json_path = out / "pictures.json";
    const std::string k4 = hex_digits(fingerprint(lib_key + " pictures 1"));
    if (stamps.fresh("pictures", k4, {pictures_json_path})) {
      stage_line(4, "pictures", "up to date");
    } else {
      stage_line(4, "pictures", "rendering scans beside their clumps (POV-Ray)");
      const auto ps = render_clump_pictures(lib, out / "pictures");
      bool ok = true;
      for (const auto& p : ps)
        if (!p.error.empty()) std::cerr << "error: " << p.error << "\n", ok = false;
      clumplib::atomic_write(pictures_json_path.string(), pictures_json(ps, out).dump(1) + "\n");
      if (ok)
        stamps.mark("pictures", k4);
      else
        ++failures;
    }

    // 5. calibrate
    const fs::path cal_json = out / "calibration.json", props_json = out / "properties.json";
    const std::string lab_key = lib_key + file_key(a->measured) + sizes_key(sizes);
    const std::string k5 = hex_digits(fingerprint(lab_key + " calibrate 1"));
    dem::CalibrationOptions co;
    co.lab.particles = sizes.lab_particles;
    co.lab.jobs = std::max(1, jobs);
    co.lab.progress = sub_progress;
    co.max_rounds = sizes.rounds;
    // Every finished lab run is kept: a run killed mid-calibration redoes only the one in flight.
    // Kept runs belong to this build of the program (another build may compute differently).
    const fs::path kept = out / ".cache";
    const std::string build_key = hex_digits(file_fingerprint("/proc/self/exe"));
    keep_lab_runs(co.lab, kept / "lab", lib_key + " " + build_key);
    // The size correction first: calibration and diagnosis use it, and it is kept beside them.
    const fs::path size_json = out / "size_correction.json";
    const std::string k_size = hex_digits(fingerprint(lab_key + " size correction 1"));
    nlohmann::json size_correction = load_json_or_null(size_json);
    const bool sized = stamps.fresh("size_correction", k_size, {size_json}) &&
                       size_correction_from_json(size_correction, co.lab);
    if (!sized) {
      try {
        size_correction =
            apply_size_correction(lib, measured, measured_particles, co.lab, sizes.size_correction);
        clumplib::atomic_write(size_json.string(), size_correction.dump(1) + "\n");
        stamps.mark("size_correction", k_size);
      } catch (const dem::DemError& e) {
        print_error(a->measured, e.what(), e.hint());
        ++failures;
      }
    }
    bool calibrated = stamps.fresh("calibrate", k5, {cal_json, props_json});
    if (calibrated) {
      stage_line(5, "calibrate", "up to date");
    } else {
      stage_line(5, "calibrate",
                 "the study's one-at-a-time sweeps, then the joint fit (" +
                     std::to_string(sizes.lab_particles) + " clumps per test)");
      try {
        const CalibrationOutcome c = calibrate_measured(lib, measured, "both", nullptr, co);
        std::vector<dem::LabRun> runs = c.stepwise.runs;
        if (c.tables.contains("joint"))
          runs.insert(runs.end(), c.final.runs.begin(), c.final.runs.end());
        nlohmann::json j = {{"measured", a->measured},
                            {"particles", sizes.lab_particles},
                            {"size_correction", size_correction},
                            {"tables", c.tables},
                            {"sweeps", sweeps_json(c)},
                            {"runs", lab_runs_json(runs)}};
        clumplib::atomic_write(props_json.string(), properties_json(c.final.final).dump(1) + "\n");
        clumplib::atomic_write(cal_json.string(), j.dump(1) + "\n");
        stamps.mark("calibrate", k5);
        calibrated = true;
      } catch (const dem::DemError& e) {
        print_error(a->measured, e.what(), e.hint());
        ++failures;
      }
    }

    // 6. experiments, with the calibrated properties
    const fs::path exp_json = out / "experiments.json";
    const std::string k6 =
        hex_digits(fingerprint(lab_key + file_key(props_json) + " experiments 2"));
    if (!calibrated) {
      stage_line(6, "experiments", "skipped: no calibrated properties");
    } else if (stamps.fresh("experiments", k6, {exp_json})) {
      stage_line(6, "experiments", "up to date");
    } else {
      stage_line(6, "experiments",
                 "fill, repose, compression, wall friction, hopper and tunnels with the "
                 "calibrated properties (" +
                     std::to_string(sizes.experiment_particles) + " clumps per test)");
      const dem::Properties props = dem::to_properties(read_microproperties(props_json.string()));
      std::vector<ExperimentJob> ej;
      for (const char* n : {"fill", "repose", "compression", "wall-friction", "hopper"})
        ej.push_back({n, props, n, (out / "experiments" / n).string(), {}, {}});
      // Horizontal tunnels by tube removal (sec. 5.1), in beds shortened along the tunnel: the
      // study's finding (a 15 mm tunnel in the real bed and under a scaled layer) in the full
      // job; scaled beds, a few dozen clumps each, in the quick one.
      for (const TunnelCase& tc : a->quick ? kQuickTunnels : kFullTunnels) {
        const std::string label = tunnel_label(tc);
        ExperimentJob job{"tunnel", props, label, (out / "experiments" / label).string(), {}, {}};
        parse_settings(
            {"bed=" + tc.bed, "method=tube", "diameter_mm=" + std::to_string(tc.diameter_mm)},
            job.settings);
        ej.push_back(job);
      }
      // Experiments finished by an earlier, interrupted run are not made again.
      const std::string job_key = k6 + " " + build_key + " ";
      for (auto& job : ej)
        job.done = recall_experiment(kept / "experiments", job_key + job.label, job.result);
      run_experiment_jobs(ej, lib, sizes.experiment_particles, 1, jobs);
      for (const auto& job : ej)
        if (!job.done && job.error.empty())
          remember_experiment(kept / "experiments", job_key + job.label, job.result);
      nlohmann::json j = {{"particles", sizes.experiment_particles},
                          {"properties", nlohmann::json::parse(std::ifstream(props_json))}};
      bool ok = true;
      for (const auto& job : ej) {
        if (!job.error.empty()) {
          std::cerr << "error: " << job.experiment << ": " << job.error << "\n";
          j["errors"][job.experiment] = job.error;
          ok = false;
          continue;
        }
        const bool tunnel = job.experiment == "tunnel";
        const std::string key = tunnel ? job.label : job.experiment;
        (tunnel ? j["tunnels"][key] : j["results"][key]) = result_json(job.result);
        for (const auto& c : job.result.curves)
          j["curves"][key + "." + c.name] = {{"columns", c.columns}, {"rows", c.rows}};
      }
      // Each tunnel after its tube was withdrawn, seen along its axis: what shows white is
      // what one sees through it.
      for (const TunnelCase& tc : a->quick ? kQuickTunnels : kFullTunnels) {
        const std::string label = tunnel_label(tc);
        if (!j.contains("tunnels") || !j["tunnels"].contains(label)) continue;
        const std::string e =
            render_snapshot_picture(out / "experiments" / label / "tunnel_seed1_removed.vtk",
                                    out / "pictures", label, Eigen::Vector3d::UnitX(),
                                    false);  // the box's end walls would veil the tunnel
        if (e.empty())
          j["tunnel_pictures"][label] = "pictures/" + label + ".png";
        else
          std::cerr << "error: " << e << "\n", ok = false;
      }
      // The final state of the pile and of the hopper, as pictures.
      // The pile, and the hopper after the smallest opening (where material stays behind).
      for (const auto& [n, file] :
           {std::pair<std::string, std::string>{"repose", "repose_seed1.vtk"},
            {"hopper", "hopper_15cm_seed1.vtk"}}) {
        const std::string e = render_snapshot_picture(out / "experiments" / n / file,
                                                      out / "pictures", n + "_snapshot");
        if (e.empty())
          j["pictures"][n] = "pictures/" + n + "_snapshot.png";
        else
          std::cerr << "error: " << e << "\n", ok = false;
      }
      clumplib::atomic_write(exp_json.string(), j.dump(1) + "\n");
      if (ok)
        stamps.mark("experiments", k6);
      else
        ++failures;
    }

    // 7. diagnose
    const fs::path diag_json = out / "diagnosis.json";
    const std::string k7 = hex_digits(fingerprint(lab_key + file_key(cal_json) + " diagnose 3"));
    // The diagnosis calibrates the study's baseline on its four responses: data without one
    // of them (a lab that ran only some tests) get no diagnosis, and that is no failure.
    const std::string unmeasured = dem::unmeasured_baseline_key(measured);
    if (!unmeasured.empty()) {
      stage_line(7, "diagnose",
                 "skipped: the measured data have no " + unmeasured +
                     " (the baseline is calibrated on bulk density, angle of repose, bulk "
                     "stiffness and wall friction)");
      std::error_code stale;
      fs::remove(diag_json, stale);  // (an earlier run's, on other data)
    } else if (stamps.fresh("diagnose", k7, {diag_json})) {
      stage_line(7, "diagnose", "up to date");
    } else {
      stage_line(7, "diagnose",
                 "the baseline calibrated, then every candidate extension (" +
                     std::to_string(sizes.lab_particles) + " clumps per test)");
      dem::DiagnoseOptions o;
      o.lab = co.lab;
      o.noise_seeds = sizes.noise_seeds;
      o.max_rounds = sizes.rounds;
      // The calibration's runs are runs of the baseline's model at the same lab size: its
      // surrogate starts from them.
      try {
        if (calibrated) {
          const nlohmann::json cj = load_json_or_null(cal_json);
          if (cj.is_object() && cj.value("particles", -1) == sizes.lab_particles &&
              cj.contains("runs"))
            o.previous = lab_runs_from_json(cj["runs"]);
        }
        nlohmann::json j = diagnosis_json(dem::diagnose(lib, measured, o));
        j["particles"] = sizes.lab_particles;
        clumplib::atomic_write(diag_json.string(), j.dump(1) + "\n");
        stamps.mark("diagnose", k7);
      } catch (const dem::DemError& e) {
        print_error(a->measured, e.what(), e.hint());
        ++failures;
      }
    }

    // 8. report
    const fs::path run_json = out / "run.json";
    const nlohmann::json settings = {{"scans", a->scans},
                                     {"measured", a->measured},
                                     {"quick", a->quick},
                                     {"lab_particles", sizes.lab_particles},
                                     {"calibration_rounds", sizes.rounds},
                                     {"experiment_particles", sizes.experiment_particles},
                                     {"noise_seeds", sizes.noise_seeds}};
    if (load_json_or_null(run_json) != settings)
      clumplib::atomic_write(run_json.string(), settings.dump(1) + "\n");
    const fs::path report = out / "report.html";
    std::string k8 = k1 + k2 + k3 + k4 + k5 + k6 + k7;
    for (const auto& p :
         {lib_json, inspect_json, pictures_json_path, cal_json, exp_json, diag_json, run_json})
      k8 += file_key(p);
    k8 = hex_digits(fingerprint(k8 + " report 2"));
    if (stamps.fresh("report", k8, {report})) {
      stage_line(8, "report", "up to date");
    } else {
      stage_line(8, "report", "writing tables, plots and the report");
      write_report(out, lib, measured);
      stamps.mark("report", k8);
    }
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s written in %.0f s (%zu scans, %d could not be used; %d stage failures)\n",
                report.string().c_str(), sec, files.size(), bad_scans, failures);
    return bad_scans || failures ? kExitPartial : kExitOk;
  };
}

}  // namespace rockclump_cli
