// PFC3D (6.0 and later command syntax): `clump template create` with the pebbles and the
// inertial attributes given explicitly. PFC templates have unit density, so the volume is
// mass / density and the inertia tensor is divided by the density; the pebbles are about the
// centre of mass (`position 0 0 0`). Not run here: PFC3D is proprietary.
#include <sstream>

#include "export_common.h"

namespace clumplib::detail {

std::vector<ExportedFile> export_pfc3d(const Library& lib, const ExportOptions& opt,
                                       const std::vector<ExportTemplate>& ts) {
  const double rho = lib.particle_density_kg_m3;
  std::ostringstream o;
  o << header_comment(lib, opt, ts, "; ")
    << "; usage: program call 'clumps.p3dat' (defines one clump template per rock)\n";
  for (const auto& t : ts) {
    const Eigen::Matrix3d I = t.body.inertia_kgm2 / rho;
    o << "; " << t.source->name << ": " << t.source->shape_class << ", mass " << num(t.body.mass_kg)
      << " kg at density " << num(rho) << "\n"
      << "clump template create name '" << t.id << "' ...\n"
      << "    pebbles " << t.body.spheres.size() << " ...\n";
    for (const Sphere& s : t.body.spheres)
      o << "        " << num(s.radius_m) << " " << num(s.centre_m.x()) << " " << num(s.centre_m.y())
        << " " << num(s.centre_m.z()) << " ...\n";
    o << "    volume " << num(t.volume_m3) << " ...\n"
      << "    inertia " << num(I(0, 0)) << " " << num(I(1, 1)) << " " << num(I(2, 2)) << " "
      << num(I(0, 1)) << " " << num(I(0, 2)) << " " << num(I(1, 2)) << " ...\n"
      << "    position 0 0 0\n";
  }
  const ExampleBox b = example_box(ts, opt);
  const DeckContact& c = opt.contact;
  std::ostringstream p;
  p << header_comment(lib, opt, ts, "; ")
    << "; Example: replicate the templates on a grid with random orientations and let them\n"
    << "; settle in a box. usage: program call 'pour.p3dat'\n"
    << "model new\nmodel large-strain on\n"
    << "model domain extent " << num(-0.1 * b.side_m) << " " << num(1.1 * b.side_m) << " "
    << num(-0.1 * b.side_m) << " " << num(1.1 * b.side_m) << " " << num(-0.1 * b.side_m) << " "
    << num(1.2 * b.height_m) << "\n"
    << "model random 2014\n"
    << "program call 'clumps.p3dat'\n"
    << "wall generate box 0 " << num(b.side_m) << " 0 " << num(b.side_m) << " 0 " << num(b.height_m)
    << "\n"
    << "contact cmat default model linear property kn " << num(c.kn_N_m) << " ks " << num(c.ks_N_m)
    << " fric " << num(c.friction) << " dp_nratio " << num(c.damping_ratio) << " dp_sratio "
    << num(c.damping_ratio) << "\n"
    << "contact cmat default type pebble-facet model linear property kn " << num(c.kn_N_m) << " ks "
    << num(c.ks_N_m) << " fric " << num(c.wall_friction) << " dp_nratio " << num(c.damping_ratio)
    << " dp_sratio " << num(c.damping_ratio) << "\n";
  double R = 0;
  for (const auto& t : ts) R = std::max(R, t.bounding_radius_m);
  const int n_side = std::max(1, static_cast<int>(b.side_m / (2 * R)));
  for (int k = 0; k < opt.pour_count; ++k) {
    const auto& t = ts[k % ts.size()];
    const int ix = k % n_side, iy = (k / n_side) % n_side, iz = k / (n_side * n_side);
    p << "clump replicate name '" << t.id << "' position " << num(R + 2 * R * ix) << " "
      << num(R + 2 * R * iy) << " " << num(R + 2 * R * iz) << " euler " << (37 * k) % 360 << " "
      << (71 * k) % 180 << " " << (113 * k) % 360 << "\n";
  }
  p << "clump attribute density " << num(rho) << "\n"
    << "model gravity 0 0 -9.81\n"
    << "model cycle 100000\n";
  return {{"clumps.p3dat", o.str()}, {"pour.p3dat", p.str()}};
}

}  // namespace clumplib::detail
