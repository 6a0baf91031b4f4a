#include "shapefit/clump_mass_models.h"

#include <gtest/gtest.h>

#include "meshio/mass_properties.h"
#include "shapefit/clump_metrics.h"
#include "shapefit/union_mesh.h"

namespace {

// Two spheres of radius r, centres at x = -d/2 and +d/2. The union's cross-section at x is a disc
// of radius rho(x) = max over the two spheres of sqrt(r^2 - (x -+ d/2)^2); integrate by Simpson:
// V = int pi rho^2, I_xx = int pi rho^4 / 2, I_yy = int (pi rho^2 x^2 + pi rho^4 / 4).
struct Slices {
  double V = 0, Ixx = 0, Iyy = 0;
};
Slices union_by_slices(double r, double d) {
  Slices s;
  const int n = 200000;
  const double a = -d / 2 - r, b = d / 2 + r, h = (b - a) / n;
  for (int i = 0; i <= n; ++i) {
    const double x = a + i * h;
    const double q1 = r * r - (x + d / 2) * (x + d / 2), q2 = r * r - (x - d / 2) * (x - d / 2);
    const double rho2 = std::max({0.0, q1, q2});
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    s.V += w * M_PI * rho2;
    s.Ixx += w * M_PI * rho2 * rho2 / 2;
    s.Iyy += w * (M_PI * rho2 * x * x + M_PI * rho2 * rho2 / 4);
  }
  s.V *= h / 3;
  s.Ixx *= h / 3;
  s.Iyy *= h / 3;
  return s;
}

}  // namespace

TEST(ClumpMassModels, TwoSphereClumpMatchesHandComputedValuesForAllThreeModels) {
  const double r = 0.01, d = 0.01, rho = 2610;
  const std::vector<clumplib::Sphere> sp = {{Eigen::Vector3d(-d / 2, 0, 0), r},
                                            {Eigen::Vector3d(d / 2, 0, 0), r}};
  const meshio::Mesh mesh = shapefit::union_mesh(sp, r / 50);
  const auto metrics = shapefit::clump_metrics(sp, mesh);
  const auto mm = shapefit::clump_mass_models(sp, mesh, rho, metrics.voxel_size_m);

  // uncorrected: two full balls, overlap counted twice.
  const double m1 = rho * 4.0 / 3 * M_PI * r * r * r;
  const auto& u = mm[static_cast<int>(clumplib::MassModelKind::uncorrected)];
  EXPECT_NEAR(u.mass_kg, 2 * m1, 1e-12);
  EXPECT_NEAR(u.inertia_kgm2(0, 0), 2 * 0.4 * m1 * r * r, 1e-15);
  EXPECT_NEAR(u.inertia_kgm2(1, 1), 2 * (0.4 * m1 * r * r + m1 * d * d / 4), 1e-15);
  EXPECT_NEAR(u.centre_of_mass_m.norm(), 0, 1e-15);

  // union: the slice integrals.
  const Slices s = union_by_slices(r, d);
  const auto& un = mm[static_cast<int>(clumplib::MassModelKind::union_)];
  EXPECT_NEAR(un.mass_kg / (rho * s.V), 1.0, 0.002);
  EXPECT_NEAR(un.inertia_kgm2(0, 0) / (rho * s.Ixx), 1.0, 0.01);
  EXPECT_NEAR(un.inertia_kgm2(1, 1) / (rho * s.Iyy), 1.0, 0.01);
  EXPECT_NEAR(un.inertia_kgm2(2, 2) / (rho * s.Iyy), 1.0, 0.01);
  EXPECT_LT(un.centre_of_mass_m.norm(), r / 100);

  // mesh: rho times the mesh's own mass properties.
  const auto mp = meshio::mass_properties(mesh);
  const auto& me = mm[static_cast<int>(clumplib::MassModelKind::mesh)];
  EXPECT_NEAR(me.mass_kg, rho * mp.volume_m3, 1e-12);
  EXPECT_TRUE(me.inertia_kgm2.isApprox(rho * mp.inertia_per_density_m5, 1e-12));
  // The mesh approximates the union: same mass within the meshing error.
  EXPECT_NEAR(me.mass_kg / (rho * s.V), 1.0, 0.005);
}
