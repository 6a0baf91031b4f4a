#include "clumplib/library_io.h"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>

#include "clumplib/atomic_write.h"
#include "clumplib/is_special_file.h"

namespace clumplib {
namespace {

using json = nlohmann::json;

json vec(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }
json mat(const Eigen::Matrix3d& m) {
  return {{m(0, 0), m(0, 1), m(0, 2)}, {m(1, 0), m(1, 1), m(1, 2)}, {m(2, 0), m(2, 1), m(2, 2)}};
}

// Walks the JSON with the path of each field, so every error names the field.
struct Field {
  const json& j;
  std::string path;
  const std::string& file;

  [[noreturn]] void fail(const std::string& what) const {
    throw LibraryError(file + ": " + (path.empty() ? "(top)" : path) + ": " + what);
  }
  Field operator[](const std::string& key) const {
    if (!j.is_object()) fail("must be an object");
    if (!j.contains(key)) Field{j, path.empty() ? key : path + "/" + key, file}.fail("missing");
    return {j.at(key), path.empty() ? key : path + "/" + key, file};
  }
  Field operator[](size_t i) const { return {j.at(i), path + "/" + std::to_string(i), file}; }
  bool has(const std::string& key) const { return j.is_object() && j.contains(key); }
  // A key outside `keys` is a typo or another program's field: refused, not ignored.
  const Field& only(std::initializer_list<const char*> keys) const {
    if (!j.is_object()) fail("must be an object");
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool known = false;
      for (const char* k : keys) known = known || it.key() == k;
      if (!known) {
        std::string list;
        for (const char* k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
        Field{it.value(), path.empty() ? it.key() : path + "/" + it.key(), file}.fail(
            "unknown key (a library file has here: " + list + ")");
      }
    }
    return *this;
  }
  size_t size() const {
    if (!j.is_array()) fail("must be a list");
    return j.size();
  }
  double number() const {
    // nlohmann writes NaN and Inf as null: a null here is a non-finite number.
    if (j.is_null()) fail("is NaN or infinite");
    if (!j.is_number()) fail("must be a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail("is NaN or infinite");
    return v;
  }
  double positive() const {
    const double v = number();
    if (!(v > 0)) fail("must be positive");
    return v;
  }
  double non_negative() const {
    const double v = number();
    if (v < 0) fail("must not be negative");
    return v;
  }
  int integer() const {
    if (!j.is_number_integer()) fail("must be an integer");
    return j.get<int>();
  }
  std::string text() const {
    if (!j.is_string()) fail("must be a string");
    return j.get<std::string>();
  }
  Eigen::Vector3d vec3() const {
    if (size() != 3) fail("must hold 3 numbers");
    return {(*this)[0].number(), (*this)[1].number(), (*this)[2].number()};
  }
  Eigen::Matrix3d mat3() const {
    if (size() != 3) fail("must be a 3 x 3 matrix");
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r) m.row(r) = (*this)[r].vec3().transpose();
    return m;
  }
};

MassModel read_mass(const Field& f) {
  f.only({"mass_kg", "centre_of_mass_m", "inertia_kgm2"});
  MassModel m;
  m.mass_kg = f["mass_kg"].positive();
  m.centre_of_mass_m = f["centre_of_mass_m"].vec3();
  m.inertia_kgm2 = f["inertia_kgm2"].mat3();
  if (!m.inertia_kgm2.isApprox(m.inertia_kgm2.transpose(), 1e-6))
    f["inertia_kgm2"].fail("must be symmetric");
  return m;
}

}  // namespace

std::string library_to_json(const Library& lib) {
  json j;
  j["format"] = "rockclump-library";
  j["version"] = kLibraryVersion;
  j["material"] = {{"particle_density_kg_m3", lib.particle_density_kg_m3}};
  j["fit"] = {{"spheres", lib.fit.spheres},
              {"init", lib.fit.init},
              {"seed", lib.fit.seed},
              {"volume_rel_tol", lib.fit.volume_rel_tol}};
  json classes = json::object();
  for (const auto& [name, s] : class_statistics(lib.templates))
    classes[name] = {{"count", s.count},
                     {"fraction", s.fraction},
                     {"rmin_m", s.rmin_m},
                     {"rmax_m", s.rmax_m},
                     {"rave_m", s.rave_m}};
  j["classes"] = classes;
  json ts = json::array();
  for (const Template& t : lib.templates) {
    json tj = {{"name", t.name},
               {"source", t.source},
               {"content_hash", t.content_hash},
               {"unit", t.unit},
               {"class", t.shape_class},
               {"equivalent_diameter_m", t.equivalent_diameter_m},
               {"mesh_volume_m3", t.mesh_volume_m3},
               {"elongation", t.elongation},
               {"flatness", t.flatness},
               {"sphericity", t.sphericity},
               {"convexity", t.convexity}};
    json cs = json::array();
    for (const TemplateClump& c : t.clumps) {
      json sp = json::array();
      for (const Sphere& s : c.clump.spheres)
        sp.push_back({s.centre_m.x(), s.centre_m.y(), s.centre_m.z(), s.radius_m});
      const ClumpMetrics& m = c.clump.metrics;
      json mm = json::object();
      for (MassModelKind k : kMassModelKinds) {
        const MassModel& x = c.clump.mass(k);
        mm[mass_model_name(k)] = {{"mass_kg", x.mass_kg},
                                  {"centre_of_mass_m", vec(x.centre_of_mass_m)},
                                  {"inertia_kgm2", mat(x.inertia_kgm2)}};
      }
      cs.push_back(
          {{"spheres", c.spheres},
           {"spheres_m", sp},
           {"body_to_scan",
            {{"rotation", mat(c.clump.rotation)}, {"translation_m", vec(c.clump.translation_m)}}},
           {"metrics",
            {{"volume_error_pct", m.volume_error_pct},
             {"missing_volume_pct", m.missing_volume_pct},
             {"excess_volume_pct", m.excess_volume_pct},
             {"rms_surface_distance_m", m.rms_surface_distance_m},
             {"max_surface_distance_m", m.max_surface_distance_m},
             {"mesh_volume_m3", m.mesh_volume_m3},
             {"union_volume_m3", m.union_volume_m3},
             {"sphere_volume_sum_m3", m.sphere_volume_sum_m3},
             {"overlap_ratio", m.overlap_ratio},
             {"voxel_size_m", m.voxel_size_m}}},
           {"mass_models", mm},
           {"seconds", c.seconds}});
    }
    tj["clumps"] = cs;
    ts.push_back(tj);
  }
  j["templates"] = ts;
  return j.dump(1) + "\n";
}

Library library_from_json(const std::string& text, const std::string& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e999
    std::string what = e.what();
    const size_t cut = what.find("] ");
    throw LibraryError(file + ": not valid JSON (truncated?): " +
                       (cut == std::string::npos ? what : what.substr(cut + 2)));
  }
  const Field top{j, "", file};
  if (!top.has("format") || !j["format"].is_string() || j["format"] != "rockclump-library")
    top["format"].fail("is not 'rockclump-library': not a clump library");
  const int version = top["version"].integer();
  if (version != kLibraryVersion)
    top["version"].fail("is " + std::to_string(version) + "; this rockclump reads version " +
                        std::to_string(kLibraryVersion));
  top.only({"format", "version", "material", "fit", "templates", "classes"});
  Library lib;
  top["material"].only({"particle_density_kg_m3"});
  lib.particle_density_kg_m3 = top["material"]["particle_density_kg_m3"].positive();
  // Rock is 1000 to 5000 kg/m3; beyond 100..30000 the unit is wrong (g/cm3, or g/m3).
  if (!particle_density_in_range(lib.particle_density_kg_m3))
    top["material"]["particle_density_kg_m3"].fail("must be " + std::string(kParticleDensityRange) +
                                                   " (check the unit)");
  const Field fit = top["fit"];
  fit.only({"spheres", "init", "seed", "volume_rel_tol"});
  for (size_t i = 0; i < fit["spheres"].size(); ++i)
    lib.fit.spheres.push_back(fit["spheres"][i].integer());
  lib.fit.init = fit["init"].text();
  lib.fit.seed = static_cast<unsigned long long>(fit["seed"].non_negative());
  lib.fit.volume_rel_tol = fit["volume_rel_tol"].positive();
  const Field ts = top["templates"];
  for (size_t t = 0; t < ts.size(); ++t) {
    const Field f = ts[t];
    f.only({"name", "source", "content_hash", "unit", "class", "equivalent_diameter_m",
            "mesh_volume_m3", "elongation", "flatness", "sphericity", "convexity", "clumps"});
    Template x;
    x.name = f["name"].text();
    x.source = f["source"].text();
    x.content_hash = f["content_hash"].text();
    x.unit = f["unit"].text();
    x.shape_class = f["class"].text();
    if (x.shape_class != "equant" && x.shape_class != "long" && x.shape_class != "flat" &&
        x.shape_class != "intermediate")
      f["class"].fail("must be equant, long, flat or intermediate");
    x.equivalent_diameter_m = f["equivalent_diameter_m"].positive();
    x.mesh_volume_m3 = f["mesh_volume_m3"].positive();
    x.elongation = f["elongation"].positive();
    x.flatness = f["flatness"].positive();
    x.sphericity = f["sphericity"].positive();
    x.convexity = f["convexity"].positive();
    const Field cs = f["clumps"];
    for (size_t c = 0; c < cs.size(); ++c) {
      const Field cf = cs[c];
      cf.only({"spheres", "spheres_m", "body_to_scan", "metrics", "mass_models", "seconds"});
      cf["body_to_scan"].only({"rotation", "translation_m"});
      cf["mass_models"].only({"uncorrected", "union", "mesh"});
      TemplateClump tc;
      tc.spheres = cf["spheres"].integer();
      const Field sp = cf["spheres_m"];
      for (size_t s = 0; s < sp.size(); ++s) {
        if (sp[s].size() != 4) sp[s].fail("must be [x, y, z, r]");
        const double r = sp[s][3].number();
        if (!(r > 0)) sp[s][3].fail("radius must be positive");
        tc.clump.spheres.push_back(
            {Eigen::Vector3d(sp[s][0].number(), sp[s][1].number(), sp[s][2].number()), r});
      }
      if (tc.clump.spheres.empty()) sp.fail("a clump needs spheres");
      tc.clump.rotation = cf["body_to_scan"]["rotation"].mat3();
      tc.clump.translation_m = cf["body_to_scan"]["translation_m"].vec3();
      const Field m = cf["metrics"];
      m.only({"volume_error_pct", "missing_volume_pct", "excess_volume_pct",
              "rms_surface_distance_m", "max_surface_distance_m", "mesh_volume_m3",
              "union_volume_m3", "sphere_volume_sum_m3", "overlap_ratio", "voxel_size_m"});
      ClumpMetrics& mt = tc.clump.metrics;
      mt.volume_error_pct = m["volume_error_pct"].number();
      mt.missing_volume_pct = m["missing_volume_pct"].non_negative();
      mt.excess_volume_pct = m["excess_volume_pct"].non_negative();
      mt.rms_surface_distance_m = m["rms_surface_distance_m"].non_negative();
      mt.max_surface_distance_m = m["max_surface_distance_m"].non_negative();
      mt.mesh_volume_m3 = m["mesh_volume_m3"].positive();
      mt.union_volume_m3 = m["union_volume_m3"].positive();
      mt.sphere_volume_sum_m3 = m["sphere_volume_sum_m3"].positive();
      mt.overlap_ratio = m["overlap_ratio"].positive();
      mt.voxel_size_m = m["voxel_size_m"].positive();
      for (MassModelKind k : kMassModelKinds)
        tc.clump.mass_models[static_cast<int>(k)] =
            read_mass(cf["mass_models"][mass_model_name(k)]);
      tc.seconds = cf["seconds"].non_negative();
      x.clumps.push_back(tc);
    }
    lib.templates.push_back(x);
  }
  lib.classes = class_statistics(lib.templates);
  return lib;
}

void write_library(const std::string& path, const Library& lib) {
  try {
    atomic_write(path, library_to_json(lib));
  } catch (const WriteError&) {
    throw;
  } catch (const std::exception& e) {
    throw LibraryError(e.what());
  }
}

Library read_library(const std::string& path) {
  if (is_special_file(path))
    throw LibraryError(path +
                       ": is not a regular file (a device, a pipe or a socket) (give the library "
                       "file that rockclump library build wrote)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LibraryError(path + ": cannot be opened (check the path)");
  std::ostringstream s;
  s << in.rdbuf();
  return library_from_json(s.str(), path);
}

}  // namespace clumplib
