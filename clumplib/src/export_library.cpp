#include "clumplib/export_library.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "clumplib/atomic_write.h"
#include "clumplib/point_masses.h"
#include "export_common.h"

namespace clumplib {

std::string export_target_name(ExportTarget t) {
  switch (t) {
    case ExportTarget::liggghts:
      return "liggghts";
    case ExportTarget::lammps:
      return "lammps";
    case ExportTarget::yade:
      return "yade";
    case ExportTarget::pfc3d:
      return "pfc3d";
    case ExportTarget::vtk:
      return "vtk";
  }
  return "vtk";
}

ExportTarget parse_export_target(const std::string& name) {
  for (ExportTarget t : {ExportTarget::liggghts, ExportTarget::lammps, ExportTarget::yade,
                         ExportTarget::pfc3d, ExportTarget::vtk})
    if (export_target_name(t) == name) return t;
  throw std::invalid_argument("unknown export target '" + name +
                              "' (use liggghts, lammps, yade, pfc3d or vtk)");
}

namespace detail {

std::string num(double x) {
  char buf[40];
  for (int p = 6; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

std::vector<ExportTemplate> export_templates(const Library& lib, const ExportOptions& opt) {
  if (lib.templates.empty()) throw ExportError("the library has no templates");
  if (!(lib.particle_density_kg_m3 > 0)) throw ExportError("particle density must be positive");
  std::vector<ExportTemplate> out;
  for (const Template& t : lib.templates) {
    const TemplateClump* tc = t.with_spheres(opt.spheres);
    if (!tc) {
      std::string have;
      for (const auto& c : t.clumps) have += (have.empty() ? "" : ",") + std::to_string(c.spheres);
      throw ExportError("template " + t.name + ": no clump with " + std::to_string(opt.spheres) +
                        " spheres (it has " + have + ")");
    }
    ExportTemplate e;
    e.source = &t;
    for (char c : t.name) e.id += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    if (e.id.empty() || std::isdigit(static_cast<unsigned char>(e.id[0]))) e.id = "t" + e.id;
    e.body = centred_body(tc->clump, opt.mass_model);
    if (!(e.body.mass_kg > 0) || !e.body.inertia_kgm2.allFinite() ||
        !(e.body.principal_moments_kgm2.minCoeff() > 0))
      throw ExportError("template " + t.name + ": mass model " + mass_model_name(opt.mass_model) +
                        " has no positive mass and inertia");
    e.volume_m3 = e.body.mass_kg / lib.particle_density_kg_m3;
    e.min_radius_m = INFINITY;
    for (const Sphere& s : e.body.spheres) {
      e.bounding_radius_m = std::max(e.bounding_radius_m, s.centre_m.norm() + s.radius_m);
      e.min_radius_m = std::min(e.min_radius_m, s.radius_m);
      e.max_radius_m = std::max(e.max_radius_m, s.radius_m);
    }
    out.push_back(std::move(e));
  }
  // Identifiers must be unique even when names differ only in punctuation.
  for (size_t i = 0; i < out.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (out[j].id == out[i].id) out[i].id += "_" + std::to_string(i + 1);
  return out;
}

namespace {

// The point of the convex hull of the sphere centres nearest to x: min |C p - x| over the
// simplex p >= 0, sum p = 1, by accelerated projected gradient (FISTA, Beck & Teboulle 2009) with
// the sort-based projection onto the simplex (Duchi et al. 2008).
Eigen::Vector3d nearest_point_of_hull(const std::vector<Sphere>& spheres,
                                      const Eigen::Vector3d& x) {
  const int n = static_cast<int>(spheres.size());
  Eigen::Matrix3Xd C(3, n);
  for (int i = 0; i < n; ++i) C.col(i) = spheres[i].centre_m;
  const double L = std::max(C.squaredNorm(), 1e-300);  // >= the gradient's Lipschitz constant
  auto project = [n](Eigen::VectorXd v) {
    std::vector<double> u(v.data(), v.data() + n);
    std::sort(u.begin(), u.end(), std::greater<double>());
    double sum = 0, theta = 0;
    for (int k = 0; k < n; ++k) {
      sum += u[k];
      const double t = (sum - 1) / (k + 1);
      if (u[k] - t > 0) theta = t;
    }
    return Eigen::VectorXd((v.array() - theta).max(0.0));
  };
  Eigen::VectorXd p = Eigen::VectorXd::Constant(n, 1.0 / n), y = p;
  double tk = 1;
  for (int it = 0; it < 20000; ++it) {
    const Eigen::VectorXd next = project(y - C.transpose() * (C * y - x) / L);
    const double tn = 0.5 * (1 + std::sqrt(1 + 4 * tk * tk));
    y = next + ((tk - 1) / tn) * (next - p);
    const double moved = (next - p).lpNorm<1>();
    p = next, tk = tn;
    if (moved < 1e-15) break;
  }
  return C * p;
}

}  // namespace

std::vector<double> centred_point_masses(const ExportTemplate& t) {
  try {
    return point_masses(t.body.spheres, t.body.mass_kg, Eigen::Vector3d::Zero());
  } catch (const std::invalid_argument& e) {
    // A centre of mass just outside the centres' hull: a union's, measured on a voxel grid, a
    // hair off a lone sphere's centre or off the line of two (0.6 um off one of 11 mm). The
    // masses then put gravity's point of action at the hull's nearest point, within a thousandth
    // of the clump's size of the true centre (the engines take the body's mass, centre and
    // inertia as given), so gravity's spurious torque is below 0.1 % of m g r.
    const Eigen::Vector3d q = nearest_point_of_hull(t.body.spheres, Eigen::Vector3d::Zero());
    // (Nudged towards the centres' mean, so that it is inside the hull, not on its boundary,
    // where some mass would have to be zero.)
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Sphere& sp : t.body.spheres) mean += sp.centre_m / t.body.spheres.size();
    const Eigen::Vector3d inside = q + 1e-4 * (mean - q);
    if (inside.norm() <= kCentreOfMassShiftFraction * t.bounding_radius_m) {
      try {
        return point_masses(t.body.spheres, t.body.mass_kg, inside);
      } catch (const std::invalid_argument&) {
      }
    }
    char off[32];
    std::snprintf(off, sizeof off, "%.3g", 1e3 * q.norm());
    throw ExportError("template " + t.source->name + ": " + e.what() + ": it is " + off +
                      " mm outside them" +
                      " (use more spheres per clump, or --mass-model union, whose centre of mass "
                      "is the spheres')");
  }
}

double restitution_from_damping_ratio(double beta) {
  if (beta <= 0) return 1;
  if (beta >= 1) return 0;
  return std::exp(-M_PI * beta / std::sqrt(1 - beta * beta));
}

ExampleBox example_box(const std::vector<ExportTemplate>& ts, const ExportOptions& opt) {
  ExampleBox b;
  double vol = 0, rb = 0, rmin = INFINITY, mmin = INFINITY;
  for (const auto& t : ts) {
    vol += t.volume_m3;
    b.mean_mass_kg += t.body.mass_kg;
    rb = std::max(rb, t.bounding_radius_m);
    rmin = std::min(rmin, t.min_radius_m);
    mmin = std::min(mmin, t.body.mass_kg);
  }
  vol /= ts.size();
  b.mean_mass_kg /= ts.size();
  // A loose pour fills about 30 % of the insertion volume; a box twice as tall as wide.
  const double needed = opt.pour_count * vol / 0.3;
  b.side_m = std::max(std::cbrt(needed / 2), 6 * rb);
  b.height_m = 2 * b.side_m;
  // A tenth of the smallest body's sqrt(m / k): the contact period is pi sqrt(m_eff / k).
  const double dt = 0.1 * std::sqrt(mmin / std::max(opt.contact.kn_N_m, opt.contact.ks_N_m));
  const double mag = std::pow(10, std::floor(std::log10(dt)));
  b.time_step_s = std::floor(dt / mag) * mag;
  b.skin_m = 0.5 * rmin;
  const double m_eff = b.mean_mass_kg / 2;
  b.dashpot_N_s_m = 2 * opt.contact.damping_ratio * std::sqrt(m_eff * opt.contact.kn_N_m);
  b.shear_dashpot_N_s_m = 2 * opt.contact.damping_ratio * std::sqrt(m_eff * opt.contact.ks_N_m);
  return b;
}

std::string header_comment(const Library& lib, const ExportOptions& opt,
                           const std::vector<ExportTemplate>& ts, const std::string& p) {
  std::ostringstream o;
  o << p << "rockclump clump library export: " << ts.size() << " templates, " << opt.spheres
    << " spheres per clump, mass model '" << mass_model_name(opt.mass_model) << "'\n"
    << p << "particle density " << num(lib.particle_density_kg_m3)
    << " kg/m3; SI units; every template drawn with count probability 1/" << ts.size() << "\n"
    << p << "class fractions of the sample (Table 1 of Coetzee & Nel 2014 form):\n";
  for (const auto& [c, s] : lib.classes) {
    char line[160];
    std::snprintf(line, sizeof line, "%s  %-13s %5.1f %%  Req min/max/mean %.1f / %.1f / %.1f mm\n",
                  p.c_str(), c.c_str(), 100 * s.fraction, s.rmin_m * 1e3, s.rmax_m * 1e3,
                  s.rave_m * 1e3);
    o << line;
  }
  return o.str();
}

std::vector<long> primes_from(long start, int n) {
  std::vector<long> out;
  for (long k = std::max(start, 10007L); static_cast<int>(out.size()) < n; ++k) {
    bool prime = k % 2 != 0;
    for (long d = 3; prime && d * d <= k; d += 2) prime = k % d != 0;
    if (prime) out.push_back(k);
  }
  return out;
}

}  // namespace detail

std::vector<ExportedFile> export_library(const Library& lib, ExportTarget target,
                                         const ExportOptions& options) {
  if (options.spheres < 1) throw ExportError("spheres per clump must be at least 1");
  if (options.pour_count < 1) throw ExportError("the example pour needs at least one clump");
  if (options.pour_count > kMaxExamplePour)
    throw ExportError("the example pour takes at most " + std::to_string(kMaxExamplePour) +
                      " clumps");
  const auto ts = detail::export_templates(lib, options);
  switch (target) {
    case ExportTarget::liggghts:
      return detail::export_liggghts(lib, options, ts);
    case ExportTarget::lammps:
      return detail::export_lammps(lib, options, ts);
    case ExportTarget::yade:
      return detail::export_yade(lib, options, ts);
    case ExportTarget::pfc3d:
      return detail::export_pfc3d(lib, options, ts);
    case ExportTarget::vtk:
      return detail::export_vtk(lib, options, ts);
  }
  return {};
}

void write_export(const std::string& dir, const std::vector<ExportedFile>& files) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw WriteError(dir, ec.message(), "check the folder's permissions");
  for (const auto& f : files) atomic_write((fs::path(dir) / f.name).string(), f.bytes);
}

}  // namespace clumplib
