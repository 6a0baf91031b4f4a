#include "run_cache.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "calibration_jobs.h"
#include "clumplib/atomic_write.h"
#include "json_params.h"

namespace rockclump_cli {
namespace {

namespace fs = std::filesystem;

std::filesystem::path file_for(const fs::path& dir, const std::string& key) {
  return dir / (hex_digits(fingerprint(key)) + ".json");
}

// JSON has no NaN or infinity: a result holding one is not kept (it is simply made again).
bool finite(const nlohmann::json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_structured())
    for (const auto& e : j)
      if (!finite(e)) return false;
  return !j.is_null();
}

nlohmann::json curve_json(const dem::Curve& c) {
  return {{"name", c.name}, {"columns", c.columns}, {"rows", c.rows}};
}

dem::Curve curve_from(const nlohmann::json& j) {
  dem::Curve c;
  c.name = j.at("name").get<std::string>();
  c.columns = j.at("columns").get<std::vector<std::string>>();
  c.rows = j.at("rows").get<std::vector<std::vector<double>>>();
  return c;
}

// The file under key, when it is there, reads and was written for this key.
bool read_kept(const fs::path& dir, const std::string& key, nlohmann::json& out) {
  std::ifstream in(file_for(dir, key));
  if (!in) return false;
  try {
    out = nlohmann::json::parse(in);
    return out.is_object() && out.value("key", std::string()) == key;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

void write_kept(const fs::path& dir, const std::string& key, nlohmann::json j) {
  if (!finite(j)) return;
  j["key"] = key;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw clumplib::WriteError(dir.string(), ec.message(), "check the folder's permissions");
  clumplib::atomic_write(file_for(dir, key).string(), j.dump() + "\n");
}

std::string lab_key(const std::string& context, const dem::Microproperties& m,
                    const std::vector<std::string>& keys, const dem::LabOptions& o) {
  nlohmann::json k = {
      {"context", context},   {"micro", lab_runs_json({dem::LabRun{m, {}}})[0]["micro"]},
      {"keys", keys},         {"particles", o.particles},
      {"seeds", o.seeds},     {"seed", o.seed},
      {"format", "lab run 1"}};
  return k.dump();
}

}  // namespace

void keep_lab_runs(dem::LabOptions& o, const fs::path& dir, const std::string& context) {
  o.recall = [dir, context](const dem::Microproperties& m, const std::vector<std::string>& keys,
                            const dem::LabOptions& lo, dem::LabResult& out) {
    nlohmann::json j;
    if (!read_kept(dir, lab_key(context, m, keys, lo), j)) return false;
    try {
      dem::LabResult r;
      r.value = j.at("value").get<std::map<std::string, double>>();
      r.spread = j.at("spread").get<std::map<std::string, double>>();
      r.seeds = j.at("seeds").get<int>();
      r.wall_s = j.at("wall_s").get<double>();
      for (const auto& c : j.at("curves"))
        r.curves.push_back({c.at("experiment").get<std::string>(), curve_from(c)});
      out = r;
      return true;
    } catch (const nlohmann::json::exception&) {
      return false;
    }
  };
  o.remember = [dir, context](const dem::Microproperties& m, const std::vector<std::string>& keys,
                              const dem::LabOptions& lo, const dem::LabResult& r) {
    nlohmann::json j = {
        {"value", r.value}, {"spread", r.spread}, {"seeds", r.seeds}, {"wall_s", r.wall_s}};
    j["curves"] = nlohmann::json::array();
    for (const auto& c : r.curves) {
      nlohmann::json e = curve_json(c.curve);
      e["experiment"] = c.experiment;
      j["curves"].push_back(e);
    }
    write_kept(dir, lab_key(context, m, keys, lo), j);
  };
}

bool recall_experiment(const fs::path& dir, const std::string& key, dem::ExperimentResult& out) {
  nlohmann::json j;
  if (!read_kept(dir, key, j)) return false;
  try {
    dem::ExperimentResult r;
    r.experiment = j.at("experiment").get<std::string>();
    r.scalars = j.at("scalars").get<std::vector<std::pair<std::string, double>>>();
    for (const auto& c : j.at("curves")) r.curves.push_back(curve_from(c));
    r.clumps = j.at("clumps").get<int>();
    r.simulated_s = j.at("simulated_s").get<double>();
    r.wall_s = j.at("wall_s").get<double>();
    r.sphere_steps = j.at("sphere_steps").get<int64_t>();
    out = r;
    return true;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

void remember_experiment(const fs::path& dir, const std::string& key,
                         const dem::ExperimentResult& r) {
  nlohmann::json j = {{"experiment", r.experiment}, {"scalars", r.scalars},
                      {"clumps", r.clumps},         {"simulated_s", r.simulated_s},
                      {"wall_s", r.wall_s},         {"sphere_steps", r.sphere_steps}};
  j["curves"] = nlohmann::json::array();
  for (const auto& c : r.curves) j["curves"].push_back(curve_json(c));
  write_kept(dir, key, j);
}

}  // namespace rockclump_cli
