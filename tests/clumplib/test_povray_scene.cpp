// povray_scene: the scenes POV-Ray renders for the report. A lone sphere seen by the orthographic
// camera covers pi r^2 of the framed area; every sphere of a clump is in the scene at its radius;
// the rock, the clumps and a snapshot with walls all render.
#include "clumplib/povray_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "support/temp_dir.h"

namespace {

struct Image {
  int w = 0, h = 0;
  std::vector<unsigned char> rgb;
  // Pixels darker than the white background in some channel.
  double covered_fraction() const {
    size_t n = 0;
    for (size_t i = 0; i + 2 < rgb.size(); i += 3)
      if (std::min({rgb[i], rgb[i + 1], rgb[i + 2]}) < 245) ++n;
    return static_cast<double>(n) / (static_cast<double>(w) * h);
  }
};

// Renders without anti-aliasing into a binary PPM (P6) and reads it back.
Image render(const std::string& scene, int w, int h) {
  testshapes::TempDir d;
  { std::ofstream(d.file("s.pov")) << scene; }
  const std::string cmd = "cd '" + d.path().string() + "' && povray +Is.pov +Os.ppm +FP +W" +
                          std::to_string(w) + " +H" + std::to_string(h) +
                          " -D -V -GA +WT1 >log 2>&1";
  Image im;
  if (std::system(cmd.c_str()) != 0) return im;
  std::ifstream in(d.file("s.ppm"), std::ios::binary);
  std::string magic;
  int maxval = 0;
  // The header's fields may be separated by comment lines (POV-Ray writes "# Software: ...").
  auto field = [&in]() {
    std::string f;
    while (in >> f && f[0] == '#') std::getline(in, f);
    return f;
  };
  magic = field();
  im.w = std::atoi(field().c_str());
  im.h = std::atoi(field().c_str());
  maxval = std::atoi(field().c_str());
  in.get();
  im.rgb.resize(static_cast<size_t>(im.w) * im.h * 3);
  in.read(reinterpret_cast<char*>(im.rgb.data()), static_cast<std::streamsize>(im.rgb.size()));
  if (magic != "P6" || maxval != 255 || !in) im.w = im.h = 0;
  return im;
}

clumplib::Template one_template(const std::vector<clumplib::Sphere>& spheres, int n) {
  clumplib::Template t;
  t.name = "rock";
  clumplib::TemplateClump tc;
  tc.spheres = n;
  tc.clump.spheres = spheres;
  tc.clump.rotation = Eigen::Matrix3d::Identity();
  tc.clump.translation_m = Eigen::Vector3d::Zero();
  t.clumps.push_back(tc);
  return t;
}

TEST(PovrayScene, ALoneSphereCoversPiRSquaredOfTheFramedArea) {
  const double r = 0.012;
  const auto t = one_template({{Eigen::Vector3d::Zero(), r}}, 1);
  const std::string scene = povray_clump_scene(t, {}, {1}, {400, 400});
  const Image im = render(scene, 400, 400);
  ASSERT_EQ(im.w, 400) << "povray failed on:\n" << scene;
  // One panel: framed width 2.2 r (the pitch), height 2.1 r widened to the square 2.2 r.
  const double expected = M_PI * r * r / (2.2 * r * 2.2 * r);
  EXPECT_NEAR(im.covered_fraction(), expected, 0.01 * expected + 2.0 / 400);
}

TEST(PovrayScene, EverySphereOfEveryClumpIsInTheSceneAtItsRadiusInMm) {
  clumplib::Template t = one_template(
      {{Eigen::Vector3d(-0.004, 0, 0), 0.005}, {Eigen::Vector3d(0.004, 0, 0), 0.006}}, 2);
  clumplib::TemplateClump three = t.clumps[0];
  three.spheres = 3;
  three.clump.spheres.push_back({Eigen::Vector3d(0, 0.003, 0.002), 0.004});
  t.clumps.push_back(three);
  clumplib::SourceMesh rock;  // a tetrahedron around the spheres
  rock.vertices_m = {Eigen::Vector3d(0.02, 0, -0.01), Eigen::Vector3d(-0.02, 0.015, -0.01),
                     Eigen::Vector3d(-0.02, -0.015, -0.01), Eigen::Vector3d(0, 0, 0.02)};
  rock.triangles = {{0, 1, 3}, {1, 2, 3}, {2, 0, 3}, {0, 2, 1}};
  const std::string scene = povray_clump_scene(t, rock, {2, 3}, {600, 200});
  const std::regex sphere(R"(sphere \{ <[-0-9.,]+>, ([0-9.]+) )");
  std::vector<double> radii;
  for (auto it = std::sregex_iterator(scene.begin(), scene.end(), sphere);
       it != std::sregex_iterator(); ++it)
    radii.push_back(std::stod((*it)[1]));
  EXPECT_EQ(radii, (std::vector<double>{5, 6, 5, 6, 4}));
  EXPECT_NE(scene.find("vertex_vectors { 4"), std::string::npos);
  EXPECT_NE(scene.find("face_indices { 4"), std::string::npos);
  const Image im = render(scene, 600, 200);
  ASSERT_EQ(im.w, 600) << "povray failed on:\n" << scene;
  EXPECT_GT(im.covered_fraction(), 0.05);
  EXPECT_THROW(povray_clump_scene(t, rock, {2, 7}, {600, 200}), clumplib::ExportError);
}

TEST(PovrayScene, ASnapshotWithWallsRendersEveryBody) {
  std::vector<clumplib::SnapshotSphere> s;
  for (int i = 0; i < 20; ++i)
    s.push_back({Eigen::Vector3d(0.02 * (i % 5), 0.02 * (i / 5), 0.01), 0.01, i});
  const std::vector<std::array<Eigen::Vector3d, 3>> wall = {{Eigen::Vector3d(-0.01, 0.07, 0),
                                                             Eigen::Vector3d(0.09, 0.07, 0),
                                                             Eigen::Vector3d(0.09, 0.07, 0.05)}};
  const std::string scene = povray_snapshot_scene(s, wall, {400, 300});
  size_t n = 0;
  for (size_t at = scene.find("\nsphere {"); at != std::string::npos;
       at = scene.find("\nsphere {", at + 1))
    ++n;
  EXPECT_EQ(n, 20u);
  const Image im = render(scene, 400, 300);
  ASSERT_EQ(im.w, 400) << "povray failed on:\n" << scene;
  EXPECT_GT(im.covered_fraction(), 0.1);
}

}  // namespace
