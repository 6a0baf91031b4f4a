// A contact law is four slots (after LAMMPS GRANULAR): normal, damping, tangential, rolling, each
// filled by name from one registry table (contact/registry.cpp), each slot with a `none` model.
// Every sub-model is a pure function of the contact geometry, its coefficients and its history,
// and declares its coefficients and history size; the combination is built and checked once.
#pragma once
#include <Eigen/Dense>
#include <initializer_list>
#include <string>
#include <vector>

#include "dem/params.h"

namespace dem {

// The geometry of one contact, seen from body i (the other body is j, or a wall).
struct ContactInput {
  double overlap_m = 0;     // > 0 in contact
  double radius_eff_m = 0;  // R* = r_i r_j / (r_i + r_j); r_i against a wall
  double mass_eff_kg = 0;   // m* = m_i m_j / (m_i + m_j); m_i against a wall
  Eigen::Vector3d normal;   // unit, from i towards j
  Eigen::Vector3d v_rel;    // velocity of i's surface point minus j's at the contact
  Eigen::Vector3d w_rel;    // angular velocity of i minus j (rolling)
  double friction = 0;      // Coulomb coefficient of this pair (particle or wall)
  double dt_s = 0;
};

enum class Slot { normal, damping, tangential, rolling };

struct NormalOut {
  double force_N = 0;        // elastic repulsion, >= 0
  double stiffness_N_m = 0;  // dF/d(overlap), for the dashpots and the time step
};
using NormalFn = NormalOut (*)(const ContactInput&, const double* coef);
// Returns the normal dashpot force (positive when i and j approach).
using DampingFn = double (*)(const ContactInput&, const NormalOut&, double approach_speed_m_s,
                             const double* coef);
// Tangential force on i; history holds its state (e.g. the shear spring's displacement).
using TangentialFn = Eigen::Vector3d (*)(const ContactInput&, const NormalOut&,
                                         double normal_force_N, const double* coef,
                                         double* history);
// Rolling resistance torque on i.
using RollingFn = Eigen::Vector3d (*)(const ContactInput&, const NormalOut&, double normal_force_N,
                                      const double* coef, double* history);

// Upper limits of the physical inputs (a value beyond is a unit mistake, not a material):
// stiffer than 1e10 N/m or 1e13 Pa (diamond is 1.2e12 Pa), friction above 10 (84 degrees).
constexpr double kMaxStiffness_N_m = 1e10, kMaxModulus_Pa = 1e13, kMaxFriction = 10;

struct CoefficientSpec {
  const char* key = "";  // e.g. "kn_N_m"
  double fallback = 0;   // used when absent, unless required
  bool required = false;
  bool positive = false;  // must be > 0 (else >= 0)
  // Above this the value is taken for a unit mistake: the critical time step of a rock-sized
  // clump would make any test run for days (e.g. kn in N/mm given as N/m times 1e6).
  double max = 1e300;
};

// A sub-model's coefficients: a short fixed list, so that the registry is a compile-time table.
constexpr int kMaxCoefficients = 4;
struct Coefficients {
  CoefficientSpec items[kMaxCoefficients] = {};
  int count = 0;
  constexpr Coefficients() = default;
  constexpr Coefficients(std::initializer_list<CoefficientSpec> list) {
    for (const CoefficientSpec& c : list) {
      if (count == kMaxCoefficients) throw "raise kMaxCoefficients";  // a compile error
      items[count++] = c;
    }
  }
  const CoefficientSpec* begin() const { return items; }
  const CoefficientSpec* end() const { return items + count; }
};

// One registry row: a sub-model for one slot.
struct SubModel {
  Slot slot;
  const char* name;
  Coefficients coefficients;
  int history_size;
  NormalFn normal = nullptr;
  DampingFn damping = nullptr;
  TangentialFn tangential = nullptr;
  RollingFn rolling = nullptr;
  bool no_tension = false;  // damping: the total normal force is clamped at zero
  const char* summary = "";
};

// The registry's rows, in its order.
const std::vector<SubModel>& contact_registry();

// The resolved law: a sub-model per slot with its coefficient values.
class ContactLaw {
 public:
  // Reads the slots and their coefficients from `contact` (keys "normal", "damping", "tangential",
  // "rolling": a model name, with coefficients beside it, or {"model": name, coefficients}).
  // Defaults: normal "linear"; damping "viscous" when damping_ratio is given, else "none";
  // tangential "mindlin" for "hertz_mindlin", else "linear_history" when ks_N_m or a friction
  // is given, else "none"; rolling "none". Throws DemError naming the key for an unknown model,
  // a missing or out-of-range coefficient, or a combination that cannot work.
  static ContactLaw from_params(const Params& contact);

  struct Result {
    Eigen::Vector3d force_N = Eigen::Vector3d::Zero();    // on i
    Eigen::Vector3d torque_Nm = Eigen::Vector3d::Zero();  // rolling torque on i (about its centre)
    double normal_force_N = 0;
    double stiffness_N_m = 0;
  };
  // Each slot's coefficient values, in its row's order, and where its history starts.
  struct Coef {
    double values[4][kMaxCoefficients] = {};
    int offset[4] = {0, 0, 0, 0};
  };
  // One combination of sub-models compiled into one function (registry.cpp makes one for every
  // combination the registry allows).
  using Kernel = Result (*)(const ContactInput&, const Coef&, double* history);
  // The same kernel over a batch of contacts: out[k] from in[k] and history[k], k < count.
  using BatchKernel = void (*)(const ContactInput* in, double* const* history, size_t count,
                               const Coef&, Result* out);

  // The force and rolling torque on i, advancing the contact's history.
  Result evaluate(const ContactInput& in, double* history) const {
    return kernel_(in, coef_, history);
  }
  // evaluate for each of a batch of contacts, in one call: their kernels inlined in one loop, so
  // that the contacts' chains of dependent operations overlap.
  void evaluate_batch(const ContactInput* in, double* const* history, size_t count,
                      Result* out) const {
    batch_(in, history, count, coef_, out);
  }

  int history_size() const { return history_size_; }
  const std::string& name(Slot s) const { return names_[static_cast<int>(s)]; }
  double particle_friction() const { return friction_; }
  // The largest stiffness the law can reach at a given overlap scale (for the time step).
  double stiffness_estimate_N_m(double radius_eff_m, double overlap_m) const;
  // The normal slot's elastic force at an overlap, without damping (N): for a blow-up's cause.
  double elastic_force_estimate_N(double radius_eff_m, double overlap_m) const;

 private:
  const SubModel* models_[4] = {nullptr, nullptr, nullptr, nullptr};
  Coef coef_;
  Kernel kernel_ = nullptr;
  BatchKernel batch_ = nullptr;
  int history_size_ = 0;
  std::string names_[4];
  double friction_ = 0;
};

// The compiled kernel of the sub-models named for the four slots (registry names; nullptr if a
// name is not in the registry).
ContactLaw::Kernel contact_kernel(const std::string names[4]);
// The same, over a batch of contacts.
ContactLaw::BatchKernel contact_batch_kernel(const std::string names[4]);

}  // namespace dem
