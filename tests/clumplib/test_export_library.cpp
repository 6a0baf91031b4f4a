// export_library: every engine's files carry our mass, centre of mass and inertia exactly, in
// the engine's own conventions, and each template is drawn with the same count probability.
#include "clumplib/export_library.h"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <sstream>

namespace {

using clumplib::ExportTarget;

// Two hand-made templates whose union-model inertia has products of inertia, so a swapped
// tensor component shows.
clumplib::Library two_templates() {
  clumplib::Library L;
  L.particle_density_kg_m3 = 2610;
  for (int k = 0; k < 2; ++k) {
    clumplib::Template t;
    t.name = k ? "rock-b" : "rock a";
    t.shape_class = k ? "long" : "equant";
    clumplib::TemplateClump tc;
    tc.spheres = 4;
    const double s = 0.01 * (1 + k);
    for (const Eigen::Vector3d& c : {Eigen::Vector3d(-s, 0, 0), Eigen::Vector3d(s, 0.2 * s, 0),
                                     Eigen::Vector3d(0, s, 0.3 * s), Eigen::Vector3d(0, -s, s)}) {
      clumplib::Sphere sp;
      sp.centre_m = c;
      sp.radius_m = 0.8 * s;
      tc.clump.spheres.push_back(sp);
    }
    for (auto kind : clumplib::kMassModelKinds) {
      auto& m = tc.clump.mass_models[static_cast<int>(kind)];
      m.mass_kg = 0.02 * (1 + k) * (kind == clumplib::MassModelKind::uncorrected ? 1.3 : 1.0);
      m.centre_of_mass_m = Eigen::Vector3d(0.1, 0.2, 0.15) * s;
      m.inertia_kgm2 << 3, 0.2, -0.1, 0.2, 4, 0.3, -0.1, 0.3, 5;
      m.inertia_kgm2 *= 1e-6 * (1 + k) * (1 + k);
    }
    t.clumps.push_back(tc);
    L.templates.push_back(t);
  }
  L.classes = clumplib::class_statistics(L.templates);
  return L;
}

const clumplib::ExportedFile& file(const std::vector<clumplib::ExportedFile>& fs,
                                   const std::string& name) {
  for (const auto& f : fs)
    if (f.name == name) return f;
  throw std::runtime_error("no file " + name);
}

std::vector<double> numbers_after(const std::string& text, const std::string& key, int n) {
  const size_t at = text.find(key);
  if (at == std::string::npos) throw std::runtime_error("no " + key);
  std::istringstream in(text.substr(at + key.size()));
  std::vector<double> v(n);
  for (double& x : v) in >> x;
  return v;
}

clumplib::MassModel union_model(const clumplib::Library& L, int k) {
  return L.templates[k].clumps[0].clump.mass(clumplib::MassModelKind::union_);
}

clumplib::ExportOptions union_options() {
  clumplib::ExportOptions o;
  o.spheres = 4;
  o.mass_model = clumplib::MassModelKind::union_;
  o.pour_count = 10;
  return o;
}

}  // namespace

TEST(ExportLibrary, EveryTargetWritesFiniteNumbersAndAnExampleThatUsesEveryTemplate) {
  const auto L = two_templates();
  for (ExportTarget t : {ExportTarget::liggghts, ExportTarget::lammps, ExportTarget::yade,
                         ExportTarget::pfc3d, ExportTarget::vtk}) {
    const auto files = clumplib::export_library(L, t, union_options());
    ASSERT_FALSE(files.empty()) << clumplib::export_target_name(t);
    std::string all;
    for (const auto& f : files) {
      EXPECT_FALSE(f.bytes.empty()) << f.name;
      all += f.bytes;
    }
    EXPECT_FALSE(std::regex_search(all, std::regex("\\b(nan|inf)\\b", std::regex::icase)))
        << clumplib::export_target_name(t);
    for (const std::string id : {"rock_a", "rock_b"}) {
      const std::string name = id == std::string("rock_a") ? "rock a" : "rock-b";
      EXPECT_TRUE(all.find(id) != std::string::npos || all.find(name) != std::string::npos)
          << clumplib::export_target_name(t) << " " << id;
    }
  }
}

TEST(ExportLibrary, LiggghtsTemplatesCarryTheMassAndFullInertiaTensorAndMassFractionWeights) {
  const auto L = two_templates();
  const auto files = clumplib::export_library(L, ExportTarget::liggghts, union_options());
  const std::string& inc = file(files, "templates.liggghts").bytes;
  double msum = 0;
  for (int k = 0; k < 2; ++k) msum += union_model(L, k).mass_kg;
  for (int k = 0; k < 2; ++k) {
    const auto m = union_model(L, k);
    const std::string fix = "fix pts_" + std::to_string(k + 1) + " ";
    const std::string line =
        inc.substr(inc.find(fix), inc.find('\n', inc.find(fix)) - inc.find(fix));
    EXPECT_NE(line.find("use_density"), std::string::npos);
    EXPECT_DOUBLE_EQ(numbers_after(line, " mass ", 1)[0], m.mass_kg);
    const auto I = numbers_after(line, "inertia_tensor ", 6);  // Ixx Ixy Ixz Iyy Iyz Izz
    const Eigen::Matrix3d& J = m.inertia_kgm2;
    EXPECT_DOUBLE_EQ(I[0], J(0, 0));
    EXPECT_DOUBLE_EQ(I[1], J(0, 1));
    EXPECT_DOUBLE_EQ(I[2], J(0, 2));
    EXPECT_DOUBLE_EQ(I[3], J(1, 1));
    EXPECT_DOUBLE_EQ(I[4], J(1, 2));
    EXPECT_DOUBLE_EQ(I[5], J(2, 2));
    // The spheres are about the model's centre of mass.
    std::istringstream sph(
        file(files, k ? "clump_rock_b.multisphere" : "clump_rock_a.multisphere").bytes);
    double x, y, z, r;
    sph >> x >> y >> z >> r;
    const auto& c0 = L.templates[k].clumps[0].clump.spheres[0];
    EXPECT_NEAR(x, c0.centre_m.x() - m.centre_of_mass_m.x(), 1e-15);
    EXPECT_DOUBLE_EQ(r, c0.radius_m);
    // Weights are mass fractions, so each template is inserted with count probability 1/2.
    const auto w = numbers_after(inc, "pts_" + std::to_string(k + 1) + " ", 1)[0];
    (void)w;
  }
  const auto dist = numbers_after(inc, "particledistribution/discrete ", 2);
  EXPECT_EQ(dist[1], 2);
  const size_t at = inc.find("particledistribution/discrete");
  const auto w1 = numbers_after(inc.substr(at), " pts_1 ", 1)[0];
  const auto w2 = numbers_after(inc.substr(at), " pts_2 ", 1)[0];
  EXPECT_NEAR(w1, union_model(L, 0).mass_kg / msum, 1e-15);
  EXPECT_NEAR(w1 + w2, 1, 1e-15);
}

TEST(ExportLibrary, LammpsMoleculeHeaderUsesLammpsTensorOrderAndAtomMassesMatchTheBody) {
  const auto L = two_templates();
  const auto files = clumplib::export_library(L, ExportTarget::lammps, union_options());
  for (int k = 0; k < 2; ++k) {
    const auto m = union_model(L, k);
    const std::string& mol = file(files, k ? "clump_rock_b.mol" : "clump_rock_a.mol").bytes;
    std::istringstream in(mol);
    std::string line;
    std::getline(in, line);  // LAMMPS skips the first line
    double mass = 0;
    std::vector<double> it(6);
    int atoms = 0;
    while (std::getline(in, line) && line != "Coords") {
      std::istringstream l(line);
      if (line.find(" atoms") != std::string::npos) l >> atoms;
      if (line.find(" mass") != std::string::npos) l >> mass;
      if (line.find(" inertia") != std::string::npos)
        for (double& x : it) l >> x;
    }
    EXPECT_EQ(atoms, 4);
    EXPECT_DOUBLE_EQ(mass, m.mass_kg);
    // LAMMPS molecule.cpp: tensor[1][2] = itensor[3], [0][2] = [4], [0][1] = [5].
    const Eigen::Matrix3d& J = m.inertia_kgm2;
    EXPECT_DOUBLE_EQ(it[0], J(0, 0));
    EXPECT_DOUBLE_EQ(it[1], J(1, 1));
    EXPECT_DOUBLE_EQ(it[2], J(2, 2));
    EXPECT_DOUBLE_EQ(it[3], J(1, 2));
    EXPECT_DOUBLE_EQ(it[4], J(0, 2));
    EXPECT_DOUBLE_EQ(it[5], J(0, 1));
    // Per-atom masses: positive, summing to the mass, first moment zero about the com (0 0 0).
    std::vector<Eigen::Vector3d> x(4);
    for (int i = 0; i < 4; ++i) {
      int id;
      in >> id >> x[i].x() >> x[i].y() >> x[i].z();
    }
    const size_t mp = mol.find("Masses");
    std::istringstream ms(mol.substr(mp + 6));
    double sum = 0;
    Eigen::Vector3d first = Eigen::Vector3d::Zero();
    for (int i = 0; i < 4; ++i) {
      int id;
      double mi;
      ms >> id >> mi;
      EXPECT_GT(mi, 0);
      sum += mi;
      first += mi * x[i];
    }
    EXPECT_NEAR(sum, m.mass_kg, 1e-14);
    EXPECT_LT(first.norm(), 1e-12 * m.mass_kg);
  }
  const std::string& inc = file(files, "clumps.lammps").bytes;
  EXPECT_NE(inc.find("variable molfrac string \"0.5 0.5\""), std::string::npos) << inc;
  const std::string& deck = file(files, "in.pour").bytes;
  EXPECT_NE(deck.find("neigh_modify delay 0 exclude molecule/intra all"), std::string::npos);
  EXPECT_NE(deck.find("reinit no"), std::string::npos);  // else LAMMPS recomputes the inertia
}

TEST(ExportLibrary, YadeSphereDensitiesGiveTheBodysMass) {
  const auto L = two_templates();
  const auto files = clumplib::export_library(L, ExportTarget::yade, union_options());
  const std::string& py = file(files, "clumps.py").bytes;
  for (int k = 0; k < 2; ++k) {
    const size_t at = py.find(k ? "name='rock-b'" : "name='rock a'");
    ASSERT_NE(at, std::string::npos);
    std::string rest = py.substr(at);
    std::string sph = rest.substr(rest.find("spheres_m=((") + 12);
    std::string den = rest.substr(rest.find("sphere_density_kg_m3=(") + 22);
    std::replace(sph.begin(), sph.end(), ',', ' ');
    std::replace(sph.begin(), sph.end(), '(', ' ');
    std::replace(sph.begin(), sph.end(), ')', ' ');
    std::replace(den.begin(), den.end(), ',', ' ');
    std::istringstream s(sph), d(den);
    double mass = 0;
    for (int i = 0; i < 4; ++i) {
      double x, y, z, r, rho;
      s >> x >> y >> z >> r;
      d >> rho;
      mass += rho * 4.0 / 3.0 * M_PI * r * r * r;
    }
    EXPECT_NEAR(mass, union_model(L, k).mass_kg, 1e-12 * mass);
  }
}

TEST(ExportLibrary, Pfc3dTemplatesHaveUnitDensityVolumeAndInertia) {
  const auto L = two_templates();
  const auto files = clumplib::export_library(L, ExportTarget::pfc3d, union_options());
  const std::string& p = file(files, "clumps.p3dat").bytes;
  const auto m = union_model(L, 0);
  EXPECT_DOUBLE_EQ(numbers_after(p, "volume ", 1)[0], m.mass_kg / 2610);
  const auto I = numbers_after(p, "inertia ", 6);  // I11 I22 I33 I12 I13 I23
  EXPECT_DOUBLE_EQ(I[0], m.inertia_kgm2(0, 0) / 2610);
  EXPECT_DOUBLE_EQ(I[3], m.inertia_kgm2(0, 1) / 2610);
  EXPECT_DOUBLE_EQ(I[5], m.inertia_kgm2(1, 2) / 2610);
}

TEST(ExportLibrary, VtkHasSpheresAndTheSourceMeshInTheBodyFrame) {
  auto L = two_templates();
  auto& c = L.templates[0].clumps[0].clump;
  c.rotation = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  c.translation_m = {1, 2, 3};
  auto opt = union_options();
  clumplib::SourceMesh mesh;  // a triangle given in the scan frame
  for (const Eigen::Vector3d& b :
       {Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d(0, 0.01, 0), Eigen::Vector3d(0, 0, 0.01)})
    mesh.vertices_m.push_back(c.rotation * b + c.translation_m);
  mesh.triangles.push_back({0, 1, 2});
  opt.meshes["rock a"] = mesh;
  const auto files = clumplib::export_library(L, ExportTarget::vtk, opt);
  const std::string& m = file(files, "rock_a_mesh.vtp").bytes;
  EXPECT_NE(m.find("NumberOfPoints=\"3\""), std::string::npos);
  EXPECT_NE(m.find("NumberOfPolys=\"1\""), std::string::npos);
  // Back in the body frame: the first vertex is (0.01, 0, 0).
  const auto v = numbers_after(m, "format=\"ascii\">\n", 3);
  EXPECT_NEAR(v[0], 0.01, 1e-15);
  EXPECT_NEAR(v[1], 0, 1e-15);
  EXPECT_NEAR(v[2], 0, 1e-15);
  EXPECT_NE(file(files, "rock_a_spheres.vtp").bytes.find("NumberOfPoints=\"4\""),
            std::string::npos);
  EXPECT_NE(file(files, "library.vtm").bytes.find("rock_a_mesh.vtp"), std::string::npos);
  EXPECT_THROW(file(files, "rock_b_mesh.vtp"), std::runtime_error);  // no mesh given
}

TEST(ExportLibrary, AMissingSphereCountNamesTheTemplate) {
  const auto L = two_templates();
  auto opt = union_options();
  opt.spheres = 7;
  try {
    clumplib::export_library(L, ExportTarget::lammps, opt);
    FAIL();
  } catch (const clumplib::ExportError& e) {
    EXPECT_NE(std::string(e.what()).find("template rock a: no clump with 7 spheres (it has 4)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(clumplib::parse_export_target("abaqus"), std::invalid_argument);
  // An example pour of more than a million clumps is refused: PFC3D's names each clump on a line,
  // and a pour of 1e9 ran until it was stopped.
  opt.spheres = 4;
  opt.pour_count = clumplib::kMaxExamplePour + 1;
  EXPECT_THROW(clumplib::export_library(L, ExportTarget::pfc3d, opt), clumplib::ExportError);
}

namespace {

// One template of one or two spheres whose mass model's centre of mass is `offset_m` off the
// centres (the body frame has its origin at the centre of mass).
clumplib::Library few_spheres(int n, const Eigen::Vector3d& offset_m) {
  clumplib::Library L;
  L.particle_density_kg_m3 = 2610;
  clumplib::Template t;
  t.name = "pebble";
  t.shape_class = "equant";
  clumplib::TemplateClump tc;
  tc.spheres = n;
  for (int i = 0; i < n; ++i) {
    clumplib::Sphere sp;
    sp.centre_m = Eigen::Vector3d(n == 1 ? 0.0 : (i ? 0.004 : -0.003), 0, 0);
    sp.radius_m = 0.011;
    tc.clump.spheres.push_back(sp);
  }
  for (auto kind : clumplib::kMassModelKinds) {
    auto& m = tc.clump.mass_models[static_cast<int>(kind)];
    m.mass_kg = 0.0145;
    m.centre_of_mass_m = offset_m;
    m.inertia_kgm2 = 0.4 * m.mass_kg * 0.011 * 0.011 * Eigen::Matrix3d::Identity();
  }
  t.clumps.push_back(tc);
  L.templates.push_back(t);
  L.classes = clumplib::class_statistics(L.templates);
  return L;
}

// The per-atom masses of the one molecule file: their sum and first moment about the header's
// centre of mass (0 0 0).
std::pair<double, Eigen::Vector3d> atom_sums(const std::string& mol) {
  std::istringstream in(mol.substr(mol.find("Coords\n\n") + 8));
  std::vector<Eigen::Vector3d> x;
  std::string line;
  while (std::getline(in, line) && !line.empty()) {
    std::istringstream l(line);
    int id;
    Eigen::Vector3d c;
    l >> id >> c.x() >> c.y() >> c.z();
    x.push_back(c);
  }
  std::istringstream ms(mol.substr(mol.find("Masses") + 6));
  double sum = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  for (const auto& c : x) {
    int id;
    double mi;
    ms >> id >> mi;
    EXPECT_GT(mi, 0);
    sum += mi, first += mi * c;
  }
  return {sum, first};
}

}  // namespace

// A union's centre of mass, measured on a voxel grid, lies a hair off a lone sphere's centre
// (0.6 um off one of 11 mm in a fit of rock_01) or off the line of two: no positive masses put
// the atoms' centre there, and the export was refused. Within a thousandth of the clump's size
// it now takes the hull's nearest point (the engines get the exact centre, mass and inertia in
// their headers; only gravity's point of action moves). A mesh centre of mass 2 % of the radius
// off a lone sphere is still refused, with the distance. LIGGGHTS and LAMMPS take no one-sphere
// clumps (LIGGGHTS stops on the template, LAMMPS 2022's fix pour crashed on it).
TEST(ExportLibrary, ACentreOfMassAHairOutsideTheSphereCentresStillExportsAndAFarOneIsRefused) {
  clumplib::ExportOptions o;
  o.mass_model = clumplib::MassModelKind::union_;
  o.pour_count = 5;
  // One sphere: 0.7 um off its centre (Yade only); two: 0.2 mm along their line and 0.67 um off.
  o.spheres = 1;
  EXPECT_NO_THROW(clumplib::export_library(few_spheres(1, Eigen::Vector3d(6e-7, -3e-7, 2e-7)),
                                           ExportTarget::yade, o));
  o.spheres = 2;
  const auto L = few_spheres(2, Eigen::Vector3d(0.0002, 6e-7, -3e-7));
  for (ExportTarget to : {ExportTarget::lammps, ExportTarget::yade, ExportTarget::liggghts})
    EXPECT_NO_THROW(clumplib::export_library(L, to, o));
  const auto files = clumplib::export_library(L, ExportTarget::lammps, o);
  const auto [sum, first] = atom_sums(file(files, "clump_pebble.mol").bytes);
  EXPECT_NEAR(sum, 0.0145, 1e-15);
  // The atoms' centre: within 1e-3 of the bounding radius (about 15 mm) of the true one, and
  // not at it (it is the hull's point).
  EXPECT_LT((first / sum).norm(), 1e-3 * 0.011);
  EXPECT_GT((first / sum).norm(), 5e-7);

  o.spheres = 1;
  o.mass_model = clumplib::MassModelKind::mesh;
  try {
    clumplib::export_library(few_spheres(1, Eigen::Vector3d(0.0002, 0, 0)), ExportTarget::yade, o);
    FAIL();
  } catch (const clumplib::ExportError& e) {
    EXPECT_NE(std::string(e.what()).find("it is 0.2 mm outside them"), std::string::npos)
        << e.what();
  }
  for (ExportTarget to : {ExportTarget::lammps, ExportTarget::liggghts}) {
    try {
      clumplib::export_library(few_spheres(1, Eigen::Vector3d::Zero()), to, o);
      FAIL();
    } catch (const clumplib::ExportError& e) {
      EXPECT_NE(std::string(e.what()).find("export N of 2 or more"), std::string::npos) << e.what();
    }
  }
}
