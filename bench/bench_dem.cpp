// The DEM speed anchors (../shared/anchors/dem): the same start states and contact law as the
// LIGGGHTS decks there, run by our solver. Prints sphere-steps per second.
// Usage: bench_dem spheres|dense|clumps STEPS THREADS
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "bench_args.h"
#include "clumplib/sphere_sum_mass.h"
#include "dem/params.h"
#include "dem/sphere_body.h"
#include "dem/world.h"

namespace {

const std::string kInit = std::string(ROCKCLUMP_SHARED_DIR) + "/anchors/dem/init/";

std::vector<std::vector<double>> rows(const std::string& file) {
  std::ifstream in(kInit + file);
  std::vector<std::vector<double>> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::vector<double> r;
    double v;
    while (s >> v) r.push_back(v);
    out.push_back(r);
  }
  return out;
}

dem::ParamValue num(double v) { return {v, "bench"}; }
dem::ParamValue str(const char* v) { return {std::string(v), "bench"}; }

}  // namespace

int main(int argc, char** argv) {
  const char* usage = "bench_dem spheres|dense|clumps STEPS THREADS";
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s\n", usage);
    return 2;
  }
  const std::string which = argv[1];
  const long steps = benchargs::integer(argv[2], 1, 100000000, usage);
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                              benchargs::integer(argv[3], 1, 256, usage));
  // The anchors' law: kn = kt = 6.2e5 N/m, mu = 0.5, normal dashpot 9.468 N s/m (damping ratio
  // 0.23 for a sphere pair), no tangential dashpot.
  dem::Params c("bench");
  c.set("normal", str("linear"));
  c.set("kn_N_m", num(6.2e5));
  c.set("ks_N_m", num(6.2e5));
  c.set("friction", num(0.5));
  c.set("damping_ratio", num(0.23));
  c.set("shear_damping_ratio", num(0.0));
  dem::WorldSettings s;
  s.time_step_s = 1e-5;
  s.skin_m = 0.002;
  dem::World w(dem::ContactLaw::from_params(c), s);
  const double rho = 2610;
  if (which == "spheres" || which == "dense") {
    for (const auto& r : rows(which == "spheres" ? "spheres.txt" : "dense20k.txt"))
      w.add_body(dem::sphere_body({{Eigen::Vector3d::Zero(), r[3]}}, rho,
                                  Eigen::Vector3d(r[0], r[1], r[2])));
  } else {
    std::vector<clumplib::Sphere> tpl;
    for (const auto& r : rows("clump10.multisphere"))
      tpl.push_back({Eigen::Vector3d(r[0], r[1], r[2]), r[3]});
    for (const auto& r : rows("clumps.txt")) {
      auto b = dem::sphere_body(tpl, rho, Eigen::Vector3d(r[0], r[1], r[2]));
      b.orientation = Eigen::Quaterniond(r[3], r[4], r[5], r[6]).normalized();
      w.add_body(b);
    }
  }
  auto plane = [&](Eigen::Vector3d p, Eigen::Vector3d n) {
    dem::Wall wall;
    wall.kind = dem::Wall::Kind::plane;
    wall.point_m = p;
    wall.normal = n;
    wall.friction = 0.5;
    w.add_wall(wall);
  };
  plane({0, 0, 0}, {0, 0, 1});
  plane({0, 0, 0}, {1, 0, 0});
  plane({0.3, 0, 0}, {-1, 0, 0});
  plane({0, 0, 0}, {0, 1, 0});
  plane({0, 0.3, 0}, {0, -1, 0});
  w.start();
  const auto t0 = std::chrono::steady_clock::now();
  w.advance(steps);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // A digest of the final state's bits (FNV-1a over every body's position, velocity, angular
  // momentum and orientation): two builds that agree here ran the same arithmetic.
  uint64_t digest = 1469598103934665603ull;
  auto mix = [&](const double* v, int n) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(v);
    for (size_t i = 0; i < n * sizeof(double); ++i) digest = (digest ^ bytes[i]) * 1099511628211ull;
  };
  for (const dem::Body& b : w.bodies()) {
    mix(b.x.data(), 3), mix(b.v.data(), 3), mix(b.L.data(), 3);
    mix(b.q.coeffs().data(), 4);
  }
  std::printf(
      "rockclump %s: %zu spheres, %ld steps, %.3f s, %.3g sphere-steps/s, %zu contacts at the "
      "end, state digest %016llx\n",
      which.c_str(), w.sphere_count(), steps, sec, w.sphere_count() * steps / sec,
      w.contact_count(), static_cast<unsigned long long>(digest));
  return 0;
}
