// rockclump library export, run in the engines themselves: a small pour of clumps fitted to real
// scans in LIGGGHTS (serial), in LAMMPS under `mpirun -np 2` and in Yade (batch mode); their logs
// must show every template accepted and the mass and inertia they use equal to the library's.
// The engines are Debian packages (liggghts, lammps, openmpi-bin, yade), installed when missing.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "clumplib/centred_body.h"
#include "clumplib/library_io.h"
#include "support/real_scans.h"
#include "support/run.h"

namespace {

bool have(const std::string& cmd) {
  return std::system(("command -v " + cmd + " >/dev/null 2>&1").c_str()) == 0;
}

// Installs the Debian package when its command is missing (the suite runs as root in CI).
void ensure(const std::string& cmd, const std::string& packages) {
  if (have(cmd)) return;
  std::system(
      ("DEBIAN_FRONTEND=noninteractive apt-get install -y -q " + packages + " >/dev/null 2>&1")
          .c_str());
  ASSERT_TRUE(have(cmd)) << cmd << " is missing and apt-get install " << packages << " failed";
}

int sh(const std::string& dir, const std::string& cmd) {
  const int s = std::system(("cd '" + dir + "' && " + cmd + " >run.out 2>&1").c_str());
  return WIFEXITED(s) ? WEXITSTATUS(s) : 128;
}

// A library of three real scans, fitted with 10 spheres, shared by the tests here.
class ExportEngines : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testshapes::TempDir;
    const std::string S = testshapes::shared_dir() + "/scans/stonepacking3d-natural-stones/";
    const auto r = testshapes::run_rockclump(
        "library build '" + S + "stone_006.obj' '" + S + "stone_014.obj' '" + S +
        "stone_036.obj' --unit cm -n 10 -o '" + dir_->file("lib.json") + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    lib_ = new clumplib::Library(clumplib::read_library(dir_->file("lib.json")));
  }
  static void TearDownTestSuite() {
    delete lib_;
    delete dir_;
  }
  // Exports to DIR/name and returns that folder.
  static std::string export_to(const std::string& target, const std::string& mass_model,
                               const std::string& name) {
    const auto r = testshapes::run_rockclump(
        "library export '" + dir_->file("lib.json") + "' --to " + target + " -n 10 --mass-model " +
        mass_model + " --pour 30 -o '" + dir_->file(name) + "'");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return dir_->file(name);
  }
  static clumplib::CentredBody body(size_t k, clumplib::MassModelKind kind) {
    return clumplib::centred_body(lib_->templates[k].with_spheres(10)->clump, kind);
  }
  static testshapes::TempDir* dir_;
  static clumplib::Library* lib_;
};
testshapes::TempDir* ExportEngines::dir_ = nullptr;
clumplib::Library* ExportEngines::lib_ = nullptr;

std::vector<double> numbers(const std::string& line) {
  std::vector<double> v;
  const std::regex num("[-+]?[0-9]*\\.?[0-9]+(?:[eE][-+]?[0-9]+)?");
  for (auto it = std::sregex_iterator(line.begin(), line.end(), num); it != std::sregex_iterator();
       ++it)
    v.push_back(std::stod(it->str()));
  return v;
}

}  // namespace

TEST_F(ExportEngines, LiggghtsAcceptsEveryTemplateWithOurMassAndFullInertiaTensor) {
  ensure("liggghts", "liggghts");
  // The union model's tensor has products of inertia, which 3.8.0's own Monte Carlo gets wrong.
  const std::string d = export_to("liggghts", "union", "liggghts");
  ASSERT_EQ(sh(d, "liggghts -in in.pour -var nsteps 2000 -log log.pour"), 0)
      << testshapes::slurp(d + "/run.out");
  std::istringstream log(testshapes::slurp(d + "/log.pour"));
  std::string line;
  size_t k = 0;
  while (std::getline(log, line) && k < lib_->templates.size()) {
    if (line.find("   mass = ") != 0) continue;
    const auto b = body(k, clumplib::MassModelKind::union_);
    EXPECT_NEAR(numbers(line)[0], b.mass_kg, 1e-6 * b.mass_kg);  // the log prints 7 digits
    while (std::getline(log, line) && line.find("Inertia tensor:") == std::string::npos) {
    }
    const double scale = b.principal_moments_kgm2.maxCoeff();
    for (int row = 0; row < 3; ++row) {
      if (row) std::getline(log, line);
      const auto v = numbers(line);
      ASSERT_EQ(v.size(), 3u) << line;
      for (int col = 0; col < 3; ++col)
        EXPECT_NEAR(v[col], b.inertia_kgm2(row, col), 1e-6 * scale) << k << " " << row << col;
    }
    ++k;
  }
  EXPECT_EQ(k, lib_->templates.size()) << "templates reported in the log";
  EXPECT_NE(testshapes::slurp(d + "/run.out").find("inserted 30 particle templates"),
            std::string::npos);
}

TEST_F(ExportEngines, LammpsUnderMpiGivesEveryBodyTheMassAndPrincipalInertiaOfItsTemplate) {
  ensure("lmp", "lammps");
  ensure("mpirun", "openmpi-bin");
  const std::string d = export_to("lammps", "mesh", "lammps");
  ASSERT_EQ(sh(d,
               "mpirun --allow-run-as-root --oversubscribe -np 2 lmp -in in.pour -var nsteps "
               "2000 -var px 2 -log log.pour"),
            0)
      << testshapes::slurp(d + "/run.out");
  const std::string log = testshapes::slurp(d + "/log.pour");
  size_t read = 0;
  for (size_t at = log.find("Read molecule template"); at != std::string::npos;
       at = log.find("Read molecule template", at + 1))
    ++read;
  EXPECT_EQ(read, lib_->templates.size());
  EXPECT_NE(log.find("2 by 1 by 1 MPI processor grid"), std::string::npos);
  std::istringstream dump(testshapes::slurp(d + "/bodies.local"));
  std::string line;
  while (std::getline(dump, line) && line.find("ITEM: ENTRIES") != 0) {
  }
  std::map<size_t, int> seen;
  int bodies = 0;
  while (std::getline(dump, line)) {
    const auto v = numbers(line);  // id mass I1 I2 I3 (principal)
    ASSERT_EQ(v.size(), 5u) << line;
    ++bodies;
    std::vector<double> got{v[2], v[3], v[4]};
    std::sort(got.begin(), got.end());
    bool matched = false;
    for (size_t k = 0; k < lib_->templates.size() && !matched; ++k) {
      const auto b = body(k, clumplib::MassModelKind::mesh);
      if (std::abs(v[1] - b.mass_kg) > 1e-9 * b.mass_kg) continue;
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(got[i], b.principal_moments_kgm2[i], 1e-9 * b.principal_moments_kgm2[2]);
      matched = true;
      ++seen[k];
    }
    EXPECT_TRUE(matched) << "a body whose mass is no template's: " << line;
  }
  EXPECT_EQ(bodies, 30);
  EXPECT_EQ(seen.size(), lib_->templates.size()) << "every template poured";
}

TEST_F(ExportEngines, YadeBuildsEveryClumpWithOurMassCentreOfMassAndInertia) {
  ensure("yade", "yade");
  const std::string d = export_to("yade", "mesh", "yade");
  ASSERT_EQ(sh(d, "NSTEPS=500 yade -nx pour.py"), 0) << testshapes::slurp(d + "/run.out");
  EXPECT_NE(testshapes::slurp(d + "/run.out").find("rockclump pour: 30 clumps, 500 steps"),
            std::string::npos)
      << testshapes::slurp(d + "/run.out");
  const std::string py = testshapes::slurp(d + "/clumps.py");
  std::vector<double> axes_error;
  const std::regex axes("axes_error=([0-9.e+-]+)");
  for (auto it = std::sregex_iterator(py.begin(), py.end(), axes); it != std::sregex_iterator();
       ++it)
    axes_error.push_back(std::stod((*it)[1].str()));
  ASSERT_EQ(axes_error.size(), lib_->templates.size());
  std::istringstream out(testshapes::slurp(d + "/yade_templates.txt"));
  std::string line;
  std::getline(out, line);  // header
  size_t k = 0;
  for (; std::getline(out, line); ++k) {
    ASSERT_LT(k, lib_->templates.size());
    const auto b = body(k, clumplib::MassModelKind::mesh);
    std::istringstream l(line);
    std::string name;
    std::vector<double> v(10);
    l >> name;
    for (double& x : v) l >> x;
    EXPECT_EQ(name, lib_->templates[k].name);
    EXPECT_NEAR(v[0], b.mass_kg, 1e-9 * b.mass_kg);
    const double size = b.spheres[0].radius_m;
    EXPECT_LT(Eigen::Vector3d(v[1], v[2], v[3]).norm(), 1e-9 * size) << "centre of mass";
    Eigen::Matrix3d J;
    J << v[4], v[7], v[8], v[7], v[5], v[9], v[8], v[9], v[6];
    const double scale = b.principal_moments_kgm2.maxCoeff();
    // Exact where Yade's member sum could be given our principal axes, else within the
    // axes_error the export reports.
    EXPECT_LT((J - b.inertia_kgm2).cwiseAbs().maxCoeff(), (1e-9 + 2 * axes_error[k]) * scale)
        << name;
  }
  EXPECT_EQ(k, lib_->templates.size());
}

TEST(ExportCli, AnUnknownTargetOrAMissingSphereCountIsAClearError) {
  testshapes::TempDir d;
  const std::string rock = std::string(ROCKCLUMP_SOURCE_DIR) + "/scans/default/rock_01_equant.stl";
  ASSERT_EQ(
      testshapes::run_rockclump("library build '" + rock + "' -n 3 -o '" + d.file("lib.json") + "'")
          .exit_code,
      0);
  auto r = testshapes::run_rockclump("library export '" + d.file("lib.json") +
                                     "' --to abaqus -o '" + d.file("x") + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: --to: unknown export target 'abaqus'"), std::string::npos) << r.err;
  r = testshapes::run_rockclump("library export '" + d.file("lib.json") +
                                "' --to lammps -n 10 -o '" + d.file("x") + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("template rock_01_equant: no clump with 10 spheres (it has 3)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("x")));
}
