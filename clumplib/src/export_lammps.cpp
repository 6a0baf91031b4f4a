// LAMMPS (GRANULAR, RIGID, MOLECULE packages): one molecule file per template for
// `fix rigid/small ... mol`, with the body's mass, centre of mass and inertia in the header (the
// header order is LAMMPS's itensor: Ixx Iyy Izz Iyz Ixz Ixy) and per-atom masses whose sum and
// first moment match them, because `fix gravity` acts on each atom. Intra-clump contacts are
// excluded with `neigh_modify exclude molecule/intra`. The dashpot uses LAMMPS's `tsuji` damping,
// whose force is alpha(e) sqrt(m_eff kn) v_n with Tsuji's polynomial alpha(e): passing the e at
// which alpha = 2 beta gives every pair exactly the critical damping ratio beta of our linear
// law (c = 2 beta sqrt(m_eff kn)). Runs under MPI.
#include <cmath>
#include <sstream>

#include "export_common.h"

namespace clumplib::detail {

namespace {

// Tsuji, Tanaka & Ishida (1992) as coded in LAMMPS pair granular: alpha(e), decreasing on [0,1].
double tsuji_alpha(double e) {
  return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * std::pow(e, 3) + 27.467 * std::pow(e, 4) -
         18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
}

// The e with tsuji_alpha(e) = 2 beta, by bisection. Throws ExportError when 2 beta is above
// alpha(0) = 1.2728 (beta > 0.636): LAMMPS's tsuji damping cannot be that strong.
double tsuji_coefficient(double beta) {
  const double target = 2 * beta;
  if (target > tsuji_alpha(0))
    throw ExportError("damping ratio " + num(beta) +
                      " is above what LAMMPS's tsuji damping can give (0.636)");
  double lo = 0, hi = 1;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (tsuji_alpha(mid) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

std::vector<ExportedFile> export_lammps(const Library& lib, const ExportOptions& opt,
                                        const std::vector<ExportTemplate>& ts) {
  // LAMMPS 2022 (Debian 12's) crashes in fix pour (Atom::map_set) on one-atom rigid molecules:
  // the example deck of a one-sphere export died with a segmentation fault at its first step.
  if (opt.spheres < 2)
    throw ExportError(
        "LAMMPS's fix pour crashes on one-atom rigid molecules (LAMMPS 2022; a clump of one "
        "sphere is a plain granular atom there: export N of 2 or more)");
  std::vector<ExportedFile> files;
  const int T = static_cast<int>(ts.size());
  std::ostringstream mols;
  double bound = 0;
  for (const auto& t : ts) {
    const std::vector<double> m = centred_point_masses(t);
    bound = std::max(bound, t.bounding_radius_m);
    const Eigen::Matrix3d& I = t.body.inertia_kgm2;
    std::ostringstream f;
    f << "rockclump clump " << t.source->name << " (" << t.source->shape_class << "), "
      << t.body.spheres.size() << " spheres, mass model " << mass_model_name(opt.mass_model)
      << ", SI units\n\n"
      << t.body.spheres.size() << " atoms\n"
      << num(t.body.mass_kg) << " mass\n"
      << "0 0 0 com\n"
      << num(I(0, 0)) << " " << num(I(1, 1)) << " " << num(I(2, 2)) << " " << num(I(1, 2)) << " "
      << num(I(0, 2)) << " " << num(I(0, 1)) << " inertia\n\nCoords\n\n";
    for (size_t i = 0; i < t.body.spheres.size(); ++i) {
      const auto& c = t.body.spheres[i].centre_m;
      f << i + 1 << " " << num(c.x()) << " " << num(c.y()) << " " << num(c.z()) << "\n";
    }
    f << "\nTypes\n\n";
    for (size_t i = 0; i < t.body.spheres.size(); ++i) f << i + 1 << " 1\n";
    f << "\nDiameters\n\n";
    for (size_t i = 0; i < t.body.spheres.size(); ++i)
      f << i + 1 << " " << num(2 * t.body.spheres[i].radius_m) << "\n";
    f << "\nMasses\n\n";
    for (size_t i = 0; i < m.size(); ++i) f << i + 1 << " " << num(m[i]) << "\n";
    const std::string name = "clump_" + t.id + ".mol";
    files.push_back({name, f.str()});
    mols << " " << name;
  }
  std::ostringstream inc;
  inc << header_comment(lib, opt, ts, "# ")
      << "# usage: include clumps.lammps; defines molecule set rockclump and variable molfrac\n"
      << "molecule rockclump" << mols.str() << "\n";
  // molfrac values must sum to 1: give the last one the remainder.
  inc << "variable molfrac string \"";
  double acc = 0;
  for (int i = 0; i < T; ++i) {
    const double f = i + 1 < T ? 1.0 / T : 1.0 - acc;
    acc += f;
    inc << (i ? " " : "") << num(f);
  }
  inc << "\"\n";
  files.push_back({"clumps.lammps", inc.str()});

  ExampleBox b = example_box(ts, opt);
  // fix pour inserts at most `fraction` of its region per batch, counting each molecule as its
  // bounding sphere: make the box big enough that the whole pour goes in at once.
  auto region_m3 = [&] { return std::pow(b.side_m - 2 * bound, 2) * (0.7 * b.height_m - bound); };
  const double per_clump_m3 = 4.0 / 3.0 * M_PI * std::pow(bound, 3);
  while (1.1 * opt.pour_count * per_clump_m3 > 0.4 * region_m3())
    b.side_m *= 1.1, b.height_m = 2 * b.side_m;
  const DeckContact& c = opt.contact;
  const double e = tsuji_coefficient(c.damping_ratio);
  // pair granular's tangential damping is x * (normal damping); sqrt(ks/kn) gives the same
  // damping ratio in shear.
  const double xgt = std::sqrt(c.ks_N_m / c.kn_N_m);
  std::ostringstream in;
  in << header_comment(lib, opt, ts, "# ")
     << "# Example: pour the clumps into a box (LAMMPS, fix rigid/small, MPI-parallel).\n"
     << "# usage: mpirun -np 2 lmp -in in.pour [-var nsteps N] [-var px 2]\n"
     << "variable nsteps index " << static_cast<long>(0.5 / b.time_step_s) << "\n"
     << "variable px index 0\n"
     << "units si\natom_style sphere\natom_modify map array\nboundary f f f\nnewton off\n"
     << "comm_modify vel yes cutoff " << num(2.2 * bound + b.skin_m) << "\n"
     << "fix prop all property/atom mol ghost yes\n"
     << "if \"${px} > 0\" then \"processors ${px} 1 1\"\n"
     << "region domain block " << num(-0.05 * b.side_m) << " " << num(1.05 * b.side_m) << " "
     << num(-0.05 * b.side_m) << " " << num(1.05 * b.side_m) << " " << num(-0.05 * b.side_m) << " "
     << num(1.1 * b.height_m) << " units box\n"
     << "create_box 1 domain\n"
     << "neighbor " << num(b.skin_m) << " bin\n"
     << "neigh_modify delay 0 exclude molecule/intra all\n\n"
     << "# linear spring-dashpot, Coulomb friction; damping ratio " << num(c.damping_ratio)
     << ": tsuji damping with e = " << num(e) << ", where its alpha(e) = 2 beta\n"
     << "pair_style granular\n"
     << "pair_coeff * * hooke " << num(c.kn_N_m) << " " << num(e) << " tangential linear_history "
     << num(c.ks_N_m) << " " << num(xgt) << " " << num(c.friction) << " damping tsuji\n"
     << "timestep " << num(b.time_step_s) << "\n"
     << "fix grav all gravity 9.81 vector 0 0 -1\n";
  const std::string wall_law = "granular hooke " + num(c.kn_N_m) + " " + num(e) +
                               " tangential linear_history " + num(c.ks_N_m) + " " + num(xgt) +
                               " " + num(c.wall_friction) + " damping tsuji";
  in << "fix floor all wall/gran " << wall_law << " zplane 0.0 NULL\n"
     << "fix xwalls all wall/gran " << wall_law << " xplane 0.0 " << num(b.side_m) << "\n"
     << "fix ywalls all wall/gran " << wall_law << " yplane 0.0 " << num(b.side_m) << "\n\n"
     << "include clumps.lammps\n"
     << "fix rigid all rigid/small molecule mol rockclump reinit no\n"
     << "region ins block " << num(bound) << " " << num(b.side_m - bound) << " " << num(bound)
     << " " << num(b.side_m - bound) << " " << num(0.3 * b.height_m) << " "
     << num(b.height_m - bound) << " units box\n"
     << "fix ins all pour " << opt.pour_count << " 0 4767548 region ins vol 0.4 500 mol "
     << "rockclump molfrac ${molfrac} rigid rigid\n\n"
     << "compute bodies all rigid/local rigid id mass inertiax inertiay inertiaz\n"
     << "compute ke all ke\ncompute rke all erotate/rigid rigid\n"
     << "thermo_style custom step atoms c_ke c_rke\nthermo 1000\n"
     << "thermo_modify lost ignore norm no\n"
     << "dump atoms all custom 5000 dump.pour id mol x y z radius\n"
     << "run ${nsteps}\n"
     << "# every body's mass and principal moments of inertia, for checking against the library\n"
     << "dump bodies all local 1 bodies.local c_bodies[*]\ndump_modify bodies format float "
        "%.12g\nrun 0\n";
  files.push_back({"in.pour", in.str()});
  return files;
}

}  // namespace clumplib::detail
