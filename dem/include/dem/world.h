// A rigid-clump DEM world: bodies made of spheres, walls with prescribed motion, one contact law.
#pragma once
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include "clumplib/Clump.h"
#include "dem/contact/contact_law.h"
#include "dem/dem_error.h"

namespace dem {

// A body as handed in: spheres and mass model in its own frame, placed in the world.
struct BodySpec {
  std::vector<clumplib::Sphere> spheres;  // own frame, m
  clumplib::MassModel mass;               // own frame: mass, centre of mass, inertia about it
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // where the own frame's origin goes
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();  // of the centre of mass
  Eigen::Vector3d angular_velocity_rad_s = Eigen::Vector3d::Zero();
  bool fixed = false;  // moves with its given velocities, no forces act (glued particles)
};

// The body as integrated: centre of mass, principal frame, angular momentum.
// (What every step reads comes first, so a step touches fewer cache lines of it.)
struct Body {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // principal frame -> world
  double mass_kg = 0;
  Eigen::Vector3d principal_moments_kgm2 = Eigen::Vector3d::Ones();
  Eigen::Vector3d x = Eigen::Vector3d::Zero();  // centre of mass, world
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d L = Eigen::Vector3d::Zero();  // angular momentum, world
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  int first_sphere = 0, sphere_count = 0;
  // (What does not change, the body's own frame and its reach, and whether it moves with a
  // prescribed velocity, is the world's: the passes over the bodies stream every byte of this
  // struct, and at 192 bytes it is three cache lines. A prescribed angular velocity here made it
  // 224, and the pour of 20,000 spheres slower by about a tenth.)

  // Of a body moving under forces (World::body_omega, World::kinetic_energy_J for any body).
  Eigen::Vector3d omega() const;  // world angular velocity from L
  double kinetic_energy_J() const;
};

// What a body keeps from its spec: its own frame relative to the principal frame, to report the
// user's orientation and frame origin (own = principal * q_own, origin offset in principal
// coordinates), and its reach from the centre of mass to its farthest sphere surface.
struct BodyFrame {
  Eigen::Quaterniond q_own = Eigen::Quaterniond::Identity();
  Eigen::Vector3d own_origin_principal = Eigen::Vector3d::Zero();
  double bounding_radius_m = 0;
};

struct WallMotion {
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity_rad_s = Eigen::Vector3d::Zero();  // about `centre_m`
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();                // at time 0
};

struct Wall {
  enum class Kind { plane, triangles, cylinder };
  Kind kind = Kind::plane;
  std::string name;
  // plane: a point and the unit normal towards the particles' side (infinite, one-sided).
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::UnitZ();
  // triangles (polygons, boxes, hopper meshes): two-sided, in the pose at time 0.
  std::vector<std::array<Eigen::Vector3d, 3>> triangles;
  // cylinder: inner surface, axis through point_m along `normal`, radius, axial extent; with
  // two_sided, both surfaces of a thin tube (particles outside a tube placed in a bed, or on
  // either side of an annulus's outer tube). Its ends have no contact.
  double radius_m = 0, axial_min_m = -std::numeric_limits<double>::infinity(),
         axial_max_m = std::numeric_limits<double>::infinity();
  bool two_sided = false;
  double friction = 0;
  WallMotion motion;
  double start_s = 0, end_s = std::numeric_limits<double>::infinity();  // present in [start, end)
  // Filled by the world: the force the particles exert on the wall this step.
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();
};

struct WorldSettings {
  Eigen::Vector3d gravity_m_s2 = Eigen::Vector3d(0, 0, -9.81);
  double time_step_s = 0;  // 0: safety * critical
  double safety_factor = 0.2;
  double skin_m = 0;                  // 0: 0.2 x the largest sphere radius
  double max_overlap_fraction = 0.5;  // blow-up detector: overlap / radius
  // The pair pass runs on threads only for at least this many pairs: below, waking them costs
  // more than the pass. The result is the same either way, bit for bit. (16,384 before the
  // ranges closed and drifted their own bodies: the pour's first 4,730 steps then ran with the
  // pass on one thread.)
  size_t parallel_min_pairs = 4096;
  // The per-body passes run on threads when the bodies hold this many spheres (each body is on
  // its own there, so the result does not depend on it). Counted in spheres, since a clump's
  // are placed one by one: counted in bodies, 2,000 clumps of ten spheres kept these passes on
  // one thread, and two threads took 4.42 s where one took 4.01.
  size_t parallel_min_body_spheres = 4096;
  // The neighbour-list rebuild searches the cells for pairs on threads from this many spheres
  // on (each thread a run of cells, joined in cell order): the same list either way.
  size_t parallel_min_spheres = 4096;
  // The pair pass reads the spheres in space's order (cell by cell) from this many spheres on,
  // when they have at least two pairs each. The pairs then come in another order, so the force
  // sums do too: the result differs in the last bits (either is the same on any thread count).
  size_t spatial_min_spheres = 4096;
  // With the slots in space's order, keep the bodies so too (the passes over the bodies then
  // walk the slots forward); the result is the same either way, bit for bit.
  bool bodies_in_space_order = true;
  // From this many spheres (with bodies_in_space_order) the bodies are kept in space's order at
  // every rebuild, sparse or dense: a pour added in random order otherwise has four pairs in ten
  // reaching from one thread's range of bodies into the other's. While the slots keep the
  // spheres' own order, the pairs then come in another order, and the result differs in the last
  // bits from the bodies kept as added (either is the same on any thread count).
  size_t space_order_min_spheres = 4096;
  // Static walls are checked only against the spheres listed near them at the last rebuild;
  // false checks every sphere each step, as a moving wall is (the reference the lists are tested
  // against). The same contacts either way; the same result bit for bit while the slots keep the
  // spheres' own order (below spatial_min_spheres), since without lists a wall's force is summed
  // in sphere order, with them in slot order.
  bool wall_lists = true;
};

// The bodies by the index add_body returned, whatever order the world keeps them in (a view:
// size, [index], and iteration in index order).
template <class WorldT, class BodyT>
class BodyView {
 public:
  BodyView(WorldT& w) : w_(&w) {}
  size_t size() const { return w_->body_at_.size(); }
  bool empty() const { return size() == 0; }
  BodyT& operator[](size_t id) const { return w_->bodies_[w_->body_at_[id]]; }
  class iterator {
   public:
    iterator(const BodyView* v, size_t id) : v_(v), id_(id) {}
    BodyT& operator*() const { return (*v_)[id_]; }
    iterator& operator++() { return ++id_, *this; }
    bool operator!=(const iterator& o) const { return id_ != o.id_; }

   private:
    const BodyView* v_;
    size_t id_;
  };
  iterator begin() const { return {this, 0}; }
  iterator end() const { return {this, size()}; }

 private:
  WorldT* w_;
};

class World {
 public:
  World(ContactLaw law, WorldSettings settings);

  int add_body(const BodySpec& spec);  // returns the body index
  int add_wall(const Wall& wall);
  // Chooses and checks the time step (DemError when above critical), places the spheres and
  // builds the neighbour list; start() then computes the first forces.
  void prepare();
  void start();
  void step();
  // n steps. The closing half kick of each is made in the pass over the bodies that starts the
  // next (one pass a step, not two); the result is that of n calls of step(), bit for bit.
  void advance(int64_t n);
  void run_until(double t_s);

  double time_s() const { return time_; }
  double dt_s() const { return dt_; }
  double critical_time_step_s() const;
  int64_t steps() const { return steps_; }
  BodyView<const World, const Body> bodies() const { return *this; }
  BodyView<World, Body> bodies() { return *this; }
  const std::vector<Wall>& walls() const { return walls_; }
  std::vector<Wall>& walls() { return walls_; }
  size_t sphere_count() const { return sphere_body_.size(); }
  // World position of sphere k (counted over the bodies in index order) and its radius.
  Eigen::Vector3d sphere_position(size_t k) const { return pos_[sphere_at_[k]]; }
  double sphere_radius(size_t k) const { return radius_[sphere_at_[k]]; }
  int sphere_body(size_t k) const { return body_id_[sphere_body_[sphere_at_[k]]]; }
  // Position and orientation of a body's own frame (as given in its spec).
  Eigen::Vector3d own_origin(int b) const;
  Eigen::Quaterniond own_orientation(int b) const;
  // From the centre of mass to the farthest sphere surface.
  double bounding_radius_m(int b) const { return frames_[body_at_[b]].bounding_radius_m; }
  double kinetic_energy_J() const;
  size_t contact_count() const { return contacts_this_step_; }
  // Steps whose pass over the bodies was made by the threaded pair pass's ranges, each closing
  // and drifting its own bodies (a count for tests and benchmarks: the result is the same).
  int64_t steps_closed_in_ranges() const { return steps_closed_in_ranges_; }
  // Steps whose wall contacts the pair pass's ranges found, each range its own spheres'.
  int64_t steps_walls_in_ranges() const { return steps_walls_in_ranges_; }
  // Removes a body (its spheres no longer interact); indices of other bodies are kept.
  void remove_body(int b);
  // Stops a body where it is (no velocity, no spin), as a hand holding it would; the energy
  // budget starts again.
  void stop_body(int b);
  bool body_active(int b) const { return active_[body_at_[b]]; }
  // Body b's world angular velocity, rad/s: its given one when it moves with given velocities.
  Eigen::Vector3d body_omega(int b) const;
  // Gravity may change during a run (a tilting test turns it instead of the plane).
  void set_gravity(const Eigen::Vector3d& g_m_s2) {
    settings_.gravity_m_s2 = g_m_s2;
    energy_started_ = false;
  }
  const Eigen::Vector3d& gravity() const { return settings_.gravity_m_s2; }

  // Whole state, for checkpoints: bodies, walls' forces, time, step count and contact history.
  struct State;
  State save_state() const;
  void load_state(const State& s);

 private:
  template <class, class>
  friend class BodyView;
  struct Pair {
    int i, j;  // spheres of different bodies, i's index below j's: the direction of the history
    int a, b;  // the slots of i and j
    bool touching = false;
    bool cross = false;  // reaches from one range of the threaded pass into a later one
  };
  // What the pair pass reads, in slots: the spheres in the spatial order of the last rebuild
  // (cell by cell, in a large dense packing) or in their own order. In space's order each step
  // writes the sphere centres and their bodies' kinematics into the slots, so a pair's two
  // spheres are near each other in memory; in their own order the pass reads the centres where
  // they are and the kinematics per body.
  struct SlotKin {
    Eigen::Vector3d xb, v, w;  // the body's centre of mass, velocity and angular velocity
  };
  // What does not change between rebuilds, per slot: radius, the body's inverse mass (0 for one
  // moving with prescribed velocity), where its kinematics and force sums are (kin_'s index), and
  // whether the kinematics are read from the body itself instead (a lone sphere while the slots
  // keep the spheres' own order: x, v and L / I are the body's, so kin_ would be a copy, written
  // every step for every sphere and read only for those in contact; without it a pour's first
  // 4,000 steps took 0.94 of the time).
  struct SlotConst {
    double r, inv_mass_per_kg;
    int kin;
    bool from_body;
  };
  // A slot's body kinematics (see SlotConst), and whether body i's are read from it.
  SlotKin slot_kin(const SlotConst& c) const;
  bool kin_from_body(size_t i) const { return !spatial_slots_ && i < lone_.size() && lone_[i]; }
  // The threaded pass stores each contact's result; they are then summed per accumulator in pair
  // order, the order in which the serial pass adds them, so the forces do not depend on threads.
  struct PairForce {
    Eigen::Vector3d force, torque_i, torque_j;
    double elastic_J;
    bool active;
  };
  static constexpr size_t kPairChunk = 256;
  // Per range of the threaded pass: the touching pairs of its own list computed while it waited
  // for its incoming pairs, and their forces.
  std::vector<std::vector<size_t>> early_pairs_;
  std::vector<std::vector<PairForce>> early_forces_;
  static constexpr size_t kWallPrefetch = 8;           // listed spheres ahead, in the wall pass
  static constexpr size_t kPairPrefetch = 16;          // pairs ahead, in the touching test
  static constexpr size_t kPrefetchMinSpheres = 4096;  // fewer: the arrays are in cache
  // Pair n's touching flag from today's positions (a contact that ended forgets its history).
  bool update_touching(size_t n, int history_size);
  // Which of pairs [n0, n1) touch (their indices into `touching`, returns how many); those that
  // stopped touching forget their history.
  // cross_done: a pair reaching into a later range (Pair::cross) was tested in the threaded
  // pass's first part; its flag is taken as it is (its second sphere may be moving by now).
  size_t touching_pairs(size_t n0, size_t n1, size_t* touching, bool cross_done = false);
  // One touching contact: its force on i, the torques on i and j about their centres of mass and
  // (on energy-check steps) the energy its springs hold.
  void pair_contact(size_t n, PairForce& out);
  // pair_contact for each of a batch of pairs (at most kContactBatch): out[k] for list[k].
  static constexpr size_t kContactBatch = 32;
  void pair_contacts(const size_t* list, size_t count, PairForce* out);
  [[noreturn, gnu::cold, gnu::noinline]] void throw_pair_overlap(const Pair& p, double overlap_m,
                                                                 double r_min_m) const;
  void pair_geometry(size_t n, ContactInput& in, Eigen::Vector3d& arm_i, Eigen::Vector3d& arm_j);
  void pair_result(const ContactInput& in, const ContactLaw::Result& r,
                   const Eigen::Vector3d& arm_i, const Eigen::Vector3d& arm_j,
                   PairForce& out) const;
  void pair_pass_serial();
  // kick_s > 0: each range also closes its bodies' step with that half kick and drifts them
  // through the next step (see ahead_); returns whether it did.
  bool pair_pass_threaded(double kick_s = 0);
  // Its spheres' world positions into pos_ (R: its rotation matrix, when already made).
  void place_spheres(const Body& b, const Eigen::Matrix3d* R = nullptr);
  void update_sphere_positions();
  double wall_travel_m() const;
  void rebuild_neighbours();
  // The forces of this step; with kick_s > 0 also the half kick that closes the step.
  // bodies_loaded: load_body has run for every body since the last rebuild.
  // defer_close: the closing half kick is left to the next step's pass (close_pending_).
  void compute_forces(double kick_s = 0, bool bodies_loaded = false, bool defer_close = false);
  void step_once(bool more_follow);  // more_follow: the caller steps again before reading
  // One body's pair and wall forces gathered and its closing half kick; false if not finite.
  bool close_body(size_t i, double kick_s);
  [[noreturn]] void throw_non_finite() const;  // names the first body that is not finite
  bool close_pending_ = false;
  // The next step's pass over the bodies, done ahead by the pair pass's ranges (each range's
  // bodies once its sums are complete, on the thread that made them): its result, and whether
  // it is there to be taken.
  struct AheadPass {
    double worst = 0;
    bool finite = true, done = false;
  } ahead_;
  int64_t steps_closed_in_ranges_ = 0, steps_walls_in_ranges_ = 0;
  // The wall contacts' forces, in the wall pass's order, each added to its accumulator after
  // that accumulator's pairs (the serial pass's order, whichever thread adds it).
  struct WallAdd {
    int kin;
    Eigen::Vector3d force, torque;
  };
  // The adds of accumulators [acc_begin, acc_end), in their order.
  void add_wall_forces(const std::vector<WallAdd>& adds, int acc_begin, int acc_end);
  bool ranges_hold_bodies_ = false;  // every body's slots lie in one range (partition_pairs)
  // Measured balance (as LAMMPS's fix balance does for domains): each range's busy seconds since
  // the ranges were cut, over the cost the model gave it, weighs the accumulators that were in it
  // at the next cut. Timing moves only the cuts; the sums are the same whatever they are.
  std::vector<double> range_busy_s_, range_model_, range_rate_;
  std::vector<int> range_acc_begin_;
  int range_steps_ = 0;
  void size_bodies_arrays();
  // One body's drift (and rotation), its spheres placed and loaded; returns its spheres' largest
  // squared travel since the neighbour list was built.
  double drift_body(size_t i);
  // drift_body's parts after the kick: the turn (a clump's, or a sphere's) and the spheres placed
  // and loaded (R, omega: the new orientation's matrix and world angular velocity, when known).
  double turn_and_place(size_t i);
  double place_and_load(size_t i, const Eigen::Matrix3d* R, const Eigen::Vector3d* omega);
  // Bodies [i0, i1): each one's closing kick of close_kick_s first (none when negative), then its
  // drift_body; worst and finite fold in their results as one body at a time would.
  void drift_bodies(size_t i0, size_t i1, double close_kick_s, double& worst, bool& finite);
  static constexpr size_t kTurnGroup = 4;  // clumps turned side by side (drift_bodies)
  // The cost model the cuts start from, in units of a pair that does not touch: an accumulator
  // (its body's closing kick and drift, about 2.4 pairs' time in a one-thread profile) and a
  // touching pair's extra (its contact law).
  static constexpr double kCutAccumulatorWeight = 2.4, kCutTouchingWeight = 3;
  static constexpr int kRecutSteps = 64;  // steps between checks of the measured balance
  bool threaded_bodies() const;
  // Runs f(i0, i1, part) over the bodies in body_parts() parts, on threads: the ranges of the
  // pair pass's last cut when it fits these bodies and threads (body_cut_fits), else blocks.
  bool body_cut_fits() const;
  size_t body_parts() const;
  void over_body_parts(const std::function<void(size_t, size_t, size_t)>& f);
  // Each body's kinetic energy and m g . x, taken by the close of step energies_step_.
  std::vector<double> body_ke_J_, body_mgx_J_;
  int64_t energies_step_ = -1;
  static size_t threads_allowed();                                   // TBB's current limit
  void load_body(size_t i, const Eigen::Vector3d* omega = nullptr);  // omega: when known
  Eigen::Vector3d wall_point_velocity(const Wall& w, const Eigen::Vector3d& x) const;
  void wall_pose(const Wall& w, Eigen::Matrix3d& R, Eigen::Vector3d& t) const;

  ContactLaw law_;
  WorldSettings settings_;
  // The bodies and their spheres are kept in the order of space (cell by cell) while the slots
  // are (a large dense packing), so that the passes over the bodies walk the slots forward, and
  // in index order otherwise. Every sum is in an order fixed by the indices and the positions
  // at the last rebuild, so where a body is kept changes no result.
  std::vector<Body> bodies_;
  std::vector<BodyFrame> frames_;           // kept with bodies_
  std::vector<int> body_id_, body_at_;      // kept -> index (add_body's); index -> kept
  std::vector<int> sphere_id_, sphere_at_;  // the same for the spheres
  // Keeps the bodies in the order new_to_old (of kept positions), their spheres with them;
  // returns each sphere's new kept position by its old one (empty: the order was kept).
  std::vector<int> reorder_bodies(const std::vector<int>& new_to_old);
  // reorder_bodies's targets: the arrays the last reorder swapped out, and each body's first
  // sphere in the new order.
  struct ReorderArrays {
    std::vector<Body> bodies;
    std::vector<BodyFrame> frames;
    std::vector<char> active, fixed, lone;
    std::vector<Eigen::Vector3d> fixed_omega, local, pos, at_build;
    std::vector<int> body_id, sphere_id, sphere_body, first;
    std::vector<double> radius;
  } reorder_;
  std::vector<int> index_order() const;  // new_to_old for index order
  std::vector<char> active_;
  std::vector<char> fixed_;                   // moves with its given velocities, no forces act
  std::vector<Eigen::Vector3d> fixed_omega_;  // its given angular velocity, rad/s (world)
  std::vector<char> lone_;  // a lone sphere at its centre of mass, moving under forces
  void classify_bodies();   // sets lone_ (the bodies' masses and spheres are set once)
  std::vector<Wall> walls_;
  std::vector<Eigen::Vector3d> local_;  // sphere centre in its body's principal frame
  std::vector<double> radius_;
  std::vector<int> sphere_body_;
  std::vector<Eigen::Vector3d> pos_, pos_at_build_;
  std::vector<Pair> pairs_;
  std::vector<double> pair_history_;  // law_.history_size() per pair, in pair order
  // The threaded pass: ranges of accumulators, each with its pairs [begin, end) and the pairs
  // that reach from one range into a later one (cross_, computed first; indices into cross_).
  struct PairRange {
    size_t begin = 0, end = 0;
    int acc_begin = 0, acc_end = 0;
    std::vector<size_t> own_cross, incoming;
    std::vector<int> cross_groups;  // the later ranges its own_cross reach into (ascending)
  };
  std::vector<PairRange> ranges_;
  int ranges_threads_ = 0;  // the thread count ranges_ was cut for (0: none yet)
  std::vector<size_t> cross_;
  std::vector<PairForce> cross_force_;
  std::vector<double> pair_energy_;  // per pair, on energy-check steps
  void partition_pairs(int threads);
  std::vector<size_t> ranges_body_cut_;         // the first body of each range (and the end)
  std::vector<int> slot_sphere_, sphere_slot_;  // slot -> sphere; sphere -> slot (-1: inactive)
  std::vector<Eigen::Vector4d> slot_x_;  // sphere centre (world) and radius (spatial slots only)
  std::vector<SlotKin> kin_;             // per slot (spatial slots), else per body
  std::vector<SlotConst> slot_const_;
  // While the slots keep the spheres' own order: each pair's sum of radii, so that the touching
  // test reads the pairs and these in order (a pair's second slot is anywhere in slot_const_).
  std::vector<double> pair_sum_r_;
  bool spatial_slots_ = false;  // slots cell by cell (else in the spheres' own order)
  // The pair and wall forces summed where the kinematics are (kin_'s index: per slot, or per
  // body).
  std::vector<Eigen::Vector3d> slot_force_, slot_torque_;
  double pair_elastic_J_ = 0;  // the pair contacts' springs, on energy-check steps
  struct WallContact {
    std::vector<double> history;
    int64_t step = -1;  // the last step it touched (none yet)
  };
  std::unordered_map<uint64_t, WallContact> wall_history_;  // key: (sphere, wall, feature)
  // The wall contacts of the last step in the order they were found, with where their history
  // is (the map's elements stay put while others come and go): a bed's contacts are found in
  // the same order step after step, so each is found by walking this list, not by hashing.
  std::vector<std::pair<uint64_t, WallContact*>> wall_order_, wall_order_next_;
  const World* wall_order_owner_ = nullptr;  // a copied world's list points into the original
  // The map holds only wall_order_'s contacts and this step's new ones (finish_walls made both;
  // false after a state is loaded or the list dropped); and the keys of those that ended.
  bool wall_history_in_order_ = false;
  std::vector<uint64_t> ended_walls_;
  // Verlet lists for walls that do not move, built with the neighbour list: the spheres within
  // reach (radius + skin) and, for triangle walls, each one's triangles within reach.
  struct WallList {
    std::vector<int> spheres, tri_begin, tris;
    std::vector<std::array<Eigen::Vector3d, 2>> boxes;  // per triangle of the wall: lo, hi
    // The wall's geometry when built: a wall moved by hand (walls() is writable) gets its list
    // built again.
    Eigen::Vector3d point = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero();
    double radius = 0;
    size_t triangles = 0;
    double triangle_checksum = 0;  // of the vertices, so triangles replaced in place are seen
    bool valid = false;
    // Where each range of the threaded pass begins in spheres (and the end), for the ranges'
    // cut of split_stamp.
    std::vector<size_t> range_split;
    uint64_t split_stamp = 0;
  };
  void build_wall_list(size_t wi);
  bool wall_list_current(size_t wi) const;
  std::vector<WallList> wall_lists_;
  std::vector<char> list_current_;  // wall_list_current, found once a step by compute_forces
  void build_wall_lists();
  // The wall contacts. Each wall is posed (and its list built) once a step, serially; then its
  // contacts are found, either all in one pass or each range of the threaded pair pass those of
  // its own spheres (on the thread that has them in cache). What is summed over many contacts
  // (a wall's force, the work, the springs' energy) and the store of histories wait until every
  // contact is found, and are then done in the serial pass's order: the bits are the same
  // whichever way the contacts were found.
  struct WallHit {
    Eigen::Vector3d point, normal;  // normal: from the sphere towards the wall
    double overlap;
    int feature_id, feature_kind;  // a triangle's index; 0 its face, 1 an edge, 2 a vertex
  };
  struct WallView {  // one wall, as this step's contacts see it
    bool on = false, moving = false, ask_ahead = false;
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), n0 = Eigen::Vector3d::Zero();
    const std::vector<std::array<Eigen::Vector3d, 3>>* tris = nullptr;
    const WallList* list = nullptr;  // null: every sphere is tried
    size_t count = 0;                // entries: the list's spheres, or every sphere
  };
  struct WallDone {  // a contact's share of the sums, and where its history is
    uint64_t key;
    WallContact* contact;  // null: a new contact, its history in its pass's fresh[fresh_index]
    size_t fresh_index;
    Eigen::Vector3d force;
    double work_J, elastic_J;
  };
  // What one pass (all the walls' contacts, or one range's) gathers. (A cache line each: the
  // ranges' threads write theirs at every contact.)
  struct alignas(64) WallSink {
    std::vector<WallHit> hits;
    std::vector<WallAdd> adds;
    std::vector<WallDone> done;
    std::vector<size_t> wall_end;  // done.size() after each wall
    std::vector<std::vector<double>> fresh;
    size_t cursor = 0, touched = 0;  // in wall_order_; stored contacts touched
  };
  std::vector<WallView> wall_views_;
  std::vector<std::vector<std::array<Eigen::Vector3d, 3>>> moved_triangles_;  // per wall
  std::vector<WallSink> wall_sinks_;  // [0] the serial pass's, [r] range r's
  std::vector<size_t>
      wall_order_start_;          // per wall and pass: where its contacts are in wall_order_
  size_t wall_order_passes_ = 0;  // how many passes made wall_order_ (0: not known)
  uint64_t partition_stamp_ = 0;  // counts the cuts of the threaded pass's ranges
  void prepare_walls();
  // Every wall list split by the ranges (false: a present wall has no list, or a list is not in
  // accumulator order, and the contacts are found in one pass).
  bool split_walls(int threads);
  // Pass `pass` of `passes` into wall_sinks_[pass]: every contact (one pass), or range pass's
  // spheres' (split_walls).
  void wall_pass(size_t passes, size_t pass);
  void wall_contacts(size_t wi, size_t c0, size_t c1, size_t passes, size_t pass, WallSink& s);
  void wall_pass_serial();
  void finish_walls(size_t passes);
  double time_ = 0, dt_ = 0, skin_ = 0;
  double time_at_build_ = 0;
  int64_t steps_ = 0;
  size_t contacts_this_step_ = 0;
  bool started_ = false;
  bool has_fixed_ = false;  // any body moving with a prescribed velocity
  // Energy blow-up detector: the kinetic energy can never exceed the energy the system had at
  // its start plus the work moving walls and prescribed bodies have done on it, minus what it
  // holds as gravitational potential (contacts are passive). A numerical instability breaks
  // that bound long before it produces NaN.
  double energy_start_J_ = 0, work_in_J_ = 0, energy_floor_J_ = 0;
  double wall_elastic_J_ = 0;  // the wall contacts' springs, summed on energy-check steps
  // The energy budget is checked every 64th step; the wall springs are summed on those only.
  bool energy_step() const { return steps_ % 64 == 0; }
  double elastic_energy_J() const;  // on an energy-check step
  double spring_energy_J(const Eigen::Vector3d& force, const Eigen::Vector3d& normal,
                         double overlap_m, double radius_eff_m) const;
  bool energy_started_ = false;
  int energy_walls_ = -1;  // walls present when the budget started
  std::vector<std::pair<size_t, Eigen::Vector3d>> hand_moves_;  // this step's, for the work
  double potential_energy_J() const;
  void check_energy();
  // The error of an overlap beyond max_overlap_fraction at sphere k: its hint gives the usual
  // causes, led by a contact too soft for the load when the body's own weight alone presses it
  // in far (then the error is the contact law's).
  DemError overlap_error(size_t k, const std::string& what, const std::string& usual) const;
};

struct World::State {
  std::vector<Body> bodies;
  std::vector<char> active, fixed;
  std::vector<Eigen::Vector3d> fixed_omega_rad_s;
  std::vector<std::pair<std::array<int, 2>, std::vector<double>>> pair_history;
  std::vector<std::pair<uint64_t, std::vector<double>>> wall_history;
  double time_s = 0;
  int64_t steps = 0;
  // Where the spheres were when the neighbour list was last built: the pairs' order, and so the
  // order in which forces are summed, follows from them, and a resumed run must sum as the
  // uninterrupted run does.
  double time_at_build_s = 0;
  std::vector<Eigen::Vector3d> positions_at_build_m;
};

}  // namespace dem
