#include "measured_io.h"

#include <algorithm>
#include <cmath>
#include <iostream>

#include "cli_common.h"
#include "clumplib/library_io.h"
#include "dem/dem_error.h"
#include "dem/properties.h"
#include "json_params.h"

namespace rockclump_cli {

namespace {

constexpr const char* kFormat = "rockclump-measured";
constexpr int kVersion = 1;

double finite_number(const nlohmann::json& j, const std::string& where) {
  if (!j.is_number() || !std::isfinite(j.get<double>()))
    throw dem::DemError(where + ": must be a finite number", "");
  return j.get<double>();
}

dem::Response response(const nlohmann::json& j, const std::string& experiment,
                       const std::string& quantity, const std::string& where) {
  if (!j.is_object() || !j.contains("value") || !j.contains("uncertainty"))
    throw dem::DemError(where + ": must be {\"value\": V, \"uncertainty\": U}",
                        "U is one standard uncertainty, in the unit of V");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "value" && it.key() != "uncertainty" && it.key() != "note")
      throw dem::DemError(where + "/" + it.key() + ": unknown key", "value, uncertainty, note");
  dem::Response r;
  r.experiment = experiment;
  r.quantity = quantity;
  r.value = finite_number(j["value"], where + "/value");
  r.uncertainty = finite_number(j["uncertainty"], where + "/uncertainty");
  if (!(r.uncertainty > 0))
    throw dem::DemError(where + "/uncertainty: must be positive", "a measurement has some");
  if (r.value == 0) throw dem::DemError(where + "/value: must not be 0", "");
  const std::string bad = dem::implausible(r.key(), r.value);
  if (!bad.empty()) throw dem::DemError(where + "/value: " + bad, "docs/calibration.md");
  // An uncertainty of more than a thousand times the value says nothing of it (a scattering
  // response's seed spread is a few times its value), and one of 1e308 overflowed when squared
  // (the likelihood's sigma^2, docs/calibration.md).
  if (r.uncertainty > 1000 * std::abs(r.value))
    throw dem::DemError(where + "/uncertainty: more than a thousand times the value",
                        "one standard uncertainty, in the unit of the value");
  return r;
}

dem::Curve curve(const nlohmann::json& j, const std::string& name, const std::string& where) {
  if (!j.is_object() || !j.contains("columns") || !j.contains("rows") || !j["columns"].is_array() ||
      !j["rows"].is_array())
    throw dem::DemError(where + ": a curve is {\"columns\": [...], \"rows\": [[...], ...]}", "");
  dem::Curve c;
  c.name = name;
  for (const auto& s : j["columns"]) {
    if (!s.is_string()) throw dem::DemError(where + "/columns: must be names", "");
    c.columns.push_back(s.get<std::string>());
  }
  for (size_t i = 0; i < j["rows"].size(); ++i) {
    const auto& row = j["rows"][i];
    const std::string w = where + "/rows/" + std::to_string(i);
    if (!row.is_array() || row.size() != c.columns.size())
      throw dem::DemError(w + ": must have one number per column", "");
    std::vector<double> v;
    for (size_t k = 0; k < row.size(); ++k) v.push_back(finite_number(row[k], w));
    c.rows.push_back(v);
  }
  return c;
}

nlohmann::json value_json(const dem::Response& r) {
  return {{"value", r.value}, {"uncertainty", r.uncertainty}};
}

}  // namespace

dem::MeasuredData read_measured(const std::string& path, int* particles_out) {
  return measured_from_json(read_json_file(path), path, particles_out);
}

dem::MeasuredData measured_from_json(const nlohmann::json& j, const std::string& path,
                                     int* particles_out) {
  const std::string w = path + ": ";
  if (!j.is_object()) throw dem::DemError(w + "must be a JSON object", "");
  // (value() would throw nlohmann's type_error for a format that is not a string.)
  if (!j.contains("format") || !j["format"].is_string() || j["format"] != kFormat)
    throw dem::DemError(w + "/format: not a measured-data file",
                        std::string("\"format\": \"") + kFormat + "\"");
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"] != kVersion)
    throw dem::DemError(w + "/version: unsupported", "this rockclump reads version 1");
  const std::vector<std::string> known = dem::measurable_responses();
  dem::MeasuredData d;
  if (j.contains("source") && !j["source"].is_string())
    throw dem::DemError(w + "/source: must be a string", "where the numbers come from");
  d.source = j.value("source", "");
  int particles = 0;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string k = it.key();
    if (k == "format" || k == "version" || k == "source" || k == "notes") continue;
    if (k == "setup") {
      if (!it->is_object()) throw dem::DemError(w + "/setup: must be an object", "");
      if (it->contains("particles")) {
        const double p = finite_number((*it)["particles"], w + "/setup/particles");
        if (p < 0 || p != std::floor(p))
          throw dem::DemError(w + "/setup/particles: must be a whole number >= 0", "0: full size");
        particles = static_cast<int>(p);
      }
      continue;
    }
    if (k == "material") {
      if (!it->is_object()) throw dem::DemError(w + "/material: must be an object", "");
      for (auto m = it->begin(); m != it->end(); ++m) {
        const std::string mw = w + "/material/" + m.key();
        if (m.key() == "particle_density_kg_m3") {
          d.responses.push_back(response(*m, "material", m.key(), mw));
          if (!(d.responses.back().value > 0))
            throw dem::DemError(mw + "/value: must be positive", "the study measured 2610");
        } else if (m.key() == "equivalent_diameter_m") {
          d.equivalent_diameter_m = finite_number(*m, mw);
          if (!(d.equivalent_diameter_m > 0)) throw dem::DemError(mw + ": must be positive", "");
        } else if (m.key() == "class_fractions") {
          if (!m->is_object()) throw dem::DemError(mw + ": must be an object", "");
          for (auto c = m->begin(); c != m->end(); ++c) {
            const double f = finite_number(*c, mw + "/" + c.key());
            if (f < 0 || f > 1) throw dem::DemError(mw + "/" + c.key() + ": must be 0 to 1", "");
          }
        } else {
          throw dem::DemError(mw + ": unknown key",
                              "particle_density_kg_m3, equivalent_diameter_m, class_fractions");
        }
      }
      continue;
    }
    if (k != "tests") throw dem::DemError(w + "/" + k + ": unknown key", "docs/calibration.md");
    if (!it->is_object()) throw dem::DemError(w + "/tests: must be an object", "");
    for (auto t = it->begin(); t != it->end(); ++t) {
      const std::string tw = w + "/tests/" + t.key();
      const auto names = dem::experiment_names();
      if (std::find(names.begin(), names.end(), t.key()) == names.end())
        throw dem::DemError(tw + ": unknown test", "docs/calibration.md lists them");
      if (!t->is_object()) throw dem::DemError(tw + ": must be an object", "");
      for (auto q = t->begin(); q != t->end(); ++q) {
        const std::string qw = tw + "/" + q.key();
        if (q.key() == "setup") continue;  // free text and numbers describing the rig
        if (q.key() == "curves") {
          if (!q->is_object()) throw dem::DemError(qw + ": must be an object of curves", "");
          for (auto c = q->begin(); c != q->end(); ++c)
            d.curves.push_back({t.key(), curve(*c, c.key(), qw + "/" + c.key())});
          continue;
        }
        const std::string key = t.key() + "." + q.key();
        if (std::find(known.begin(), known.end(), key) == known.end())
          throw dem::DemError(qw + ": not a response the virtual lab measures",
                              "docs/calibration.md lists them");
        d.responses.push_back(response(*q, t.key(), q.key(), qw));
      }
    }
  }
  if (d.responses.empty()) throw dem::DemError(w + "holds no measured response", "");
  // (The material alone calibrates nothing: it is where the calibration starts. A file of it
  // went on to minutes of full-size fills before finding nothing to fit.)
  if (d.experiments().empty())
    throw dem::DemError(w + "/tests: holds no lab test's response, so there is nothing to "
                            "calibrate against",
                        "e.g. tests.fill.bulk_density_kg_m3 or tests.repose.angle_deg "
                        "(docs/calibration.md)");
  if (!d.find("material.particle_density_kg_m3"))
    throw dem::DemError(w + "/material/particle_density_kg_m3: missing",
                        "the calibration starts from the measured particle density");
  if (particles_out) *particles_out = particles;
  return d;
}

bool read_measured_and_library(const std::string& measured_path, const std::string& library_path,
                               dem::MeasuredData& d, int& particles, clumplib::Library& lib) {
  try {
    d = read_measured(measured_path, &particles);
  } catch (const dem::DemError& e) {
    print_located_error(e.what(), e.hint());
    return false;
  }
  return read_library_or_report(library_path, lib);
}

nlohmann::json measured_json(const dem::MeasuredData& d, int particles) {
  nlohmann::json j = {{"format", kFormat},
                      {"version", kVersion},
                      {"source", d.source},
                      {"setup", {{"particles", particles}}}};
  for (const dem::Response& r : d.responses) {
    if (r.experiment == "material")
      j["material"][r.quantity] = value_json(r);
    else
      j["tests"][r.experiment][r.quantity] = value_json(r);
  }
  if (d.equivalent_diameter_m > 0) j["material"]["equivalent_diameter_m"] = d.equivalent_diameter_m;
  for (const dem::MeasuredCurve& c : d.curves)
    j["tests"][c.experiment]["curves"][c.curve.name] = {{"columns", c.curve.columns},
                                                        {"rows", c.curve.rows}};
  return j;
}

dem::Microproperties read_microproperties(const std::string& path) {
  const nlohmann::json j = read_json_file(path);
  dem::read_properties(json_to_params(j, path));  // the full validation first
  dem::Microproperties m;
  m.particle_density_kg_m3 = j["particle_density_kg_m3"];
  m.mass_model = j["mass_model"];
  m.spheres_per_clump = j["spheres_per_clump"];
  const auto& c = j["contact"];
  m.normal = c.value("normal", "linear");
  if (m.normal == "hertz_mindlin") {
    m.youngs_modulus_Pa = c.value("youngs_modulus_Pa", m.youngs_modulus_Pa);
    m.poisson_ratio = c.value("poisson_ratio", m.poisson_ratio);
  } else if (m.normal == "linear") {
    m.kn_N_m = c.value("kn_N_m", m.kn_N_m);
    if (c.value("ks_N_m", m.kn_N_m) != m.kn_N_m)
      throw dem::DemError(path + ": /contact/ks_N_m: calibration takes ks = kn", "as the study");
  } else {
    throw dem::DemError(path + ": /contact/normal: calibration knows linear and hertz_mindlin", "");
  }
  m.friction = c.value("friction", 0.0);
  m.damping_ratio = c.value("damping_ratio", 0.0);
  if (c.contains("rolling") && c["rolling"].is_object() &&
      c["rolling"].value("model", "none") == "epsd2")
    m.rolling_friction = c["rolling"].value("coefficient", 0.0);
  m.wall_friction = j["wall"]["friction"];
  return m;
}

nlohmann::json properties_json(const dem::Microproperties& m) {
  nlohmann::json contact = {
      {"normal", m.normal}, {"friction", m.friction}, {"damping_ratio", m.damping_ratio}};
  if (m.normal == "hertz_mindlin") {
    contact["youngs_modulus_Pa"] = m.youngs_modulus_Pa;
    contact["poisson_ratio"] = m.poisson_ratio;
  } else {
    contact["kn_N_m"] = m.kn_N_m;
    contact["ks_N_m"] = m.kn_N_m;
  }
  contact["rolling"] = m.rolling_friction > 0
                           ? nlohmann::json{{"model", "epsd2"}, {"coefficient", m.rolling_friction}}
                           : nlohmann::json{{"model", "none"}};
  return {{"particle_density_kg_m3", m.particle_density_kg_m3},
          {"mass_model", m.mass_model},
          {"spheres_per_clump", m.spheres_per_clump},
          {"contact", contact},
          {"wall", {{"friction", m.wall_friction}}}};
}

}  // namespace rockclump_cli
