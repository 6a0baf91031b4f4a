#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "clumplib/atomic_write.h"
#include "dem/checkpoint.h"
#include "dem/dem_error.h"
#include "dem/run_scenario.h"
#include "vtk_snapshot.h"

namespace dem {
namespace {

void append_rows(std::FILE* f, const World& w) {
  for (size_t b = 0; b < w.bodies().size(); ++b) {
    if (!w.body_active(static_cast<int>(b))) continue;
    const Body& body = w.bodies()[b];
    const Eigen::Vector3d om = w.body_omega(static_cast<int>(b));
    const Eigen::Quaterniond q = w.own_orientation(static_cast<int>(b));
    std::fprintf(
        f,
        "%.17g,%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
        w.time_s(), b, body.x.x(), body.x.y(), body.x.z(), body.v.x(), body.v.y(), body.v.z(),
        om.x(), om.y(), om.z(), q.w(), q.x(), q.y(), q.z());
  }
}

// Steps between outputs. An interval far beyond the run (1e300 s) overflowed llround, whose
// result then made a row every step: capped at 1e15 steps, beyond any run's length (the scenario
// allows 1e12), the output comes at the run's start and end alone.
int64_t every(double interval, double dt) {
  return std::max<int64_t>(1, std::llround(std::min(interval / dt, 1e15)));
}

}  // namespace

void write_vtk(const std::string& path, const World& w, const std::string& title,
               bool active_only) {
  std::vector<size_t> ks;
  for (size_t k = 0; k < w.sphere_count(); ++k)
    if (!active_only || w.body_active(w.sphere_body(k))) ks.push_back(k);
  std::ostringstream s;
  s.precision(9);
  s << "# vtk DataFile Version 3.0\nrockclump " << title << " t=" << w.time_s()
    << "\nASCII\nDATASET POLYDATA\nPOINTS " << ks.size() << " double\n";
  for (size_t k : ks) {
    const Eigen::Vector3d p = w.sphere_position(k);
    s << p.x() << " " << p.y() << " " << p.z() << "\n";
  }
  s << "POINT_DATA " << ks.size() << "\nSCALARS radius_m double 1\nLOOKUP_TABLE default\n";
  for (size_t k : ks) s << w.sphere_radius(k) << "\n";
  s << "SCALARS body int 1\nLOOKUP_TABLE default\n";
  for (size_t k : ks) s << w.sphere_body(k) << "\n";
  clumplib::atomic_write(path, s.str());
}

void write_walls_vtk(const std::string& path, const World& w, const std::string& title) {
  std::vector<std::array<Eigen::Vector3d, 3>> tris;
  const double t = w.time_s();
  for (const Wall& wall : w.walls()) {
    if (wall.kind != Wall::Kind::triangles || t < wall.start_s || t >= wall.end_s) continue;
    // x(t) = R (x0 - c) + c + v t, as the world moves it.
    const double ang = wall.motion.angular_velocity_rad_s.norm() * t;
    const Eigen::Matrix3d R =
        ang > 0 ? Eigen::AngleAxisd(ang, wall.motion.angular_velocity_rad_s.normalized())
                      .toRotationMatrix()
                : Eigen::Matrix3d::Identity();
    const Eigen::Vector3d c = wall.motion.centre_m, v = wall.motion.velocity_m_s;
    for (const auto& tr : wall.triangles)
      tris.push_back(
          {R * (tr[0] - c) + c + v * t, R * (tr[1] - c) + c + v * t, R * (tr[2] - c) + c + v * t});
  }
  std::ostringstream s;
  s.precision(9);
  s << "# vtk DataFile Version 3.0\nrockclump " << title << " walls t=" << t
    << "\nASCII\nDATASET POLYDATA\nPOINTS " << 3 * tris.size() << " double\n";
  for (const auto& tr : tris)
    for (const auto& p : tr) s << p.x() << " " << p.y() << " " << p.z() << "\n";
  s << "POLYGONS " << tris.size() << " " << 4 * tris.size() << "\n";
  for (size_t i = 0; i < tris.size(); ++i)
    s << "3 " << 3 * i << " " << 3 * i + 1 << " " << 3 * i + 2 << "\n";
  clumplib::atomic_write(path, s.str());
}

namespace {

// The time series could not be written (a full disk): the last checkpoint still holds the run.
DemError rows_unwritten(const std::string& csv, int err) {
  return DemError(csv + ": cannot be written: " + std::strerror(err),
                  "is the disk full? free space and go on with --resume on the last checkpoint");
}

}  // namespace

RunSummary run_scenario(Scenario& sc, const RunOptions& o) {
  namespace fs = std::filesystem;
  World& w = *sc.world;
  std::error_code ec;
  fs::create_directories(fs::path(o.out_dir) / "vtk", ec);
  if (ec)
    throw DemError(o.out_dir + ": cannot create the output folder: " + ec.message(),
                   "check permissions");
  // The rows go to bodies.csv.partial while the run is on, renamed bodies.csv when it ends: an
  // earlier run's bodies.csv stays whole until then, and a run stopped by a full disk keeps
  // what it wrote for --resume.
  const std::string csv_done = (fs::path(o.out_dir) / "bodies.csv").string();
  const std::string csv = csv_done + ".partial";
  const std::string ckpt = (fs::path(o.out_dir) / "checkpoint.bin").string();
  RunSummary sum;
  sum.time_step_s = w.dt_s();
  std::FILE* f = nullptr;
  if (!o.resume_checkpoint.empty()) {
    const Checkpoint c = read_checkpoint(o.resume_checkpoint);
    if (c.scenario_fingerprint != o.scenario_fingerprint)
      throw DemError(o.resume_checkpoint + ": the checkpoint belongs to another scenario",
                     "resume with the scenario it was made from");
    w.load_state(c.state);
    sum.resumed_from_step = c.state.steps;
    // bodies.csv is cut back to what it held at the checkpoint, then continued (a run that had
    // ended is continued from its finished file).
    if (!fs::exists(csv) && fs::exists(csv_done)) fs::rename(csv_done, csv, ec);
    const uintmax_t have = fs::exists(csv) ? fs::file_size(csv) : 0;
    if (have < c.csv_bytes)
      throw DemError(csv + ": shorter than at the checkpoint",
                     "the outputs were changed; start the run afresh");
    fs::resize_file(csv, c.csv_bytes, ec);
    if (ec) throw DemError(csv + ": cannot be resized: " + ec.message(), "check permissions");
    f = std::fopen(csv.c_str(), "ab");
  } else {
    f = std::fopen(csv.c_str(), "wb");
    if (f) {
      std::fputs(
          "time_s,body,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s,qw,qx,qy,qz\n",
          f);
      append_rows(f, w);
    }
  }
  if (!f) throw DemError(csv + ": cannot be written", "check that the output folder is writable");
  const int64_t out_every = every(sc.output.interval_s, w.dt_s());
  const int64_t vtk_every =
      sc.output.vtk_interval_s > 0 ? every(sc.output.vtk_interval_s, w.dt_s()) : 0;
  const int64_t ckpt_every = every(sc.output.checkpoint_interval_s, w.dt_s());
  const int64_t total = std::llround(sc.duration_s / w.dt_s());
  const int64_t first = w.steps();
  if (vtk_every && first == 0)
    write_vtk((fs::path(o.out_dir) / "vtk" / "spheres_000000.vtk").string(), w, "spheres", false);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    while (w.steps() < total) {
      // Straight on to the next step that writes something (the steps between are one advance,
      // which closes each step in the pass that starts the next).
      const int64_t s0 = w.steps();
      auto next = [&](int64_t every) { return every > 0 ? (s0 / every + 1) * every : total; };
      w.advance(std::min({total, next(out_every), next(vtk_every), next(ckpt_every),
                          o.progress ? next(1000) : total}) -
                s0);
      const int64_t s = w.steps();
      if (s % out_every == 0 || s == total) append_rows(f, w);
      if (vtk_every && s % vtk_every == 0) {
        char name[64];
        std::snprintf(name, sizeof name, "spheres_%06lld.vtk",
                      static_cast<long long>(s / vtk_every));
        write_vtk((fs::path(o.out_dir) / "vtk" / name).string(), w, "spheres", false);
      }
      if (s % ckpt_every == 0 || s == total) {
        // A write that failed earlier in the buffer leaves the stream's error flag set.
        if (std::fflush(f) != 0 || std::ferror(f) || ::fsync(fileno(f)) != 0)
          throw rows_unwritten(csv, errno);
        Checkpoint c;
        c.scenario_fingerprint = o.scenario_fingerprint;
        c.csv_bytes = static_cast<uint64_t>(std::ftell(f));
        c.state = w.save_state();
        write_checkpoint(ckpt, c);
      }
      if (o.progress && s % 1000 == 0) o.progress(w.time_s(), sc.duration_s);
    }
  } catch (...) {
    std::fclose(f);
    throw;
  }
  const bool failed_before = std::ferror(f) != 0;
  if (std::fclose(f) != 0 || failed_before) throw rows_unwritten(csv, errno);
  fs::rename(csv, csv_done, ec);
  if (ec) throw DemError(csv_done + ": cannot be written: " + ec.message(), "check permissions");
  sum.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sum.steps = w.steps();
  sum.steps_this_process = w.steps() - first;
  sum.sphere_steps_per_second = sum.wall_seconds > 0 ? static_cast<double>(w.sphere_count()) *
                                                           sum.steps_this_process / sum.wall_seconds
                                                     : 0;
  std::ostringstream js;
  js.precision(10);
  js << "{\n  \"steps\": " << sum.steps << ",\n  \"steps_this_process\": " << sum.steps_this_process
     << ",\n  \"wall_seconds\": " << sum.wall_seconds
     << ",\n  \"sphere_steps_per_second\": " << sum.sphere_steps_per_second
     << ",\n  \"time_step_s\": " << sum.time_step_s << ",\n  \"spheres\": " << w.sphere_count()
     << ",\n  \"bodies\": " << w.bodies().size()
     << ",\n  \"resumed_from_step\": " << sum.resumed_from_step << "\n}\n";
  clumplib::atomic_write((fs::path(o.out_dir) / "summary.json").string(), js.str());
  return sum;
}

}  // namespace dem
