// LIGGGHTS-PUBLIC 3.8: one `fix particletemplate/multisphere` per template with `mass`,
// `inertia_tensor` and `use_density`, so the engine takes our mass, centre of mass (the origin of
// the sphere file) and inertia instead of its Monte Carlo (whose yz term is wrong in 3.8.0);
// `fix particledistribution/discrete` weights are mass fractions, chosen so each template is
// inserted with count probability 1/T. Multisphere clumps run serially in LIGGGHTS-PUBLIC.
#include <sstream>

#include "export_common.h"

namespace clumplib::detail {

std::vector<ExportedFile> export_liggghts(const Library& lib, const ExportOptions& opt,
                                          const std::vector<ExportTemplate>& ts) {
  // LIGGGHTS 3.8 stops on a one-sphere multisphere template ("illegal number of spheres",
  // fix_template_multiplespheres.cpp:92), and a lone sphere is its particletemplate/sphere.
  if (opt.spheres < 2)
    throw ExportError(
        "LIGGGHTS's multisphere templates need at least 2 spheres (a clump of one sphere is a "
        "plain particletemplate/sphere there: export N of 2 or more)");
  std::vector<ExportedFile> files;
  const int T = static_cast<int>(ts.size());
  const std::vector<long> seeds = primes_from(15485863, T + 2);
  std::ostringstream inc;
  inc << header_comment(lib, opt, ts, "# ")
      << "# usage: include templates.liggghts after the pair style; defines fix pdd_rockclump\n"
      << "# sphere files: x y z r in m, about the centre of mass, axes along the body frame\n";
  double msum = 0;
  for (const auto& t : ts) msum += t.body.mass_kg;
  for (int i = 0; i < T; ++i) {
    const auto& t = ts[i];
    std::ostringstream sph;
    for (const Sphere& s : t.body.spheres)
      sph << num(s.centre_m.x()) << " " << num(s.centre_m.y()) << " " << num(s.centre_m.z()) << " "
          << num(s.radius_m) << "\n";
    const std::string file = "clump_" + t.id + ".multisphere";
    files.push_back({file, sph.str()});
    const Eigen::Matrix3d& I = t.body.inertia_kgm2;
    inc << "# " << t.source->name << ": " << t.source->shape_class << ", mass "
        << num(t.body.mass_kg) << " kg\n"
        << "fix pts_" << i + 1 << " all particletemplate/multisphere " << seeds[i]
        << " atom_type 1 density constant " << num(lib.particle_density_kg_m3) << " nspheres "
        << t.body.spheres.size() << " ntry 100000 spheres file " << file << " scale 1.0 type "
        << i + 1 << " mass " << num(t.body.mass_kg) << " inertia_tensor " << num(I(0, 0)) << " "
        << num(I(0, 1)) << " " << num(I(0, 2)) << " " << num(I(1, 1)) << " " << num(I(1, 2)) << " "
        << num(I(2, 2)) << " use_density\n";
  }
  inc << "fix pdd_rockclump all particledistribution/discrete " << seeds[T] << " " << T;
  for (int i = 0; i < T; ++i) inc << " pts_" << i + 1 << " " << num(ts[i].body.mass_kg / msum);
  inc << "\n";
  files.push_back({"templates.liggghts", inc.str()});

  const ExampleBox b = example_box(ts, opt);
  const DeckContact& c = opt.contact;
  std::ostringstream in;
  in << header_comment(lib, opt, ts, "# ")
     << "# Example: pour the clumps into a box and let them settle (LIGGGHTS-PUBLIC, serial).\n"
     << "# usage: liggghts -in in.pour [-var nsteps N]\n"
     << "# Contact: linear spring-dashpot with Coulomb friction (hooke/stiffness); dashpots\n"
     << "# set for damping ratio " << num(c.damping_ratio) << " between two clumps of mean mass "
     << num(b.mean_mass_kg) << " kg.\n"
     << "variable nsteps index " << static_cast<long>(0.5 / b.time_step_s) << "\n"
     << "atom_style sphere\natom_modify map array sort 0 0\nboundary f f f\nnewton off\n"
     << "communicate single vel yes\nunits si\n\n"
     << "region domain block " << num(-0.05 * b.side_m) << " " << num(1.05 * b.side_m) << " "
     << num(-0.05 * b.side_m) << " " << num(1.05 * b.side_m) << " " << num(-0.05 * b.side_m) << " "
     << num(1.1 * b.height_m) << " units box\n"
     << "create_box 2 domain\n"
     << "neighbor " << num(b.skin_m) << " bin\nneigh_modify delay 0\n\n"
     << "# type 1: clump spheres, type 2: walls\n"
     << "fix m1 all property/global kn peratomtypepair 2 " << num(c.kn_N_m) << " " << num(c.kn_N_m)
     << " " << num(c.kn_N_m) << " " << num(c.kn_N_m) << "\n"
     << "fix m2 all property/global kt peratomtypepair 2 " << num(c.ks_N_m) << " " << num(c.ks_N_m)
     << " " << num(c.ks_N_m) << " " << num(c.ks_N_m) << "\n"
     << "fix m3 all property/global gamman_abs peratomtypepair 2 " << num(b.dashpot_N_s_m) << " "
     << num(b.dashpot_N_s_m) << " " << num(b.dashpot_N_s_m) << " " << num(b.dashpot_N_s_m) << "\n"
     << "fix m4 all property/global gammat_abs peratomtypepair 2 " << num(b.shear_dashpot_N_s_m)
     << " " << num(b.shear_dashpot_N_s_m) << " " << num(b.shear_dashpot_N_s_m) << " "
     << num(b.shear_dashpot_N_s_m) << "\n"
     << "fix m5 all property/global coefficientFriction peratomtypepair 2 " << num(c.friction)
     << " " << num(c.wall_friction) << " " << num(c.wall_friction) << " " << num(c.wall_friction)
     << "\n\n"
     << "pair_style gran model hooke/stiffness tangential history absolute_damping on\n"
     << "pair_coeff * *\n"
     << "timestep " << num(b.time_step_s) << "\n"
     << "fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n";
  const char* walls[][2] = {{"zplane", "0.0"},
                            {"xplane", "0.0"},
                            {"xplane", nullptr},
                            {"yplane", "0.0"},
                            {"yplane", nullptr}};
  int k = 0;
  for (const auto& w : walls)
    in << "fix wall" << k++ << " all wall/gran model hooke/stiffness tangential history "
       << "primitive type 2 " << w[0] << " " << (w[1] ? std::string(w[1]) : num(b.side_m))
       << " absolute_damping on\n";
  in << "\ninclude templates.liggghts\n"
     << "region ins block 0 " << num(b.side_m) << " 0 " << num(b.side_m) << " 0 " << num(b.height_m)
     << " units box\n"
     << "fix ins all insert/pack seed " << seeds[T + 1]
     << " distributiontemplate pdd_rockclump vel constant 0. 0. 0. insert_every once "
     << "overlapcheck yes all_in yes orientation random maxattempt 2000 region ins "
     << "particles_in_region " << opt.pour_count << " ntry_mc 10000\n"
     << "fix ms all multisphere\n\n"
     << "compute rke all erotate/sphere\nthermo_style custom step atoms ke c_rke\n"
     << "thermo 1000\nthermo_modify lost ignore norm no\n"
     << "dump dmp all custom 5000 dump.pour id type x y z radius\n"
     << "run 1\nunfix ins\nrun ${nsteps}\n";
  files.push_back({"in.pour", in.str()});
  return files;
}

}  // namespace clumplib::detail
