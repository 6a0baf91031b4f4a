#include "dem/world.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <thread>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

#include "dem/dem_error.h"

namespace dem {

namespace {
// Runs f(r) for r in [0, n), one task each, and task r on the thread of arena index r when that
// thread is free to take it: the pair pass's range r then finds in its core's cache the bodies
// the same core closed and drifted in the step before (the ranges stay between cuts).
template <class F>
void on_own_threads(int n, F&& f) {
  std::array<std::atomic<bool>, 64> taken{};
  tbb::parallel_for(
      tbb::blocked_range<int>(0, n, 1),
      [&](const tbb::blocked_range<int>& rr) {
        for (int t = rr.begin(); t < rr.end(); ++t) {
          const int me = tbb::this_task_arena::current_thread_index();
          int r = -1;
          if (me >= 0 && me < n && !taken[me].exchange(true)) r = me;
          for (int k = 0; r < 0 && k < n; ++k)
            if (!taken[k].exchange(true)) r = k;
          f(r);
        }
      },
      tbb::simple_partitioner());
}

// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5).
// feature: 0 inside the face, 1 on an edge, 2 at a vertex.
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                    int& feature) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  feature = 2;
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  feature = 1;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  feature = 2;
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  feature = 1;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  feature = 0;
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

uint64_t pair_key(int i, int j) {
  return (static_cast<uint64_t>(i) << 32) | static_cast<uint32_t>(j);
}
// A wall contact's history is found by sphere, wall and feature (its triangle) packed in 64
// bits: 32 for the sphere, 12 for the wall, 20 for the triangle. Beyond these counts two
// contacts would share one shear spring, so add_wall refuses them.
constexpr size_t kMaxWalls = size_t(1) << 12, kMaxWallTriangles = size_t(1) << 20;
uint64_t wall_key(int sphere, int wall, int feature) {
  return (static_cast<uint64_t>(sphere) << 32) |
         (static_cast<uint64_t>(wall & (kMaxWalls - 1)) << 20) |
         static_cast<uint64_t>(feature & (kMaxWallTriangles - 1));
}

// The turn per step is about 1e-4 rad, where the Taylor series of sin and cos are exact to far
// below one ulp: to x^5 and x^6 for |x| < 1e-3 (the next terms are under 1e-21 of the result),
// to x^9 and x^10 for |x| < 1e-2 (under 1e-27); larger angles go to libm. Given x^2, this
// returns sin(x)/x and cos(x): both are series in x^2, so a small turn needs no square root.
[[gnu::always_inline]] inline void sinc_cos(double x2, double& sinc, double& c) {
  constexpr double k3 = 1.0 / 6, k5 = 1.0 / 20, k7 = 1.0 / 42, k9 = 1.0 / 72;
  constexpr double k2 = 1.0 / 2, k4 = 1.0 / 12, k6 = 1.0 / 30, k8 = 1.0 / 56, k10 = 1.0 / 90;
  if (x2 < 1e-6) {
    sinc = 1 - x2 * k3 * (1 - x2 * k5);
    c = 1 - x2 * k2 * (1 - x2 * k4 * (1 - x2 * k6));
  } else if (x2 < 1e-4) {
    sinc = 1 - x2 * k3 * (1 - x2 * k5 * (1 - x2 * k7 * (1 - x2 * k9)));
    c = 1 - x2 * k2 * (1 - x2 * k4 * (1 - x2 * k6 * (1 - x2 * k8 * (1 - x2 * k10))));
  } else {
    const double x = std::sqrt(x2);
    sinc = std::sin(x) / x;
    c = std::cos(x);
  }
}

[[gnu::always_inline]] inline void sin_cos(double x, double& s, double& c) {
  double sinc;
  sinc_cos(x * x, sinc, c);
  s = x * sinc;
}

// One rotation of the symplectic splitting for the free rigid body (Dullweber, Leimkuhler &
// McLachlan 1997, J. Chem. Phys. 107, 5840): turn about principal axis k for time tau, by
// phi = tau Lb_k / I_k (inv_I: the inverse principal moments). The axis is a template
// argument: five turns in a row are a chain each waiting on the last, and with the indices known
// at compile time the quaternion and Lb stay in registers instead of going through memory.
template <int k>
inline void rotate_about(Eigen::Quaterniond& q, Eigen::Vector3d& Lb, const Eigen::Vector3d& inv_I,
                         double tau) {
  const double phi = tau * Lb[k] * inv_I[k];
  double sh, ch;
  sin_cos(0.5 * phi, sh, ch);
  // q * (ch, sh e_k), written out: half the products of a general quaternion product.
  constexpr int i = (k + 1) % 3, j = (k + 2) % 3;
  const double w = q.w(), qk = q.vec()[k], qi = q.vec()[i], qj = q.vec()[j];
  q.w() = ch * w - sh * qk;
  q.vec()[k] = ch * qk + sh * w;
  q.vec()[i] = ch * qi + sh * qj;
  q.vec()[j] = ch * qj - sh * qi;
  // Lb turned by -phi about axis k: cos phi = 1 - 2 sin^2(phi/2), sin phi = 2 sin cos (phi/2).
  const double c = 1 - 2 * sh * sh, s = 2 * sh * ch;
  const double li = Lb[i], lj = Lb[j];
  Lb[i] = c * li + s * lj;
  Lb[j] = -s * li + c * lj;
}

}  // namespace

// The passes over the bodies stream it: three cache lines (see the struct).
static_assert(sizeof(Body) == 192);

namespace {
// An isotropic body's world angular velocity, L / I. The one expression for the drift, the
// contacts reading a lone sphere's body (World::slot_kin) and Body::omega: they must agree to
// the bit.
inline Eigen::Vector3d isotropic_omega(const Body& b) { return b.L / b.principal_moments_kgm2[0]; }
}  // namespace

Eigen::Vector3d Body::omega() const {
  const Eigen::Vector3d& I = principal_moments_kgm2;
  if (I.maxCoeff() - I.minCoeff() <= 1e-12 * I.maxCoeff()) return isotropic_omega(*this);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Eigen::Vector3d Lb = R.transpose() * L;
  return R * Lb.cwiseQuotient(principal_moments_kgm2);
}

Eigen::Vector3d World::body_omega(int id) const {
  const size_t i = body_at_[id];
  return fixed_[i] ? fixed_omega_[i] : bodies_[i].omega();
}

double Body::kinetic_energy_J() const {
  const Eigen::Vector3d Lb = q.toRotationMatrix().transpose() * L;
  return 0.5 * mass_kg * v.squaredNorm() +
         0.5 * Lb.cwiseProduct(Lb).cwiseQuotient(principal_moments_kgm2).sum();
}

World::World(ContactLaw law, WorldSettings settings) : law_(std::move(law)), settings_(settings) {}

int World::add_body(const BodySpec& s) {
  if (s.spheres.empty()) throw DemError("a body needs at least one sphere", "check the body");
  if (!(s.mass.mass_kg > 0) || !std::isfinite(s.mass.mass_kg))
    throw DemError("a body's mass must be positive", "check its density and spheres");
  Body b;
  BodyFrame f;
  b.mass_kg = s.mass.mass_kg;
  // Principal frame of the mass model's inertia about its centre of mass.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(
      0.5 * (s.mass.inertia_kgm2 + s.mass.inertia_kgm2.transpose()));
  Eigen::Matrix3d A = es.eigenvectors();
  if (A.determinant() < 0) A.col(2) *= -1;
  b.principal_moments_kgm2 = es.eigenvalues().cwiseMax(1e-30);
  const Eigen::Quaterniond qA(A);  // principal -> own
  b.q = (s.orientation * qA).normalized();
  f.q_own = qA.conjugate();  // own -> principal
  f.own_origin_principal = -(A.transpose() * s.mass.centre_of_mass_m);
  b.x = s.position_m + s.orientation * s.mass.centre_of_mass_m;
  b.v = s.velocity_m_s;
  const Eigen::Matrix3d R = b.q.toRotationMatrix();
  b.L = R * b.principal_moments_kgm2.cwiseProduct(R.transpose() * s.angular_velocity_rad_s);
  b.first_sphere = static_cast<int>(local_.size());
  b.sphere_count = static_cast<int>(s.spheres.size());
  const int index = static_cast<int>(bodies_.size());  // kept last, whatever the order
  const int id = static_cast<int>(body_id_.size());
  for (const auto& sp : s.spheres) {
    if (!(sp.radius_m > 0))
      throw DemError("a sphere's radius must be positive", "check the body's spheres");
    const Eigen::Vector3d loc = A.transpose() * (sp.centre_m - s.mass.centre_of_mass_m);
    local_.push_back(loc);
    radius_.push_back(sp.radius_m);
    sphere_body_.push_back(index);
    sphere_at_.push_back(static_cast<int>(sphere_id_.size()));
    sphere_id_.push_back(static_cast<int>(sphere_id_.size()));
    f.bounding_radius_m = std::max(f.bounding_radius_m, loc.norm() + sp.radius_m);
  }
  bodies_.push_back(b);
  frames_.push_back(f);
  active_.push_back(1);
  fixed_.push_back(s.fixed);
  fixed_omega_.push_back(s.angular_velocity_rad_s);
  body_id_.push_back(id);
  body_at_.push_back(index);
  pos_.resize(local_.size());
  started_ = false;
  return id;
}

std::vector<int> World::index_order() const { return body_at_; }

std::vector<int> World::reorder_bodies(const std::vector<int>& new_to_old) {
  bool same = true;
  for (size_t p = 0; p < new_to_old.size() && same; ++p)
    same = new_to_old[p] == static_cast<int>(p);
  if (same) return {};
  const size_t nb = bodies_.size(), ns = local_.size();
  // Into the arrays of the last reorder (kept, so a rebuild neither allocates nor clears them),
  // then swapped in: each body and its spheres go to where the prefix of the sphere counts puts
  // them, so the copies are independent and run on threads for many spheres (the pour of 20,000
  // spheres reorders at most rebuilds; one thread copying while the other waited was a tenth of
  // the wait on two threads).
  ReorderArrays& o = reorder_;
  o.bodies.resize(nb), o.frames.resize(nb), o.active.resize(nb), o.fixed.resize(nb);
  o.lone.resize(lone_.size() == nb ? nb : 0), o.fixed_omega.resize(nb), o.body_id.resize(nb);
  o.sphere_id.resize(ns), o.sphere_body.resize(ns), o.local.resize(ns), o.pos.resize(ns);
  o.at_build.resize(pos_at_build_.size() == ns ? ns : 0), o.radius.resize(ns);
  o.first.resize(nb + 1);
  std::vector<int> old_to_new(ns);
  o.first[0] = 0;
  for (size_t p = 0; p < nb; ++p) o.first[p + 1] = o.first[p] + bodies_[new_to_old[p]].sphere_count;
  auto copy = [&](size_t p0, size_t p1) {
    for (size_t p = p0; p < p1; ++p) {
      const int b = new_to_old[p];
      o.bodies[p] = bodies_[b];
      o.frames[p] = frames_[b];
      o.active[p] = active_[b];
      o.fixed[p] = fixed_[b], o.fixed_omega[p] = fixed_omega_[b];
      if (!o.lone.empty()) o.lone[p] = lone_[b];
      o.body_id[p] = body_id_[b];
      int k = o.first[p];
      o.bodies[p].first_sphere = k;
      for (int j = bodies_[b].first_sphere; j < bodies_[b].first_sphere + bodies_[b].sphere_count;
           ++j, ++k) {
        old_to_new[j] = k;
        o.local[k] = local_[j], o.pos[k] = pos_[j], o.radius[k] = radius_[j];
        if (!o.at_build.empty()) o.at_build[k] = pos_at_build_[j];
        o.sphere_id[k] = sphere_id_[j], o.sphere_body[k] = static_cast<int>(p);
      }
    }
  };
  // Each range of the last cut copies the bodies that take its places, on its own thread when
  // free: they are near the ones it drifted (the order is space's, at both rebuilds), and what
  // it copies is in its core's cache when it next drifts them.
  if (threaded_bodies())
    over_body_parts([&](size_t p0, size_t p1, size_t) { copy(p0, p1); });
  else
    copy(0, nb);
  bodies_.swap(o.bodies), frames_.swap(o.frames), active_.swap(o.active);
  body_id_.swap(o.body_id), fixed_.swap(o.fixed), fixed_omega_.swap(o.fixed_omega);
  if (!o.lone.empty()) lone_.swap(o.lone);
  local_.swap(o.local), pos_.swap(o.pos), radius_.swap(o.radius), sphere_id_.swap(o.sphere_id);
  sphere_body_.swap(o.sphere_body);
  if (!o.at_build.empty()) pos_at_build_.swap(o.at_build);
  for (size_t p = 0; p < nb; ++p) body_at_[body_id_[p]] = static_cast<int>(p);
  for (size_t j = 0; j < ns; ++j) sphere_at_[sphere_id_[j]] = static_cast<int>(j);
  return old_to_new;
}

int World::add_wall(const Wall& w) {
  // The counts first: a mesh wall is not copied only to be refused.
  if (walls_.size() >= kMaxWalls)
    throw DemError("more than " + std::to_string(kMaxWalls) + " walls",
                   "join walls into triangle walls (one mesh holds many faces)");
  if (w.triangles.size() > kMaxWallTriangles)
    throw DemError("a triangle wall has " + std::to_string(w.triangles.size()) +
                       " triangles, more than " + std::to_string(kMaxWallTriangles),
                   "decimate the mesh to fewer triangles");
  Wall c = w;
  if (c.kind == Wall::Kind::triangles) {
    // A triangle without area (three points on a line, as scans and hand-made lists hold) has
    // no face to touch and no normal, and its edges are its neighbours': it is left out.
    auto flat = [](const std::array<Eigen::Vector3d, 3>& t) {
      const double e = std::max(
          {(t[1] - t[0]).squaredNorm(), (t[2] - t[1]).squaredNorm(), (t[0] - t[2]).squaredNorm()});
      return !((t[1] - t[0]).cross(t[2] - t[0]).norm() > 1e-12 * e);
    };
    c.triangles.erase(std::remove_if(c.triangles.begin(), c.triangles.end(), flat),
                      c.triangles.end());
    if (c.triangles.empty())
      throw DemError("a triangle wall whose every triangle has no area",
                     "its corners are on one line; give triangles with an area");
  }
  if (c.kind != Wall::Kind::triangles) {
    if (!(c.normal.norm() > 0))
      throw DemError("a wall's normal or axis must not be zero", "e.g. [0, 0, 1]");
    c.normal.normalize();
  }
  if (c.kind == Wall::Kind::cylinder && !(c.radius_m > 0))
    throw DemError("a cylinder's radius must be positive", "");
  if (c.friction < 0) throw DemError("wall friction must not be negative", "use 0 to 2");
  walls_.push_back(std::move(c));
  return static_cast<int>(walls_.size()) - 1;
}

void World::stop_body(int b) {
  Body& B = bodies_[body_at_[b]];
  B.v.setZero();
  B.L.setZero();
  energy_started_ = false;
}

void World::remove_body(int b) {
  active_[body_at_[b]] = 0;
  energy_started_ = false;
  rebuild_neighbours();
}

Eigen::Vector3d World::own_origin(int b) const {
  const Body& B = bodies_[body_at_[b]];
  return B.x + B.q * frames_[body_at_[b]].own_origin_principal;
}
Eigen::Quaterniond World::own_orientation(int b) const {
  return (bodies_[body_at_[b]].q * frames_[body_at_[b]].q_own).normalized();
}

double World::critical_time_step_s() const {
  double dt = INFINITY;
  double rmin = INFINITY;
  for (double r : radius_) rmin = std::min(rmin, r);
  // No spheres yet (a pour whose first wave found no room): nothing limits the step. (A zero
  // here made the step zero, and run_until never ended.)
  if (!std::isfinite(rmin)) return INFINITY;
  // The stiffest contact a sphere meets: at an overlap of 1 % of the smallest radius.
  const double k = law_.stiffness_estimate_N_m(rmin / 2, 0.01 * rmin);
  if (!(k > 0)) return INFINITY;
  for (size_t i = 0; i < bodies_.size(); ++i) {
    const Body& b = bodies_[i];
    if (fixed_[i] || !active_[i]) continue;
    // Rotation makes a clump lighter at its rim: m_eff = min(m, I_min / r_bound^2).
    const double m_eff =
        std::min(b.mass_kg,
                 b.principal_moments_kgm2.minCoeff() /
                     std::max(frames_[i].bounding_radius_m * frames_[i].bounding_radius_m, 1e-30));
    dt = std::min(dt, std::sqrt(m_eff / k));
  }
  return dt;
}

void World::start() {
  energy_started_ = false;
  has_fixed_ = std::any_of(fixed_.begin(), fixed_.end(), [](char f) { return f != 0; });
  classify_bodies();
  prepare();
  compute_forces();
  started_ = true;
}

void World::prepare() {
  const double crit = critical_time_step_s();
  if (settings_.time_step_s > 0) {
    if (std::isfinite(crit) && settings_.time_step_s > crit) {
      std::ostringstream m;
      m << "time step " << settings_.time_step_s
        << " s is above the critical step sqrt(m/k) = " << crit << " s";
      throw DemError(m.str(), "use a smaller time_step_s, or leave it out to get " +
                                  std::to_string(settings_.safety_factor) + " x critical");
    }
    dt_ = settings_.time_step_s;
  } else {
    dt_ = std::isfinite(crit) ? settings_.safety_factor * crit : 1e-5;
  }
  double rmax = 0;
  for (double r : radius_) rmax = std::max(rmax, r);
  skin_ = settings_.skin_m > 0 ? settings_.skin_m : 0.2 * rmax;
  update_sphere_positions();
  rebuild_neighbours();
}

void World::wall_pose(const Wall& w, Eigen::Matrix3d& R, Eigen::Vector3d& t) const {
  const double ang = w.motion.angular_velocity_rad_s.norm() * time_;
  R = ang > 0
          ? Eigen::AngleAxisd(ang, w.motion.angular_velocity_rad_s.normalized()).toRotationMatrix()
          : Eigen::Matrix3d::Identity();
  // x(t) = R (x0 - c) + c + v t
  t = w.motion.centre_m - R * w.motion.centre_m + w.motion.velocity_m_s * time_;
}

Eigen::Vector3d World::wall_point_velocity(const Wall& w, const Eigen::Vector3d& x) const {
  const Eigen::Vector3d c = w.motion.centre_m + w.motion.velocity_m_s * time_;
  return w.motion.velocity_m_s + w.motion.angular_velocity_rad_s.cross(x - c);
}

void World::place_spheres(const Body& b, const Eigen::Matrix3d* R) {
  const int k0 = b.first_sphere, k1 = b.first_sphere + b.sphere_count;
  if (!R && b.sphere_count == 1 && local_[k0].isZero(0)) {  // a lone sphere
    pos_[k0] = b.x;
    return;
  }
  const Eigen::Matrix3d Rq = R ? *R : b.q.toRotationMatrix();
  for (int k = k0; k < k1; ++k) pos_[k] = b.x + Rq * local_[k];
}

void World::update_sphere_positions() {
  for (const Body& b : bodies_) place_spheres(b);
}

double World::wall_travel_m() const {
  // Moving triangle walls are found through the neighbour list's skin too.
  double travel = 0;
  for (const Wall& w : walls_)
    if (w.kind == Wall::Kind::triangles &&
        (!w.motion.velocity_m_s.isZero(0) || !w.motion.angular_velocity_rad_s.isZero(0))) {
      double extent = 0;
      for (const auto& t : w.triangles)
        for (const auto& p : t) extent = std::max(extent, (p - w.motion.centre_m).norm());
      travel = std::max(
          travel, (w.motion.velocity_m_s.norm() + w.motion.angular_velocity_rad_s.norm() * extent) *
                      (time_ - time_at_build_));
    }
  return travel;
}

void World::rebuild_neighbours() {
  pos_at_build_ = pos_;
  time_at_build_ = time_;
  const int H = law_.history_size();
  std::unordered_map<uint64_t, size_t> keep;  // touching pair -> its old history offset
  for (size_t n = 0; n < pairs_.size(); ++n)
    if (pairs_[n].touching)
      keep.emplace(pair_key(sphere_id_[pairs_[n].i], sphere_id_[pairs_[n].j]), n * H);
  const std::vector<double> old_history = std::move(pair_history_);
  pairs_.clear();
  pair_history_.clear();
  slot_sphere_.clear();
  spatial_slots_ = false;
  ranges_threads_ = 0;
  const size_t n = pos_.size();
  sphere_slot_.assign(n, -1);
  if (n == 0) return;
  double rmax = 0;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (size_t k = 0; k < n; ++k) {
    if (!active_[sphere_body_[k]]) continue;
    rmax = std::max(rmax, radius_[k]);
    lo = lo.cwiseMin(pos_[k]);
    hi = hi.cwiseMax(pos_[k]);
  }
  if (!(rmax > 0)) return;
  // Cell list: cells of 2 r_max + skin, so every pair within reach is in neighbouring cells.
  double cell = 2 * rmax + skin_;
  Eigen::Vector3d span = (hi - lo) / cell;
  while ((span.array() + 1).prod() > 4.0e6) {  // a body far away must not explode the grid
    cell *= 2;
    span = (hi - lo) / cell;
  }
  const Eigen::Vector3i dims = (span.array().floor().cast<int>() + 1).matrix();
  auto cell_of = [&](const Eigen::Vector3d& p) {
    int c[3];
    for (int d = 0; d < 3; ++d)
      c[d] = std::clamp(static_cast<int>(std::floor((p[d] - lo[d]) / cell)), 0, dims[d] - 1);
    return Eigen::Vector3i(c[0], c[1], c[2]);
  };
  const int ncell = dims.prod();
  // Counted in index order, so that the cells' order does not depend on the kept order.
  std::vector<int> head(ncell + 1, 0), order(n);
  std::vector<int> cid(n, -1);
  for (const int k : sphere_at_) {
    if (!active_[sphere_body_[k]]) continue;
    const Eigen::Vector3i c = cell_of(pos_[k]);
    cid[k] = c.x() + dims.x() * (c.y() + dims.y() * c.z());
    ++head[cid[k] + 1];
  }
  for (int c = 0; c < ncell; ++c) head[c + 1] += head[c];
  std::vector<int> fill(head.begin(), head.end() - 1);
  for (const int k : sphere_at_)
    if (cid[k] >= 0) order[fill[cid[k]]++] = k;
  // The pairs: each within reach once (c < s in cell order). On threads for many spheres, each
  // a run of cells into its own list, joined in cell order: the same list as one pass makes.
  // (The three cells along x of a neighbouring row are consecutive in cell order, so their
  // spheres are one run of `order`: nine runs per sphere, not 27 cells. Which pairs are found
  // does not depend on the order they are found in, and the list is sorted below.)
  const int listed = head[ncell];
  auto search = [&](int c0, int c1, std::vector<Pair>& out) {
    for (int c = c0; c < c1; ++c) {
      const int k = order[c];
      const Eigen::Vector3d pk = pos_[k];
      const Eigen::Vector3i cc = cell_of(pk);
      const int x0 = std::max(cc.x() - 1, 0), x1 = std::min(cc.x() + 1, dims.x() - 1);
      for (int z = std::max(cc.z() - 1, 0); z <= std::min(cc.z() + 1, dims.z() - 1); ++z)
        for (int y = std::max(cc.y() - 1, 0); y <= std::min(cc.y() + 1, dims.y() - 1); ++y) {
          const int row = dims.x() * (y + dims.y() * z);
          for (int s = std::max(head[row + x0], c + 1); s < head[row + x1 + 1]; ++s) {
            const int j = order[s];
            if (sphere_body_[j] == sphere_body_[k]) continue;
            const double reach = radius_[k] + radius_[j] + skin_;
            if ((pos_[j] - pk).squaredNorm() > reach * reach) continue;
            out.push_back(sphere_id_[k] < sphere_id_[j] ? Pair{k, j, 0, 0, false}
                                                        : Pair{j, k, 0, 0, false});
          }
        }
    }
  };
  const bool threaded =
      threads_allowed() > 1 && static_cast<size_t>(listed) >= settings_.parallel_min_spheres;
  if (threaded) {
    const int parts = 8 * static_cast<int>(threads_allowed());
    std::vector<std::vector<Pair>> part(parts);
    tbb::parallel_for(0, parts, [&](int t) {
      search(static_cast<int>(int64_t(listed) * t / parts),
             static_cast<int>(int64_t(listed) * (t + 1) / parts), part[t]);
    });
    size_t total = 0;
    for (const auto& q : part) total += q.size();
    pairs_.reserve(total);
    for (const auto& q : part) pairs_.insert(pairs_.end(), q.begin(), q.end());
  } else {
    search(0, listed, pairs_);
  }
  // The slots. In a large dense packing (several pairs per sphere, more spheres than the core's
  // cache holds) they go cell by cell, so a pair's two spheres are near each other in the arrays
  // the pair pass reads; the price is moving each body's state into its slots and back every
  // step, which a sparse packing (a pour) or a small one does not repay: there the slots keep
  // the spheres' own order.
  const int slots = head[ncell];
  const bool spatial = static_cast<size_t>(slots) >= settings_.spatial_min_spheres &&
                       pairs_.size() >= 2 * static_cast<size_t>(slots);
  spatial_slots_ = spatial;
  // The bodies kept in the cells' order (each where its first sphere is), or in index order.
  // In space's order a run of bodies is a region, so a thread's range of them meets few pairs
  // that reach into another's, and a pair's two spheres are near each other in memory.
  std::vector<int> new_to_old;
  if (settings_.bodies_in_space_order &&
      (spatial || static_cast<size_t>(slots) >= settings_.space_order_min_spheres)) {
    std::vector<char> placed(bodies_.size(), 0);
    for (int c = 0; c < slots; ++c) {
      const int b = sphere_body_[order[c]];
      if (!placed[b]) placed[b] = 1, new_to_old.push_back(b);
    }
    for (const int b : body_at_)
      if (!placed[b]) new_to_old.push_back(b);
  } else {
    new_to_old = index_order();
  }
  const std::vector<int> moved = reorder_bodies(new_to_old);
  if (!moved.empty()) {
    for (int c = 0; c < slots; ++c) order[c] = moved[order[c]];
    for (Pair& p : pairs_) p.i = moved[p.i], p.j = moved[p.j];
  }
  if (spatial) {
    slot_sphere_.assign(order.begin(), order.begin() + slots);
  } else {  // the listed spheres in index order: a pass over a mask, not a sort
    std::vector<char> listed_sphere(n, 0);
    for (int c = 0; c < slots; ++c) listed_sphere[order[c]] = 1;
    slot_sphere_.reserve(slots);
    for (size_t k = 0; k < n; ++k)
      if (listed_sphere[k]) slot_sphere_.push_back(static_cast<int>(k));
  }
  slot_const_.resize(slots);
  slot_x_.resize(spatial ? slots : 0);
  for (int a = 0; a < slots; ++a) {
    const int k = slot_sphere_[a];
    const int bi = sphere_body_[k];
    sphere_slot_[k] = a;
    if (spatial) slot_x_[a][3] = radius_[k];
    slot_const_[a] = {radius_[k], fixed_[bi] ? 0.0 : 1.0 / bodies_[bi].mass_kg, spatial ? a : bi,
                      kin_from_body(bi)};
  }
  for (Pair& p : pairs_) p.a = sphere_slot_[p.i], p.b = sphere_slot_[p.j];
  // In slot order, so the pass walks the slots forward.
  // (No two pairs have the same two slots, so any sort, on threads or not, gives this order.)
  const auto slot_order = [](const Pair& x, const Pair& y) {
    const int x0 = std::min(x.a, x.b), y0 = std::min(y.a, y.b);
    return x0 != y0 ? x0 < y0 : std::max(x.a, x.b) < std::max(y.a, y.b);
  };
  if (threaded)
    tbb::parallel_sort(pairs_.begin(), pairs_.end(), slot_order);
  else
    std::sort(pairs_.begin(), pairs_.end(), slot_order);
  pair_sum_r_.resize(spatial ? 0 : pairs_.size());
  for (size_t n = 0; n < pair_sum_r_.size(); ++n)
    pair_sum_r_[n] = slot_const_[pairs_[n].a].r + slot_const_[pairs_[n].b].r;
  // The pairs and slots depend only on the positions at this rebuild: deterministic, and a
  // checkpoint keeps those positions so a resumed run rebuilds the same.
  pair_history_.assign(pairs_.size() * H, 0.0);
  auto carry = [&](size_t n0, size_t n1) {  // each pair its own history: any order
    for (size_t n = n0; n < n1; ++n) {
      auto it = keep.find(pair_key(sphere_id_[pairs_[n].i], sphere_id_[pairs_[n].j]));
      if (it == keep.end()) continue;
      pairs_[n].touching = true;
      std::copy(old_history.begin() + it->second, old_history.begin() + it->second + H,
                pair_history_.begin() + n * H);
    }
  };
  if (threaded && !keep.empty())
    tbb::parallel_for(tbb::blocked_range<size_t>(0, pairs_.size(), 4096),
                      [&](const tbb::blocked_range<size_t>& r) { carry(r.begin(), r.end()); });
  else
    carry(0, pairs_.size());
  ranges_threads_ = 0;  // the threaded pass partitions the new list when it first runs
  build_wall_lists();
}

namespace {

bool wall_is_static(const Wall& w) {
  return w.motion.velocity_m_s.isZero(0) && w.motion.angular_velocity_rad_s.isZero(0);
}

double triangle_checksum(const Wall& w) {
  double c = 0;
  for (size_t i = 0; i < w.triangles.size(); ++i)
    for (const auto& v : w.triangles[i]) c += (i + 1) * (v.x() + 2 * v.y() + 3 * v.z());
  return c;
}

}  // namespace

void World::build_wall_lists() {
  wall_lists_.assign(walls_.size(), WallList{});
  for (size_t wi = 0; wi < walls_.size(); ++wi) build_wall_list(wi);
}

bool World::wall_list_current(size_t wi) const {
  if (wi >= wall_lists_.size() || !wall_lists_[wi].valid) return false;
  const Wall& w = walls_[wi];
  const WallList& L = wall_lists_[wi];
  return wall_is_static(w) && L.point == w.point_m && L.normal == w.normal &&
         L.radius == w.radius_m && L.triangles == w.triangles.size() &&
         (w.triangles.empty() || L.triangle_checksum == triangle_checksum(w));
}

void World::build_wall_list(size_t wi) {
  // A sphere moves less than the skin between two rebuilds of the neighbour list (it is rebuilt
  // at half the skin from where it was built), so one farther than radius + skin from a static
  // wall cannot touch it until then.
  const Wall& w = walls_[wi];
  WallList& L = wall_lists_[wi];
  L = WallList{};
  if (!wall_is_static(w)) return;
  L.point = w.point_m, L.normal = w.normal, L.radius = w.radius_m;
  L.triangles = w.triangles.size();
  L.triangle_checksum = triangle_checksum(w);
  L.valid = true;
  for (const auto& tr : w.triangles)
    L.boxes.push_back(
        {tr[0].cwiseMin(tr[1]).cwiseMin(tr[2]), tr[0].cwiseMax(tr[1]).cwiseMax(tr[2])});
  L.tri_begin.push_back(0);
  for (const int k : slot_sphere_) {  // active spheres, in slot order
    const int b = sphere_body_[k];
    if (fixed_[b]) continue;
    const Eigen::Vector3d& x = pos_[k];
    const double reach = radius_[k] + skin_;
    bool near = false;
    if (w.kind == Wall::Kind::plane) {
      near = std::abs((x - w.point_m).dot(w.normal)) < reach;
    } else if (w.kind == Wall::Kind::cylinder) {
      const Eigen::Vector3d rel = x - w.point_m;
      const double s = rel.dot(w.normal);
      const double gap = w.radius_m - (rel - s * w.normal).norm();
      near = s >= w.axial_min_m - reach && s <= w.axial_max_m + reach &&
             (w.two_sided ? std::abs(gap) : gap) < reach;
    } else {
      for (size_t ti = 0; ti < w.triangles.size(); ++ti) {
        const Eigen::Vector3d &lo = L.boxes[ti][0], &hi = L.boxes[ti][1];
        if ((x.array() < lo.array() - reach).any() || (x.array() > hi.array() + reach).any())
          continue;
        // The box of an inclined triangle (a hopper's cone) holds many spheres far from its
        // plane: list only those within reach of the triangle itself. One left out is farther
        // than radius + skin from it, so it makes no contact before the next rebuild: the same
        // contacts as listing every sphere in the box, for fewer distances a step.
        const auto& tr = w.triangles[ti];
        int feature;
        if ((closest_on_triangle(x, tr[0], tr[1], tr[2], feature) - x).squaredNorm() >=
            reach * reach)
          continue;
        L.tris.push_back(static_cast<int>(ti));
        near = true;
      }
    }
    if (!near) continue;
    L.spheres.push_back(static_cast<int>(k));
    L.tri_begin.push_back(static_cast<int>(L.tris.size()));
  }
}

void World::size_bodies_arrays() {
  kin_.resize(spatial_slots_ ? slot_sphere_.size() : bodies_.size());
}

void World::load_body(size_t i, const Eigen::Vector3d* omega) {
  // The force starts at the body's weight; its kinematics and its spheres go where the pair pass
  // reads them. (The slots are in space's order, the bodies in the user's: these are scattered
  // stores, which do not wait the way gathered loads would.)
  Body& b = bodies_[i];
  b.force = b.mass_kg * settings_.gravity_m_s2;
  b.torque.setZero();
  if (kin_from_body(i)) return;  // its slot reads the body (SlotConst::from_body)
  const Eigen::Vector3d w = omega ? *omega : fixed_[i] ? fixed_omega_[i] : b.omega();
  if (!spatial_slots_) {
    kin_[i] = {b.x, b.v, w};
    return;
  }
  for (int k = b.first_sphere; k < b.first_sphere + b.sphere_count; ++k) {
    const int a = sphere_slot_[k];
    if (a < 0) continue;
    slot_x_[a].head<3>() = pos_[k];
    kin_[a] = {b.x, b.v, w};
  }
}

void World::compute_forces(double kick_s, bool bodies_loaded, bool defer_close) {
  contacts_this_step_ = 0;
  // A static wall moved by hand (a servo-controlled lid) does work F . d on the particles; the
  // energy budget counts it. A wall otherwise reshaped starts the budget again.
  list_current_.assign(walls_.size(), 0);
  for (size_t wi = 0; wi < walls_.size() && wi < wall_lists_.size(); ++wi) {
    const Wall& w = walls_[wi];
    const WallList& L = wall_lists_[wi];
    if (!L.valid) continue;
    list_current_[wi] = wall_list_current(wi);
    if (list_current_[wi]) continue;
    // The trapezoid rule over the move: half with the force before it, half with the force
    // after (added below), exact for a linear spring the wall jumps into.
    if (L.normal == w.normal && L.radius == w.radius_m && L.triangles == w.triangles.size() &&
        w.kind != Wall::Kind::triangles) {
      const Eigen::Vector3d d = w.point_m - L.point;
      work_in_J_ -= 0.5 * w.force_N.dot(d);
      hand_moves_.push_back({wi, d});
    } else {
      energy_started_ = false;
    }
  }
  for (Wall& w : walls_) w.force_N.setZero();
  wall_elastic_J_ = 0;
  if (!bodies_loaded) {
    size_bodies_arrays();
    for (size_t i = 0; i < bodies_.size(); ++i) load_body(i);
  }
  // The sums start at zero: the last close gathered every slot into its body and zeroed it then,
  // while it was in cache (a rebuilt list of another size starts afresh).
  if (slot_force_.size() != kin_.size() || slot_torque_.size() != kin_.size()) {
    slot_force_.assign(kin_.size(), Eigen::Vector3d::Zero());
    slot_torque_.assign(kin_.size(), Eigen::Vector3d::Zero());
  }
  pair_elastic_J_ = 0;
  // The wall contacts before the pairs' sums are complete (their forces wait in a WallSink),
  // so that a range of the threaded pair pass holds every sum of its accumulators when its
  // pairs are done.
  prepare_walls();
  bool ahead = false;
  if (threads_allowed() > 1 && pairs_.size() >= settings_.parallel_min_pairs) {
    ahead = pair_pass_threaded(defer_close && threaded_bodies() ? kick_s : 0);
  } else {
    wall_pass_serial();
    pair_pass_serial();
    add_wall_forces(wall_sinks_[0].adds, 0, static_cast<int>(kin_.size()));
  }
  for (const auto& [wi, d] : hand_moves_) work_in_J_ -= 0.5 * walls_[wi].force_N.dot(d);
  hand_moves_.clear();
  // The pair forces into the bodies, and in the same pass the step's closing half kick (each
  // body on its own: on threads for many); or, deferred, in the pass that starts the next step.
  if (ahead) return;  // (closed, and the next step's pass made)
  if (defer_close) {
    close_pending_ = true;
    return;
  }
  // On an energy-check step each body's kinetic and potential energy too, while it is in cache
  // (summed in body order by check_energy, as a pass of its own would).
  const bool energy = energy_step();
  if (energy) body_ke_J_.resize(bodies_.size()), body_mgx_J_.resize(bodies_.size());
  auto close = [&](size_t i0, size_t i1) {
    bool ok = true;
    for (size_t i = i0; i < i1; ++i) ok = close_body(i, kick_s) && ok;
    for (size_t i = i0; i < i1 && energy; ++i) {
      body_ke_J_[i] = bodies_[i].kinetic_energy_J();
      body_mgx_J_[i] = bodies_[i].mass_kg * settings_.gravity_m_s2.dot(bodies_[i].x);
    }
    return ok;
  };
  bool finite = true;
  if (threaded_bodies()) {
    std::vector<char> ok(body_parts(), 1);
    over_body_parts([&](size_t i0, size_t i1, size_t part) { ok[part] = close(i0, i1); });
    for (const char c : ok) finite = finite && c;
  } else {
    finite = close(0, bodies_.size());
  }
  energies_step_ = energy ? steps_ : -1;
  if (!finite) throw_non_finite();
}

bool World::body_cut_fits() const {
  const size_t threads = std::min<size_t>(threads_allowed(), 64);
  return ranges_body_cut_.size() == threads + 1 && ranges_body_cut_.back() == bodies_.size();
}

size_t World::body_parts() const {
  return body_cut_fits() ? ranges_body_cut_.size() - 1 : (bodies_.size() + 511) / 512;
}

void World::over_body_parts(const std::function<void(size_t, size_t, size_t)>& f) {
  // Each range of the pair pass's last cut on its own thread when free: its bodies are in that
  // core's cache (its pairs, and its close and drift when they run in the ranges). Else in
  // blocks of 512 on any thread.
  const std::vector<size_t>& cut = ranges_body_cut_;
  if (body_cut_fits()) {
    on_own_threads(static_cast<int>(cut.size() - 1), [&](int r) { f(cut[r], cut[r + 1], r); });
    return;
  }
  const size_t nb = bodies_.size(), parts = (nb + 511) / 512;
  tbb::parallel_for(size_t(0), parts,
                    [&](size_t p) { f(p * 512, std::min(nb, (p + 1) * 512), p); });
}

bool World::close_body(size_t i, double kick_s) {
  Body& b = bodies_[i];
  if (!spatial_slots_) {
    b.force += slot_force_[i];
    b.torque += slot_torque_[i];
    slot_force_[i].setZero();
    slot_torque_[i].setZero();
  } else {
    // Spatial slots' sums (pairs, then walls), gathered in sphere order by the pass over the
    // bodies (on threads when it is), not copied back to sphere order first.
    for (int k = b.first_sphere; k < b.first_sphere + b.sphere_count; ++k) {
      const int a = sphere_slot_[k];
      if (a < 0) continue;
      b.force += slot_force_[a];
      b.torque += slot_torque_[a];
      slot_force_[a].setZero();
      slot_torque_[a].setZero();
    }
  }
  if (kick_s == 0 || !active_[i] || fixed_[i]) return true;
  b.v += kick_s * b.force / b.mass_kg;
  b.L += kick_s * b.torque;
  return b.x.allFinite() && b.v.allFinite() && b.L.allFinite();
}

void World::throw_non_finite() const {
  for (size_t id = 0; id < bodies_.size(); ++id) {  // the first one, whatever the threads
    const size_t i = body_at_[id];
    const Body& b = bodies_[i];
    if (active_[i] && !fixed_[i] && (!b.x.allFinite() || !b.v.allFinite() || !b.L.allFinite())) {
      std::ostringstream m;
      m << "body " << id << " has a non-finite position or velocity at t = " << time_ << " s";
      throw DemError(m.str(),
                     "the simulation blew up: reduce the time step or check the properties");
    }
  }
  throw DemError(
      "a body has a non-finite position or velocity at t = " + std::to_string(time_) + " s",
      "the simulation blew up: reduce the time step or check the properties");
}

inline bool World::update_touching(size_t n, int H) {
  Pair& p = pairs_[n];
  double dist2, sum;
  if (spatial_slots_) {  // centre and radius side by side: one load per sphere
    const Eigen::Vector4d &A = slot_x_[p.a], &B = slot_x_[p.b];
    dist2 = (B - A).head<3>().squaredNorm(), sum = A[3] + B[3];
  } else {
    dist2 = (pos_[p.j] - pos_[p.i]).squaredNorm();
    sum = pair_sum_r_[n];
  }
  // The flag by arithmetic on bools, not branches: touching or not is a coin toss in a dense
  // bed, and a mispredicted branch per pair cost more than the test. Two spheres of two bodies
  // at one centre touch (the overlap check then refuses them: their overlap is both radii);
  // they used to be left out, and passed through each other without a force.
  const bool t = dist2 < sum * sum;
  if (p.touching && !t)  // the contact ended: it forgets its history
    std::fill(pair_history_.data() + n * H, pair_history_.data() + (n + 1) * H, 0.0);
  p.touching = t;
  return t;
}

size_t World::touching_pairs(size_t n0, size_t n1, size_t* touching, bool cross_done) {
  // Branch-free: in a dense bed touching and not alternate unpredictably.
  const int H = law_.history_size();
  size_t count = 0, n = n0;
  if (pos_.size() >= kPrefetchMinSpheres) {
    // A pair's second sphere is anywhere in the arrays when the spheres are not in space's
    // order (a pour): asked for ahead, its cache misses overlap instead of queueing. (Not for a
    // few spheres, which the core's cache holds: there the requests only cost.)
    for (; n + kPairPrefetch < n1; ++n) {
      const Pair& q = pairs_[n + kPairPrefetch];
      if (spatial_slots_) {
        __builtin_prefetch(&slot_x_[q.b]);
      } else {
        __builtin_prefetch(&pos_[q.j]);
      }
      touching[count] = n;
      count += cross_done && pairs_[n].cross ? pairs_[n].touching : update_touching(n, H);
    }
  }
  for (; n < n1; ++n) {
    touching[count] = n;
    count += cross_done && pairs_[n].cross ? pairs_[n].touching : update_touching(n, H);
  }
  return count;
}

inline World::SlotKin World::slot_kin(const SlotConst& c) const {
  if (!c.from_body) return kin_[c.kin];
  // What load_body would have copied for a lone sphere.
  const Body& b = bodies_[c.kin];
  return {b.x, b.v, isotropic_omega(b)};
}

void World::throw_pair_overlap(const Pair& p, double overlap_m, double r_min_m) const {
  std::ostringstream m;
  m << "overlap of " << 100 * overlap_m / r_min_m << " % of a sphere's radius between body "
    << body_id_[sphere_body_[p.i]] << " and body " << body_id_[sphere_body_[p.j]]
    << " at t = " << time_ << " s";
  throw overlap_error(p.i, m.str(),
                      "the time step is too large for the stiffness, the "
                      "bodies were created overlapping, or a wall moves too "
                      "fast");
}

[[gnu::always_inline]] inline void World::pair_geometry(size_t n, ContactInput& in,
                                                        Eigen::Vector3d& arm_i,
                                                        Eigen::Vector3d& arm_j) {
  const Pair& p = pairs_[n];
  const SlotConst &Ac = slot_const_[p.a], &Bc = slot_const_[p.b];
  const SlotKin A = slot_kin(Ac), B = slot_kin(Bc);
  // The centres: in the slots when those are in space's order, else the spheres' own.
  const Eigen::Vector3d xa = spatial_slots_ ? Eigen::Vector3d(slot_x_[p.a].head<3>()) : pos_[p.i];
  const Eigen::Vector3d xb = spatial_slots_ ? Eigen::Vector3d(slot_x_[p.b].head<3>()) : pos_[p.j];
  const Eigen::Vector3d d = xb - xa;
  const double sum = Ac.r + Bc.r;
  const double dist = d.norm();
  in.overlap_m = sum - dist;
  if (in.overlap_m > settings_.max_overlap_fraction * std::min(Ac.r, Bc.r))
    throw_pair_overlap(p, in.overlap_m, std::min(Ac.r, Bc.r));
  in.normal = d * (1.0 / dist);
  in.radius_eff_m = Ac.r * Bc.r / sum;
  in.mass_eff_kg =
      1.0 / (Ac.inv_mass_per_kg + Bc.inv_mass_per_kg);  // a body with prescribed motion: 0
  // The contact point, midway through the overlap, from each body's centre of mass.
  const Eigen::Vector3d rc = in.normal * (Ac.r - 0.5 * in.overlap_m);
  arm_i = (xa - A.xb) + rc, arm_j = (xb - B.xb) + (rc - d);
  in.v_rel = (A.v + A.w.cross(arm_i)) - (B.v + B.w.cross(arm_j));
  in.w_rel = A.w - B.w;
  in.friction = law_.particle_friction();
  in.dt_s = dt_;
}

inline void World::pair_result(const ContactInput& in, const ContactLaw::Result& r,
                               const Eigen::Vector3d& arm_i, const Eigen::Vector3d& arm_j,
                               PairForce& out) const {
  out.force = r.force_N;
  out.torque_i = arm_i.cross(r.force_N) + r.torque_Nm;
  out.torque_j = arm_j.cross(r.force_N) + r.torque_Nm;
  out.elastic_J =
      energy_step() ? spring_energy_J(r.force_N, in.normal, in.overlap_m, in.radius_eff_m) : 0.0;
  out.active = true;
}

void World::pair_contact(size_t n, PairForce& out) {
  ContactInput in;
  Eigen::Vector3d arm_i, arm_j;
  pair_geometry(n, in, arm_i, arm_j);
  const ContactLaw::Result r = law_.evaluate(in, pair_history_.data() + n * law_.history_size());
  pair_result(in, r, arm_i, arm_j, out);
}

void World::pair_contacts(const size_t* list, size_t count, PairForce* out) {
  // In three loops, each over the batch: the geometry, the law (one call for the batch, its
  // kernel inlined in its loop) and the results. A contact is a long chain of dependent
  // operations; contacts in a loop of their own overlap where one call each kept them apart.
  // Each contact's arithmetic is the one of pair_contact, so the forces are the same to the bit.
  if (count == 0) return;
  ContactInput in[kContactBatch];
  double* hist[kContactBatch] = {};
  Eigen::Vector3d arm_i[kContactBatch], arm_j[kContactBatch];
  ContactLaw::Result r[kContactBatch];
  const int H = law_.history_size();
  for (size_t k = 0; k < count; ++k) {
    pair_geometry(list[k], in[k], arm_i[k], arm_j[k]);
    hist[k] = pair_history_.data() + list[k] * H;
  }
  law_.evaluate_batch(in, hist, count, r);
  for (size_t k = 0; k < count; ++k) pair_result(in[k], r[k], arm_i[k], arm_j[k], out[k]);
}

void World::pair_pass_serial() {
  // Each contact's result goes straight into its two slots, in pair order.
  PairForce f[kContactBatch];
  size_t touching[kPairChunk];
  for (size_t n0 = 0; n0 < pairs_.size(); n0 += kPairChunk) {
    const size_t count = touching_pairs(n0, std::min(n0 + kPairChunk, pairs_.size()), touching);
    for (size_t b0 = 0; b0 < count; b0 += kContactBatch) {
      const size_t bn = std::min(kContactBatch, count - b0);
      pair_contacts(touching + b0, bn, f);
      for (size_t c = 0; c < bn; ++c) {
        const Pair& p = pairs_[touching[b0 + c]];
        ++contacts_this_step_;
        const int ia = slot_const_[p.a].kin, ib = slot_const_[p.b].kin;
        slot_force_[ia] += f[c].force;
        slot_force_[ib] -= f[c].force;
        slot_torque_[ia] += f[c].torque_i;
        slot_torque_[ib] -= f[c].torque_j;
        pair_elastic_J_ += f[c].elastic_J;
      }
    }
  }
}

void World::partition_pairs(int threads) {
  // Ranges of accumulators cut where the pairs' first accumulator changes (the list is sorted by
  // it, and a body's slots are consecutive), each with about as much of a step's work: its pairs,
  // a touching one weighing more, and the passes over its bodies, which take the same cuts.
  ranges_.assign(threads, PairRange{});
  ++partition_stamp_;
  cross_.clear();
  for (Pair& p : pairs_) p.cross = false;
  auto first = [&](size_t n) {
    const Pair& p = pairs_[n];
    return std::min(slot_const_[p.a].kin, slot_const_[p.b].kin);
  };
  const double per_acc = kCutAccumulatorWeight, per_touch = kCutTouchingWeight;
  const int K = static_cast<int>(kin_.size());
  // The rate of each old range (busy seconds per unit of modelled cost) over their mean, kept
  // within a factor of 4 and smoothed; 1 for a range with no cost or no time (an empty one).
  if (static_cast<int>(range_busy_s_.size()) == threads && range_steps_ > 0) {
    if (static_cast<int>(range_rate_.size()) != threads) range_rate_.assign(threads, 0);
    std::vector<double> rate(threads, 0);
    double sum = 0;
    int counted = 0;
    for (int q = 0; q < threads; ++q)
      if (range_model_[q] > 0 && range_busy_s_[q] > 0) {
        rate[q] = range_busy_s_[q] / range_model_[q];
        sum += rate[q], ++counted;
      }
    for (int q = 0; q < threads; ++q) {
      const double r =
          counted > 0 && rate[q] > 0 ? std::clamp(rate[q] * counted / sum, 0.25, 4.0) : 1.0;
      range_rate_[q] = range_rate_[q] > 0 ? 0.5 * (range_rate_[q] + r) : r;
    }
  } else {
    range_rate_.assign(threads, 1.0);
    range_acc_begin_.assign(threads, 0);
  }
  // Each accumulator's modelled cost, and that weighed by the rate of the old range it was in.
  std::vector<double> model_cost(K, per_acc), acc_cost(K);
  {
    size_t m = 0;
    for (int k = 0; k < K; ++k)
      for (; m < pairs_.size() && first(m) == k; ++m)
        model_cost[k] += 1 + per_touch * pairs_[m].touching;
    int q = 0;
    for (int k = 0; k < K; ++k) {
      while (q + 1 < threads && k >= range_acc_begin_[q + 1]) ++q;
      acc_cost[k] = model_cost[k] * range_rate_[q];
    }
  }
  double total = 0;
  for (double c : acc_cost) total += c;
  double done = 0;
  size_t n = 0;
  int r = 0;
  ranges_[0].begin = 0, ranges_[0].acc_begin = 0;
  auto body_of = [&](int k) { return spatial_slots_ ? sphere_body_[slot_sphere_[k]] : k; };
  for (int k = 0; k < K; ++k) {
    // (A range begins where a body does, so that each body's slots are in one range.)
    while (r + 1 < threads && done >= total * (r + 1) / threads &&
           (k == 0 || body_of(k) != body_of(k - 1))) {
      ranges_[r].end = n;
      ++r;
      ranges_[r].begin = n, ranges_[r].acc_begin = k;
    }
    done += acc_cost[k];
    while (n < pairs_.size() && first(n) == k) ++n;  // (k's pairs, counted in its cost)
  }
  while (r + 1 < threads) {
    ranges_[r].end = n;
    ++r;
    ranges_[r].begin = n, ranges_[r].acc_begin = K;
  }
  ranges_[r].end = pairs_.size();
  for (int q = 0; q < threads; ++q)
    ranges_[q].acc_end = q + 1 < threads ? ranges_[q + 1].acc_begin : K;
  range_acc_begin_.resize(threads);
  range_model_.assign(threads, 0);
  for (int q = 0; q < threads; ++q) {
    range_acc_begin_[q] = ranges_[q].acc_begin;
    for (int k = ranges_[q].acc_begin; k < ranges_[q].acc_end; ++k)
      range_model_[q] += model_cost[k];
  }
  range_busy_s_.assign(threads, 0);
  range_steps_ = 0;
  // A pair whose second accumulator is in a later range is computed with the later range's
  // incoming (pair_pass_threaded's groups) before either range adds it; its result is added by
  // its own range (first accumulator) and by the later one.
  for (int r = 0; r < threads; ++r)
    for (size_t m = ranges_[r].begin; m < ranges_[r].end; ++m) {
      const Pair& p = pairs_[m];
      const int second = std::max(slot_const_[p.a].kin, slot_const_[p.b].kin);
      if (second < ranges_[r].acc_end) continue;
      int q = r + 1;
      while (second >= ranges_[q].acc_end) ++q;
      pairs_[m].cross = true;
      std::vector<int>& g = ranges_[r].cross_groups;
      if (std::find(g.begin(), g.end(), q) == g.end()) g.push_back(q);
      ranges_[r].own_cross.push_back(cross_.size());
      ranges_[q].incoming.push_back(cross_.size());
      cross_.push_back(m);
    }
  ranges_threads_ = threads;
  // Where the ranges begin, as bodies (non-decreasing whatever the slots' order: a range that
  // would begin before the last one begins where that one does); and each body's slots in the
  // range that cut puts it in: then a range may close and drift its bodies on its own
  // (pair_pass_threaded).
  std::vector<size_t>& cut = ranges_body_cut_;
  cut.assign(threads + 1, 0);
  for (int q = 1; q < threads; ++q) {
    const int acc = ranges_[q].acc_begin;
    const size_t c = acc >= K         ? bodies_.size()
                     : spatial_slots_ ? static_cast<size_t>(sphere_body_[slot_sphere_[acc]])
                                      : static_cast<size_t>(acc);
    cut[q] = std::min(bodies_.size(), std::max(cut[q - 1], c));
  }
  cut[threads] = bodies_.size();
  ranges_hold_bodies_ = true;
  if (!spatial_slots_) {
    // Body i's accumulator is i: the cuts hold them when they lie within the ranges (this reads
    // no body, where the loop below streams every one).
    for (int q = 0; q < threads; ++q)
      ranges_hold_bodies_ = ranges_hold_bodies_ &&
                            (cut[q] == cut[q + 1] || (cut[q] >= size_t(ranges_[q].acc_begin) &&
                                                      cut[q + 1] <= size_t(ranges_[q].acc_end)));
    return;
  }
  for (int q = 0; q < threads && ranges_hold_bodies_; ++q)
    for (size_t i = cut[q]; i < cut[q + 1] && ranges_hold_bodies_; ++i) {
      const Body& b = bodies_[i];
      for (int k = b.first_sphere; k < b.first_sphere + b.sphere_count; ++k) {
        const int acc = spatial_slots_ ? sphere_slot_[k] : static_cast<int>(i);
        if (acc >= 0 && (acc < ranges_[q].acc_begin || acc >= ranges_[q].acc_end))
          ranges_hold_bodies_ = false;
      }
    }
}

bool World::pair_pass_threaded(double kick_s) {
  // The serial pass's additions, in its order, on threads: every accumulator gets its pairs'
  // results in pair order. The list is cut into ranges of accumulators; a range adds what its
  // pairs give its own accumulators, first the results of the earlier ranges' pairs that reach
  // into it (computed first: they come first in pair order), then its own pairs'.
  const int threads = static_cast<int>(std::min<size_t>(threads_allowed(), 64));
  if (ranges_threads_ != threads) partition_pairs(threads);
  // The wall contacts of each range's spheres in the range (else all of them first, here).
  const bool walls_in_ranges = split_walls(threads);
  if (!walls_in_ranges) wall_pass_serial();
  if (wall_sinks_.size() < size_t(threads)) wall_sinks_.resize(threads);
  cross_force_.resize(cross_.size());
  const int H = law_.history_size();
  // The pairs that reach into range q (its incoming) are computed by whichever range first
  // asks: a range that owns some of them as it starts, or q itself as it starts. A
  // range that asks for pairs another is computing waits for it to finish, and the one
  // computing waits on nothing, so no wait can close a cycle; and a range's bodies drift only
  // after its pairs with later ranges are done. (They were computed in a parallel pass of
  // their own before the ranges, one more join a step, its pairs spread over both cores: the
  // dense bed's 5,000 steps on two threads took 7.91 to 8.02 s so, against 7.75 to 7.86 s now.)
  std::array<std::atomic<int>, 64> group{};  // 0: not asked for, 1: being computed, 2: done
  auto compute_group = [&](int q) {
    const std::vector<size_t>& in = ranges_[q].incoming;
    PairForce f[kContactBatch];
    size_t list[kContactBatch], slot[kContactBatch];
    for (size_t b0 = 0; b0 < in.size(); b0 += kContactBatch) {
      const size_t bn = std::min(kContactBatch, in.size() - b0);
      size_t m = 0;
      for (size_t c = 0; c < bn; ++c) {
        const size_t k = in[b0 + c];
        cross_force_[k].active = false;
        if (update_touching(cross_[k], H)) list[m] = cross_[k], slot[m++] = k;
      }
      pair_contacts(list, m, f);
      for (size_t c = 0; c < m; ++c) cross_force_[slot[c]] = f[c];
    }
  };
  auto ensure_group = [&](int q) {
    int expect = 0;
    if (group[q].compare_exchange_strong(expect, 1, std::memory_order_acquire)) {
      try {
        compute_group(q);
      } catch (...) {  // (an overlap error: no range may wait for these forever)
        group[q].store(2, std::memory_order_release);
        throw;
      }
      group[q].store(2, std::memory_order_release);
      return;
    }
    while (group[q].load(std::memory_order_acquire) != 2) std::this_thread::yield();
  };
  const bool energy = energy_step();
  if (energy) pair_energy_.resize(pairs_.size());
  std::vector<size_t> counts(threads, 0);
  const bool fuse = kick_s > 0 && ranges_hold_bodies_ && !energy;
  std::array<double, 64> busy_s{};
  std::array<AheadPass, 64> parts;
  if (early_pairs_.size() < size_t(threads))
    early_pairs_.resize(threads), early_forces_.resize(threads);
  const std::vector<size_t>& cut = ranges_body_cut_;
  auto add = [&](const Pair& p, const PairForce& f, bool side_a, bool side_b) {
    const int ia = slot_const_[p.a].kin, ib = slot_const_[p.b].kin;
    if (side_a) slot_force_[ia] += f.force, slot_torque_[ia] += f.torque_i;
    if (side_b) slot_force_[ib] -= f.force, slot_torque_[ib] -= f.torque_j;
  };
  on_own_threads(threads, [&](int r) {
    // (The range's busy time, however the task ends.)
    struct Busy {
      std::chrono::steady_clock::time_point t0;
      double& out;
      ~Busy() {
        out = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
    } busy{std::chrono::steady_clock::now(), busy_s[r]};
    {
      const PairRange& R = ranges_[r];
      // Its pairs into later ranges first: they are in its stretch of the list (their flags and
      // histories), and the later range does its wall contacts meanwhile. (Computed by the later
      // range as it started, they were written into this range's lines of the list by the other
      // core every step: the pour on two threads took 1 % longer, the dense bed 1.6 %.)
      for (const int q : R.cross_groups) ensure_group(q);
      if (walls_in_ranges) wall_pass(threads, r);
      // While an earlier range computes the pairs reaching into this one, this one computes the
      // forces of the first stretches of its own list that reach into no other range. They are
      // added after the incoming, in pair order, as they would have been: a force does not
      // depend on the sums. (It waited there: 0.38 s of the pour's 20,000 steps.)
      std::vector<size_t>& early = early_pairs_[r];
      std::vector<PairForce>& early_f = early_forces_[r];
      early.clear(), early_f.clear();
      size_t n_start = R.begin;
      {
        if (group[r].load(std::memory_order_acquire) == 0) ensure_group(r);  // (none is at it)
        size_t touching[kPairChunk], next = 0;
        while (group[r].load(std::memory_order_acquire) != 2) {
          const size_t n1 = std::min(n_start + kPairChunk, R.end);
          while (next < R.own_cross.size() && cross_[R.own_cross[next]] < n_start) ++next;
          if (energy || n_start >= R.end ||
              (next < R.own_cross.size() && cross_[R.own_cross[next]] < n1)) {
            std::this_thread::yield();
            continue;
          }
          const size_t k = touching_pairs(n_start, n1, touching);
          early.insert(early.end(), touching, touching + k);
          early_f.resize(early.size());
          for (size_t b0 = 0; b0 < k; b0 += kContactBatch)
            pair_contacts(touching + b0, std::min(kContactBatch, k - b0),
                          early_f.data() + early.size() - k + b0);
          n_start = n1;
        }
      }
      for (const size_t c : R.incoming) {  // this range's accumulator is the second
        const PairForce& f = cross_force_[c];
        if (!f.active) continue;
        const Pair& p = pairs_[cross_[c]];
        const bool a_second = slot_const_[p.a].kin >= R.acc_begin;
        add(p, f, a_second, !a_second);
      }
      for (size_t e = 0; e < early.size(); ++e) add(pairs_[early[e]], early_f[e], true, true);
      // In batches: the pairs of a batch that reach into a later range are their group's;
      // the others are computed together, then all are added in pair order. A stretch of the
      // list with no such pair (most of them) goes as the serial pass goes: its bookkeeping per
      // contact made one range's pass 6 % slower than the serial pass (the dense bed, the pass
      // forced onto one range).
      PairForce f[kContactBatch];
      size_t touching[kPairChunk], own[kContactBatch], next = 0, count = early.size();
      const size_t crossing = R.own_cross.size();
      bool groups_ready = false;
      for (size_t n0 = n_start; n0 < R.end; n0 += kPairChunk) {
        const size_t n1 = std::min(n0 + kPairChunk, R.end);
        while (next < crossing && cross_[R.own_cross[next]] < n0) ++next;
        const bool plain = !energy && (next == crossing || cross_[R.own_cross[next]] >= n1);
        if (!plain && !groups_ready) {  // (its pairs' flags and forces are the groups')
          for (const int q : R.cross_groups) ensure_group(q);
          groups_ready = true;
        }
        const size_t k =
            plain ? touching_pairs(n0, n1, touching) : touching_pairs(n0, n1, touching, true);
        if (plain) {
          for (size_t b0 = 0; b0 < k; b0 += kContactBatch) {
            const size_t bn = std::min(kContactBatch, k - b0);
            pair_contacts(touching + b0, bn, f);
            for (size_t c = 0; c < bn; ++c) add(pairs_[touching[b0 + c]], f[c], true, true);
          }
          count += k;
          continue;
        }
        for (size_t b0 = 0; b0 < k; b0 += kContactBatch) {
          const size_t bn = std::min(kContactBatch, k - b0);
          size_t m = 0;
          for (size_t c = 0; c < bn; ++c)
            if (!pairs_[touching[b0 + c]].cross) own[m++] = touching[b0 + c];
          pair_contacts(own, m, f);
          m = 0;
          for (size_t c = 0; c < bn; ++c) {
            const size_t n = touching[b0 + c];
            const Pair& p = pairs_[n];
            const bool cross = p.cross;
            if (cross)
              while (next + 1 < R.own_cross.size() && cross_[R.own_cross[next]] < n) ++next;
            const PairForce& g = cross ? cross_force_[R.own_cross[next]] : f[m++];
            const bool a_first = slot_const_[p.a].kin < R.acc_end;
            add(p, g, a_first || !cross, !a_first || !cross);
            if (energy) pair_energy_[n] = g.elastic_J;
            ++count;
          }
        }
      }
      counts[r] = count;
      add_wall_forces(wall_sinks_[walls_in_ranges ? r : 0].adds, R.acc_begin, R.acc_end);
      if (!fuse) return;
      // This range's sums are complete and no other range reads its bodies now (its pairs
      // with later ranges are done): close its bodies' step and make their part of the next
      // step's pass, as step_once would.
      AheadPass A;  // (a local: parts[r] and parts[r + 1] may share a cache line)
      drift_bodies(cut[r], cut[r + 1], kick_s, A.worst, A.finite);
      parts[r] = A;
    }
  });
  if (walls_in_ranges) {
    finish_walls(threads);
    ++steps_walls_in_ranges_;
  }
  for (int q = 0; q < threads; ++q) range_busy_s_[q] += busy_s[q];
  ++range_steps_;
  // Cut again by the measured rates every so often, the list unchanged, when the ranges differ
  // by more than 4 %.
  if (range_steps_ >= kRecutSteps) {
    const auto [lo, hi] = std::minmax_element(range_busy_s_.begin(), range_busy_s_.end());
    if (*hi > 1.04 * *lo) ranges_threads_ = 0;
  }
  if (fuse) {
    ahead_ = AheadPass{0, true, true};
    for (int r = 0; r < threads; ++r)
      ahead_.worst = std::max(ahead_.worst, parts[r].worst), ahead_.finite &= parts[r].finite;
  }
  for (size_t c : counts) contacts_this_step_ += c;
  if (energy)  // summed in pair order, as the serial pass does
    for (size_t n = 0; n < pairs_.size(); ++n)
      if (pairs_[n].touching) pair_elastic_J_ += pair_energy_[n];
  return fuse;
}

void World::add_wall_forces(const std::vector<WallAdd>& adds, int acc_begin, int acc_end) {
  for (const WallAdd& w : adds)
    if (w.kin >= acc_begin && w.kin < acc_end)
      slot_force_[w.kin] += w.force, slot_torque_[w.kin] += w.torque;
}

void World::prepare_walls() {
  // (Sized first: the views point into these.)
  if (wall_lists_.size() < walls_.size()) wall_lists_.resize(walls_.size());
  if (moved_triangles_.size() < walls_.size()) moved_triangles_.resize(walls_.size());
  wall_views_.assign(walls_.size(), WallView{});
  if (wall_order_owner_ != this)
    wall_order_.clear(), wall_order_passes_ = 0, wall_history_in_order_ = false;
  for (size_t wi = 0; wi < walls_.size(); ++wi) {
    const Wall& w = walls_[wi];
    WallView& v = wall_views_[wi];
    if (time_ < w.start_s || time_ >= w.end_s) continue;
    v.on = true;
    // A static wall is where it was made; a moving one is posed for this time.
    v.moving = !wall_is_static(w);
    v.p0 = w.point_m, v.n0 = w.normal;
    if (v.moving) {
      Eigen::Matrix3d R;
      Eigen::Vector3d t;
      wall_pose(w, R, t);
      auto& moved = moved_triangles_[wi];
      moved.clear();
      if (w.kind == Wall::Kind::triangles)
        for (const auto& tr : w.triangles)
          moved.push_back({R * tr[0] + t, R * tr[1] + t, R * tr[2] + t});
      v.p0 = R * w.point_m + t, v.n0 = R * w.normal;
    }
    v.tris = v.moving ? &moved_triangles_[wi] : &w.triangles;
    bool current = !v.moving && list_current_[wi];
    if (!v.moving && !current) {
      build_wall_list(wi);
      current = wall_list_current(wi);
    }
    v.list = current && settings_.wall_lists ? &wall_lists_[wi] : nullptr;
    v.count = v.list ? v.list->spheres.size() : pos_.size();
    // (Decided once per wall: the contacts write to the world, so the compiler cannot.)
    v.ask_ahead = v.list && pos_.size() >= kPrefetchMinSpheres;
  }
}

bool World::split_walls(int threads) {
  // A list is in slot order, and the accumulators of slots in order do not decrease (a slot's
  // own, or its body's), so each range's spheres are one stretch of it.
  for (size_t wi = 0; wi < walls_.size(); ++wi) {
    if (!wall_views_[wi].on) continue;
    if (!wall_views_[wi].list) return false;
    WallList& L = wall_lists_[wi];
    if (L.split_stamp == partition_stamp_ && L.range_split.size() == size_t(threads) + 1) continue;
    L.range_split.assign(threads + 1, L.spheres.size());
    L.range_split[0] = 0;
    int q = 1, last = -1;
    for (size_t c = 0; c < L.spheres.size(); ++c) {
      const int a = sphere_slot_[L.spheres[c]];
      if (a < 0 || slot_const_[a].kin < last) return false;
      last = slot_const_[a].kin;
      while (q < threads && last >= ranges_[q].acc_begin) L.range_split[q++] = c;
    }
    L.split_stamp = partition_stamp_;
  }
  return true;
}

void World::wall_pass(size_t passes, size_t pass) {
  WallSink& s = wall_sinks_[pass];
  s.adds.clear();
  s.done.clear();
  s.wall_end.clear();
  s.fresh.clear();
  s.cursor = 0, s.touched = 0;
  for (size_t wi = 0; wi < walls_.size(); ++wi) {
    const WallView& v = wall_views_[wi];
    if (v.on) {
      if (passes == 1) {
        wall_contacts(wi, 0, v.count, 1, 0, s);
      } else {
        const std::vector<size_t>& split = wall_lists_[wi].range_split;
        wall_contacts(wi, split[pass], split[pass + 1], passes, pass, s);
      }
    }
    s.wall_end.push_back(s.done.size());
  }
}

void World::wall_contacts(size_t wi, size_t c0, size_t c1, size_t passes, size_t pass,
                          WallSink& s) {
  const Wall& w = walls_[wi];
  const WallView& v = wall_views_[wi];
  const WallList* list = v.list;
  const std::vector<std::array<Eigen::Vector3d, 3>>& tris = *v.tris;
  const Eigen::Vector3d p0 = v.p0, n0 = v.n0;
  const bool energy = energy_step();
  // The last step's contacts of this wall and pass begin here in its list, when it was made by
  // as many passes (else the walk goes on from the last wall, as one pass's does).
  if (wall_order_passes_ == passes && wi * passes + pass < wall_order_start_.size())
    s.cursor = wall_order_start_[wi * passes + pass];
  for (size_t c = c0; c < c1; ++c) {
    const size_t k = list ? list->spheres[c] : c;
    if (v.ask_ahead && c + kWallPrefetch < v.count) {
      // A list in sphere order is scattered through the sphere arrays when the spheres are
      // not in space's order (a pour): a cache miss in each array per sphere, one after the
      // other. Asked for ahead, they overlap.
      const int kf = list->spheres[c + kWallPrefetch];
      __builtin_prefetch(&sphere_slot_[kf]);
      __builtin_prefetch(&radius_[kf]);
      if (!spatial_slots_) __builtin_prefetch(&pos_[kf]);  // (else the list walks the slots)
    }
    // A list holds only active bodies that move under forces (a body removed or loaded
    // rebuilds it): the check that reads the body, a cache miss per sphere, is for no list.
    if (!list && (!active_[sphere_body_[k]] || fixed_[sphere_body_[k]])) continue;
    // What the contact needs of its sphere and body is in the sphere's slot (a list is in slot
    // order, so in a dense packing these are near each other), and its force goes there.
    const int a = sphere_slot_[k];
    if (a < 0) continue;  // (a list left from before every body was removed)
    const Eigen::Vector3d x = spatial_slots_ ? Eigen::Vector3d(slot_x_[a].head<3>()) : pos_[k];
    const double r = radius_[k];
    // One contact of this sphere with the wall.
    auto touch = [&](const WallHit& h) {
      const int kb = slot_const_[a].kin;
      const SlotKin B = slot_kin(slot_const_[a]);
      if (h.overlap > settings_.max_overlap_fraction * r) {
        std::ostringstream m;
        m << "overlap of " << 100 * h.overlap / r << " % of a sphere's radius between body "
          << body_id_[sphere_body_[k]] << " and wall '"
          << (w.name.empty() ? std::to_string(wi) : w.name) << "' at t = " << time_ << " s";
        throw overlap_error(k, m.str(),
                            "the body started inside the wall, the time step "
                            "is too large, or the wall moves too fast");
      }
      ContactInput in;
      in.overlap_m = h.overlap;
      in.normal = h.normal;
      in.radius_eff_m = r;
      in.mass_eff_kg = 1.0 / slot_const_[a].inv_mass_per_kg;
      const Eigen::Vector3d v_wall = wall_point_velocity(w, h.point);
      in.v_rel = (B.v + B.w.cross(h.point - B.xb)) - v_wall;
      in.w_rel = B.w - w.motion.angular_velocity_rad_s;
      in.friction = w.friction;
      in.dt_s = dt_;
      const uint64_t key = wall_key(sphere_id_[k], static_cast<int>(wi), h.feature_id);
      WallContact* found = nullptr;
      // Where the last step's list says it is (or one further on: a contact before it ended);
      // else in the store (only looked up here: a new contact is stored by finish_walls).
      for (int ahead = 0; ahead < 2 && !found && s.cursor + ahead < wall_order_.size(); ++ahead)
        if (wall_order_[s.cursor + ahead].first == key) {
          found = wall_order_[s.cursor + ahead].second;
          s.cursor += ahead + 1;
        }
      if (!found) {
        const auto it = wall_history_.find(key);
        if (it != wall_history_.end()) found = &it->second;
      }
      double* history;
      size_t fresh_index = 0;
      if (found) {
        s.touched += found->step != steps_;
        found->step = steps_;
        history = found->history.data();
      } else {
        fresh_index = s.fresh.size();
        s.fresh.emplace_back(law_.history_size(), 0.0);
        history = s.fresh.back().data();
        ++s.touched;
      }
      const ContactLaw::Result res = law_.evaluate(in, history);
      s.adds.push_back({kb, res.force_N, (h.point - B.xb).cross(res.force_N) + res.torque_Nm});
      s.done.push_back({key, found, fresh_index, res.force_N, res.force_N.dot(v_wall) * dt_,
                        energy ? spring_energy_J(res.force_N, h.normal, h.overlap, r) : 0.0});
    };
    // A plane or a cylinder touches a sphere once at most: that contact at once; triangles
    // collect theirs first, to keep only faces or the deepest.
    std::vector<WallHit>& hits = s.hits;
    hits.clear();
    if (w.kind == Wall::Kind::plane) {
      const double dist = (x - p0).dot(n0);
      if (dist < r && dist > -r) touch({x - dist * n0, -n0, r - dist, 0, 0});
    } else if (w.kind == Wall::Kind::cylinder) {
      const Eigen::Vector3d rel = x - p0;
      const double sa = rel.dot(n0);
      if (sa < w.axial_min_m || sa > w.axial_max_m) continue;
      const Eigen::Vector3d rho = rel - sa * n0;
      const double rn = rho.norm();
      if (!(rn > 0)) continue;
      const Eigen::Vector3d out = rho / rn;
      // Inner surface: the wall is outward from the sphere. A thin tube's outer surface is
      // inward when the sphere is outside it.
      const double gap = w.radius_m - rn;  // > 0: the sphere's centre is inside
      if (w.two_sided && gap < 0 && -gap < r)
        touch({p0 + sa * n0 + w.radius_m * out, -out, r + gap, 0, 0});
      else if (gap < r && (gap >= 0 || !w.two_sided))
        touch({p0 + sa * n0 + w.radius_m * out, out, r - gap, 0, 0});
    } else {
      const size_t t0 = list ? list->tri_begin[c] : 0,
                   t1 = list ? list->tri_begin[c + 1] : tris.size();
      for (size_t tk = t0; tk < t1; ++tk) {
        const size_t ti = list ? list->tris[tk] : tk;
        const auto& tr = tris[ti];
        // Cheap reject by the triangle's bounding box (a static wall's, from its list).
        const Eigen::Vector3d lo =
                                  list ? list->boxes[ti][0] : tr[0].cwiseMin(tr[1]).cwiseMin(tr[2]),
                              hi =
                                  list ? list->boxes[ti][1] : tr[0].cwiseMax(tr[1]).cwiseMax(tr[2]);
        if ((x.array() < lo.array() - r).any() || (x.array() > hi.array() + r).any()) continue;
        int feature;
        const Eigen::Vector3d q = closest_on_triangle(x, tr[0], tr[1], tr[2], feature);
        const Eigen::Vector3d dv = q - x;
        const double d2 = dv.squaredNorm();
        if (!(d2 < r * r && d2 > 0)) continue;  // the root only for a touch
        const double dist = std::sqrt(d2);
        hits.push_back({q, dv / dist, r - dist, static_cast<int>(ti), feature});
      }
      // A sphere on a face also touches that face's edges through its neighbours: keep face
      // contacts if there are any, else only the deepest edge or vertex contact.
      if (hits.size() > 1) {
        const bool any_face = std::any_of(hits.begin(), hits.end(),
                                          [](const WallHit& h) { return h.feature_kind == 0; });
        if (any_face) {
          hits.erase(std::remove_if(hits.begin(), hits.end(),
                                    [](const WallHit& h) { return h.feature_kind != 0; }),
                     hits.end());
        } else {
          auto deepest = std::max_element(
              hits.begin(), hits.end(),
              [](const WallHit& a, const WallHit& c) { return a.overlap < c.overlap; });
          const WallHit keep = *deepest;
          hits.assign(1, keep);
        }
      }
      for (const WallHit& h : hits) touch(h);
    }
  }
}

void World::wall_pass_serial() {
  if (wall_sinks_.empty()) wall_sinks_.resize(1);
  wall_pass(1, 0);
  finish_walls(1);
}

void World::finish_walls(size_t passes) {
  // The sums in the order of one pass: wall by wall, and in each the passes in turn (the ranges
  // hold the list's stretches in order); new contacts stored, and the order list for the next
  // step.
  const bool energy = energy_step();
  wall_order_next_.clear();
  wall_order_start_.assign(walls_.size() * passes, 0);
  size_t touched = 0;
  for (size_t p = 0; p < passes; ++p)
    touched += wall_sinks_[p].touched, contacts_this_step_ += wall_sinks_[p].done.size();
  for (size_t wi = 0; wi < walls_.size(); ++wi) {
    Wall& w = walls_[wi];
    for (size_t p = 0; p < passes; ++p) {
      WallSink& s = wall_sinks_[p];
      wall_order_start_[wi * passes + p] = wall_order_next_.size();
      for (size_t d = wi == 0 ? 0 : s.wall_end[wi - 1]; d < s.wall_end[wi]; ++d) {
        WallDone& x = s.done[d];
        if (!x.contact) {
          WallContact& c = wall_history_[x.key];
          c.history = std::move(s.fresh[x.fresh_index]);
          c.step = steps_;
          x.contact = &c;
        }
        wall_order_next_.push_back({x.key, x.contact});
        w.force_N -= x.force;
        if (energy) wall_elastic_J_ += x.elastic_J;
        work_in_J_ += x.work_J;
      }
    }
  }
  // Contacts that ended this step lose their history (when every stored one was touched, none
  // ended: the common case of a bed at rest needs no pass over the store).
  // A stored contact is one of the last step's (the map then held those only) or new in this
  // one: the last step's list names those that ended, and walking it reads the contacts
  // independently, where walking the map chases one node to the next. (The keys first: the
  // list's pointers are not read once the erasing has begun.)
  if (touched != wall_history_.size() && wall_history_in_order_) {
    ended_walls_.clear();
    for (const auto& [key, c] : wall_order_)
      if (c->step != steps_) ended_walls_.push_back(key);
    for (const uint64_t key : ended_walls_) wall_history_.erase(key);
  } else if (touched != wall_history_.size()) {
    for (auto it = wall_history_.begin(); it != wall_history_.end();)
      it = it->second.step == steps_ ? std::next(it) : wall_history_.erase(it);
  }
  wall_history_in_order_ = true;
  // Every contact of this step is in the map still (those erased were not touched).
  std::swap(wall_order_, wall_order_next_);
  wall_order_owner_ = this;
  wall_order_passes_ = passes;
}

namespace {

// An isotropic body (a sphere) over dt: omega = L / I is constant between kicks, so one exact
// rotation (the quaternion of a turn by phi about u is (cos phi/2, sin phi/2 u)). With
// a = dt / (2 I), phi/2 = a |L| and sin(phi/2) u = a sinc(phi/2) L: from |L|^2 alone, no square
// root. The product of two unit quaternions is a unit one to rounding (|q|^2 = 1 + e, e ~ 1e-16),
// so one Newton step for 1/sqrt(|q|^2), (3 - |q|^2) / 2, renormalises it to O(e^2).
inline void turn_isotropic(Body& b, double dt) {
  const double a = 0.5 * dt / b.principal_moments_kgm2[0];
  double sinc, ch;
  sinc_cos(a * a * b.L.squaredNorm(), sinc, ch);
  const Eigen::Vector3d u = (a * sinc) * b.L;
  b.q = Eigen::Quaterniond(ch, u.x(), u.y(), u.z()) * b.q;
  b.q.coeffs() *= 0.5 * (3.0 - b.q.squaredNorm());
}

// The half kick and the drift of a body that moves under forces (velocity Verlet).
inline void kick_and_move(Body& b, double h, double dt) {
  b.v += h * b.force / b.mass_kg;
  b.L += h * b.torque;
  b.x += dt * b.v;
}

// A clump's turn over dt, the free-body splitting between the torque half kicks (conserves |L|
// exactly and the energy to O(dt^2)), for N bodies at once: each body's five turns are a chain,
// each waiting on the last, and N chains side by side overlap in the core. Each body gets the
// arithmetic of one alone. Out: R (the new orientation's rotation matrix, which places the
// spheres) and omega (the world angular velocity: Lb is L in the new principal frame).
template <size_t N>
inline void turn_clumps(Body* const (&b)[N], double h, double dt, Eigen::Matrix3d (&R)[N],
                        Eigen::Vector3d (&omega)[N]) {
  Eigen::Vector3d Lb[N], inv_I[N];
  for (size_t n = 0; n < N; ++n) {
    Lb[n] = b[n]->q.conjugate() * b[n]->L;
    inv_I[n] = b[n]->principal_moments_kgm2.cwiseInverse();
  }
  for (size_t n = 0; n < N; ++n) rotate_about<0>(b[n]->q, Lb[n], inv_I[n], h);
  for (size_t n = 0; n < N; ++n) rotate_about<1>(b[n]->q, Lb[n], inv_I[n], h);
  for (size_t n = 0; n < N; ++n) rotate_about<2>(b[n]->q, Lb[n], inv_I[n], dt);
  for (size_t n = 0; n < N; ++n) rotate_about<1>(b[n]->q, Lb[n], inv_I[n], h);
  for (size_t n = 0; n < N; ++n) rotate_about<0>(b[n]->q, Lb[n], inv_I[n], h);
  for (size_t n = 0; n < N; ++n) {
    b[n]->q.normalize();
    R[n] = b[n]->q.toRotationMatrix();
    omega[n] = R[n] * Lb[n].cwiseProduct(inv_I[n]);
  }
}

inline bool isotropic(const Body& b) {
  const Eigen::Vector3d& I = b.principal_moments_kgm2;
  return I.maxCoeff() - I.minCoeff() <= 1e-12 * I.maxCoeff();
}

}  // namespace

double World::drift_body(size_t i) {
  const double h = 0.5 * dt_;
  Body& b = bodies_[i];
  if (!active_[i]) {
    // A removed body does not move (no kick reaches it), and no pair, wall list or wall pass
    // holds its spheres: they stay where its last step put them, with its kinematics (placing
    // them again gave the same bits, and in a repose run, where most clumps leave the
    // platform, it was most of this pass). Only its force starts again at its weight.
    b.force = b.mass_kg * settings_.gravity_m_s2;
    b.torque.setZero();
    return 0;
  }
  if (lone_[i]) {
    // A lone sphere (the general path below, with what cannot apply to it left out): a kick,
    // a drift, and one exact turn about L, which is constant between kicks (omega = L / I).
    kick_and_move(b, h, dt_);
    if (b.L.squaredNorm() != 0) turn_isotropic(b, dt_);
    const int k = b.first_sphere;
    pos_[k] = b.x;
    const Eigen::Vector3d omega = isotropic_omega(b);
    load_body(i, &omega);
    return (pos_[k] - pos_at_build_[k]).squaredNorm();
  }
  if (!fixed_[i]) {
    kick_and_move(b, h, dt_);
    return turn_and_place(i);
  }
  // A body moved as prescribed: its spheres and what the force pass needs of it, in the same
  // pass.
  b.x += b.v * dt_;
  const Eigen::Vector3d& w = fixed_omega_[i];
  const double ang = w.norm() * dt_;
  if (ang > 0)
    b.q = (Eigen::Quaterniond(Eigen::AngleAxisd(ang, w.normalized())) * b.q).normalized();
  return place_and_load(i, nullptr, nullptr);
}

double World::turn_and_place(size_t i) {
  Body& b = bodies_[i];
  if (b.L.squaredNorm() == 0) return place_and_load(i, nullptr, nullptr);  // not turning
  if (isotropic(b)) {
    turn_isotropic(b, dt_);
    return place_and_load(i, nullptr, nullptr);
  }
  Body* const one[1] = {&b};
  Eigen::Matrix3d R[1];
  Eigen::Vector3d omega[1];
  turn_clumps<1>(one, 0.5 * dt_, dt_, R, omega);
  return place_and_load(i, &R[0], &omega[0]);
}

double World::place_and_load(size_t i, const Eigen::Matrix3d* R, const Eigen::Vector3d* omega) {
  const Body& b = bodies_[i];
  place_spheres(b, R);
  double worst = 0;
  if (active_[i])
    for (int k = b.first_sphere; k < b.first_sphere + b.sphere_count; ++k)
      worst = std::max(worst, (pos_[k] - pos_at_build_[k]).squaredNorm());
  load_body(i, omega);
  return worst;
}

void World::drift_bodies(size_t i0, size_t i1, double close_kick_s, double& worst, bool& finite) {
  // kTurnGroup clumps that turn at a time (turn_clumps), else one body at a time; each body's
  // step is its own, so the order of neighbours' parts does not matter, and the largest travel is
  // taken in body order, as one at a time.
  constexpr size_t G = kTurnGroup;
  size_t i = i0;
  for (; i + G <= i1; i += G) {
    bool clumps = true;
    for (size_t g = 0; g < G; ++g) {
      const size_t j = i + g;
      if (close_kick_s >= 0) finite = close_body(j, close_kick_s) && finite;
      clumps = clumps && !lone_[j] && active_[j] && !fixed_[j] && !isotropic(bodies_[j]);
    }
    if (!clumps) {
      for (size_t g = 0; g < G; ++g) worst = std::max(worst, drift_body(i + g));
      continue;
    }
    const double h = 0.5 * dt_;
    Body* group[G];
    bool turning = true;
    for (size_t g = 0; g < G; ++g) {
      group[g] = &bodies_[i + g];
      kick_and_move(*group[g], h, dt_);
      turning = turning && group[g]->L.squaredNorm() != 0;
    }
    if (!turning) {
      for (size_t g = 0; g < G; ++g) worst = std::max(worst, turn_and_place(i + g));
      continue;
    }
    Eigen::Matrix3d R[G];
    Eigen::Vector3d omega[G];
    turn_clumps<G>(group, h, dt_, R, omega);
    for (size_t g = 0; g < G; ++g) worst = std::max(worst, place_and_load(i + g, &R[g], &omega[g]));
  }
  for (; i < i1; ++i) {
    if (close_kick_s >= 0) finite = close_body(i, close_kick_s) && finite;
    worst = std::max(worst, drift_body(i));
  }
}

size_t World::threads_allowed() {
  return tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
}

bool World::threaded_bodies() const {
  return pos_.size() >= settings_.parallel_min_body_spheres && threads_allowed() > 1;
}

void World::step() { advance(1); }

void World::advance(int64_t n) {
  if (!started_) start();
  for (int64_t k = 0; k < n; ++k) step_once(k + 1 < n);
}

void World::step_once(bool more_follow) {  // (its callers have started the world)
  const double h = 0.5 * dt_;
  // One pass over the bodies: the last step's closing half kick when it was deferred, then this
  // step's half kick and drift (each body on its own, so in any order, and on threads for many).
  // The largest squared sphere travel since the neighbour list was built is a maximum: the same
  // in any order.
  struct Pass {
    double worst = 0;
    bool finite = true;
  };
  const bool closing = close_pending_;
  auto pass = [&](size_t i0, size_t i1, Pass p) {
    drift_bodies(i0, i1, closing ? h : -1.0, p.worst, p.finite);
    return p;
  };
  size_bodies_arrays();
  Pass done;
  if (ahead_.done) {
    done = Pass{ahead_.worst, ahead_.finite};
    ahead_.done = false;
    ++steps_closed_in_ranges_;
  } else if (threaded_bodies()) {
    std::vector<Pass> parts(body_parts());
    over_body_parts([&](size_t i0, size_t i1, size_t part) { parts[part] = pass(i0, i1, Pass{}); });
    for (const Pass& p : parts)
      done.worst = std::max(done.worst, p.worst), done.finite = done.finite && p.finite;
  } else {
    done = pass(0, bodies_.size(), Pass{});
  }
  close_pending_ = false;
  if (!done.finite) throw_non_finite();  // (at the time of the step whose forces it was)
  time_ += dt_;
  ++steps_;
  bool loaded = true;
  if (std::sqrt(done.worst) + wall_travel_m() > 0.5 * skin_) {
    rebuild_neighbours();  // new slots: the bodies are loaded again
    loaded = false;
  }
  // The close waits for the next step's pass unless this step's closed state is read: by the
  // caller, the energy check, or the work of bodies with prescribed motion.
  compute_forces(h, loaded, more_follow && !has_fixed_ && !energy_step());
  if (close_pending_ || ahead_.done) return;
  // Work done on the others by bodies moving with a prescribed velocity.
  for (size_t i = 0; i < bodies_.size() && has_fixed_; ++i) {
    const Body& b = bodies_[i];
    if (active_[i] && fixed_[i])
      work_in_J_ -= ((b.force - b.mass_kg * settings_.gravity_m_s2).dot(b.v) +
                     b.torque.dot(fixed_omega_[i])) *
                    dt_;
  }
  if (energy_step()) check_energy();
}

double World::potential_energy_J() const {
  double e = 0;
  for (size_t i = 0; i < bodies_.size(); ++i)
    if (active_[i] && !fixed_[i])
      e -= bodies_[i].mass_kg * settings_.gravity_m_s2.dot(bodies_[i].x);
  return e;
}

double World::spring_energy_J(const Eigen::Vector3d& f, const Eigen::Vector3d& normal,
                              double overlap_m, double radius_eff_m) const {
  // The least the springs hold, so that a contact being loaded never looks like energy out of
  // nowhere: normal, the work of F dd, 2/5 F overlap (Hertz; a linear spring holds 1/2 F
  // overlap); shear, 4/5 of Ft^2 / 2 k at the contact's stiffness.
  const double fn = std::abs(f.dot(normal)), ft2 = std::max(f.squaredNorm() - fn * fn, 0.0);
  const double k = law_.stiffness_estimate_N_m(radius_eff_m, overlap_m);
  return 0.4 * fn * overlap_m + (k > 0 ? 0.4 * ft2 / k : 0.0);
}

double World::elastic_energy_J() const { return wall_elastic_J_ + pair_elastic_J_; }

void World::check_energy() {
  // The contacts' springs count with gravity's potential: a bed unloaded (a clump removed, a
  // tube withdrawn) gives back what they held as motion.
  double ke = 0, pe = 0;
  if (energies_step_ == steps_) {  // (taken by the close; in body order, as the passes would)
    for (size_t i = 0; i < bodies_.size(); ++i)
      if (active_[i] && !fixed_[i]) ke += body_ke_J_[i];
    for (size_t i = 0; i < bodies_.size(); ++i)
      if (active_[i] && !fixed_[i]) pe -= body_mgx_J_[i];
  } else {
    ke = kinetic_energy_J(), pe = potential_energy_J();
  }
  pe += elastic_energy_J();
  // A wall that appears can push bodies without a velocity of its own: start the budget again.
  int present = 0;
  for (const Wall& w : walls_) present += time_ >= w.start_s && time_ < w.end_s;
  if (present != energy_walls_) energy_started_ = false, energy_walls_ = present;
  if (!energy_started_) {
    // The floor: lifting every body by a thousandth of its size, or a thousandth of the
    // starting kinetic energy, so a bed at rest does not trip on rounding.
    double lift = 0;
    for (size_t i = 0; i < bodies_.size(); ++i)
      if (active_[i] && !fixed_[i])
        lift += bodies_[i].mass_kg * settings_.gravity_m_s2.norm() * frames_[i].bounding_radius_m;
    // And, with no gravity and nothing moving, a level far below any real motion (the energy
    // of moving a body by a millionth of its size per step) but above rounding.
    double still = 0;
    for (size_t i = 0; i < bodies_.size(); ++i)
      if (active_[i] && !fixed_[i])
        still += bodies_[i].mass_kg * std::pow(1e-6 * frames_[i].bounding_radius_m / dt_, 2);
    energy_floor_J_ = 1e-3 * (lift + ke) + still + 1e-300;
    energy_start_J_ = ke + pe;
    work_in_J_ = 0;
    energy_started_ = true;
    return;
  }
  const double available = energy_start_J_ + work_in_J_ - pe;
  if (ke > 2 * std::max(available, 0.0) + energy_floor_J_) {
    std::ostringstream m;
    m << "energy blow-up at t = " << time_ << " s: kinetic energy " << ke
      << " J, more than twice the " << std::max(available, 0.0)
      << " J the start, gravity, the contacts' springs and moving walls can have given";
    throw DemError(m.str(),
                   "a numerical instability: reduce time_step_s (rotation of bodies with small "
                   "inertia is the usual cause) or check the contact parameters");
  }
}

DemError World::overlap_error(size_t k, const std::string& what, const std::string& usual) const {
  // The overlap at which the sphere's elastic force against a flat wall carries its body's
  // weight (the normal slot's own law, by bisection). A body at the bottom of a pile carries
  // the weight of many, so a contact that gives way by more than 1 % under one body's weight
  // reaches the detector's 50 % under a few dozen: the spring is too soft, whatever the step.
  const double r = radius_[k];
  const double weight_N = bodies_[sphere_body_[k]].mass_kg * settings_.gravity_m_s2.norm();
  if (!(weight_N > 0) || !(r > 0)) return DemError(what, usual);
  double lo = 0, hi = r;
  if (law_.elastic_force_estimate_N(r, hi) < weight_N) {
    lo = hi;
  } else {
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (law_.elastic_force_estimate_N(r, mid) < weight_N ? lo : hi) = mid;
    }
  }
  const double fraction = lo / r;
  if (!(fraction > 0.01)) return DemError(what, usual);
  std::ostringstream m;
  m << "the contact is too soft for the load: a body's weight alone presses it into a wall by ";
  if (fraction >= 1)
    m << "more than its radius";
  else
    m << std::setprecision(2) << 100 * fraction << " % of its radius";
  m << ", and a body under a pile carries many: raise kn_N_m or youngs_modulus_Pa until that is "
       "under 1 %; otherwise "
    << usual;
  return DemError(what, m.str(), DemError::Source::contact_law);
}

void World::run_until(double t_s) {
  if (!started_) start();
  // (Whether another step follows is decided with the very sums the loop's test will make.)
  while (time_ + 0.5 * dt_ < t_s) step_once((time_ + dt_) + 0.5 * dt_ < t_s);
}

double World::kinetic_energy_J() const {
  double e = 0;
  for (size_t i = 0; i < bodies_.size(); ++i)
    if (active_[i] && !fixed_[i]) e += bodies_[i].kinetic_energy_J();
  return e;
}

World::State World::save_state() const {
  // In index order, the spheres counted so, whatever order the world keeps them in.
  State s;
  for (const int b : body_at_) {
    s.bodies.push_back(bodies_[b]);
    s.bodies.back().first_sphere = sphere_id_[bodies_[b].first_sphere];
    s.active.push_back(active_[b]);
    s.fixed.push_back(fixed_[b]);
    s.fixed_omega_rad_s.push_back(fixed_omega_[b]);
  }
  const int H = law_.history_size();
  for (size_t n = 0; n < pairs_.size(); ++n)
    if (pairs_[n].touching)
      s.pair_history.push_back({{sphere_id_[pairs_[n].i], sphere_id_[pairs_[n].j]},
                                std::vector<double>(pair_history_.begin() + n * H,
                                                    pair_history_.begin() + (n + 1) * H)});
  for (const auto& [k, v] : wall_history_) s.wall_history.push_back({k, v.history});
  std::sort(s.wall_history.begin(), s.wall_history.end());
  s.time_s = time_;
  s.steps = steps_;
  s.time_at_build_s = time_at_build_;
  if (!pos_at_build_.empty())  // (empty before the first rebuild)
    for (const int k : sphere_at_) s.positions_at_build_m.push_back(pos_at_build_[k]);
  return s;
}

void World::load_state(const State& s) {
  ahead_.done = false;  // (a step's pass made ahead belongs to the state it was made from)
  if (s.bodies.size() != bodies_.size())
    throw DemError("checkpoint holds another number of bodies", "");
  // The scenario's fingerprint is checked before this, but a checkpoint damaged in a way its
  // framing does not show (a flipped bit in a count) must not index past an array: its bodies'
  // spheres and its contacts' histories are checked against this world's before anything is
  // taken from it.
  const int H = law_.history_size();
  const size_t spheres = pos_.size();
  auto corrupt = [](const std::string& what) {
    return DemError("checkpoint is corrupt (" + what + ")", "use an earlier checkpoint");
  };
  for (size_t i = 0; i < bodies_.size(); ++i) {
    const Body& now = bodies_[body_at_[i]];  // (saved with its spheres counted in index order)
    if (s.bodies[i].first_sphere != sphere_id_[now.first_sphere] ||
        s.bodies[i].sphere_count != now.sphere_count)
      throw corrupt("body " + std::to_string(i) + "'s spheres");
  }
  for (const auto& [ij, h] : s.pair_history)
    if (ij[0] < 0 || ij[1] < 0 || static_cast<size_t>(ij[0]) >= spheres ||
        static_cast<size_t>(ij[1]) >= spheres || h.size() != static_cast<size_t>(H))
      throw corrupt("a contact's history");
  for (const auto& [k, h] : s.wall_history)
    if (h.size() != static_cast<size_t>(H)) throw corrupt("a wall contact's history");
  if (!started_) start();
  // The saved bodies carry the forces of their step; recomputing them would advance the shear
  // history a second time, so only the neighbour list is rebuilt and the histories put back.
  // They are in index order: so are the world's until the rebuild.
  reorder_bodies(index_order());
  bodies_ = s.bodies;
  active_ = s.active;
  fixed_ = s.fixed;
  fixed_omega_ = s.fixed_omega_rad_s;
  classify_bodies();  // (before the rebuild: a slot's from_body follows it)
  energy_started_ = false;
  time_ = s.time_s;
  steps_ = s.steps;
  pairs_.clear();
  if (s.positions_at_build_m.size() == pos_.size()) {
    // The neighbour list as the uninterrupted run built it, from the positions it had then.
    pos_ = s.positions_at_build_m;
    time_ = s.time_at_build_s;
    rebuild_neighbours();
    time_ = s.time_s;
    update_sphere_positions();
  } else {
    update_sphere_positions();
    rebuild_neighbours();
  }
  std::unordered_map<uint64_t, const std::vector<double>*> hist;
  for (const auto& [ij, h] : s.pair_history) hist[pair_key(ij[0], ij[1])] = &h;
  for (size_t n = 0; n < pairs_.size(); ++n) {
    auto it = hist.find(pair_key(sphere_id_[pairs_[n].i], sphere_id_[pairs_[n].j]));
    if (it == hist.end()) continue;
    pairs_[n].touching = true;
    std::copy(it->second->begin(), it->second->end(), pair_history_.begin() + n * H);
  }
  wall_history_.clear();
  wall_order_.clear();
  wall_order_passes_ = 0;
  wall_history_in_order_ = false;
  for (const auto& [k, v] : s.wall_history) wall_history_[k] = WallContact{v, steps_};
}

void World::classify_bodies() {
  lone_.resize(bodies_.size());
  for (size_t i = 0; i < bodies_.size(); ++i) {
    const Body& b = bodies_[i];
    const Eigen::Vector3d& I = b.principal_moments_kgm2;
    lone_[i] = !fixed_[i] && b.sphere_count == 1 && local_[b.first_sphere].isZero(0) &&
               I.maxCoeff() - I.minCoeff() <= 1e-12 * I.maxCoeff();
  }
}

}  // namespace dem
