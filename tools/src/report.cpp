#include "report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "cli_common.h"
#include "clumplib/atomic_write.h"
#include "dem/diagnose.h"
#include "dem/measured.h"

namespace rockclump_cli {
namespace {

namespace fs = std::filesystem;

// RFC 4648 base64 (for images inlined as data: URIs): each 3 bytes become 4 characters, a
// short last group is padded with '='. (Unsigned: the usual running-int version shifts its
// accumulator left past the sign bit, which is undefined behaviour.)
std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (size_t i = 0; i < in.size(); i += 3) {
    const size_t n = std::min<size_t>(3, in.size() - i);
    uint32_t g = 0;
    for (size_t k = 0; k < 3; ++k)
      g = (g << 8) | (k < n ? static_cast<unsigned char>(in[i + k]) : 0u);
    for (size_t k = 0; k < 4; ++k) out.push_back(k <= n ? t[(g >> (18 - 6 * k)) & 0x3F] : '=');
  }
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s)
    o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return o;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// Coetzee & Nel (2014), Table 1: % of sample, Rmin, Rmax, Rave (mm).
const std::map<std::string, std::array<double, 4>> kStudyTable1 = {
    {"equant", {16, 10.4, 17.0, 13.2}},
    {"long", {20, 13.9, 21.2, 15.6}},
    {"flat", {24, 9.8, 19.3, 16.3}},
    {"intermediate", {40, 10.4, 21.3, 16.1}}};

// Every number the page shows from a JSON output carries data-json="FILE#/pointer", so a test
// (tests/tools/test_report_browser.cpp) can check it against that file.
std::string g4(double v) { return fmt("%.4g", v); }

nlohmann::json load(const fs::path& p) {
  if (!fs::exists(p)) return nullptr;
  try {
    return nlohmann::json::parse(std::ifstream(p));
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

// A table cell holding j[pointer] of file, or "-" when absent or not a number.
std::string cell(const nlohmann::json& j, const std::string& file, const std::string& pointer) {
  const nlohmann::json::json_pointer ptr(pointer);
  if (j.is_null() || !j.contains(ptr) || !j.at(ptr).is_number()) return "<td>-</td>";
  return "<td data-json='" + file + "#" + pointer + "'>" + g4(j.at(ptr).get<double>()) + "</td>";
}

std::string img_tag(const fs::path& png, const std::string& alt) {
  if (!fs::exists(png)) return "<p class='notyet'>" + esc(alt) + ": the picture is missing.</p>\n";
  return "<img alt='" + esc(alt) + "' src='data:image/png;base64," + base64(slurp(png)) + "'>\n";
}

// Writes out/<stem>.gp and renders out/<stem>.png with gnuplot; returns the img tag or a note.
std::string gnuplot_png(const fs::path& out, const std::string& stem, const std::string& body,
                        const std::string& alt, int w = 760, int h = 440) {
  std::ostringstream gp;
  // Run in `out` with its files named alone, so that no path of the user's (which may hold a
  // quote) is inside a gnuplot string; the script also runs from a copy of the folder.
  gp << "set terminal pngcairo size " << w << "," << h << " font 'sans,10'\nset output '" << stem
     << ".png'\nset datafile separator ','\n"
     << body;
  clumplib::atomic_write((out / (stem + ".gp")).string(), gp.str());
  fs::remove(out / (stem + ".png"));
  if (!run_gnuplot(out, stem + ".gp", "2>>gnuplot.log") || !fs::exists(out / (stem + ".png")))
    return "<p class='notyet'>" + esc(alt) +
           ": gnuplot could not draw the plot (gnuplot.log)</p>\n";
  return img_tag(out / (stem + ".png"), alt);
}

void write_csv(const fs::path& file, const std::vector<std::string>& columns,
               const std::vector<std::vector<std::string>>& rows) {
  std::ostringstream o;
  for (size_t i = 0; i < columns.size(); ++i) o << (i ? "," : "") << columns[i];
  o << "\n";
  for (const auto& r : rows) {
    for (size_t i = 0; i < r.size(); ++i) o << (i ? "," : "") << r[i];
    o << "\n";
  }
  clumplib::atomic_write(file.string(), o.str());
}

std::string num_or_empty(const nlohmann::json& v) {
  return v.is_number() ? fmt("%.9g", v.get<double>()) : "";
}

// The reduced box's bulk density corrected to the measured data's size (docs/calibration.md).
std::string size_correction_note(const nlohmann::json& cal) {
  const nlohmann::json sc = cal.value("size_correction", nlohmann::json::object());
  std::ostringstream h;
  if (!sc.value("applied", false)) {
    h << "<p>The lab's bulk densities are not corrected for its smaller box (the measured data "
         "are of the same size, or the run was <code>--quick</code>): a reduced box packs "
         "looser than the lab's.</p>\n";
    return h.str();
  }
  auto span = [&](const char* key, double v) {
    std::ostringstream s;
    s << "<span data-json='calibration.json#/size_correction/" << key << "'>" << g4(v) << "</span>";
    return s.str();
  };
  h << "<p>A reduced box packs looser than the lab's, so the lab's bulk densities and solid "
       "fractions are multiplied by "
    << span("factor", sc.value("factor", 1.0)) << ": the fill test with the start's "
    << "microproperties gave "
    << span("measured_size_bulk_density_kg_m3", sc.value("measured_size_bulk_density_kg_m3", 0.0))
    << " kg/m3 at the measured data's size and "
    << span("lab_size_bulk_density_kg_m3", sc.value("lab_size_bulk_density_kg_m3", 0.0))
    << " kg/m3 at " << sc.value("lab_particles", 0) << " clumps.</p>\n";
  return h.str();
}

// Tables 2 and 3 of one calibration (the study's form), with their CSV files.
std::string calibration_tables(const fs::path& out, const nlohmann::json& cal,
                               const std::string& method) {
  const std::string base = "/tables/" + method;
  const nlohmann::json::json_pointer bp(base);
  if (cal.is_null() || !cal.contains(bp)) return "";
  const auto& t = cal.at(bp);
  std::ostringstream h;
  h << "<h3>" << method << " (" << t.value("lab_runs", 0) << " lab runs"
    << (t.value("converged", false) ? "" : ", not converged") << ")</h3>\n";
  h << "<table id='table2_" << method
    << "'><tr><th>microproperty (Table 2)</th><th>initial</th><th>final</th></tr>\n";
  std::vector<std::vector<std::string>> rows2, rows3;
  for (size_t i = 0; i < t["microproperties"].size(); ++i) {
    const auto& r = t["microproperties"][i];
    const std::string p = base + "/microproperties/" + std::to_string(i);
    h << "<tr><td>" << esc(r["name"].get<std::string>()) << "</td>"
      << cell(cal, "calibration.json", p + "/initial")
      << cell(cal, "calibration.json", p + "/final") << "</tr>\n";
    rows2.push_back({r["name"], num_or_empty(r["initial"]), num_or_empty(r["final"])});
  }
  h << "</table>\n<table id='table3_" << method
    << "'><tr><th>response (Table 3)</th><th>measured</th><th>initial</th><th>error %</th>"
       "<th>final</th><th>error %</th><th></th></tr>\n";
  for (size_t i = 0; i < t["responses"].size(); ++i) {
    const auto& r = t["responses"][i];
    const std::string p = base + "/responses/" + std::to_string(i);
    h << "<tr><td>" << esc(r["name"].get<std::string>()) << "</td>"
      << cell(cal, "calibration.json", p + "/measured")
      << cell(cal, "calibration.json", p + "/initial")
      << cell(cal, "calibration.json", p + "/initial_error_pct")
      << cell(cal, "calibration.json", p + "/final")
      << cell(cal, "calibration.json", p + "/final_error_pct") << "<td>"
      << (r.value("fitted", false) ? "calibrated" : "predicted") << "</td></tr>\n";
    rows3.push_back({r["name"], num_or_empty(r["measured"]), num_or_empty(r["initial"]),
                     num_or_empty(r["final"]), r.value("fitted", false) ? "1" : "0"});
  }
  h << "</table>\n";
  write_csv(out / ("table2_" + method + ".csv"), {"microproperty", "initial", "final"}, rows2);
  write_csv(out / ("table3_" + method + ".csv"),
            {"response", "measured", "initial", "final", "calibrated"}, rows3);
  return h.str();
}

// The sweeps of the stepwise calibration, one panel per (microproperty, response): Fig. 6.
std::string sweeps_plot(const fs::path& out, const nlohmann::json& cal,
                        const dem::MeasuredData& measured) {
  if (cal.is_null() || !cal.contains("sweeps") || cal["sweeps"].empty()) return "";
  std::vector<std::vector<std::string>> rows;
  const auto& sw = cal["sweeps"];
  std::ostringstream gp;
  const int panels = static_cast<int>(sw.size());
  const int cols = panels > 2 ? 2 : panels, lines = (panels + cols - 1) / cols;
  gp << "set multiplot layout " << lines << "," << cols
     << " title 'Calibration sweeps, one microproperty at a time (cf. Coetzee and Nel 2014, Fig. "
        "6)'\nset grid\nunset key\n";
  for (int k = 0; k < panels; ++k) {
    const std::string param = sw[k]["parameter"], key = sw[k]["response"];
    int sweep = 0;
    for (const auto& pts : sw[k]["sweeps"]) {
      for (const auto& pt : pts)
        rows.push_back(
            {param, key, std::to_string(sweep), num_or_empty(pt[0]), num_or_empty(pt[1])});
      ++sweep;
    }
    gp << "set xlabel '" << param << "' noenhanced\nset ylabel '" << key
       << "' noenhanced\nset xtics rotate by -30\n";
    if (param == "kn_N_m") gp << "set logscale x\n";
    gp << "plot 'sweeps.csv' skip 1 using (strcol(1) eq '" << param << "' && strcol(2) eq '" << key
       << "' ? $4 : NaN):5:($3+1) with linespoints lw 2 pt 7 lc variable";
    if (const dem::Response* r = measured.find(key))
      gp << ", " << r->value << " with lines dt 2 lw 2 lc rgb 'black'";
    gp << "\nunset logscale x\n";
  }
  gp << "unset multiplot\n";
  write_csv(out / "sweeps.csv", {"microproperty", "response", "sweep", "value", "response_value"},
            rows);
  return gnuplot_png(out, "sweeps", gp.str(), "calibration sweeps", 760, 330 * lines + 40) +
         "<p>Each line is one sweep of the microproperty with the others held; the dashed line is "
         "the measured response. The colour is the pass.</p>\n";
}

std::string experiments_section(const fs::path& out, const nlohmann::json& ex,
                                const dem::MeasuredData& measured) {
  std::ostringstream h;
  h << "<h2>The lab tests with the calibrated properties</h2>\n";
  if (ex.is_null())
    return h.str() + "<p class='notyet'>Not run: the calibration did not finish.</p>\n";
  h << "<p>Each test with about " << ex.value("particles", 0)
    << " clumps (the containers scaled to hold them; docs/experiments.md). Stiffnesses are "
       "given at the study's full size.</p>\n<table id='experiments'><tr><th>test</th>"
       "<th>quantity</th><th>simulated</th><th>measured</th></tr>\n";
  std::vector<std::vector<std::string>> rows;
  if (ex.contains("results"))
    for (auto t = ex["results"].begin(); t != ex["results"].end(); ++t)
      for (auto q = t.value().begin(); q != t.value().end(); ++q) {
        if (!q.value().is_number() || q.key() == "sphere_steps") continue;
        const dem::Response* m = measured.find(t.key() + "." + q.key());
        h << "<tr><td>" << t.key() << "</td><td>" << q.key() << "</td>"
          << cell(ex, "experiments.json", "/results/" + t.key() + "/" + q.key()) << "<td>"
          << (m ? g4(m->value) : "") << "</td></tr>\n";
        rows.push_back({t.key(), q.key(), num_or_empty(q.value()), m ? g4(m->value) : ""});
      }
  h << "</table>\n";
  write_csv(out / "experiments.csv", {"test", "quantity", "simulated", "measured"}, rows);
  if (ex.contains("errors"))
    for (auto e = ex["errors"].begin(); e != ex["errors"].end(); ++e)
      h << "<p class='notyet'>" << e.key() << " failed: " << esc(e.value().get<std::string>())
        << "</p>\n";
  // Compression: the load-displacement curve at the study's full size.
  const nlohmann::json::json_pointer cp("/curves/compression.load_displacement");
  const nlohmann::json::json_pointer kp("/results/compression");
  if (ex.contains(cp) && ex.contains(kp)) {
    const auto& r = ex.at(kp);
    const double k = r.value("bulk_stiffness_N_m", 0.0),
                 kf = r.value("bulk_stiffness_full_size_N_m", 0.0);
    const double s = kf > 0 ? k / kf : 1;  // length scale of the reduced sample
    std::vector<std::vector<std::string>> c;
    // The start and end of cycle 2's loading branch, for the measured slope's line.
    // Displacements from the start of cycle 1 (the settling under the preload left out).
    double d0 = NAN, f0 = NAN, d1 = NAN, start = NAN;
    for (const auto& row : ex.at(cp)["rows"]) {
      if (row[0].get<double>() < 1) continue;
      if (std::isnan(start)) start = row[3].get<double>();
      const double disp_mm = (row[3].get<double>() - start) / s * 1e3;
      const double load_kN = row[2].get<double>() / (s * s) / 1e3;
      c.push_back({fmt("%g", row[0].get<double>()), fmt("%g", row[1].get<double>()),
                   fmt("%.6g", load_kN), fmt("%.6g", disp_mm)});
      if (row[0].get<double>() == 2 && row[1].get<double>() == 1) {
        if (std::isnan(d0)) d0 = disp_mm, f0 = load_kN;
        d1 = disp_mm;
      }
    }
    write_csv(out / "compression_curve.csv", {"cycle", "loading", "load_kN", "displacement_mm"}, c);
    std::ostringstream gp;
    gp << "set xlabel 'lid displacement from the start of cycle 1 (mm, full size)'\nset ylabel "
          "'lid load (kN, full size)'\n"
       << "set grid\nset key top left\nset title 'Confined compression, three load cycles'\n"
       << "plot 'compression_curve.csv' skip 1 using 4:3 with linespoints lw 2 pt 7 ps 0.6 title "
          "'simulated'";
    const dem::Response* m = measured.find("compression.bulk_stiffness_full_size_N_m");
    if (m && std::isfinite(d0) && d1 > d0) {
      // kN per mm is N/m / 1e6.
      write_csv(out / "compression_measured_slope.csv", {"displacement_mm", "load_kN"},
                {{fmt("%.6g", d0), fmt("%.6g", f0)},
                 {fmt("%.6g", d1), fmt("%.6g", f0 + m->value / 1e6 * (d1 - d0))}});
      gp << ", 'compression_measured_slope.csv' skip 1 using 1:2 with lines dt 2 lw 2 lc rgb "
            "'black' title 'measured mean loading "
            "slope'";
    }
    for (const auto& mc : measured.curves)
      if (mc.experiment == "compression") {
        std::vector<std::vector<std::string>> mr;
        int li = -1, di = -1;
        for (size_t i = 0; i < mc.curve.columns.size(); ++i) {
          if (mc.curve.columns[i] == "load_N") li = static_cast<int>(i);
          if (mc.curve.columns[i] == "displacement_m") di = static_cast<int>(i);
        }
        if (li < 0 || di < 0) continue;
        for (const auto& row : mc.curve.rows)
          mr.push_back({fmt("%.6g", row[li] / 1e3), fmt("%.6g", row[di] * 1e3)});
        write_csv(out / "compression_measured.csv", {"load_kN", "displacement_mm"}, mr);
        gp << ", 'compression_measured.csv' skip 1 using 2:1 with points pt 6 title 'measured'";
      }
    gp << "\n";
    h << "<h3>Compression</h3>\n"
      << gnuplot_png(out, "compression", gp.str(), "compression curve")
      << "<p>The study gives its measured curve only as a figure; its mean loading slope of "
         "cycles 2 and 3 is drawn from the start of the simulated cycle 2. A measured-data file "
         "with a compression curve is drawn as points.</p>\n";
  }
  // Hopper: mass in the hopper against time, per opening.
  const nlohmann::json::json_pointer hp("/curves/hopper.mass_time");
  if (ex.contains(hp)) {
    std::vector<std::vector<std::string>> c;
    std::vector<double> openings;
    for (const auto& row : ex.at(hp)["rows"]) {
      c.push_back({fmt("%.2f", row[0].get<double>()), fmt("%.6g", row[1].get<double>()),
                   fmt("%.6g", row[2].get<double>())});
      if (std::find(openings.begin(), openings.end(), row[0].get<double>()) == openings.end())
        openings.push_back(row[0].get<double>());
    }
    write_csv(out / "hopper_mass_time.csv", {"opening_m", "time_s", "mass_kg"}, c);
    std::ostringstream gp;
    gp << "set xlabel 'time after opening (s)'\nset ylabel 'mass in the hopper (kg, reduced "
          "sample)'\nset grid\nset key top right\nset title 'Hopper discharge'\nplot ";
    for (size_t i = 0; i < openings.size(); ++i)
      gp << (i ? ", " : "") << "'hopper_mass_time.csv' skip 1 using (abs($1-" << openings[i]
         << ")<1e-6 ? $2 : NaN):3 with lines lw 2 "
         << "title 'opening " << fmt("%.2f", openings[i]) << " m'";
    gp << "\n";
    h << "<h3>Hopper discharge (the study's validation)</h3>\n"
      << gnuplot_png(out, "hopper", gp.str(), "hopper mass-time curves");
  }
  if (ex.contains("pictures")) {
    h << "<h3>Snapshots</h3>\n<div class='row'>";
    for (auto p = ex["pictures"].begin(); p != ex["pictures"].end(); ++p)
      h << "<figure>" << img_tag(out / p.value().get<std::string>(), p.key() + " snapshot")
        << "<figcaption>" << p.key()
        << (p.key() == "hopper" ? ": after the 0.15 m opening" : ": the pile")
        << "</figcaption></figure>";
    h << "</div>\n";
  }
  return h.str();
}

// The packed-bed tunnels (sec. 5.1): one row per tunnel, and each seen along its axis.
std::string tunnels_section(const fs::path& out, const nlohmann::json& ex) {
  std::ostringstream h;
  if (ex.is_null() || !ex.contains("tunnels")) return "";
  h << "<h3>Packed beds with tunnels (tube removal)</h3>\n<p>A horizontal tube 100 mm above "
       "the floor, the bed poured around it, the tube pulled out at 0.5 m/s. The free fraction "
       "is the part of the tube's cross-section one sees through along the tunnel (full from "
       "0.9, zero below 0.1); collapsed clumps reached into the tunnel and are then removed, "
       "as in the lab, before the tunnel is judged again (docs/experiments.md). The beds are "
       "shortened along the tunnel, so they are easier to see through than the study's; the "
       "study found the real bed mostly at zero visibility and every 15 mm tunnel under a "
       "scaled layer fully visible, over five beds each. One bed each here. In a layered bed, "
       "those from the top layer came down through the scaled layer before the tube was "
       "withdrawn (the study's own reading of its collapses; docs/experiments.md has a deeper "
       "scaled layer that keeps them out).</p>\n"
       "<table id='tunnels'><tr><th>tunnel</th><th>bed length (m)</th><th>with the tube</th>"
       "<th>free fraction</th><th>visibility</th><th>collapsed clumps</th>"
       "<th>of them from the top layer</th><th>after clearing</th></tr>\n";
  static const char* kClass[] = {"zero", "partial", "full"};
  std::vector<std::vector<std::string>> rows;
  for (auto t = ex["tunnels"].begin(); t != ex["tunnels"].end(); ++t) {
    const std::string p = "/tunnels/" + t.key() + "/";
    const int cls = static_cast<int>(t.value().value("visibility", 0.0));
    h << "<tr><td>" << esc(t.key()) << "</td>" << cell(ex, "experiments.json", p + "box_length_m")
      << cell(ex, "experiments.json", p + "free_fraction_with_tube")
      << cell(ex, "experiments.json", p + "free_fraction") << "<td>" << kClass[cls % 3] << "</td>"
      << cell(ex, "experiments.json", p + "collapsed_clumps")
      << (t.value().contains("collapsed_top_layer")
              ? cell(ex, "experiments.json", p + "collapsed_top_layer")
              : std::string("<td></td>"))
      << cell(ex, "experiments.json", p + "free_fraction_cleared") << "</tr>\n";
    auto value = [&](const char* k) {
      return t.value().contains(k) ? num_or_empty(t.value().at(k)) : std::string();
    };
    rows.push_back({t.key(), value("box_length_m"), value("free_fraction"), kClass[cls % 3],
                    value("collapsed_clumps"), value("collapsed_top_layer"),
                    value("free_fraction_cleared")});
  }
  h << "</table>\n";
  write_csv(out / "tunnels.csv",
            {"tunnel", "bed_length_m", "free_fraction", "visibility", "collapsed_clumps",
             "collapsed_top_layer", "free_fraction_cleared"},
            rows);
  if (ex.contains("tunnel_pictures")) {
    h << "<div class='row'>";
    for (auto p = ex["tunnel_pictures"].begin(); p != ex["tunnel_pictures"].end(); ++p)
      h << "<figure>" << img_tag(out / p.value().get<std::string>(), p.key() + " along its axis")
        << "<figcaption>" << esc(p.key()) << ": seen along the tunnel after the tube was "
        << "withdrawn</figcaption></figure>";
    h << "</div>\n";
  }
  return h.str();
}

std::string diagnosis_section(const fs::path& out, const nlohmann::json& dg,
                              const dem::MeasuredData& measured) {
  std::ostringstream h;
  h << "<h2>Diagnosis: what the calibrated model gets wrong, and why</h2>\n";
  if (dg.is_null()) {
    if (const std::string k = dem::unmeasured_baseline_key(measured); !k.empty())
      return h.str() + "<p class='notyet'>Not run: the measured data have no " + esc(k) +
             ", and the diagnosis calibrates the study's model on bulk density, angle of "
             "repose, bulk stiffness and wall friction.</p>\n";
    return h.str() + "<p class='notyet'>Not run, or it failed (see the run's output).</p>\n";
  }
  h << "<p>The study's model (linear contact, no rolling resistance, overlaps counted twice in "
       "the mass) calibrated on bulk density, angle of repose, bulk stiffness and wall friction; "
       "every candidate extension re-calibrated and scored by chi<sup>2</sup> plus ln(n) per "
       "free parameter (docs/calibration.md), with "
    << dg.value("particles", 0) << " clumps per test.</p>\n"
    << "<p class='verdict'>Cause: <b id='cause'>" << esc(dg.value("cause", std::string("none")))
    << "</b>; score gain over the baseline <span data-json='diagnosis.json#/gain/score'>"
    << g4(dg["gain"].value("score", 0.0))
    << "</span> (decisive above 10). Held-out chi<sup>2</sup>: baseline "
    << "<span data-json='diagnosis.json#/gain/heldout_chi2_baseline'>"
    << g4(dg["gain"].value("heldout_chi2_baseline", 0.0)) << "</span>, "
    << esc(dg.value("best_candidate", std::string())) << " "
    << "<span data-json='diagnosis.json#/gain/heldout_chi2_extended'>"
    << g4(dg["gain"].value("heldout_chi2_extended", 0.0)) << "</span>.</p>\n";
  h << "<table id='diagnosis'><tr><th>response</th><th>measured</th><th>initial</th>"
       "<th>baseline</th><th>error %</th><th>"
    << esc(dg.value("best_candidate", std::string("extended")))
    << "</th><th>error %</th><th>noise %</th></tr>\n";
  std::vector<std::vector<std::string>> rows;
  if (dg.contains("findings"))
    for (size_t i = 0; i < dg["findings"].size(); ++i) {
      const auto& f = dg["findings"][i];
      const std::string p = "/findings/" + std::to_string(i);
      h << "<tr><td>" << esc(f["response"].get<std::string>()) << "</td>"
        << cell(dg, "diagnosis.json", p + "/measured") << cell(dg, "diagnosis.json", p + "/initial")
        << cell(dg, "diagnosis.json", p + "/baseline")
        << cell(dg, "diagnosis.json", p + "/baseline_error_pct")
        << cell(dg, "diagnosis.json", p + "/extended")
        << cell(dg, "diagnosis.json", p + "/extended_error_pct")
        << cell(dg, "diagnosis.json", p + "/noise_pct") << "</tr>\n";
      rows.push_back({f["response"], num_or_empty(f["measured"]), num_or_empty(f["initial"]),
                      num_or_empty(f["baseline"]), num_or_empty(f["extended"]),
                      num_or_empty(f["noise_pct"])});
    }
  h << "</table>\n";
  write_csv(out / "diagnosis.csv",
            {"response", "measured", "initial", "baseline", "extended", "noise_pct"}, rows);
  h << "<table id='models'><tr><th>model</th><th>chi<sup>2</sup></th><th>score</th>"
       "<th>free microproperties</th></tr>\n<tr><td>baseline</td>"
    << cell(dg, "diagnosis.json", "/baseline/chi2") << cell(dg, "diagnosis.json", "/baseline/score")
    << "<td>" << esc(dg["baseline"]["free"].dump()) << "</td></tr>\n";
  if (dg.contains("candidates"))
    for (size_t i = 0; i < dg["candidates"].size(); ++i) {
      const std::string p = "/candidates/" + std::to_string(i);
      h << "<tr><td>" << esc(dg["candidates"][i]["name"].get<std::string>()) << "</td>"
        << cell(dg, "diagnosis.json", p + "/chi2") << cell(dg, "diagnosis.json", p + "/score")
        << "<td>" << esc(dg["candidates"][i]["free"].dump()) << "</td></tr>\n";
    }
  h << "</table>\n<h3>What the baseline gets wrong</h3>\n<ul>";
  if (!dg.contains("patterns") || dg["patterns"].empty()) h << "<li>nothing beyond the noise</li>";
  for (const auto& p : dg.value("patterns", nlohmann::json::array()))
    h << "<li>" << esc(p.get<std::string>()) << "</li>";
  h << "</ul>\n";
  for (const auto& n : dg.value("notes", nlohmann::json::array()))
    h << "<p class='note'>" << esc(n.get<std::string>()) << "</p>\n";
  return h.str();
}

}  // namespace

void write_report(const fs::path& out, const clumplib::Library& lib,
                  const dem::MeasuredData& measured) {
  const nlohmann::json inspect = load(out / "inspect.json");
  const nlohmann::json pictures = load(out / "pictures.json");
  const nlohmann::json cal = load(out / "calibration.json");
  const nlohmann::json ex = load(out / "experiments.json");
  const nlohmann::json dg = load(out / "diagnosis.json");
  const nlohmann::json run = load(out / "run.json");
  const std::vector<std::string> classes = {"equant", "long", "flat", "intermediate"};
  // Table 1 (ours), as JSON and CSV; the page shows exactly these numbers.
  nlohmann::json t1 = nlohmann::json::object();
  std::ostringstream t1csv;
  t1csv << "class,percent,rmin_mm,rmax_mm,rave_mm,count\n";
  for (const auto& c : classes) {
    if (!lib.classes.count(c)) continue;
    const auto& s = lib.classes.at(c);
    t1[c] = {{"percent", fmt("%.0f", 100 * s.fraction)},
             {"rmin_mm", fmt("%.1f", s.rmin_m * 1e3)},
             {"rmax_mm", fmt("%.1f", s.rmax_m * 1e3)},
             {"rave_mm", fmt("%.1f", s.rave_m * 1e3)},
             {"count", s.count}};
    t1csv << c << "," << t1[c]["percent"].get<std::string>() << ","
          << t1[c]["rmin_mm"].get<std::string>() << "," << t1[c]["rmax_mm"].get<std::string>()
          << "," << t1[c]["rave_mm"].get<std::string>() << "," << s.count << "\n";
  }
  clumplib::atomic_write((out / "table1.json").string(), t1.dump(1) + "\n");
  clumplib::atomic_write((out / "table1.csv").string(), t1csv.str());

  // Volume error and missing + excess against N per class (medians): the study's Fig. 5.
  nlohmann::json ve = nlohmann::json::object();
  std::ostringstream vecsv;
  vecsv << "class,spheres,volume_error_pct,missing_plus_excess_pct\n";
  for (const auto& c : classes)
    for (int n : lib.fit.spheres) {
      std::vector<double> e, me;
      for (const auto& t : lib.templates)
        if (t.shape_class == c)
          if (const auto* k = t.with_spheres(n)) {
            e.push_back(k->clump.metrics.volume_error_pct);
            me.push_back(k->clump.metrics.missing_volume_pct + k->clump.metrics.excess_volume_pct);
          }
      if (e.empty()) continue;
      ve[c][std::to_string(n)] = {{"volume_error_pct", fmt("%.2f", median(e))},
                                  {"missing_plus_excess_pct", fmt("%.2f", median(me))}};
      vecsv << c << "," << n << "," << fmt("%.2f", median(e)) << "," << fmt("%.2f", median(me))
            << "\n";
    }
  clumplib::atomic_write((out / "volume_error.json").string(), ve.dump(1) + "\n");
  clumplib::atomic_write((out / "volume_error.csv").string(), vecsv.str());

  // The plot, by gnuplot, from the CSV.
  std::string png_b64;
  {
    std::ostringstream gp;
    gp << "set terminal pngcairo size 720,420 font 'sans,11'\nset output 'volume_error.png'"
       << "\nset datafile separator ','\nset key outside right\nset xlabel 'spheres per clump'\n"
       << "set ylabel 'median missing + excess volume (%)'\nset grid\nset logscale x\nset xrange "
          "[8:95]\nset xtics (10, 35, 75)\n"
       << "set title 'Clump volume error against spheres per clump (cf. Coetzee and Nel 2014, Fig. "
          "5)'\nplot ";
    bool first = true;
    for (const auto& c : classes) {
      if (!ve.contains(c)) continue;
      gp << (first ? "" : ", ") << "'volume_error.csv' skip 1 using (strcol(1) eq '" << c
         << "' ? $2 : NaN):4 with linespoints lw 2 pt 7 title '" << c << "'";
      first = false;
    }
    gp << "\n";
    clumplib::atomic_write((out / "volume_error.gp").string(), gp.str());
    if (run_gnuplot(out, "volume_error.gp", "2>gnuplot.log") &&
        fs::exists(out / "volume_error.png"))
      png_b64 = base64(slurp(out / "volume_error.png"));
  }

  std::ostringstream h;
  h << "<!doctype html><html><head><meta charset='utf-8'><title>rockclump report</title><style>"
       "body{font-family:sans-serif;max-width:60em;margin:2em "
       "auto;color:#222}table{border-collapse:collapse;margin:1em 0}"
       "td,th{border:1px solid #bbb;padding:.3em "
       ".7em;text-align:right}th{background:#eee}td:first-child{text-align:left}"
       ".notyet{color:#a40}img{max-width:100%}figure{margin:1em 0}figcaption{color:#555;"
       "font-size:.9em}.row{display:flex;gap:1em}.row figure{flex:1}"
       ".verdict{font-size:1.15em;background:#f4f1e8;padding:.5em}</style></head><body>\n";
  h << "<h1>rockclump report</h1>\n<p>" << lib.templates.size() << " clump templates from "
    << inspect.size() << " scans; particle density " << lib.particle_density_kg_m3
    << " kg/m<sup>3</sup>.</p>\n";
  if (!run.is_null()) {
    // 0 clumps: the study's full-size containers.
    auto clumps = [](int n) {
      return n == 0 ? std::string("full-size containers")
                    : "about " + std::to_string(n) + " clumps";
    };
    h << "<p>Lab tests: " << clumps(run.value("lab_particles", 0))
      << " per test in the calibration and the diagnosis (" << run.value("calibration_rounds", 0)
      << " rounds), " << clumps(run.value("experiment_particles", 0))
      << " in the lab tests with the calibrated properties; the study's containers held "
         "thousands, and a test at full size takes hours (<code>rockclump experiment</code> "
         "without <code>--particles</code>).</p>\n";
    if (run.value("quick", false))
      h << "<p class='notyet'>A quick run: lab tests this small give a pile of a few clumps, so "
           "the angle of repose, and the friction calibrated from it, are mostly noise (see the "
           "noise column of the diagnosis). Run without <code>--quick</code> for numbers to "
           "use.</p>\n";
  }
  h << "<h2>Shape classes and sizes (the study's Table 1)</h2>\n<table "
       "id='table1'><tr><th>class</th><th>% (ours)</th>"
       "<th>R<sub>min</sub> mm</th><th>R<sub>max</sub> mm</th><th>R<sub>ave</sub> mm</th><th>% "
       "(study)</th>"
       "<th>R<sub>min</sub></th><th>R<sub>max</sub></th><th>R<sub>ave</sub></th></tr>\n";
  for (const auto& c : classes) {
    const auto& st = kStudyTable1.at(c);
    h << "<tr><td>" << c << "</td>";
    if (t1.contains(c))
      h << "<td>" << t1[c]["percent"].get<std::string>() << "</td><td>"
        << t1[c]["rmin_mm"].get<std::string>() << "</td><td>" << t1[c]["rmax_mm"].get<std::string>()
        << "</td><td>" << t1[c]["rave_mm"].get<std::string>() << "</td>";
    else
      h << "<td>0</td><td>-</td><td>-</td><td>-</td>";
    h << "<td>" << st[0] << "</td><td>" << st[1] << "</td><td>" << st[2] << "</td><td>" << st[3]
      << "</td></tr>\n";
  }
  h << "</table>\n<p>Classes by Zingg's 2/3 rule on the inertia-axis extents "
       "(docs/shapefit.md).</p>\n";
  h << "<h2>Clump accuracy against spheres per clump</h2>\n";
  if (!png_b64.empty())
    h << "<img alt='volume error against N' src='data:image/png;base64," << png_b64 << "'>\n";
  else
    h << "<p class='notyet'>gnuplot was not available: the plot is missing (the table below has "
         "its "
         "numbers).</p>\n";
  h << "<table id='volume_error'><tr><th>class</th><th>N</th><th>median volume error %</th>"
       "<th>median missing + excess %</th></tr>\n";
  for (const auto& c : classes)
    if (ve.contains(c))
      for (int n : lib.fit.spheres)
        if (ve[c].contains(std::to_string(n)))
          h << "<tr><td>" << c << "</td><td>" << n << "</td><td>"
            << ve[c][std::to_string(n)]["volume_error_pct"].get<std::string>() << "</td><td>"
            << ve[c][std::to_string(n)]["missing_plus_excess_pct"].get<std::string>()
            << "</td></tr>\n";
  h << "</table>\n";
  std::ostringstream bad;
  for (const auto& r : inspect)
    if (r.contains("error"))
      bad << "<li><code>" << esc(r["file"].get<std::string>())
          << "</code>: " << esc(r["error"].get<std::string>()) << "</li>\n";
  if (!bad.str().empty())
    h << "<h2>Scans that could not be used</h2>\n<ul>" << bad.str() << "</ul>\n";
  h << "<h2>Exports</h2>\n<p>The library for other DEM codes, in <code>exports/</code>: "
       "<code>liggghts_n10</code>, <code>lammps_n10</code> (MPI), <code>yade_n10</code>, "
       "<code>pfc3d_n10</code> with the 10-sphere clumps and the rock's own mass, centre of mass "
       "and inertia, each with an example pour; <code>vtk_n*</code> with every clump and its scan "
       "for ParaView (open <code>library.vtm</code>).</p>\n";
  // Pictures: the scans beside their clumps.
  h << "<h2>Scans and their clumps</h2>\n";
  if (pictures.is_array())
    for (size_t i = 0; i < pictures.size(); ++i) {
      const auto& p = pictures[i];
      h << "<figure>";
      if (p.contains("png"))
        h << img_tag(out / p["png"].get<std::string>(), p["template"].get<std::string>());
      else
        h << "<p class='notyet'>" << esc(p.value("error", std::string("not rendered"))) << "</p>";
      h << "<figcaption>" << esc(p["template"].get<std::string>()) << " ("
        << esc(p["shape_class"].get<std::string>()) << "): the scan, then";
      for (size_t k = 0; k < p["spheres"].size(); ++k)
        h << (k ? "," : "") << " " << p["spheres"][k].get<int>() << " spheres (missing + excess "
          << "<span data-json='pictures.json#/" << i << "/missing_plus_excess_pct/" << k << "'>"
          << g4(p["missing_plus_excess_pct"][k].get<double>()) << "</span> %)";
      h << "</figcaption></figure>\n";
    }
  h << "<h2>Calibration to the measured data</h2>\n";
  if (cal.is_null()) {
    h << "<p class='notyet'>Not run, or it failed (see the run's output).</p>\n";
  } else {
    h << "<p>Measured data: <code>" << esc(cal.value("measured", std::string()))
      << "</code>. Lab runs with about " << cal.value("particles", 0)
      << " clumps per test. First the study's procedure (one microproperty at a time, by sweeps "
         "and linear interpolation), then all together by NLopt on a surrogate of those runs "
         "(docs/calibration.md). The experiments below use the joint result "
         "(<code>properties.json</code>).</p>\n"
      << size_correction_note(cal) << calibration_tables(out, cal, "stepwise")
      << calibration_tables(out, cal, "joint") << sweeps_plot(out, cal, measured);
  }
  h << experiments_section(out, ex, measured) << tunnels_section(out, ex);
  h << diagnosis_section(out, dg, measured);
  // The page checks its own pictures once loaded: a browser test reads these attributes.
  h << "<script>window.addEventListener('load',function(){var ok=0,bad=0;"
       "document.querySelectorAll('img').forEach(function(i){(i.complete&&i.naturalWidth>0)?ok++:"
       "bad++;});document.body.setAttribute('data-images-loaded',ok);"
       "document.body.setAttribute('data-images-broken',bad);});</script>\n</body></html>\n";
  clumplib::atomic_write((out / "report.html").string(), h.str());
}

}  // namespace rockclump_cli
