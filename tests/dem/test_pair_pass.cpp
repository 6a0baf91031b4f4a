// The pair pass's two ways (straight into the slots; on threads, stored and summed per slot) and
// a resumed run add the same forces in the same order: the results agree bit for bit. The slots
// are put in space's order here whenever the pile is dense, as large beds have them.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstring>
#include <limits>

#include "dem/dem_error.h"
#include "dem_support.h"

namespace {

// A pile of three-sphere clumps and lone spheres settling in a box: dense enough for the slots
// to go cell by cell once it has fallen, sparse at the start. The bodies are added in lattice
// order, or with `scrambled` in an order far from space's (the m-th added is lattice site
// 77 m mod 200).
void build(dem::World& w, bool scrambled = false) {
  for (int m = 0; m < 200; ++m) {
    const int n = scrambled ? (77 * m) % 200 : m;
    const int i = n % 5, j = (n / 5) % 5, k = n / 25;
    const Eigen::Vector3d at(0.008 + 0.011 * i + 1e-4 * (n % 3), 0.008 + 0.011 * j,
                             0.008 + 0.012 * k);
    const std::vector<clumplib::Sphere> s = testdem::sphere_or_clump(n % 2, 0.002);
    auto b = dem::sphere_body(s, 2610, at);
    b.angular_velocity_rad_s = Eigen::Vector3d(n % 5, 1, -(n % 3));
    w.add_body(b);
  }
  w.add_wall(testdem::floor_plane(0.5));
  for (int a = 0; a < 2; ++a)
    for (double side : {0.0, 0.062}) {
      dem::Wall s;
      s.point_m = Eigen::Vector3d::Zero();
      s.point_m[a] = side;
      s.normal = Eigen::Vector3d::Zero();
      s.normal[a] = side == 0 ? 1 : -1;
      s.friction = 0.3;
      w.add_wall(s);
    }
}

dem::Params law() {
  return testdem::contact({{"normal", "linear"},
                           {"kn_N_m", 2e4},
                           {"ks_N_m", 2e4},
                           {"damping_ratio", 0.2},
                           {"friction", 0.5}});
}

bool same_bits(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0;
}

void expect_identical(const dem::World& a, const dem::World& b) {
  ASSERT_EQ(a.bodies().size(), b.bodies().size());
  for (size_t i = 0; i < a.bodies().size(); ++i) {
    const dem::Body &x = a.bodies()[i], &y = b.bodies()[i];
    EXPECT_TRUE(same_bits(x.x, y.x) && same_bits(x.v, y.v) && same_bits(x.L, y.L) &&
                x.q.coeffs() == y.q.coeffs())
        << "body " << i;
  }
}

}  // namespace

// The bodies kept in space's order only once the pile is dense (as added while it falls), or at
// every rebuild (as large worlds keep them): each way on one thread and on two.
constexpr size_t kSpaceOrderWays[] = {std::numeric_limits<size_t>::max(), 0};

TEST(PairPass, ThreadedSumsGiveTheSerialForcesBitForBit) {
  // On four threads (more than this machine's cores) the ranges' pairs with later ranges come
  // from several ranges into one and from one into several: each group is computed by whichever
  // range asks first, and waited for by the others.
  for (const size_t space_order : kSpaceOrderWays) {
    SCOPED_TRACE(space_order);
    dem::WorldSettings s = testdem::settings(2e-5);
    s.parallel_min_pairs = 0;         // threads on every pair pass when there are threads
    s.parallel_min_spheres = 0;       // and on every rebuild's search for pairs
    s.parallel_min_body_spheres = 0;  // and on the bodies, closed and drifted by the ranges
    s.spatial_min_spheres = 0;        // and the slots in space's order once the pile is dense
    s.space_order_min_spheres = space_order;
    dem::World one(dem::ContactLaw::from_params(law()), s);
    build(one, true);
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
      one.run_until(0.15);
    }
    EXPECT_GT(one.contact_count(), one.bodies().size());  // a settled pile, not a free fall
    EXPECT_EQ(one.steps_closed_in_ranges(), 0);
    for (const int threads : {2, 4}) {
      SCOPED_TRACE(threads);
      dem::World many(dem::ContactLaw::from_params(law()), s);
      build(many, true);
      {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
        many.run_until(0.15);
      }
      // Nearly every step's bodies were closed and drifted by the pair ranges (not the energy
      // checks' steps, nor the last of each run_until).
      EXPECT_GT(many.steps_closed_in_ranges(), many.steps() / 2);
      expect_identical(one, many);
    }
  }
}

TEST(PairPass, AWorldResumedFromItsStateContinuesBitForBit) {
  for (const size_t space_order : kSpaceOrderWays) {
    SCOPED_TRACE(space_order);
    dem::WorldSettings s = testdem::settings(2e-5);
    s.spatial_min_spheres = 0;
    s.space_order_min_spheres = space_order;
    s.parallel_min_pairs = 0;  // (on two threads: the ranges close and drift their bodies)
    s.parallel_min_body_spheres = 0;
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    dem::World whole(dem::ContactLaw::from_params(law()), s);
    build(whole, true);     // kept in space's order, not as added: the resumed world must find it
    whole.run_until(0.02);  // still falling: sparse
    const dem::World::State sparse = whole.save_state();
    whole.run_until(0.05);
    const dem::World::State saved = whole.save_state();
    whole.run_until(0.15);
    for (const dem::World::State* from : {&sparse, &saved}) {
      dem::World resumed(dem::ContactLaw::from_params(law()), s);
      build(resumed, true);
      resumed.load_state(*from);
      resumed.run_until(0.15);
      expect_identical(whole, resumed);
    }
  }
}

// The tilt test and the hopper take a world back to an earlier state of its own and go on from
// there. The wall contacts' histories then live in a new store, and a contact found through the
// lists of the steps before must not reach the old one. (A change tried on 2026-12-24, a list
// per range, left a list it did not walk as it was: the wall contacts went on in freed memory,
// valgrind found it, the tilt test's angle changed in the fifth decimal in one run of eight,
// and no test failed; this one then crashed.) On one thread and on two, the world taken back
// ends as a world resumed from that state.
TEST(PairPass, AWorldTakenBackToAnEarlierStateGoesOnAsOneResumedFromIt) {
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    dem::WorldSettings s = testdem::settings(2e-5);
    s.spatial_min_spheres = 0;
    s.parallel_min_pairs = 0;
    s.parallel_min_body_spheres = 0;
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
    dem::World back(dem::ContactLaw::from_params(law()), s);
    build(back);
    back.run_until(0.08);  // on the floor and the walls: wall contacts with shear history
    const dem::World::State saved = back.save_state();
    EXPECT_FALSE(saved.wall_history.empty());
    back.run_until(0.12);
    back.load_state(saved);
    back.run_until(0.15);
    dem::World resumed(dem::ContactLaw::from_params(law()), s);
    build(resumed);
    resumed.load_state(saved);
    resumed.run_until(0.15);
    expect_identical(back, resumed);
    for (size_t wi = 0; wi < back.walls().size(); ++wi)
      EXPECT_TRUE(same_bits(back.walls()[wi].force_N, resumed.walls()[wi].force_N)) << wi;
  }
}

// A falling pile kept in space's order at every rebuild against kept as added: the same forces
// summed in another order, so the bodies agree to rounding (a force given to the wrong body, or
// a pair lost in the reordering, would move one by millimetres), over the fall and the first
// impacts on the floor and on each other.
TEST(PairPass, KeepingASparsePileInSpaceOrderChangesOnlyTheRounding) {
  dem::WorldSettings s = testdem::settings(2e-5);
  s.space_order_min_spheres = 0;
  dem::World moved(dem::ContactLaw::from_params(law()), s);
  s.bodies_in_space_order = false;
  dem::World kept(dem::ContactLaw::from_params(law()), s);
  build(moved, true);
  build(kept, true);
  moved.run_until(0.045);
  kept.run_until(0.045);
  EXPECT_GT(moved.contact_count(), 20u);
  EXPECT_EQ(moved.contact_count(), kept.contact_count());
  ASSERT_EQ(moved.sphere_count(), kept.sphere_count());
  double worst_m = 0;
  for (size_t k = 0; k < moved.sphere_count(); ++k)
    worst_m = std::max(worst_m, (moved.sphere_position(k) - kept.sphere_position(k)).norm());
  EXPECT_LT(worst_m, 1e-9);
}

// A state whose framing is whole but whose content does not fit the world (a checkpoint with a
// flipped bit in a count) is refused before anything is taken from it: a contact history longer
// than the law's was copied past its pair's place, a body's first sphere indexed anywhere.
TEST(PairPass, AStateThatDoesNotFitTheWorldIsRefusedBeforeItIsLoaded) {
  dem::WorldSettings s = testdem::settings(2e-5);
  s.spatial_min_spheres = 0;
  dem::World w(dem::ContactLaw::from_params(law()), s);
  build(w, true);
  w.run_until(0.05);
  const dem::World::State saved = w.save_state();
  ASSERT_FALSE(saved.pair_history.empty());
  std::vector<dem::World::State> bad(4, saved);
  bad[0].pair_history[0].second.push_back(0.0);
  bad[1].pair_history[0].first[1] = static_cast<int>(w.sphere_count());
  bad[2].bodies[1].first_sphere += 1;
  bad[3].wall_history.push_back({7, {}});
  for (size_t k = 0; k < bad.size(); ++k) {
    SCOPED_TRACE(k);
    dem::World fresh(dem::ContactLaw::from_params(law()), s);
    build(fresh, true);
    try {
      fresh.load_state(bad[k]);
      ADD_FAILURE() << "loaded";
    } catch (const dem::DemError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("checkpoint is corrupt (", 0), 0u) << e.what();
    }
  }
}

TEST(PairPass, KeepingTheBodiesInSpaceOrderChangesNoResultBitForBit) {
  // The bodies kept cell by cell (their spheres with them) against kept as added: the same sums
  // in the same order, so the same bits; and the bodies are still found by their index.
  // (While the pile is sparse the bodies are kept as added in both: see the test above.)
  dem::WorldSettings s = testdem::settings(2e-5);
  s.spatial_min_spheres = 0;
  s.space_order_min_spheres = std::numeric_limits<size_t>::max();
  dem::World moved(dem::ContactLaw::from_params(law()), s);
  s.bodies_in_space_order = false;
  dem::World kept(dem::ContactLaw::from_params(law()), s);
  build(moved, true);
  build(kept, true);
  moved.run_until(0.1);
  kept.run_until(0.1);
  EXPECT_GT(moved.contact_count(), moved.bodies().size());  // dense: slots in space's order
  expect_identical(moved, kept);
  ASSERT_EQ(moved.sphere_count(), kept.sphere_count());
  for (size_t k = 0; k < moved.sphere_count(); ++k) {
    EXPECT_EQ(moved.sphere_body(k), kept.sphere_body(k));
    EXPECT_TRUE(same_bits(moved.sphere_position(k), kept.sphere_position(k))) << "sphere " << k;
  }
  const dem::World::State a = moved.save_state(), b = kept.save_state();
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (size_t i = 0; i < a.bodies.size(); ++i)
    EXPECT_EQ(a.bodies[i].first_sphere, b.bodies[i].first_sphere);
  EXPECT_EQ(a.pair_history, b.pair_history);
  EXPECT_EQ(a.wall_history, b.wall_history);
}

TEST(PairPass, ClosingEachStepInTheNextStepsPassChangesNoBit) {
  // advance(n) makes each step's closing half kick in the pass that starts the next; n calls of
  // step() close each at once. Same sums per body, so the same bits, on one thread and on two.
  for (int threads : {1, 2}) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
    dem::WorldSettings s = testdem::settings(2e-5);
    s.spatial_min_spheres = 0;
    s.parallel_min_pairs = 0;
    s.parallel_min_body_spheres = 0;
    dem::World stepped(dem::ContactLaw::from_params(law()), s),
        advanced(dem::ContactLaw::from_params(law()), s);
    build(stepped, true);
    build(advanced, true);
    for (int k = 0; k < 7500; ++k) stepped.step();
    advanced.advance(7500);
    EXPECT_EQ(stepped.steps(), advanced.steps());
    EXPECT_GT(advanced.contact_count(), advanced.bodies().size());
    expect_identical(stepped, advanced);
  }
}

TEST(PairPass, WallContactsFoundByThePairRangesGiveTheOnePassForcesBitForBit) {
  // Beside the box's planes: a floor of two triangles (a slight slope) and a thin post (a
  // two-sided cylinder) among the clumps; once the pile has settled, a lid of triangles comes
  // down onto it (a moving wall has no list, so the contacts are then found in one pass again).
  // On two threads each range of the pair pass finds its own spheres' wall contacts; the walls'
  // forces and the work are summed in the one pass's order afterwards, so bodies, wall forces,
  // energy and stored histories agree bit for bit with one thread.
  dem::WorldSettings s = testdem::settings(2e-5);
  s.parallel_min_pairs = 0;
  s.parallel_min_spheres = 0;
  s.parallel_min_body_spheres = 0;
  s.spatial_min_spheres = 0;
  auto make = [&](dem::World& w) {
    build(w, true);
    const Eigen::Vector3d a(0, 0, 0.004), b(0.062, 0, 0), c(0.062, 0.062, 0), d(0, 0.062, 0.004);
    dem::Wall floor;
    floor.kind = dem::Wall::Kind::triangles;
    floor.triangles = {{a, b, c}, {a, c, d}};
    floor.friction = 0.4;
    w.add_wall(floor);
    dem::Wall post;
    post.kind = dem::Wall::Kind::cylinder;
    post.point_m = Eigen::Vector3d(0.0245, 0.0245, 0);
    post.normal = Eigen::Vector3d::UnitZ();
    post.radius_m = 0.0015;
    post.two_sided = true;
    post.friction = 0.2;
    w.add_wall(post);
  };
  dem::World one(dem::ContactLaw::from_params(law()), s),
      two(dem::ContactLaw::from_params(law()), s);
  make(one);
  make(two);
  auto expect_same = [&]() {
    expect_identical(one, two);
    ASSERT_EQ(one.walls().size(), two.walls().size());
    for (size_t wi = 0; wi < one.walls().size(); ++wi)
      EXPECT_TRUE(same_bits(one.walls()[wi].force_N, two.walls()[wi].force_N)) << "wall " << wi;
    EXPECT_EQ(one.kinetic_energy_J(), two.kinetic_energy_J());
    const dem::World::State a = one.save_state(), b = two.save_state();
    EXPECT_FALSE(a.wall_history.empty());
    EXPECT_EQ(a.wall_history, b.wall_history);
  };
  auto run = [&](double t) {
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
      one.run_until(t);
    }
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two.run_until(t);
  };
  run(0.15);
  EXPECT_EQ(one.steps_walls_in_ranges(), 0);
  EXPECT_GT(two.steps_walls_in_ranges(), two.steps() / 2);  // the ranges found them
  expect_same();
  // Every wall but the floor plane (under the triangles) touched the pile, the triangles and
  // the post too.
  for (size_t wi = 1; wi < one.walls().size(); ++wi)
    EXPECT_GT(one.walls()[wi].force_N.norm(), 0) << "wall " << wi;
  // The lid, 0.2 mm above the pile's top at 0.15 s, coming down at 3 cm/s.
  double top = 0;
  for (size_t k = 0; k < one.sphere_count(); ++k)
    top = std::max(top, one.sphere_position(k).z() + one.sphere_radius(k));
  const double z = top + 0.0002 + 0.03 * 0.15;
  dem::Wall lid;
  lid.kind = dem::Wall::Kind::triangles;
  lid.triangles = {
      {Eigen::Vector3d(0, 0, z), Eigen::Vector3d(0.062, 0, z), Eigen::Vector3d(0.062, 0.062, z)},
      {Eigen::Vector3d(0, 0, z), Eigen::Vector3d(0.062, 0.062, z), Eigen::Vector3d(0, 0.062, z)}};
  lid.motion.velocity_m_s = Eigen::Vector3d(0, 0, -0.03);
  lid.start_s = 0.15;
  one.add_wall(lid);
  two.add_wall(lid);
  const int64_t before = two.steps_walls_in_ranges();
  run(0.21);
  EXPECT_EQ(two.steps_walls_in_ranges(), before);  // the moving lid: one pass
  EXPECT_GT(one.walls().back().force_N.norm(), 0);
  expect_same();
}
