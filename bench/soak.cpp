// The soak benchmark: a long run of a rotating drum half full of clumps (a steady flow that never
// settles, so every code path of the contact pass, the neighbour list rebuilds, the wall contacts'
// history and the checkpoints turns over for as long as it runs). Every `report` seconds of
// CPU it prints the resident memory, the kinetic energy and the energy the drum has put in; at
// the end it judges:
//   memory flat:     the resident set at the end is within 2 % + 1 MB of its value after the
//                    first tenth of the run (the start-up allocations are made by then);
//   energy bounded:  the kinetic energy over the second half never exceeds twice its highest value
//                    over the first half, and no value is non-finite (the solver's own blow-up
//                    detector runs all along and would stop the run with an error).
// A checkpoint of the whole state is written (atomically) and read back every simulated second,
// as `rockclump simulate` does, so that path is soaked too. SIGINT or SIGTERM ends the run early;
// what ran is judged the same way.
// Usage: soak LIBRARY.json CPU_SECONDS [CLUMPS] [REPORT_SECONDS]
#include <sys/resource.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "bench_args.h"
#include "clumplib/library_io.h"
#include "dem/checkpoint.h"
#include "dem/dem_error.h"
#include "dem/insert_clumps.h"
#include "dem/params.h"
#include "dem/world.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop(int) { g_stop = 1; }

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Resident set size in MB, from /proc/self/statm (pages).
double resident_mb() {
  std::ifstream in("/proc/self/statm");
  long size = 0, resident = 0;
  in >> size >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

dem::ParamValue num(double v) { return {v, "soak"}; }
dem::ParamValue str(const char* v) { return {std::string(v), "soak"}; }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || argc > 5) {
    std::fprintf(stderr, "usage: soak LIBRARY.json CPU_SECONDS [CLUMPS] [REPORT_SECONDS]\n");
    return 2;
  }
  const char* usage = "soak LIBRARY.json CPU_SECONDS [CLUMPS] [REPORT_SECONDS]";
  const double budget_s = benchargs::number(argv[2], 1, 1e6, usage);
  const int clumps =
      argc > 3 ? static_cast<int>(benchargs::integer(argv[3], 1, 100000, usage)) : 70;
  const double report_s =
      argc > 4 ? benchargs::number(argv[4], 0.01, 1e6, usage) : std::max(budget_s / 30, 1.0);
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  std::signal(SIGINT, on_stop);
  std::signal(SIGTERM, on_stop);
  try {
    const clumplib::Library lib = clumplib::read_library(argv[1]);
    // The study's final properties (scans/study/calibrated_properties.json).
    dem::Params c("soak");
    c.set("normal", str("linear"));
    c.set("kn_N_m", num(6.2e5));
    c.set("ks_N_m", num(6.2e5));
    c.set("friction", num(0.9));
    c.set("damping_ratio", num(0.23));
    dem::World w(dem::ContactLaw::from_params(c), dem::WorldSettings{});
    // The drum: radius 0.15 m, 0.2 m long, axis along y, turning at 1.8 rad/s (Froude number
    // w^2 R / g = 0.05, the rolling regime), with end plates turning with it.
    const double R = 0.15, L = 0.2, omega = 1.8;
    dem::Wall drum;
    drum.kind = dem::Wall::Kind::cylinder;
    drum.name = "drum";
    drum.normal = Eigen::Vector3d::UnitY();
    drum.radius_m = R;
    drum.axial_min_m = 0;
    drum.axial_max_m = L;
    drum.friction = 0.85;
    drum.motion.angular_velocity_rad_s = Eigen::Vector3d(0, omega, 0);
    w.add_wall(drum);
    for (const double y : {0.0, L}) {
      dem::Wall end;
      end.kind = dem::Wall::Kind::plane;
      end.name = y == 0 ? "front" : "back";
      end.point_m = Eigen::Vector3d(0, y, 0);
      end.normal = Eigen::Vector3d(0, y == 0 ? 1 : -1, 0);
      end.friction = 0.85;
      end.motion.angular_velocity_rad_s = drum.motion.angular_velocity_rad_s;
      w.add_wall(end);
    }
    dem::InsertSpec in;
    in.mass_model = clumplib::MassModelKind::uncorrected;
    in.count = clumps;
    in.density_scale = 1610.0 / 2610.0;
    in.region_max_m = Eigen::Vector3d(0.1, L - 0.005, 0.1);
    // Poured in waves into the drum's upper half, each wave falling clear before the next.
    in.region_min_m = Eigen::Vector3d(-0.1, 0.005, 0.0);
    in.as_many_as_fit = true;
    in.avoid_existing = true;
    in.max_attempts_per_clump = 300;
    for (int wave = 0; static_cast<int>(w.bodies().size()) < clumps && wave < 100; ++wave) {
      in.count = clumps - static_cast<int>(w.bodies().size());
      in.seed = 1 + wave;
      dem::insert_clumps(w, lib, in);
      if (wave == 0) w.start();
      w.run_until(w.time_s() + 0.3);
    }
    const std::string ckpt = "soak_checkpoint.bin";
    const int64_t ckpt_every = std::llround(1.0 / w.dt_s());
    std::printf("soak: %zu clumps, %zu spheres, dt %.3g s, %.0f s of CPU, one thread\n",
                w.bodies().size(), w.sphere_count(), w.dt_s(), budget_s);
    std::printf("%10s %12s %10s %14s %12s %8s %8s %8s\n", "cpu_s", "simulated_s", "rss_MB",
                "kinetic_J", "contacts", "x_com_m", "z_com_m", "far_m");
    const double cpu0 = cpu_seconds();
    // One sample per report: CPU used, the highest kinetic energy since the last report (the
    // energy is read every 200 steps), resident memory. Kept per report, not per reading, so
    // that the benchmark's own memory stays flat.
    struct Sample {
      double cpu_s, kinetic_J, rss_MB;
    };
    std::vector<Sample> samples;
    samples.reserve(static_cast<size_t>(budget_s / report_s) + 16);
    double next_report = report_s, ke_max = 0;
    bool finite = true;
    while (!g_stop) {
      for (int k = 0; k < 200; ++k) {
        w.step();
        if (w.steps() % ckpt_every == 0) {
          dem::Checkpoint cp;
          cp.state = w.save_state();
          dem::write_checkpoint(ckpt, cp);
          const dem::Checkpoint back = dem::read_checkpoint(ckpt);
          if (back.state.steps != w.steps()) throw dem::DemError("checkpoint read back wrong", "");
        }
      }
      const double used = cpu_seconds() - cpu0, ke = w.kinetic_energy_J();
      finite = finite && std::isfinite(ke);
      ke_max = std::max(ke_max, ke);
      if (used >= next_report || used >= budget_s || g_stop) {
        samples.push_back({used, ke_max, resident_mb()});
        ke_max = 0;
        // Where the bed is: its centre of mass in the drum's section (it rides up the rising
        // side, x < 0 for a drum turning about +y), and the farthest clump from the axis.
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        double m = 0, far = 0;
        for (const auto& b : w.bodies()) {
          c += b.mass_kg * b.x, m += b.mass_kg;
          far = std::max(far, std::hypot(b.x.x(), b.x.z()));
        }
        c /= m;
        std::printf("%10.0f %12.2f %10.1f %14.6g %12zu %8.3f %8.3f %8.3f\n", used, w.time_s(),
                    samples.back().rss_MB, ke, w.contact_count(), c.x(), c.z(), far);
        std::fflush(stdout);
        next_report += report_s;
      }
      if (used >= budget_s) break;
    }
    std::remove(ckpt.c_str());
    // Judged on what ran (SIGINT or SIGTERM ends the run early and still judges it).
    const double total = samples.empty() ? 0 : samples.back().cpu_s;
    double rss_early = -1, ke_first = 0, ke_second = 0;
    finite = finite && !samples.empty();
    for (const Sample& x : samples) {
      if (rss_early < 0 && x.cpu_s >= total / 10) rss_early = x.rss_MB;
      (x.cpu_s < total / 2 ? ke_first : ke_second) =
          std::max(x.cpu_s < total / 2 ? ke_first : ke_second, x.kinetic_J);
    }
    const double rss_end = samples.empty() ? 0 : samples.back().rss_MB;
    const bool flat = rss_end <= rss_early * 1.02 + 1;
    const bool bounded = finite && ke_second <= 2 * ke_first;
    std::printf("ran %.0f s of CPU, %.2f s simulated, %lld steps\n", total, w.time_s(),
                static_cast<long long>(w.steps()));
    std::printf("memory: %.1f MB after a tenth of the run, %.1f MB at the end: %s\n", rss_early,
                rss_end, flat ? "flat" : "GROWING");
    std::printf("kinetic energy: at most %.4g J in the first half, %.4g J in the second: %s\n",
                ke_first, ke_second, bounded ? "bounded" : "NOT BOUNDED");
    return flat && bounded ? 0 : 1;
  } catch (const dem::DemError& e) {
    std::fprintf(stderr, "error: %s (%s)\n", e.what(), e.hint().c_str());
    return 1;
  } catch (const clumplib::LibraryError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
