#include "dem/contact/contact_law.h"

#include <cstdio>

#include <cmath>

#include "dem/dem_error.h"

namespace {
std::string fmt_g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}
}  // namespace

namespace dem {
namespace {

const SubModel* find_model(Slot slot, const std::string& name) {
  for (const SubModel& m : contact_registry())
    if (m.slot == slot && name == m.name) return &m;
  return nullptr;
}

std::string names_for(Slot slot) {
  std::string s;
  for (const SubModel& m : contact_registry())
    if (m.slot == slot) s += (s.empty() ? "" : ", ") + std::string(m.name);
  return s;
}

const char* slot_key(Slot s) {
  switch (s) {
    case Slot::normal:
      return "normal";
    case Slot::damping:
      return "damping";
    case Slot::tangential:
      return "tangential";
    case Slot::rolling:
      return "rolling";
  }
  return "";
}

}  // namespace

ContactLaw ContactLaw::from_params(const Params& contact) {
  ContactLaw law;
  law.friction_ = contact.number("friction", 0.0);
  if (law.friction_ < 0)
    throw DemError(contact.where_of("friction") + ": friction must not be negative", "use 0 to 2");
  if (law.friction_ > kMaxFriction)
    throw DemError(contact.where_of("friction") + ": friction " + fmt_g(law.friction_) +
                       " is beyond the plausible " + fmt_g(kMaxFriction),
                   "use 0 to 2");
  const std::string normal = contact.text("normal", "linear");
  // Defaults follow what is given: a dashpot when a damping ratio is, a shear spring when a
  // shear stiffness or a friction is (so friction without ks_N_m is an error, not silently lost).
  const bool shear = contact.has("ks_N_m") || contact.number("friction", 0.0) > 0;
  const std::string defaults[4] = {
      "linear", contact.has("damping_ratio") ? "viscous" : "none",
      normal == "hertz_mindlin" ? "mindlin" : (shear ? "linear_history" : "none"), "none"};
  int offset = 0;
  for (int s = 0; s < 4; ++s) {
    const Slot slot = static_cast<Slot>(s);
    const char* key = slot_key(slot);
    // A slot is a name with coefficients beside it, or an object {"model": name, ...}.
    const Params* own = nullptr;
    std::string name = defaults[s];
    if (contact.is_dict(key)) {
      own = &contact.dict(key);
      name = own->text("model");
    } else if (contact.has(key)) {
      name = contact.text(key);
    }
    const SubModel* m = find_model(slot, name);
    if (!m)
      throw DemError(contact.where_of(key) + ": unknown " + key + " model '" + name + "'",
                     "one of: " + names_for(slot));
    const Params& from = own ? *own : contact;
    int index = 0;
    for (const CoefficientSpec& c : m->coefficients) {
      double v = c.fallback;
      if (from.has(c.key)) {
        v = from.number(c.key);
      } else if (c.required) {
        throw DemError(
            from.where() + ": the " + key + " model '" + name + "' needs '" + c.key + "'",
            "add it to the contact properties");
      }
      if (std::string(c.key) == "shear_damping_ratio" && v < 0)
        v = contact.number("damping_ratio", 0.0);
      if (c.positive ? !(v > 0) : !(v >= 0))
        throw DemError(from.where_of(c.key) + ": '" + c.key + "' must be " +
                           (c.positive ? "positive" : "at least 0"),
                       "check the value");
      if (v > c.max)
        throw DemError(from.where_of(c.key) + ": '" + c.key + "' is " + fmt_g(v) +
                           ", beyond the plausible " + fmt_g(c.max),
                       "check the unit: the key's name gives it");
      if (std::string(c.key) == "poisson_ratio" && !(v < 0.5))
        throw DemError(from.where_of(c.key) + ": Poisson's ratio must be below 0.5",
                       "rock is about 0.25");
      if (std::string(c.key) == "damping_ratio" && v >= 1)
        throw DemError(from.where_of(c.key) + ": damping ratio must be below 1 (critical damping)",
                       "the study's is 0.23");
      law.coef_.values[s][index++] = v;
    }
    law.models_[s] = m;
    law.coef_.offset[s] = offset;
    offset += m->history_size;
    law.names_[s] = name;
  }
  // Checked once: a linear shear spring a thousand times softer or stiffer than the normal one
  // is a unit slip (ks = 1e-3 N/m beside kn = 6.2e5 left a sliding tester of wall friction 0.85
  // at 0.005: the shear spring never built up its force); rock contacts have ks / kn of 0.5 to 1.
  if (law.names_[0] == "linear" && law.names_[2] == "linear_history") {
    const double ratio = law.coef_.values[2][0] / law.coef_.values[0][0];
    if (!(ratio >= 1e-3 && ratio <= 1e3)) {
      const Params& t = contact.is_dict("tangential") ? contact.dict("tangential") : contact;
      throw DemError(t.where_of("ks_N_m") + ": ks_N_m is " + fmt_g(ratio) +
                         " times kn_N_m, beyond 1e-3 to 1e3",
                     "check the unit; the study used ks = kn");
    }
  }
  // Checked once: rolling resistance and dashpots act through the normal stiffness.
  if (law.names_[0] == "none" && law.names_[3] != "none")
    throw DemError(contact.where() + ": rolling resistance needs a normal model",
                   "set normal to linear or hertz_mindlin");
  law.history_size_ = offset;
  law.kernel_ = contact_kernel(law.names_);
  law.batch_ = contact_batch_kernel(law.names_);
  return law;
}

double ContactLaw::stiffness_estimate_N_m(double radius_eff_m, double overlap_m) const {
  ContactInput in;
  in.radius_eff_m = radius_eff_m;
  in.overlap_m = overlap_m;
  return models_[0]->normal(in, coef_.values[0]).stiffness_N_m;
}

double ContactLaw::elastic_force_estimate_N(double radius_eff_m, double overlap_m) const {
  ContactInput in;
  in.radius_eff_m = radius_eff_m;
  in.overlap_m = overlap_m;
  return models_[0]->normal(in, coef_.values[0]).force_N;
}

}  // namespace dem
