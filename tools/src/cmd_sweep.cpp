// rockclump sweep EXPERIMENT --library LIB --props PROPS --vary KEY=VALUES [--vary ...]
//   [--particles N] [--seeds K] [-j J] -o DIR
// One experiment over a grid of properties: VALUES is a:b:n (n numbers from a to b) or a comma
// list of numbers or names; KEY is a dotted path into the properties (contact.friction). Writes
// DIR/sweep.csv, DIR/sweep.json and DIR/sweep.png (the study's Fig. 6 form: the experiment's
// first result against the first varied key, a line per value of the others).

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
namespace {

// The most grid points one sweep runs (the study's Fig. 6 has 10).
constexpr int kMaxGridPoints = 10000;

struct Axis {
  std::string key;
  std::vector<nlohmann::json> values;
};

// "contact.friction=0.1:1.0:10" or "mass_model=uncorrected,mesh" or "spheres_per_clump=10,35".
bool parse_vary(const std::string& text, Axis& axis, std::string& why) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    return why = "expected KEY=VALUES", false;
  axis.key = text.substr(0, eq);
  const std::string v = text.substr(eq + 1);
  auto number = [](const std::string& s, double& x) {
    try {
      size_t used = 0;
      x = std::stod(s, &used);
      return used == s.size() && std::isfinite(x);
    } catch (const std::exception&) {
      return false;
    }
  };
  if (std::count(v.begin(), v.end(), ':') == 2) {
    const size_t a = v.find(':'), b = v.find(':', a + 1);
    double lo, hi, n;
    if (!number(v.substr(0, a), lo) || !number(v.substr(a + 1, b - a - 1), hi) ||
        !number(v.substr(b + 1), n) || n < 1 || n > 1000 || n != std::floor(n))
      return why = "a range is FROM:TO:COUNT, e.g. 0.1:1.0:10", false;
    for (int i = 0; i < n; ++i) axis.values.push_back(n == 1 ? lo : lo + (hi - lo) * i / (n - 1));
    return true;
  }
  std::stringstream ss(v);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    double x;
    if (tok.empty()) return why = "an empty value in the list", false;
    if (number(tok, x))
      axis.values.push_back(x == std::floor(x) && std::abs(x) < 1e9 ? nlohmann::json(long(x))
                                                                    : nlohmann::json(x));
    else
      axis.values.push_back(tok);
  }
  return true;
}

void set_path(nlohmann::json& j, const std::string& key, const nlohmann::json& v) {
  nlohmann::json* at = &j;
  std::string k = key;
  for (size_t dot; (dot = k.find('.')) != std::string::npos; k = k.substr(dot + 1))
    at = &(*at)[k.substr(0, dot)];
  (*at)[k] = v;
}

std::string text_of(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v.get<double>());
  return buf;
}

}  // namespace

Runner add_sweep(CLI::App& app) {
  struct Args {
    std::string experiment, library, props, out;
    std::vector<std::string> vary, settings;
    int particles = 0, seeds = 1, jobs = 0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand("sweep", "Run one experiment over a grid of properties");
  c->add_option("experiment", a->experiment, experiment_names_text())->required();
  c->add_option("--set", a->settings, "the experiment's own setting KEY=VALUE (repeatable)");
  c->add_option("--library", a->library, "clump library")->required();
  c->add_option("--props", a->props, "properties file: the values not varied")->required();
  c->add_option("--vary", a->vary, "KEY=FROM:TO:COUNT or KEY=A,B,C (repeatable)")->required();
  c->add_option("--particles", a->particles, "about this many clumps (default: full size)");
  c->add_option("--seeds", a->seeds, "insertion seeds per grid point (default 1)");
  c->add_option("-j,--jobs", a->jobs, "grid points at once (default: all cores)")
      ->check(CLI::Range(0, 4096));
  c->add_option("-o,--out", a->out, "folder for sweep.csv, sweep.json, sweep.png")->required();
  return [a]() -> int {
    if (!known_experiment_or_report(a->experiment)) return kExitBadInput;
    std::vector<Axis> axes;
    for (const auto& v : a->vary) {
      Axis ax;
      std::string why;
      if (!parse_vary(v, ax, why)) return print_error("--vary", "'" + v + "': " + why, ""), 2;
      for (const Axis& other : axes)
        if (other.key == ax.key)
          return print_error("--vary", "'" + ax.key + "' is varied twice",
                             "give all its values in one --vary"),
                 kExitBadInput;
      axes.push_back(ax);
    }
    // The grid is the product of the axes: three of 1000 values made 1e9 grid points, which
    // filled 8 GB of memory before the first ran.
    double grid_points = 1;
    for (const Axis& ax : axes) grid_points *= static_cast<double>(ax.values.size());
    if (grid_points > kMaxGridPoints)
      return print_error("--vary",
                         "a grid of " + text_of(grid_points) + " points, more than " +
                             std::to_string(kMaxGridPoints),
                         "fewer values, or split the sweep into several"),
             kExitBadInput;
    dem::Params settings("--set");
    if (!parse_settings(a->settings, settings)) return kExitBadInput;
    try {
      dem::check_experiment_settings(a->experiment, settings);
    } catch (const dem::DemError& e) {
      return print_located_error(e.what(), e.hint()), kExitBadInput;
    }
    nlohmann::json base;
    try {
      base = read_json_file(a->props);
    } catch (const dem::DemError& e) {
      return print_located_error(e.what(), e.hint()), kExitBadInput;
    }
    clumplib::Library lib;
    if (!read_library_or_report(a->library, lib)) return kExitBadInput;
    // The grid, each point's properties validated before anything runs.
    std::vector<std::vector<nlohmann::json>> points(1);
    for (const Axis& ax : axes) {
      std::vector<std::vector<nlohmann::json>> next;
      for (const auto& p : points)
        for (const auto& v : ax.values) {
          next.push_back(p);
          next.back().push_back(v);
        }
      points = next;
    }
    std::vector<ExperimentJob> jobs(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      nlohmann::json j = base;
      std::string label;
      for (size_t k = 0; k < axes.size(); ++k) {
        set_path(j, axes[k].key, points[i][k]);
        label += (k ? ", " : "") + axes[k].key + "=" + text_of(points[i][k]);
      }
      jobs[i].experiment = a->experiment;
      jobs[i].label = label;
      jobs[i].settings = settings;
      try {
        jobs[i].props = dem::read_properties(json_to_params(j, a->props + " [" + label + "]"));
      } catch (const dem::DemError& e) {
        return print_located_error(e.what(), e.hint()), kExitBadInput;
      }
    }
    if (!output_folder_ready(a->out)) return kExitBadInput;
    run_experiment_jobs(jobs, lib, a->particles, a->seeds, a->jobs);
    std::ostringstream csv;
    nlohmann::json js = nlohmann::json::array();
    std::vector<std::string> names;
    for (const auto& job : jobs)
      if (!job.result.scalars.empty()) {
        for (const auto& [k, v] : job.result.scalars) names.push_back(k);
        break;
      }
    if (names.empty()) {
      print_error(a->library, "no grid point ran: " + jobs[0].error, "");
      return kExitBadInput;
    }
    for (const Axis& ax : axes) csv << ax.key << ",";
    for (size_t k = 0; k < names.size(); ++k)
      csv << names[k] << (k + 1 < names.size() ? "," : "\n");
    int failed = 0;
    for (size_t i = 0; i < points.size(); ++i) {
      nlohmann::json row;
      for (size_t k = 0; k < axes.size(); ++k) {
        csv << text_of(points[i][k]) << ",";
        row[axes[k].key] = points[i][k];
      }
      if (!jobs[i].error.empty()) {
        ++failed;
        row["error"] = jobs[i].error;
        std::cerr << "error: " << a->props << ": grid point " << i << ": " << jobs[i].error << "\n";
      }
      for (size_t k = 0; k < names.size(); ++k) {
        const double v = jobs[i].error.empty() ? jobs[i].result.scalar(names[k]) : NAN;
        // A point that failed, or a result this point lacks, is an empty cell, not "nan".
        char buf[32] = "";
        if (std::isfinite(v)) std::snprintf(buf, sizeof buf, "%.6g", v);
        csv << buf << (k + 1 < names.size() ? "," : "\n");
        if (std::isfinite(v)) row[names[k]] = v;
      }
      js.push_back(row);
    }
    namespace fs = std::filesystem;
    const fs::path out(a->out);
    fs::create_directories(out);
    clumplib::atomic_write((out / "sweep.csv").string(), csv.str());
    clumplib::atomic_write((out / "sweep.json").string(), js.dump(1) + "\n");
    // The plot: first result against the first key (numeric keys only), a line per value of
    // the other keys.
    if (!axes[0].values[0].is_string()) {
      std::ostringstream gp;
      gp << "set terminal pngcairo size 720,420 font 'sans,11'\nset output 'sweep.png'"
         << "\nset termoption noenhanced\nset grid\nset key top left\n"
         << "set xlabel '" << axes[0].key << "'\nset ylabel '" << names[0] << "'\n"
         << "set title '" << a->experiment << ": " << names[0] << " against " << axes[0].key
         << " (cf. Coetzee and Nel 2014, Fig. 6)'";
      // One data block per combination of the other keys (points run with the last key
      // fastest, so a group is every stride-th point).
      const size_t groups = points.size() / axes[0].values.size();
      std::ostringstream blocks, plot;
      for (size_t g = 0; g < groups; ++g) {
        std::string title;
        for (size_t k = 1; k < axes.size(); ++k)
          title += (k > 1 ? ", " : "") + axes[k].key + " = " + text_of(points[g][k]);
        blocks << "$g" << g << " << EOD\n";
        for (size_t i = g; i < points.size(); i += groups)
          if (jobs[i].error.empty())
            blocks << points[i][0].get<double>() << " " << jobs[i].result.scalar(names[0]) << "\n";
        blocks << "EOD\n";
        plot << (g ? ", " : "") << "$g" << g << " using 1:2 with linespoints lw 2 pt 7 title '"
             << (title.empty() ? names[0] : title) << "'";
      }
      gp << "\n" << blocks.str() << "plot " << plot.str();
      gp << "\n";
      clumplib::atomic_write((out / "sweep.gp").string(), gp.str());
      if (!run_gnuplot(out, "sweep.gp", "2>/dev/null"))
        std::cerr << "note: gnuplot could not draw sweep.png (the table is in sweep.csv)\n";
    }
    std::printf("%zu grid points (%d failed) -> %s\n", points.size(), failed, a->out.c_str());
    return failed ? kExitPartial : kExitOk;
  };
}

}  // namespace rockclump_cli
