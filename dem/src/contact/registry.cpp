// The one table of contact sub-models. An extension is one function (in its slot's header), one
// row here and one test. Every combination of rows is compiled into one kernel (below), so a
// contact costs one call whatever the models: the slots are filled once, when the law is built.
#include <array>
#include <utility>

#include "dem/contact/contact_law.h"
#include "models.h"

namespace dem {
namespace {

constexpr SubModel kRegistry[] = {
    {Slot::normal, "none", {}, 0, contact::normal_none},
    {Slot::normal,
     "linear",
     {{"kn_N_m", 0, true, true, kMaxStiffness_N_m}},
     0,
     contact::normal_linear,
     nullptr,
     nullptr,
     nullptr,
     false,
     "F = kn overlap (PFC3D linear model)"},
    {Slot::normal,
     "hertz_mindlin",
     {{"youngs_modulus_Pa", 0, true, true, kMaxModulus_Pa}, {"poisson_ratio", 0.25, false, false}},
     0,
     contact::normal_hertz,
     nullptr,
     nullptr,
     nullptr,
     false,
     "F = 4/3 E* sqrt(R*) overlap^1.5 (Hertz 1882), E* = E / (2 (1 - nu^2))"},
    {Slot::damping, "none", {}, 0, nullptr, contact::damping_none},
    {Slot::damping,
     "viscous",
     {{"damping_ratio", 0, true, false}},
     0,
     nullptr,
     contact::damping_viscous,
     nullptr,
     nullptr,
     false,
     "F = 2 beta sqrt(m* k) v_n; tensile total normal force allowed"},
    {Slot::damping,
     "viscous_no_tension",
     {{"damping_ratio", 0, true, false}},
     0,
     nullptr,
     contact::damping_viscous,
     nullptr,
     nullptr,
     true,
     "as viscous, total normal force clamped at zero"},
    {Slot::tangential, "none", {}, 0, nullptr, nullptr, contact::tangential_none},
    {Slot::tangential,
     "linear_history",
     {{"ks_N_m", 0, true, true, kMaxStiffness_N_m}, {"shear_damping_ratio", -1, false, false}},
     3,
     nullptr,
     nullptr,
     contact::tangential_linear,
     nullptr,
     false,
     "shear spring ks on the accumulated tangential displacement, shear dashpot, Coulomb limit"},
    {Slot::tangential,
     "mindlin",
     {{"youngs_modulus_Pa", 0, true, true, kMaxModulus_Pa},
      {"poisson_ratio", 0.25, false, false},
      {"shear_damping_ratio", -1, false, false}},
     3,
     nullptr,
     nullptr,
     contact::tangential_mindlin,
     nullptr,
     false,
     "kt = 8 G* sqrt(R* overlap) (Mindlin 1949), Coulomb limit"},
    {Slot::rolling, "none", {}, 0, nullptr, nullptr, nullptr, contact::rolling_none},
    {Slot::rolling,
     "epsd2",
     {{"coefficient", 0, true, false, kMaxFriction}},
     3,
     nullptr,
     nullptr,
     nullptr,
     contact::rolling_epsd2,
     false,
     "elastic-plastic spring, kr = 2.25 kn mu_r^2 R*^2, |M| <= mu_r R* F_n (Iwashita & Oda 1998; "
     "Ai et al. 2011)"},
};

constexpr size_t kRows = sizeof kRegistry / sizeof kRegistry[0];

constexpr size_t rows_in(Slot slot) {
  size_t n = 0;
  for (const SubModel& m : kRegistry) n += m.slot == slot;
  return n;
}

// The registry's rows of one slot, in the table's order.
template <Slot S>
constexpr std::array<size_t, rows_in(S)> rows_of() {
  std::array<size_t, rows_in(S)> rows{};
  size_t n = 0;
  for (size_t i = 0; i < kRows; ++i)
    if (kRegistry[i].slot == S) rows[n++] = i;
  return rows;
}
constexpr auto kNormal = rows_of<Slot::normal>();
constexpr auto kDamping = rows_of<Slot::damping>();
constexpr auto kTangential = rows_of<Slot::tangential>();
constexpr auto kRolling = rows_of<Slot::rolling>();

constexpr bool is_none(const char* name) {
  return name[0] == 'n' && name[1] == 'o' && name[2] == 'n' && name[3] == 'e' && name[4] == 0;
}

// One combination: the normal force with its dashpot, the tangential force and the rolling
// torque, each sub-model called directly (and so inlined); a `none` slot adds nothing and is
// left out. (Always inlined into the batch's loop, below; the one-contact kernel is its own copy.)
template <size_t n, size_t d, size_t t, size_t r>
[[gnu::always_inline]] inline ContactLaw::Result kernel(const ContactInput& in,
                                                        const ContactLaw::Coef& c,
                                                        double* history) {
  constexpr const SubModel& N = kRegistry[kNormal[n]];
  constexpr const SubModel& D = kRegistry[kDamping[d]];
  constexpr const SubModel& T = kRegistry[kTangential[t]];
  constexpr const SubModel& R = kRegistry[kRolling[r]];
  ContactLaw::Result res;
  const NormalOut no = N.normal(in, c.values[0]);
  double fn = no.force_N;
  if constexpr (!is_none(D.name)) {
    const double approach = in.v_rel.dot(in.normal);  // > 0: i moves towards j
    fn += D.damping(in, no, approach, c.values[1]);
    if constexpr (D.no_tension) fn = std::max(fn, 0.0);
  }
  res.normal_force_N = fn;
  res.stiffness_N_m = no.stiffness_N_m;
  res.force_N = -fn * in.normal;
  if constexpr (!is_none(T.name))
    res.force_N += T.tangential(in, no, fn, c.values[2], history + c.offset[2]);
  if constexpr (!is_none(R.name))
    res.torque_Nm = R.rolling(in, no, fn, c.values[3], history + c.offset[3]);
  return res;
}

// The kernel over a batch of contacts, in one loop: consecutive contacts' chains overlap.
template <size_t n, size_t d, size_t t, size_t r>
void batch(const ContactInput* in, double* const* history, size_t count, const ContactLaw::Coef& c,
           ContactLaw::Result* out) {
  for (size_t k = 0; k < count; ++k) out[k] = kernel<n, d, t, r>(in[k], c, history[k]);
}

constexpr size_t kD = kDamping.size(), kT = kTangential.size(), kR = kRolling.size();
template <size_t... I>
constexpr std::array<ContactLaw::Kernel, sizeof...(I)> make_kernels(std::index_sequence<I...>) {
  return {&kernel<I / (kD * kT * kR), I / (kT * kR) % kD, I / kR % kT, I % kR>...};
}
template <size_t... I>
constexpr std::array<ContactLaw::BatchKernel, sizeof...(I)> make_batches(
    std::index_sequence<I...>) {
  return {&batch<I / (kD * kT * kR), I / (kT * kR) % kD, I / kR % kT, I % kR>...};
}
constexpr auto kKernels = make_kernels(std::make_index_sequence<kNormal.size() * kD * kT * kR>{});
constexpr auto kBatches = make_batches(std::make_index_sequence<kNormal.size() * kD * kT * kR>{});

template <size_t K>
int position(const std::array<size_t, K>& rows, const std::string& name) {
  for (size_t i = 0; i < K; ++i)
    if (name == kRegistry[rows[i]].name) return static_cast<int>(i);
  return -1;
}

}  // namespace

const std::vector<SubModel>& contact_registry() {
  static const std::vector<SubModel> table(std::begin(kRegistry), std::end(kRegistry));
  return table;
}

namespace {
// The combination's index in kKernels and kBatches, or -1 when a name is not in the registry.
int combination(const std::string names[4]) {
  const int n = position(kNormal, names[0]), d = position(kDamping, names[1]),
            t = position(kTangential, names[2]), r = position(kRolling, names[3]);
  if (n < 0 || d < 0 || t < 0 || r < 0) return -1;
  return static_cast<int>(((n * kD + d) * kT + t) * kR + r);
}
}  // namespace

ContactLaw::Kernel contact_kernel(const std::string names[4]) {
  const int c = combination(names);
  return c < 0 ? nullptr : kKernels[c];
}

ContactLaw::BatchKernel contact_batch_kernel(const std::string names[4]) {
  const int c = combination(names);
  return c < 0 ? nullptr : kBatches[c];
}

}  // namespace dem
