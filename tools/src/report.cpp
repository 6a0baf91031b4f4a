#include "report.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "clumplib/atomic_write.h"

namespace rockclump_cli {
namespace {

namespace fs = std::filesystem;

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  int val = 0, bits = -6;
  for (unsigned char c : in) {
    val = (val << 8) + c;
    bits += 8;
    while (bits >= 0) {
      out.push_back(t[(val >> bits) & 0x3F]);
      bits -= 6;
    }
  }
  if (bits > -6) out.push_back(t[((val << 8) >> (bits + 8)) & 0x3F]);
  while (out.size() % 4) out.push_back('=');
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

}  // namespace

void write_report(const fs::path& out, const clumplib::Library& lib,
                  const nlohmann::json& inspect) {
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
    gp << "set terminal pngcairo size 720,420 font 'sans,11'\nset output '"
       << (out / "volume_error.png").string()
       << "'\nset datafile separator ','\nset key outside right\nset xlabel 'spheres per clump'\n"
       << "set ylabel 'median missing + excess volume (%)'\nset grid\nset logscale x\nset xrange "
          "[8:95]\nset xtics (10, 35, 75)\n"
       << "set title 'Clump volume error against spheres per clump (cf. Coetzee and Nel 2014, Fig. "
          "5)'\nplot ";
    bool first = true;
    for (const auto& c : classes) {
      if (!ve.contains(c)) continue;
      gp << (first ? "" : ", ") << "'" << (out / "volume_error.csv").string()
         << "' skip 1 using (strcol(1) eq '" << c
         << "' ? $2 : NaN):4 with linespoints lw 2 pt 7 title '" << c << "'";
      first = false;
    }
    gp << "\n";
    clumplib::atomic_write((out / "volume_error.gp").string(), gp.str());
    const std::string cmd = "gnuplot '" + (out / "volume_error.gp").string() + "' 2>'" +
                            (out / "gnuplot.log").string() + "'";
    if (std::system(cmd.c_str()) == 0 && fs::exists(out / "volume_error.png"))
      png_b64 = base64(slurp(out / "volume_error.png"));
  }

  std::ostringstream h;
  h << "<!doctype html><html><head><meta charset='utf-8'><title>rockclump report</title><style>"
       "body{font-family:sans-serif;max-width:60em;margin:2em "
       "auto;color:#222}table{border-collapse:collapse;margin:1em 0}"
       "td,th{border:1px solid #bbb;padding:.3em "
       ".7em;text-align:right}th{background:#eee}td:first-child{text-align:left}"
       ".notyet{color:#a40}</style></head><body>\n";
  h << "<h1>rockclump report</h1>\n<p>" << lib.templates.size() << " clump templates from "
    << inspect.size() << " scans; particle density " << lib.particle_density_kg_m3
    << " kg/m<sup>3</sup>.</p>\n";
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
  h << "<h2 class='notyet'>Not yet in this version</h2>\n<p class='notyet'>"
       "Pictures of scans beside their clumps; the virtual lab tests (fill, repose, compression, "
       "wall friction, hopper, "
       "tunnels); calibration (the study's Tables 2 and 3) and the diagnosis. The library "
       "(library.json) can already be "
       "used with <code>rockclump simulate</code>.</p>\n</body></html>\n";
  clumplib::atomic_write((out / "report.html").string(), h.str());
}

}  // namespace rockclump_cli
