#include "dem/checkpoint.h"

#include <cstring>
#include <fstream>
#include <sstream>

#include "clumplib/atomic_write.h"
#include "clumplib/is_special_file.h"
#include "dem/dem_error.h"

namespace dem {
namespace {

constexpr char kMagic[8] = {'R', 'C', 'K', 'P', 'T', '0', '0', '3'};
constexpr char kEnd[8] = {'R', 'C', 'K', 'P', 'T', 'E', 'N', 'D'};

struct Writer {
  std::string b;
  template <typename T>
  void put(const T& v) {
    b.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void vec(const Eigen::Vector3d& v) { put(v.x()), put(v.y()), put(v.z()); }
  void quat(const Eigen::Quaterniond& q) { put(q.w()), put(q.x()), put(q.y()), put(q.z()); }
  void doubles(const std::vector<double>& v) {
    put(static_cast<uint64_t>(v.size()));
    for (double d : v) put(d);
  }
};

struct Reader {
  const std::string& b;
  const std::string& path;
  size_t at = 0;
  template <typename T>
  T get() {
    if (at + sizeof(T) > b.size())
      throw DemError(path + ": checkpoint is truncated", "use an earlier checkpoint");
    T v;
    std::memcpy(&v, b.data() + at, sizeof v);
    at += sizeof v;
    return v;
  }
  uint64_t count(uint64_t limit) {
    const uint64_t n = get<uint64_t>();
    if (n > limit)
      throw DemError(path + ": checkpoint is corrupt (a count of " + std::to_string(n) + ")", "");
    return n;
  }
  Eigen::Vector3d vec() {
    const double x = get<double>(), y = get<double>(), z = get<double>();
    return {x, y, z};
  }
  Eigen::Quaterniond quat() {
    const double w = get<double>(), x = get<double>(), y = get<double>(), z = get<double>();
    return Eigen::Quaterniond(w, x, y, z);
  }
  std::vector<double> doubles() {
    std::vector<double> v(count((b.size() - at) / 8));
    for (double& d : v) d = get<double>();
    return v;
  }
};

}  // namespace

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  Writer w;
  w.b.append(kMagic, 8);
  w.put(c.scenario_fingerprint);
  w.put(c.csv_bytes);
  const World::State& s = c.state;
  w.put(s.time_s);
  w.put(s.steps);
  w.put(static_cast<uint64_t>(s.bodies.size()));
  for (size_t i = 0; i < s.bodies.size(); ++i) {
    const Body& b = s.bodies[i];
    w.put(b.mass_kg);
    w.vec(b.principal_moments_kgm2);
    w.vec(b.x);
    w.vec(b.v);
    w.quat(b.q);
    w.vec(b.L);
    w.vec(b.force);
    w.vec(b.torque);
    w.put(static_cast<int64_t>(b.first_sphere));
    w.put(static_cast<int64_t>(b.sphere_count));
    w.put(static_cast<uint8_t>(s.fixed[i]));
    w.vec(s.fixed_omega_rad_s[i]);
    w.put(static_cast<uint8_t>(s.active[i]));
  }
  w.put(static_cast<uint64_t>(s.pair_history.size()));
  for (const auto& [ij, h] : s.pair_history) {
    w.put(static_cast<int64_t>(ij[0]));
    w.put(static_cast<int64_t>(ij[1]));
    w.doubles(h);
  }
  w.put(static_cast<uint64_t>(s.wall_history.size()));
  for (const auto& [k, h] : s.wall_history) {
    w.put(k);
    w.doubles(h);
  }
  w.put(s.time_at_build_s);
  w.put(static_cast<uint64_t>(s.positions_at_build_m.size()));
  for (const auto& p : s.positions_at_build_m) w.vec(p);
  w.b.append(kEnd, 8);
  try {
    clumplib::atomic_write(path, w.b);
  } catch (const clumplib::WriteError& e) {
    throw DemError(e.what(), e.hint());
  }
}

Checkpoint read_checkpoint(const std::string& path) {
  if (clumplib::is_special_file(path))
    throw DemError(path + ": is not a regular file (a device, a pipe or a socket)",
                   "give a checkpoint that simulate wrote");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DemError(path + ": checkpoint cannot be opened", "check the path");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string b = ss.str();
  if (b.size() < 16 || std::memcmp(b.data(), kMagic, 8) != 0)
    throw DemError(path + ": not a rockclump checkpoint of this version",
                   "checkpoints are written by simulate");
  if (std::memcmp(b.data() + b.size() - 8, kEnd, 8) != 0)
    throw DemError(path + ": checkpoint is truncated", "use an earlier checkpoint");
  Reader r{b, path, 8};
  Checkpoint c;
  c.scenario_fingerprint = r.get<uint64_t>();
  c.csv_bytes = r.get<uint64_t>();
  World::State& s = c.state;
  s.time_s = r.get<double>();
  s.steps = r.get<int64_t>();
  const uint64_t nb = r.count(b.size() / 64);
  s.bodies.resize(nb);
  s.active.resize(nb);
  s.fixed.resize(nb);
  s.fixed_omega_rad_s.resize(nb);
  for (uint64_t i = 0; i < nb; ++i) {
    Body& x = s.bodies[i];
    x.mass_kg = r.get<double>();
    x.principal_moments_kgm2 = r.vec();
    x.x = r.vec();
    x.v = r.vec();
    x.q = r.quat();
    x.L = r.vec();
    x.force = r.vec();
    x.torque = r.vec();
    x.first_sphere = static_cast<int>(r.get<int64_t>());
    x.sphere_count = static_cast<int>(r.get<int64_t>());
    s.fixed[i] = static_cast<char>(r.get<uint8_t>() != 0);
    s.fixed_omega_rad_s[i] = r.vec();
    s.active[i] = static_cast<char>(r.get<uint8_t>());
  }
  const uint64_t np = r.count(b.size() / 24);
  for (uint64_t k = 0; k < np; ++k) {
    const int i = static_cast<int>(r.get<int64_t>()), j = static_cast<int>(r.get<int64_t>());
    s.pair_history.push_back({{i, j}, r.doubles()});
  }
  const uint64_t nw = r.count(b.size() / 16);
  for (uint64_t k = 0; k < nw; ++k) {
    const uint64_t key = r.get<uint64_t>();
    s.wall_history.push_back({key, r.doubles()});
  }
  s.time_at_build_s = r.get<double>();
  const uint64_t ns = r.count(b.size() / 24);
  s.positions_at_build_m.resize(ns);
  for (auto& p : s.positions_at_build_m) p = r.vec();
  if (r.at + 8 != b.size()) throw DemError(path + ": checkpoint is corrupt (trailing bytes)", "");
  return c;
}

}  // namespace dem
