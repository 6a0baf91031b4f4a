#include "dem/microproperties.h"

#include "dem/dem_error.h"

namespace dem {

namespace {

// The named fields, in microproperty_names() order.
double* field(Microproperties& m, const std::string& name) {
  if (name == "particle_density_kg_m3") return &m.particle_density_kg_m3;
  if (name == "kn_N_m") return &m.kn_N_m;
  if (name == "youngs_modulus_Pa") return &m.youngs_modulus_Pa;
  if (name == "friction") return &m.friction;
  if (name == "damping_ratio") return &m.damping_ratio;
  if (name == "rolling_friction") return &m.rolling_friction;
  if (name == "wall_friction") return &m.wall_friction;
  return nullptr;
}

ParamValue num(double v, const std::string& where) { return ParamValue{v, where}; }
ParamValue text(const std::string& v, const std::string& where) { return ParamValue{v, where}; }

}  // namespace

std::vector<std::string> microproperty_names() {
  return {"particle_density_kg_m3", "kn_N_m",           "youngs_modulus_Pa", "friction",
          "damping_ratio",          "rolling_friction", "wall_friction"};
}

double Microproperties::get(const std::string& name) const {
  double* f = field(const_cast<Microproperties&>(*this), name);
  if (!f) throw DemError("unknown microproperty '" + name + "'", "");
  return *f;
}

void Microproperties::set(const std::string& name, double value) {
  double* f = field(*this, name);
  if (!f) throw DemError("unknown microproperty '" + name + "'", "");
  *f = value;
}

Properties to_properties(const Microproperties& m) {
  const std::string w = "microproperties";
  auto contact = std::make_shared<Params>(w + ": contact");
  contact->set("normal", text(m.normal, w));
  if (m.normal == "hertz_mindlin") {
    contact->set("youngs_modulus_Pa", num(m.youngs_modulus_Pa, w));
    contact->set("poisson_ratio", num(m.poisson_ratio, w));
  } else {
    contact->set("kn_N_m", num(m.kn_N_m, w));
    contact->set("ks_N_m", num(m.kn_N_m, w));  // ks = kn, as the study
  }
  contact->set("friction", num(m.friction, w));
  contact->set("damping_ratio", num(m.damping_ratio, w));
  auto rolling = std::make_shared<Params>(w + ": contact/rolling");
  if (m.rolling_friction > 0) {
    rolling->set("model", text("epsd2", w));
    rolling->set("coefficient", num(m.rolling_friction, w));
  } else {
    rolling->set("model", text("none", w));
  }
  contact->set("rolling", ParamValue{rolling, w});
  auto wall = std::make_shared<Params>(w + ": wall");
  wall->set("friction", num(m.wall_friction, w));
  Params p(w);
  p.set("particle_density_kg_m3", num(m.particle_density_kg_m3, w));
  p.set("mass_model", text(m.mass_model, w));
  p.set("spheres_per_clump", num(m.spheres_per_clump, w));
  p.set("contact", ParamValue{contact, w});
  p.set("wall", ParamValue{wall, w});
  return read_properties(p);
}

}  // namespace dem
