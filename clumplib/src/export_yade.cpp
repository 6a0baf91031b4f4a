// Yade 2023: a Python module (clumps.py) with every template and add_clump(). Yade computes a
// clump's mass, centre of mass and principal axes itself from its member spheres (each at its
// material's density, overlaps counted twice), and its members' layout cannot be changed
// afterwards. So each member sphere gets its own density, rho_i = m_i / V_i, with per-sphere
// masses m_i that sum to our mass and put Yade's sum at our centre of mass with our principal
// axes (point_masses with principal_axes); add_clump then sets the exact mass and our principal
// moments of inertia (our tensor projected on Yade's axes). Where no positive masses give our
// axes, only the centre of mass is matched and the template's axes_error says how far Yade's
// axes are from ours.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "clumplib/point_masses.h"
#include "export_common.h"

namespace clumplib::detail {

namespace {

std::string vec(const Eigen::Vector3d& v) {
  return "(" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + ")";
}

}  // namespace

std::vector<ExportedFile> export_yade(const Library& lib, const ExportOptions& opt,
                                      const std::vector<ExportTemplate>& ts) {
  const ExampleBox b = example_box(ts, opt);
  const DeckContact& c = opt.contact;
  double rmean = 0;
  size_t count = 0;
  for (const auto& t : ts)
    for (const Sphere& s : t.body.spheres) rmean += s.radius_m, ++count;
  rmean /= count;
  std::ostringstream py;
  py << header_comment(lib, opt, ts, "# ")
     << "# usage, inside a Yade script: exec(open('clumps.py').read()); then\n"
     << "#   add_clump(i, position, orientation, material) -> clump id, with i drawn from "
        "WEIGHTS.\n"
     << "# position places the centre of mass; spheres_m are about it, in the body frame.\n"
     << "TEMPLATES = [\n";
  for (const auto& t : ts) {
    // Our principal axes if positive masses can give them; else only the centre of mass, and
    // Yade's axes (from its member sum) differ from ours by axes_error (the largest product
    // of our inertia in Yade's axes, relative to the largest moment).
    std::vector<double> m;
    double axes_error = 0;
    try {
      m = point_masses(t.body.spheres, t.body.mass_kg, Eigen::Vector3d::Zero(),
                       &t.body.principal_axes);
    } catch (const std::invalid_argument&) {
      m = centred_point_masses(t);
      Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
      for (size_t i = 0; i < m.size(); ++i) {
        const Sphere& s = t.body.spheres[i];
        const Eigen::Vector3d& d = s.centre_m;
        sum += m[i] *
               ((d.squaredNorm() + 0.4 * s.radius_m * s.radius_m) * Eigen::Matrix3d::Identity() -
                d * d.transpose());
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ys(sum);
      const Eigen::Matrix3d J =
          ys.eigenvectors().transpose() * t.body.inertia_kgm2 * ys.eigenvectors();
      axes_error = std::max({std::abs(J(0, 1)), std::abs(J(0, 2)), std::abs(J(1, 2))}) /
                   t.body.principal_moments_kgm2.maxCoeff();
    }
    const size_t n = t.body.spheres.size();
    const Eigen::Matrix3d& I = t.body.inertia_kgm2;
    py << "  dict(name='" << t.source->name << "', shape_class='" << t.source->shape_class
       << "', mass_kg=" << num(t.body.mass_kg) << ",\n       inertia_kgm2=(" << vec(I.row(0))
       << ", " << vec(I.row(1)) << ", " << vec(I.row(2)) << "),\n       spheres_m=(";
    for (size_t i = 0; i < n; ++i) {
      const Sphere& s = t.body.spheres[i];
      py << (i ? ", " : "") << "(" << num(s.centre_m.x()) << ", " << num(s.centre_m.y()) << ", "
         << num(s.centre_m.z()) << ", " << num(s.radius_m) << ")";
    }
    py << ",),\n       sphere_density_kg_m3=(";
    for (size_t i = 0; i < n; ++i)
      py << (i ? ", " : "")
         << num(m[i] / (4.0 / 3.0 * M_PI * std::pow(t.body.spheres[i].radius_m, 3)));
    py << ",), axes_error=" << num(axes_error) << "),\n";
  }
  py << "]\nWEIGHTS = (";
  for (size_t i = 0; i < ts.size(); ++i) py << (i ? ", " : "") << num(1.0 / ts.size());
  py << ",)\n\n"
     << "_MATERIALS = {}\n\n"
     << "def _material(density, young, poisson, friction_angle):\n"
     << "    key = (density, young, poisson, friction_angle)\n"
     << "    mid = _MATERIALS.get(key)\n"
     << "    if mid is None or mid >= len(O.materials) or O.materials[mid].density != density:\n"
     << "        mid = O.materials.append(FrictMat(density=density, young=young, "
        "poisson=poisson, frictionAngle=friction_angle))\n"
     << "        _MATERIALS[key] = mid\n"
     << "    return mid\n\n"
     << "def add_clump(i, position, orientation=None, young=" << num(c.kn_N_m / rmean)
     << ", poisson=" << num(c.ks_N_m / c.kn_N_m)
     << ", friction_angle=" << num(std::atan(c.friction)) << "):\n"
     << "    \"\"\"Adds template i as a clump with its centre of mass at position (m) and the "
        "given orientation; returns the clump's id. young, poisson and friction_angle are "
        "those of Yade's FrictMat.\"\"\"\n"
     << "    from yade import utils\n"
     << "    t = TEMPLATES[i]\n"
     << "    ori = orientation if orientation is not None else Quaternion((1, 0, 0), 0)\n"
     << "    members = [utils.sphere(Vector3(*position) + ori * Vector3(x, y, z), r, "
        "material=_material(rho, young, poisson, friction_angle))\n"
     << "               for (x, y, z, r), rho in zip(t['spheres_m'], t['sphere_density_kg_m3'])]\n"
     << "    clump_id, _ = O.bodies.appendClumped(members, discretization=0)\n"
     << "    c = O.bodies[clump_id]\n"
     << "    c.state.mass = t['mass_kg']\n"
     << "    Q = ori.toRotationMatrix()\n"
     << "    I = Q * Matrix3(*[v for row in t['inertia_kgm2'] for v in row]) * Q.transpose()\n"
     << "    E = c.state.ori.toRotationMatrix()\n"
     << "    c.state.inertia = Vector3(*[E.col(k).dot(I * E.col(k)) for k in range(3)])\n"
     << "    return clump_id\n";

  std::ostringstream pour;
  pour << header_comment(lib, opt, ts, "# ")
       << "# Example: pour the clumps into a box in Yade.  usage: cd THIS_FOLDER && yade -nx "
          "pour.py\n"
       << "# First writes yade_templates.txt: each template's mass, centre of mass and inertia\n"
       << "# tensor as Yade computed them, for checking against the library.\n"
       << "# Contact: Yade's linear law (FrictMat, CundallStrack): kn = young * r for equal\n"
       << "# spheres, so young is set for the mean sphere radius; that law has no viscous\n"
       << "# dashpot, so Yade's local damping stands in for the damping ratio.\n"
       << "import math, os, random\n"
       << "exec(open('clumps.py').read())\n\n"
       << "with open('yade_templates.txt', 'w') as out:\n"
       << "    out.write('# name mass_kg x_m y_m z_m Ixx Iyy Izz Ixy Ixz Iyz (kg m2)\\n')\n"
       << "    for i, t in enumerate(TEMPLATES):\n"
       << "        O.reset()\n"
       << "        c = O.bodies[add_clump(i, (0, 0, 0))]\n"
       << "        R = c.state.ori.toRotationMatrix()\n"
       << "        J = [[sum(R[a][k] * c.state.inertia[k] * R[b][k] for k in range(3)) for b in "
          "range(3)] for a in range(3)]\n"
       << "        p = c.state.pos\n"
       << "        out.write('%s %.12g %.12g %.12g %.12g %.12g %.12g %.12g %.12g %.12g %.12g\\n' % "
          "(t['name'], c.state.mass, p[0], p[1], p[2], J[0][0], J[1][1], J[2][2], J[0][1], "
          "J[0][2], J[1][2]))\n\n"
       << "O.reset()\n"
       << "steel = O.materials.append(FrictMat(young=" << num(c.kn_N_m / rmean)
       << ", poisson=" << num(c.ks_N_m / c.kn_N_m)
       << ", frictionAngle=" << num(std::atan(c.wall_friction)) << ", density=7850))\n"
       << "L = " << num(b.side_m) << "\n"
       << "O.bodies.append([utils.wall(0, axis=2, material=steel), utils.wall(0, axis=0, "
          "material=steel), utils.wall(L, axis=0, material=steel), utils.wall(0, axis=1, "
          "material=steel), utils.wall(L, axis=1, material=steel)])\n"
       << "rng = random.Random(2014)\n"
       << "R = max(max(math.sqrt(x * x + y * y + z * z) + r for x, y, z, r in t['spheres_m']) for "
          "t in TEMPLATES)\n"
       << "n_side = max(1, int(L / (2 * R)))\n"
       << "for k in range(" << opt.pour_count << "):\n"
       << "    i = rng.choices(range(len(TEMPLATES)), WEIGHTS)[0]\n"
       << "    ix, iy, iz = k % n_side, (k // n_side) % n_side, k // (n_side * n_side)\n"
       << "    pos = (R + 2 * R * ix, R + 2 * R * iy, R + 2 * R * iz)\n"
       << "    axis = Vector3(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1))\n"
       << "    add_clump(i, pos, Quaternion(axis / axis.norm(), rng.uniform(0, 2 * math.pi)))\n\n"
       << "O.engines = [\n"
       << "    ForceResetter(),\n"
       << "    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),\n"
       << "    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],\n"
       << "                    [Ip2_FrictMat_FrictMat_FrictPhys()],\n"
       << "                    [Law2_ScGeom_FrictPhys_CundallStrack()]),\n"
       << "    NewtonIntegrator(damping=0.2, gravity=(0, 0, -9.81)),\n"
       << "]\n"
       << "O.dt = " << num(b.time_step_s) << "\n"
       << "nsteps = int(os.environ.get('NSTEPS', " << static_cast<long>(0.5 / b.time_step_s)
       << "))\n"
       << "O.run(nsteps, True)\n"
       << "print('rockclump pour: %d clumps, %d steps, %.3f s simulated' % (len([b for b in "
          "O.bodies if b.isClump]), O.iter, O.time))\n";
  return {{"clumps.py", py.str()}, {"pour.py", pour.str()}};
}

}  // namespace clumplib::detail
