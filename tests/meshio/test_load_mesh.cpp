#include "meshio/load_mesh.h"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "meshio/check_mesh.h"
#include "meshio/mass_properties.h"
#include "meshio/mesh_error.h"
#include "support/shapes.h"
#include "support/temp_dir.h"

namespace {

// The unit cube [0,2]^3 mm written in every supported encoding, by hand, so the loader is tested
// against bytes we control rather than against our own writer.
const meshio::Mesh kCube = testshapes::box(2, 2, 2);

std::string ascii_stl() {
  std::ostringstream s;
  s << "solid cube\n";
  for (int f = 0; f < kCube.F.rows(); ++f) {
    s << " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) s << "   vertex " << kCube.V.row(kCube.F(f, k)) << "\n";
    s << "  endloop\n endfacet\n";
  }
  s << "endsolid cube\n";
  return s.str();
}

std::string binary_stl(const std::string& header80) {
  std::string b(80, ' ');
  std::memcpy(b.data(), header80.data(), std::min<size_t>(80, header80.size()));
  const uint32_t n = static_cast<uint32_t>(kCube.F.rows());
  b.append(reinterpret_cast<const char*>(&n), 4);
  for (int f = 0; f < kCube.F.rows(); ++f) {
    float rec[12] = {0};
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        rec[3 + 3 * k + d] = static_cast<float>(kCube.V(kCube.F(f, k), d));
    b.append(reinterpret_cast<const char*>(rec), sizeof rec);
    b.append(2, '\0');
  }
  return b;
}

std::string ply_header(const std::string& format, const std::string& type, int faces, bool quads) {
  std::ostringstream s;
  s << "ply\nformat " << format << " 1.0\nelement vertex 8\nproperty " << type << " x\nproperty "
    << type << " y\nproperty " << type << " z\nelement face " << faces
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  (void)quads;
  return s.str();
}

// The cube as 6 quads (PLY and OBJ polygons must be triangulated).
const int kQuads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                          {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};

std::string ply_ascii_quads() {
  std::ostringstream s;
  s << ply_header("ascii", "float", 6, true);
  for (int i = 0; i < 8; ++i) s << kCube.V.row(i) << "\n";
  for (auto& q : kQuads) s << "4 " << q[0] << " " << q[1] << " " << q[2] << " " << q[3] << "\n";
  return s.str();
}

template <typename T>
std::string ply_binary(const std::string& type) {
  std::string b = ply_header("binary_little_endian", type, 12, false);
  for (int i = 0; i < 8; ++i)
    for (int d = 0; d < 3; ++d) {
      const T x = static_cast<T>(kCube.V(i, d));
      b.append(reinterpret_cast<const char*>(&x), sizeof x);
    }
  for (int f = 0; f < 12; ++f) {
    b.push_back(3);
    for (int k = 0; k < 3; ++k) {
      const int32_t idx = kCube.F(f, k);
      b.append(reinterpret_cast<const char*>(&idx), 4);
    }
  }
  return b;
}

std::string obj_negative_quads() {
  std::ostringstream s;
  s << "# cube with relative indices\n";
  for (int i = 0; i < 8; ++i) s << "v " << kCube.V.row(i) << "\n";
  for (auto& q : kQuads)
    s << "f " << q[0] - 8 << " " << q[1] - 8 << " " << q[2] - 8 << " " << q[3] - 8 << "\n";
  return s.str();
}

std::string off_quads() {
  std::ostringstream s;
  s << "OFF\n8 6 0\n";
  for (int i = 0; i < 8; ++i) s << kCube.V.row(i) << "\n";
  for (auto& q : kQuads) s << "4 " << q[0] << " " << q[1] << " " << q[2] << " " << q[3] << "\n";
  return s.str();
}

void expect_cube(const meshio::Mesh& m, double side_m) {
  EXPECT_EQ(m.V.rows(), 8) << "welding leaves the 8 corners";
  EXPECT_EQ(m.F.rows(), 12);
  const auto c = meshio::check_mesh(m);
  EXPECT_TRUE(c.closed() && c.manifold() && c.oriented() && c.outward());
  EXPECT_NEAR(meshio::mass_properties(m).volume_m3 / std::pow(side_m, 3), 1.0, 1e-12);
}

}  // namespace

TEST(LoadMesh, EveryFormatGivesTheSameWeldedClosedCube) {
  testshapes::TempDir dir;
  const std::vector<std::pair<std::string, std::string>> files = {
      {"ascii.stl", ascii_stl()},
      {"binary.stl", binary_stl("binary cube")},
      {"binary_solid.stl", binary_stl("solid header of a binary file")},
      {"quads_ascii.ply", ply_ascii_quads()},
      {"float.ply", ply_binary<float>("float")},
      {"double.ply", ply_binary<double>("double")},
      {"negative.obj", obj_negative_quads()},
      {"quads.off", off_quads()},
  };
  for (const auto& [name, bytes] : files) {
    SCOPED_TRACE(name);
    expect_cube(meshio::load_mesh(dir.write(name, bytes), meshio::Unit::mm), 2e-3);
  }
}

TEST(LoadMesh, UnitOptionScalesMillimetresCentimetresAndMetresToMetres) {
  testshapes::TempDir dir;
  const std::string f = dir.write("cube.stl", binary_stl("cube"));
  expect_cube(meshio::load_mesh(f, meshio::Unit::mm), 2e-3);
  expect_cube(meshio::load_mesh(f, meshio::Unit::cm), 2e-2);
  expect_cube(meshio::load_mesh(f, meshio::Unit::m), 2.0);
}

TEST(LoadMesh, PlyHeaderEndingInCarriageReturnOnlyIsRead) {
  testshapes::TempDir dir;
  std::string b = ply_binary<double>("double");
  for (size_t p = 0; p < b.find("end_header") + 11; ++p)
    if (b[p] == '\n') b[p] = '\r';
  expect_cube(meshio::load_mesh(dir.write("cr.ply", b), meshio::Unit::mm), 2e-3);
}

// assimp returns float coordinates; a double PLY far from the origin must keep its doubles, or
// vertices a micrometre apart are merged by welding.
TEST(LoadMesh, DoublePlyKeepsFullPrecisionFarFromTheOrigin) {
  testshapes::TempDir dir;
  std::string b = ply_header("binary_little_endian", "double", 12, false);
  const double off = 326.2895852;  // metres, as in an Open3D export
  for (int i = 0; i < 8; ++i)
    for (int d = 0; d < 3; ++d) {
      const double x = off + kCube.V(i, d) * 1e-6;  // a 2 micrometre cube
      b.append(reinterpret_cast<const char*>(&x), 8);
    }
  for (int f = 0; f < 12; ++f) {
    b.push_back(3);
    for (int k = 0; k < 3; ++k) {
      const int32_t idx = kCube.F(f, k);
      b.append(reinterpret_cast<const char*>(&idx), 4);
    }
  }
  const meshio::Mesh m = meshio::load_mesh(dir.write("far.ply", b), meshio::Unit::m);
  ASSERT_EQ(m.V.rows(), 8);
  EXPECT_NEAR(meshio::mass_properties(m).volume_m3 / 8e-18, 1.0, 1e-6);
}

TEST(LoadMesh, RefusesWhatItCannotUseWithAReason) {
  testshapes::TempDir dir;
  auto reason = [&](const std::string& name, const std::string& bytes) {
    try {
      meshio::load_mesh(dir.write(name, bytes));
    } catch (const meshio::MeshError& e) {
      EXPECT_FALSE(e.hint().empty()) << name;
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  EXPECT_NE(reason("empty.stl", "").find("empty"), std::string::npos);
  EXPECT_NE(reason("t.stl", binary_stl("x").substr(0, 300)).find("truncated"), std::string::npos);
  EXPECT_NE(reason("x.xyz", "1 2 3").find("unknown extension"), std::string::npos);
  EXPECT_NE(reason("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").find("NaN"),
            std::string::npos);
  const std::string oor = reason("oor.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  EXPECT_NE(oor.find("uses vertex 7 but there are only 3"), std::string::npos) << oor;
  std::string huge = ply_header("binary_little_endian", "float", 12, false);
  huge.replace(huge.find("vertex 8"), 8, "vertex 4000000000");
  EXPECT_NE(reason("huge.ply", huge).find("claims"), std::string::npos);
}

// A device or a pipe named like a scan has no size to bound the read by (a pipe that no one
// writes would block the read for ever): it is refused before it is opened.
TEST(LoadMesh, ADeviceOrAPipeNamedLikeAScanIsRefusedBeforeItIsRead) {
  testshapes::TempDir dir;
  const std::string fifo = dir.file("pipe.stl"), device = dir.file("zero.ply");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::filesystem::create_symlink("/dev/zero", device);
  for (const std::string& f : {fifo, device}) {
    try {
      meshio::load_mesh(f);
      ADD_FAILURE() << f << " was read";
    } catch (const meshio::MeshError& e) {
      EXPECT_EQ(std::string(e.what()), "is not a regular file (a device, a pipe or a socket)");
    }
  }
}

// assimp reads a PLY header until a line that is end_header: glued to other bytes, end_header
// sent it searching for ever (found by fuzzing, tests/corpus/fuzz_regressions). The header is
// read first: end_header must stand alone, and every line must start with a PLY keyword.
TEST(LoadMesh, APlyHeaderIsRefusedUnlessEveryLineIsAKeywordAndEndHeaderStandsAlone) {
  auto reason = [](const std::string& bytes) {
    try {
      meshio::load_mesh_from_memory(bytes, "ply");
    } catch (const meshio::MeshError& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  std::string glued = ply_header("ascii", "float", 12, false);
  glued.replace(glued.find("end_header"), 0, "\xff\xff\xff\x07");
  EXPECT_EQ(reason(glued), "PLY header has no end_header line");
  std::string stray = ply_header("ascii", "float", 12, false);
  stray.replace(stray.find("end_header"), 0, "rrrr 5\n");
  EXPECT_EQ(reason(stray), "PLY header line 9 is not a header line");
  // Comments, obj_info and blank lines are header lines too: the cube still loads.
  std::string commented = ply_ascii_quads();
  commented.replace(commented.find("element"), 0, "comment made by hand\nobj_info none\n\n");
  EXPECT_EQ(reason(commented), "loaded");
}

// Inputs the fuzzer once flagged (tests/corpus/fuzz_regressions; first byte picks the format,
// as in the fuzz target) end in a mesh or a MeshError, never anything else.
TEST(LoadMesh, FuzzRegressionInputsEndInAMeshOrAMeshError) {
  const std::string dir = std::string(ROCKCLUMP_SOURCE_DIR) + "/tests/corpus/fuzz_regressions";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string bytes = testshapes::slurp_file(e.path().string());
    if (bytes.empty()) continue;
    static const char* kExt[] = {"stl", "ply", "obj", "off"};
    ++n;
    try {
      meshio::load_mesh_from_memory(bytes.substr(1),
                                    kExt[static_cast<unsigned char>(bytes[0]) % 4]);
    } catch (const meshio::MeshError&) {
    }
  }
  EXPECT_GT(n, 0);
}
