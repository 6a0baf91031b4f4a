// The contact law (dem/contact/contact_law.h): one invariant over every combination of the
// registry's sub-models.
#include "dem/contact/contact_law.h"

#include <gtest/gtest.h>

#include <map>

#include "dem/dem_error.h"

namespace {

// A value for every coefficient a registered sub-model may ask for (all given, so no fallback
// rule applies).
const std::map<std::string, double> kValues = {
    {"kn_N_m", 1e5},        {"ks_N_m", 8e4},        {"youngs_modulus_Pa", 1e8},
    {"poisson_ratio", 0.3}, {"damping_ratio", 0.2}, {"shear_damping_ratio", 0.15},
    {"coefficient", 0.1}};

dem::ParamValue number(double v, const std::string& key) { return {v, "test: /contact/" + key}; }

// Calls f(law, slot models, their coefficient values) for every combination of the registry's
// rows that the law accepts.
template <class F>
void for_each_law(F f) {
  std::vector<const dem::SubModel*> rows[4];
  for (const dem::SubModel& m : dem::contact_registry())
    rows[static_cast<int>(m.slot)].push_back(&m);
  const char* keys[4] = {"normal", "damping", "tangential", "rolling"};
  for (const dem::SubModel* n : rows[0])
    for (const dem::SubModel* d : rows[1])
      for (const dem::SubModel* t : rows[2])
        for (const dem::SubModel* r : rows[3]) {
          const dem::SubModel* slot[4] = {n, d, t, r};
          dem::Params p("test: /contact");
          p.set("friction", number(0.4, "friction"));
          std::vector<double> coef[4];
          for (int s = 0; s < 4; ++s) {
            p.set(keys[s], {std::string(slot[s]->name), std::string("test: /contact/") + keys[s]});
            for (const dem::CoefficientSpec& c : slot[s]->coefficients) {
              p.set(c.key, number(kValues.at(c.key), c.key));
              coef[s].push_back(kValues.at(c.key));
            }
          }
          dem::ContactLaw law;
          try {
            law = dem::ContactLaw::from_params(p);
          } catch (const dem::DemError&) {
            continue;  // a combination the law refuses (rolling resistance without a normal)
          }
          f(law, slot, coef);
        }
}

}  // namespace

// The law built for any combination of slots gives the force of its four sub-models composed as
// the slots say: the normal force plus its dashpot (clamped at zero when the dashpot says so),
// minus along the normal, plus the tangential force; the rolling torque beside. Checked over
// several steps, so each sub-model's history is where the law keeps it.
TEST(ContactLaw, EveryCombinationOfSubModelsGivesTheSumOfItsSlots) {
  int checked = 0;
  for_each_law([&](const dem::ContactLaw& law, const dem::SubModel* const slot[4],
                   const std::vector<double> coef[4]) {
    const dem::SubModel *n = slot[0], *d = slot[1], *t = slot[2], *r = slot[3];
    const int offset_t = n->history_size + d->history_size;
    const int offset_r = offset_t + t->history_size;
    ASSERT_EQ(law.history_size(), offset_r + r->history_size);
    std::vector<double> h_law(law.history_size(), 0.0), h_ref(law.history_size(), 0.0);
    dem::ContactInput in;
    in.radius_eff_m = 0.004;
    in.mass_eff_kg = 0.01;
    in.friction = 0.4;
    in.dt_s = 1e-5;
    for (int step = 0; step < 4; ++step) {
      in.overlap_m = 1e-5 * (1 + step);
      in.normal = Eigen::Vector3d(0.1 * step, 0.2, 1).normalized();
      in.v_rel = Eigen::Vector3d(0.05, -0.02 * step, 0.01);
      in.w_rel = Eigen::Vector3d(3, 1 - step, 0.5);
      const dem::ContactLaw::Result got = law.evaluate(in, h_law.data());
      const dem::NormalOut no = n->normal(in, coef[0].data());
      double fn = no.force_N;
      fn += d->damping(in, no, in.v_rel.dot(in.normal), coef[1].data());
      if (d->no_tension) fn = std::max(fn, 0.0);
      const Eigen::Vector3d ft = t->tangential(in, no, fn, coef[2].data(), h_ref.data() + offset_t);
      const Eigen::Vector3d torque =
          r->rolling(in, no, fn, coef[3].data(), h_ref.data() + offset_r);
      const Eigen::Vector3d force = -fn * in.normal + ft;
      const std::string what = std::string(n->name) + "/" + d->name + "/" + t->name + "/" +
                               r->name + " step " + std::to_string(step);
      EXPECT_DOUBLE_EQ(got.normal_force_N, fn) << what;
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(got.force_N[k], force[k], 1e-12 * (1 + force.norm())) << what;
        EXPECT_NEAR(got.torque_Nm[k], torque[k], 1e-12 * (1 + torque.norm())) << what;
      }
      for (size_t k = 0; k < h_law.size(); ++k) EXPECT_NEAR(h_law[k], h_ref[k], 1e-15) << what;
    }
    ++checked;
  });
  // Every combination but those with rolling resistance and no normal model.
  std::vector<const dem::SubModel*> rows[4];
  for (const dem::SubModel& m : dem::contact_registry())
    rows[static_cast<int>(m.slot)].push_back(&m);
  EXPECT_EQ(checked,
            static_cast<int>(rows[0].size() * rows[1].size() * rows[2].size() * rows[3].size() -
                             rows[1].size() * rows[2].size() * (rows[3].size() - 1)));
}

// The solver evaluates its pairs' contacts in batches (one call, the kernel inlined in a loop):
// each contact of a batch gets the same bits, force, torque and history, as when it is evaluated
// alone, for every combination, over steps that slide and stick.
TEST(ContactLaw, EveryCombinationGivesTheSameBitsInABatchAsOneContactAtATime) {
  int checked = 0;
  for_each_law([&](const dem::ContactLaw& law, const dem::SubModel* const slot[4],
                   const std::vector<double>*) {
    constexpr int kContacts = 5;
    const size_t H = law.history_size();
    std::vector<double> h_one(kContacts * H, 0.0), h_batch(kContacts * H, 0.0);
    for (int step = 0; step < 4; ++step) {
      dem::ContactInput in[kContacts];
      double* hist[kContacts];
      for (int c = 0; c < kContacts; ++c) {
        in[c].radius_eff_m = 0.004 * (1 + 0.1 * c);
        in[c].mass_eff_kg = 0.01 * (1 + 0.2 * c);
        in[c].friction = 0.1 + 0.2 * c;
        in[c].dt_s = 1e-5;
        in[c].overlap_m = 1e-5 * (1 + step) * (1 + 0.3 * c);
        in[c].normal = Eigen::Vector3d(0.1 * step, 0.2 * c, 1).normalized();
        in[c].v_rel = Eigen::Vector3d(0.05 * c, -0.02 * step, 0.01);
        in[c].w_rel = Eigen::Vector3d(3, 1 - step, 0.5 * c);
        hist[c] = H ? h_batch.data() + c * H : nullptr;
      }
      dem::ContactLaw::Result got[kContacts];
      law.evaluate_batch(in, hist, kContacts, got);
      for (int c = 0; c < kContacts; ++c) {
        const dem::ContactLaw::Result one = law.evaluate(in[c], H ? h_one.data() + c * H : nullptr);
        const std::string what = std::string(slot[0]->name) + "/" + slot[1]->name + "/" +
                                 slot[2]->name + "/" + slot[3]->name + " step " +
                                 std::to_string(step) + " contact " + std::to_string(c);
        EXPECT_EQ(got[c].normal_force_N, one.normal_force_N) << what;
        EXPECT_EQ(got[c].stiffness_N_m, one.stiffness_N_m) << what;
        for (int k = 0; k < 3; ++k) {
          EXPECT_EQ(got[c].force_N[k], one.force_N[k]) << what;
          EXPECT_EQ(got[c].torque_Nm[k], one.torque_Nm[k]) << what;
        }
      }
      for (size_t k = 0; k < h_one.size(); ++k) EXPECT_EQ(h_batch[k], h_one[k]) << k;
    }
    ++checked;
  });
  EXPECT_GT(checked, 40);
}
