// Loading goes through assimp, but assimp trusts headers: it allocates a PLY's claimed element
// count, clamps out-of-range OFF indices silently and passes bad PLY indices through. So every
// format is pre-checked here (claimed sizes against the bytes present, indices against the
// vertex count) before assimp sees the bytes, and the result is validated after.
#include "meshio/load_mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "meshio/mesh_error.h"
#include "meshio/weld_vertices.h"

namespace meshio {
namespace {

constexpr uint64_t kMaxFileBytes = 4ull << 30;  // 4 GiB: far beyond any particle scan

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool looks_like_ascii_stl(const std::string& b) {
  size_t i = 0;
  while (i < b.size() && std::isspace(static_cast<unsigned char>(b[i]))) ++i;
  if (b.compare(i, 5, "solid") != 0) return false;
  // Binary files often start with "solid" too; ASCII ones are 7-bit text with facets.
  const size_t n = std::min<size_t>(b.size(), 4096);
  for (size_t k = 0; k < n; ++k)
    if (static_cast<unsigned char>(b[k]) > 127 || b[k] == '\0') return false;
  return b.find("facet") != std::string::npos || b.find("endsolid") != std::string::npos;
}

// Text formats hold no NUL bytes; assimp's text parsers stop advancing at one (found by
// fuzzing: an ASCII PLY with NULs in its body hung the loader).
void require_text(const std::string& b, const char* format) {
  const size_t z = b.find('\0');
  if (z != std::string::npos)
    throw MeshError(std::string(format) + " file holds a NUL byte at offset " + std::to_string(z),
                    "binary data in a text format: the file is corrupt");
}

// Returns the bytes assimp should read (a binary STL with trailing bytes is trimmed).
std::string precheck_stl(const std::string& b) {
  if (b.size() >= 84) {
    uint32_t n;
    std::memcpy(&n, b.data() + 80, 4);
    const uint64_t expected = 84 + 50ull * n;
    if (expected == b.size()) {
      if (n == 0) throw MeshError("binary STL holds no triangles", "the scan is empty");
      return b;
    }
    if (looks_like_ascii_stl(b)) {
      require_text(b, "ASCII STL");
      return b;
    }
    if (expected > b.size()) {
      std::ostringstream m;
      if (expected > 16 * b.size()) {
        // Far more than fits: a corrupt count, or not an STL at all.
        m << "not a valid STL: not ASCII, and read as binary its header claims " << n
          << " triangles, far more than its " << b.size() << " bytes can hold";
        throw MeshError(m.str(), "the file is corrupt or in another format");
      }
      m << "binary STL is truncated: its header claims " << n << " triangles (" << expected
        << " bytes) but the file has " << b.size() << " bytes";
      throw MeshError(m.str(), "the file was cut short; export it again");
    }
    if (n == 0) throw MeshError("binary STL holds no triangles", "the scan is empty");
    return b.substr(0, expected);  // trailing bytes after the last facet are ignored
  }
  if (looks_like_ascii_stl(b)) {
    require_text(b, "ASCII STL");
    return b;
  }
  throw MeshError("file is too short for a binary STL (84-byte header) and is not ASCII STL",
                  "the file is truncated or not an STL");
}

size_t ply_type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

struct PlyProperty {
  std::string name, type, count_type;  // count_type non-empty for lists
};
struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> props;
};
struct PlyLayout {
  std::string format;
  size_t body = 0;  // offset of the first byte after the header
  std::vector<PlyElement> elements;
};

PlyLayout precheck_ply(const std::string& b) {
  PlyLayout layout;
  if (b.compare(0, 3, "ply") != 0 || (b.size() > 3 && b[3] != '\n' && b[3] != '\r'))
    throw MeshError("not a PLY file (it does not start with 'ply')", "check the file's format");
  // end_header must be a line of its own: assimp looks for it as one, and a header whose
  // end_header is glued to other bytes sent it searching for ever (found by fuzzing).
  size_t end = b.find("end_header");
  while (end != std::string::npos && end > 0 && b[end - 1] != '\n' && b[end - 1] != '\r')
    end = b.find("end_header", end + 1);
  if (end == std::string::npos)
    throw MeshError("PLY header has no end_header line", "the file is truncated or corrupt");
  size_t body = end + 10;
  if (body < b.size() && b[body] != '\r' && b[body] != '\n')
    throw MeshError("PLY end_header is not followed by a line end", "the header is corrupt");
  if (body < b.size() && b[body] == '\r') ++body;
  if (body < b.size() && b[body] == '\n') ++body;
  const uint64_t remaining = b.size() - std::min(body, b.size());

  layout.body = body;
  std::string head = b.substr(0, end);
  for (char& ch : head)
    if (ch == '\r') ch = '\n';  // some exporters end header lines with CR alone
  std::istringstream header(head);
  std::string line, format;
  struct Element {
    std::string name;
    uint64_t count = 0;
    uint64_t fixed_bytes = 0;  // per element, binary: fixed properties plus list count fields
    int properties = 0;
    bool has_x = false, has_y = false, has_z = false, has_list = false;
  };
  std::vector<Element> elements;
  int line_no = 0;
  while (std::getline(header, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    // Every header line is one of PLY's keywords (or blank); anything else is a corrupt header,
    // which assimp would read on into the body.
    if (line_no > 1 && !word.empty() && word != "format" && word != "element" &&
        word != "property" && word != "comment" && word != "obj_info")
      throw MeshError("PLY header line " + std::to_string(line_no) + " is not a header line",
                      "the header is corrupt: each line must start with format, element, "
                      "property, comment or obj_info");
    if (word == "format") {
      ls >> format;
    } else if (word == "element") {
      Element e;
      std::string count;
      ls >> e.name >> count;
      if (count.empty() || count.find_first_not_of("0123456789") != std::string::npos ||
          count.size() > 19)
        throw MeshError("PLY element '" + e.name + "' has an invalid count '" + count + "'",
                        "the header is corrupt");
      e.count = std::stoull(count);
      elements.push_back(e);
      layout.elements.push_back({e.name, e.count, {}});
    } else if (word == "property") {
      if (elements.empty())
        throw MeshError("PLY property before any element", "the header is corrupt");
      Element& e = elements.back();
      std::string type;
      ls >> type;
      ++e.properties;
      if (type == "list") {
        std::string count_type, item_type, name;
        ls >> count_type >> item_type >> name;
        if (!ply_type_size(count_type) || !ply_type_size(item_type))
          throw MeshError("PLY list property '" + name + "' has an unknown type",
                          "the header is corrupt");
        e.fixed_bytes += ply_type_size(count_type);
        e.has_list = true;
        layout.elements.back().props.push_back({name, item_type, count_type});
      } else {
        std::string name;
        ls >> name;
        if (!ply_type_size(type))
          throw MeshError("PLY property '" + name + "' has unknown type '" + type + "'",
                          "the header is corrupt");
        e.fixed_bytes += ply_type_size(type);
        layout.elements.back().props.push_back({name, type, ""});
        if (name == "x") e.has_x = true;
        if (name == "y") e.has_y = true;
        if (name == "z") e.has_z = true;
      }
    }
  }
  layout.format = format;
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
    throw MeshError("PLY format '" + format + "' is not understood",
                    "expected ascii, binary_little_endian or binary_big_endian");
  if (format == "ascii") require_text(b, "ASCII PLY");
  const bool binary = format != "ascii";
  bool have_vertex = false, have_face = false;
  for (const Element& e : elements) {
    // The least room an element can take: binary, its fixed bytes; ASCII, one digit and one
    // separator per property. More claimed than fits means a corrupt header, and refusing it
    // here keeps assimp from allocating what the header claims.
    const uint64_t least = binary ? e.fixed_bytes : 2ull * std::max(e.properties, 1);
    if (least > 0 && e.count > remaining / least) {
      std::ostringstream m;
      m << "PLY header claims " << e.count << " " << e.name << " elements but the file holds at "
        << "most " << remaining / least;
      throw MeshError(m.str(), "the file is truncated or its header is corrupt");
    }
    if (e.name == "vertex") {
      have_vertex = e.count > 0;
      if (!(e.has_x && e.has_y && e.has_z))
        throw MeshError("PLY vertex element lacks x, y or z", "the file is not a surface mesh");
    }
    if (e.name == "face") have_face = e.count > 0 && e.has_list;
  }
  if (!have_vertex || !have_face)
    throw MeshError("PLY file has no vertices or no faces",
                    "a point cloud is not a surface; mesh it first");
  return layout;
}

// assimp reads coordinates as float. Scans placed far from the origin (Open3D exports in metres
// at 300 m offsets) then lose the micrometres that keep nearby vertices apart, and welding
// merges them. When the PLY stores double x, y, z in a vertex element that comes first, the
// doubles are read back here. Returns false (keep assimp's floats) unless every value read
// rounds to the float assimp returned, so a mismatch in order can never corrupt the mesh.
bool ply_double_vertices(const std::string& b, const PlyLayout& L,
                         std::vector<Eigen::Vector3d>& out) {
  if (L.elements.empty() || L.elements[0].name != "vertex") return false;
  const PlyElement& e = L.elements[0];
  int ix = -1, iy = -1, iz = -1;
  for (int k = 0; k < static_cast<int>(e.props.size()); ++k) {
    const PlyProperty& p = e.props[k];
    if (!p.count_type.empty()) return false;
    const bool dbl = p.type == "double" || p.type == "float64";
    if (p.name == "x") ix = dbl ? k : -2;
    if (p.name == "y") iy = dbl ? k : -2;
    if (p.name == "z") iz = dbl ? k : -2;
  }
  if (ix < 0 || iy < 0 || iz < 0 || out.size() != e.count) return false;
  std::vector<Eigen::Vector3d> exact(e.count);
  if (L.format == "ascii") {
    std::istringstream in(b.substr(L.body));
    std::string line;
    for (uint64_t v = 0; v < e.count; ++v) {
      if (!std::getline(in, line)) return false;
      std::istringstream ls(line);
      std::vector<double> vals(e.props.size());
      for (double& x : vals)
        if (!(ls >> x)) return false;
      exact[v] = {vals[ix], vals[iy], vals[iz]};
    }
  } else {
    const bool swap = L.format == "binary_big_endian";
    size_t stride = 0;
    std::vector<size_t> offset;
    for (const PlyProperty& p : e.props) {
      offset.push_back(stride);
      stride += ply_type_size(p.type);
    }
    if (L.body + stride * e.count > b.size()) return false;
    auto read = [&](size_t at) {
      unsigned char raw[8];
      std::memcpy(raw, b.data() + at, 8);
      if (swap) std::reverse(raw, raw + 8);
      double x;
      std::memcpy(&x, raw, 8);
      return x;
    };
    for (uint64_t v = 0; v < e.count; ++v) {
      const size_t at = L.body + v * stride;
      exact[v] = {read(at + offset[ix]), read(at + offset[iy]), read(at + offset[iz])};
    }
  }
  for (uint64_t v = 0; v < e.count; ++v)
    for (int d = 0; d < 3; ++d)
      if (static_cast<float>(exact[v][d]) != static_cast<float>(out[v][d])) return false;
  out = std::move(exact);
  return true;
}

// Next non-comment line of an OFF file.
bool off_line(std::istringstream& in, std::string& line) {
  while (std::getline(in, line)) {
    size_t h = line.find('#');
    if (h != std::string::npos) line.resize(h);
    if (line.find_first_not_of(" \t\r") != std::string::npos) return true;
  }
  return false;
}

void precheck_off(const std::string& b) {
  require_text(b, "OFF");
  std::istringstream in(b);
  std::string line;
  if (!off_line(in, line)) throw MeshError("OFF file is empty", "check the file");
  std::istringstream first(line);
  std::string magic;
  first >> magic;
  if (magic.size() < 3 || magic.compare(magic.size() - 3, 3, "OFF") != 0)
    throw MeshError("not an OFF file (no OFF header)", "check the file's format");
  long long nv = -1, nf = -1;
  if (!(first >> nv)) {
    if (!off_line(in, line)) throw MeshError("OFF file has no counts line", "truncated file");
    std::istringstream counts(line);
    counts >> nv >> nf;
  } else {
    first >> nf;
  }
  if (nv <= 0 || nf <= 0)
    throw MeshError("OFF counts are missing or not positive", "the header is corrupt");
  // Each vertex takes at least 6 bytes ("0 0 0\n"), each triangle 8 ("3 0 1 2\n").
  if (static_cast<unsigned long long>(nv) > b.size() / 6 ||
      static_cast<unsigned long long>(nf) > b.size() / 8) {
    std::ostringstream m;
    m << "OFF header claims " << nv << " vertices and " << nf
      << " faces, more than the file can hold";
    throw MeshError(m.str(), "the file is truncated or its header is corrupt");
  }
  for (long long i = 0; i < nv; ++i)
    if (!off_line(in, line)) throw MeshError("OFF file ends inside the vertices", "truncated file");
  for (long long f = 0; f < nf; ++f) {
    if (!off_line(in, line)) throw MeshError("OFF file ends inside the faces", "truncated file");
    std::istringstream fs(line);
    long long k = 0;
    fs >> k;
    if (k < 3 || k > 1000000)
      throw MeshError("OFF face " + std::to_string(f) + " has " + std::to_string(k) + " corners",
                      "faces need 3 or more corners");
    for (long long c = 0; c < k; ++c) {
      long long idx = -1;
      if (!(fs >> idx))
        throw MeshError("OFF face " + std::to_string(f) + " is missing indices", "corrupt face");
      if (idx < 0 || idx >= nv) {
        std::ostringstream m;
        m << "OFF face " << f << " uses vertex " << idx << " but there are only " << nv;
        throw MeshError(m.str(), "face index out of range; the file is corrupt");
      }
    }
  }
}

void precheck_obj(const std::string& b) {
  require_text(b, "OBJ");
  std::istringstream in(b);
  std::string line;
  long long nv = 0, max_index = 0, max_line = 0, lineno = 0, faces = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.size() >= 2 && line[0] == 'v' && (line[1] == ' ' || line[1] == '\t')) {
      ++nv;
    } else if (line.size() >= 2 && line[0] == 'f' && (line[1] == ' ' || line[1] == '\t')) {
      ++faces;
      std::istringstream fs(line.substr(2));
      std::string tok;
      int corners = 0;
      while (fs >> tok) {
        ++corners;
        const std::string head = tok.substr(0, tok.find('/'));
        char* endp = nullptr;
        const long long idx = std::strtoll(head.c_str(), &endp, 10);
        if (head.empty() || *endp != '\0' || idx == 0)
          throw MeshError("OBJ line " + std::to_string(lineno) + ": bad face index '" + tok + "'",
                          "OBJ indices start at 1 (or count back from -1)");
        if (idx < 0 && nv + idx < 0)
          throw MeshError("OBJ line " + std::to_string(lineno) + ": relative index " +
                              std::to_string(idx) + " reaches before the first vertex",
                          "face index out of range");
        if (idx > max_index) {
          max_index = idx;
          max_line = lineno;
        }
      }
      if (corners < 3)
        throw MeshError("OBJ line " + std::to_string(lineno) + ": a face needs 3 or more corners",
                        "corrupt face");
    }
  }
  if (max_index > nv)
    throw MeshError("OBJ line " + std::to_string(max_line) + ": face uses vertex " +
                        std::to_string(max_index) + " but the file has " + std::to_string(nv),
                    "face index out of range");
  if (nv == 0 || faces == 0)
    throw MeshError("OBJ file has no vertices or no faces", "a point cloud is not a surface");
}

}  // namespace

Mesh load_mesh_from_memory(const std::string& bytes_in, const std::string& ext_in, Unit unit) {
  const std::string ext = lower(ext_in);
  if (bytes_in.empty()) throw MeshError("file is empty", "the export or copy failed");
  std::string bytes = bytes_in;
  PlyLayout ply;
  if (ext == "stl")
    bytes = precheck_stl(bytes_in);
  else if (ext == "ply")
    ply = precheck_ply(bytes);
  else if (ext == "obj")
    precheck_obj(bytes);
  else if (ext == "off")
    precheck_off(bytes);
  else
    throw MeshError("unknown extension '." + ext + "'", "rockclump reads .stl, .ply, .obj, .off");

  Assimp::Importer importer;
  // No post-processing but validation: assimp's triangulation reads vertices through face
  // indices, so polygons are split here, after the indices have been checked.
  const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(),
                                                     aiProcess_ValidateDataStructure, ext.c_str());
  if (!scene || !scene->mRootNode)
    throw MeshError(std::string("cannot be read as ") + ext + ": " + importer.GetErrorString(),
                    "the file is corrupt or not a mesh");

  std::vector<Eigen::Vector3d> verts;
  std::vector<Eigen::Vector3i> tris;
  // Walk the node tree so that node transforms (OBJ groups, PLY are identity) are applied.
  std::vector<std::pair<const aiNode*, aiMatrix4x4>> stack{{scene->mRootNode, aiMatrix4x4()}};
  int depth_guard = 0;
  while (!stack.empty()) {
    if (++depth_guard > 1000000) throw MeshError("scene graph is too large", "corrupt file");
    auto [node, parent] = stack.back();
    stack.pop_back();
    const aiMatrix4x4 xf = parent * node->mTransformation;
    for (unsigned c = 0; c < node->mNumChildren; ++c) stack.push_back({node->mChildren[c], xf});
    for (unsigned mi = 0; mi < node->mNumMeshes; ++mi) {
      if (node->mMeshes[mi] >= scene->mNumMeshes) continue;
      const aiMesh* m = scene->mMeshes[node->mMeshes[mi]];
      const int base = static_cast<int>(verts.size());
      for (unsigned v = 0; v < m->mNumVertices; ++v) {
        const aiVector3D p = xf * m->mVertices[v];
        Eigen::Vector3d q(p.x, p.y, p.z);
        if (!q.allFinite()) {
          std::ostringstream s;
          s << "vertex " << v << " has a NaN or infinite coordinate";
          throw MeshError(s.str(), "the file is corrupt");
        }
        verts.push_back(q);
      }
      for (unsigned f = 0; f < m->mNumFaces; ++f) {
        const aiFace& face = m->mFaces[f];
        if (face.mNumIndices < 3) continue;  // points and lines are not surface
        for (unsigned k = 0; k < face.mNumIndices; ++k)
          if (face.mIndices[k] >= m->mNumVertices)
            throw MeshError("face " + std::to_string(f) + " uses vertex " +
                                std::to_string(face.mIndices[k]) + " but there are only " +
                                std::to_string(m->mNumVertices),
                            "face index out of range; the file is corrupt");
        // Fan triangulation: scan polygons are small and convex (quads from remeshers).
        for (unsigned k = 1; k + 1 < face.mNumIndices; ++k)
          tris.emplace_back(base + static_cast<int>(face.mIndices[0]),
                            base + static_cast<int>(face.mIndices[k]),
                            base + static_cast<int>(face.mIndices[k + 1]));
      }
    }
  }
  if (tris.empty()) throw MeshError("file holds no triangles", "a point cloud is not a surface");
  if (ext == "ply" && scene->mNumMeshes == 1) ply_double_vertices(bytes, ply, verts);
  for (auto& v : verts) {
    if (!v.allFinite())
      throw MeshError("a vertex has a NaN or infinite coordinate", "the file is corrupt");
    v *= metres_per_unit(unit);
  }
  Mesh soup;
  soup.V.resize(static_cast<int>(verts.size()), 3);
  for (size_t i = 0; i < verts.size(); ++i) soup.V.row(i) = verts[i];
  soup.F.resize(static_cast<int>(tris.size()), 3);
  for (size_t i = 0; i < tris.size(); ++i) soup.F.row(i) = tris[i];
  return weld_vertices(soup, 0.0);
}

Mesh load_mesh(const std::string& path, Unit unit) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw MeshError("file does not exist", "check the path");
  if (fs::is_directory(st))
    throw MeshError("is a directory, not a mesh file", "give .stl, .ply, .obj or .off files");
  // A device, a pipe or a socket named like a scan has no size to bound the read by.
  if (!fs::is_regular_file(st))
    throw MeshError("is not a regular file (a device, a pipe or a socket)",
                    "give a scan file saved on disk");
  std::string ext = fs::path(path).extension().string();
  if (!ext.empty()) ext = ext.substr(1);
  ext = lower(ext);
  if (ext != "stl" && ext != "ply" && ext != "obj" && ext != "off")
    throw MeshError("unknown extension '" + (ext.empty() ? std::string("") : "." + ext) + "'",
                    "rockclump reads .stl, .ply, .obj and .off");
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) throw MeshError("cannot be read: " + ec.message(), "check permissions");
  if (size > kMaxFileBytes)
    throw MeshError("file is larger than 4 GiB", "decimate the scan before loading it");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshError("cannot be opened", "check permissions");
  std::string bytes(static_cast<size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (static_cast<uintmax_t>(in.gcount()) != size)
    throw MeshError("could not be read to the end", "the file changed while reading");
  return load_mesh_from_memory(bytes, ext, unit);
}

}  // namespace meshio
