#include "meshio/subdivide_mesh.h"

#include <gtest/gtest.h>

#include "meshio/check_mesh.h"
#include "meshio/mass_properties.h"
#include "support/shapes.h"

TEST(SubdivideMesh, EachLevelQuadruplesTheFacesAndKeepsTheVolumeCentroidAndInertia) {
  // A box turned off the axes: 12 faces, then 48 and 192; every new vertex is an edge midpoint,
  // so the solid is the same and its divergence-theorem volume and mass properties too.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const meshio::Mesh m =
      testshapes::transformed(testshapes::box(0.03, 0.02, 0.01), R, {0.1, -0.2, 0.05});
  const meshio::MassProperties p0 = meshio::mass_properties(m);
  for (int level : {0, 1, 2}) {
    const meshio::Mesh s = meshio::subdivide_mesh(m, level);
    EXPECT_EQ(s.F.rows(), m.F.rows() << (2 * level));
    // V - E + F = 2 for a closed genus-0 surface, with E = 3F / 2.
    EXPECT_EQ(s.V.rows() - 3 * s.F.rows() / 2 + s.F.rows(), 2);
    EXPECT_NEAR(testshapes::divergence_volume(s), 6e-6, 1e-18);
    const meshio::MassProperties p = meshio::mass_properties(s);
    EXPECT_LT((p.centroid_m - p0.centroid_m).norm(), 1e-15);
    EXPECT_LT((p.inertia_per_density_m5 - p0.inertia_per_density_m5).norm(),
              1e-12 * p0.inertia_per_density_m5.norm());
    const meshio::MeshChecks c = meshio::check_mesh(s);
    EXPECT_TRUE(c.closed() && c.manifold() && c.oriented() && c.outward());
  }
}

TEST(SubdivideMesh, NoVertexMovesOffItsFaceSoAnIcosahedronStaysInsideItsSphere) {
  // Planar subdivision: the new vertices of an icosahedron inscribed in the unit sphere lie on
  // its faces, strictly inside the sphere, at least at the faces' inscribed distance.
  const meshio::Mesh ico = testshapes::icosphere(1.0, 0);
  const meshio::Mesh s = meshio::subdivide_mesh(ico, 1);
  const double inner = testshapes::inscribed_radius(ico);
  for (int i = 0; i < s.V.rows(); ++i) {
    const double r = s.V.row(i).norm();
    EXPECT_LE(r, 1.0 + 1e-15);
    EXPECT_GE(r, inner - 1e-15);
  }
  EXPECT_NEAR(testshapes::divergence_volume(s), testshapes::divergence_volume(ico), 1e-15);
}
