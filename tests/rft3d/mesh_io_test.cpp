// Reading bodies from STL (ASCII and binary) and OBJ files with Assimp
// (lib/grft/rft3d/mesh_io.hpp): a primitive written to a file (by
// ToStlAscii or by the byte writers here) reads back with the same
// triangles, area and volume; units scale; bad files are refused with
// messages that name the file and what is wrong.
#include "grft/rft3d/mesh_io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "grft/core/error.hpp"
#include "grft/rft3d/body.hpp"

namespace grft::rft3d {
namespace {

namespace fs = std::filesystem;

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

double MaxEdge(const Mesh& m) {
  double e = 0;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      e = std::max(e, (m.vertices[t[k]] - m.vertices[t[(k + 1) % 3]]).norm());
  return e;
}

Mesh Scaled(Mesh m, double factor) {
  for (Vec3& v : m.vertices) v *= factor;
  return m;
}

/// Binary STL, written byte by byte (little endian): 80-byte header, uint32
/// count, per facet 12 float32 (normal, 3 vertices) and a uint16.
std::string BinaryStl(const Mesh& m) {
  std::string out(80, ' ');
  out.replace(0, 26, "grft test binary STL file.");
  auto u32 = [&](std::uint32_t v) {
    for (int b = 0; b < 4; ++b) out += static_cast<char>((v >> (8 * b)) & 0xff);
  };
  auto f32 = [&](double v) { u32(std::bit_cast<std::uint32_t>(static_cast<float>(v))); };
  u32(static_cast<std::uint32_t>(m.triangles.size()));
  for (const auto& t : m.triangles) {
    const Vec3 n = (m.vertices[t[1]] - m.vertices[t[0]])
                       .cross(m.vertices[t[2]] - m.vertices[t[0]])
                       .normalized();
    for (int k = 0; k < 3; ++k) f32(n[k]);
    for (const int i : t)
      for (int k = 0; k < 3; ++k) f32(m.vertices[i][k]);
    out += std::string(2, '\0');
  }
  return out;
}

/// Wavefront OBJ: "v x y z" and 1-based "f a b c".
std::string Obj(const Mesh& m) {
  std::string out = "# grft test\no body\n";
  char buf[128];
  for (const Vec3& v : m.vertices) {
    std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g\n", v.x(), v.y(), v.z());
    out += buf;
  }
  for (const auto& t : m.triangles)
    out += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
           std::to_string(t[2] + 1) + "\n";
  return out;
}

class Rft3dMeshIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("grft_rft3d_mesh_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Write(const std::string& name, const std::string& bytes) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
  /// The error message of reading `p` (or "(no error)").
  static std::string ReadError(const fs::path& p, const MeshReadOptions& o = {}) {
    try {
      ReadMeshBody(p, o);
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  }

  fs::path dir_;
};

/// The read body is the primitive: same triangle and vertex counts (the
/// vertices joined back), area and volume to float precision, closed.
void ExpectSameBody(const Body& read, const Body& made, double tol = 2e-6) {
  SCOPED_TRACE(read.name + " vs " + made.name);
  EXPECT_EQ(read.mesh.triangles.size(), made.mesh.triangles.size());
  EXPECT_EQ(read.mesh.vertices.size(), made.mesh.vertices.size());
  EXPECT_NEAR(read.TotalArea(), made.TotalArea(), tol * made.TotalArea());
  const double v = EnclosedVolume(made.mesh);
  EXPECT_NEAR(EnclosedVolume(read.mesh), v, tol * v);
  EXPECT_NO_THROW(CheckClosedManifold(read.mesh, read.name));
  EXPECT_TRUE(read.MinCorner().isApprox(made.MinCorner(), 1e-6));
  EXPECT_TRUE(read.MaxCorner().isApprox(made.MaxCorner(), 1e-6));
}

TEST_F(Rft3dMeshIo, AsciiStlOfABoxAndASphereReadsBack) {
  for (const Body& made : {MakeBox(0.05, 0.03, 0.01, 0.006), MakeSphere(0.03, 0.01)}) {
    const fs::path p = Write("body.stl", ToStlAscii(made.mesh, made.name));
    const Body read = ReadMeshBody(p);
    ExpectSameBody(read, made);
    EXPECT_TRUE(Contains(read.name, "body.stl")) << read.name;
  }
}

TEST_F(Rft3dMeshIo, BinaryStlOfABoxAndASphereReadsBack) {
  for (const Body& made : {MakeBox(0.05, 0.03, 0.01, 0.006), MakeSphere(0.03, 0.01)}) {
    const fs::path p = Write("body.stl", BinaryStl(made.mesh));
    ExpectSameBody(ReadMeshBody(p), made);
  }
}

TEST_F(Rft3dMeshIo, ObjOfABoxAndASphereReadsBack) {
  for (const Body& made : {MakeBox(0.05, 0.03, 0.01, 0.006), MakeSphere(0.03, 0.01)}) {
    const fs::path p = Write("body.obj", Obj(made.mesh));
    ExpectSameBody(ReadMeshBody(p), made);
  }
}

TEST_F(Rft3dMeshIo, ObjQuadsAreTriangulatedAndExtensionsAreCaseInsensitive) {
  // Unit cube with six outward quads, in a .OBJ file.
  const fs::path p =
      Write("cube.OBJ",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
            "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n");
  const Body b = ReadMeshBody(p);
  EXPECT_EQ(b.mesh.triangles.size(), 12u);
  EXPECT_EQ(b.mesh.vertices.size(), 8u);
  EXPECT_NEAR(b.TotalArea(), 6.0, 1e-12);
  EXPECT_NEAR(EnclosedVolume(b.mesh), 1.0, 1e-12);
}

TEST_F(Rft3dMeshIo, MillimetreFilesScaleToMetres) {
  const Body made = MakeBox(0.05, 0.03, 0.01, 0.006);
  const Mesh mm = Scaled(made.mesh, 1e3);
  MeshReadOptions o;
  o.scale_to_m = 1e-3;
  ExpectSameBody(ReadMeshBody(Write("box_mm.stl", ToStlAscii(mm, "box in mm")), o), made);
  ExpectSameBody(ReadMeshBody(Write("box_mm.obj", Obj(mm)), o), made);
  // Unscaled, it is a thousand times larger.
  EXPECT_NEAR(ReadMeshBody(dir_ / "box_mm.obj").TotalArea(), 1e6 * made.TotalArea(),
              1e-5 * made.TotalArea() * 1e6);
  o.scale_to_m = -1;
  const std::string e = ReadError(dir_ / "box_mm.obj", o);
  EXPECT_TRUE(Contains(e, "box_mm.obj") && Contains(e, "scale_to_m = -1")) << e;
}

TEST_F(Rft3dMeshIo, MaxEdgeRefinesAfterReading) {
  const Body made = MakeBox(0.05, 0.03, 0.01, 1.0);  // 24 large triangles
  MeshReadOptions o;
  o.max_edge_m = 0.004;
  const Body b = ReadMeshBody(Write("box.stl", ToStlAscii(made.mesh, "box")), o);
  EXPECT_LE(MaxEdge(b.mesh), 0.004 * (1 + 1e-9));
  EXPECT_GT(b.mesh.triangles.size(), 100u);
  EXPECT_NEAR(b.TotalArea(), made.TotalArea(), 1e-6 * made.TotalArea());
  EXPECT_NEAR(EnclosedVolume(b.mesh), EnclosedVolume(made.mesh), 1e-6 * EnclosedVolume(made.mesh));
  EXPECT_NO_THROW(CheckClosedManifold(b.mesh, b.name));
  EXPECT_EQ(b.elements.size(), b.mesh.triangles.size());
}

// ---- Bad files ---------------------------------------------------------------

TEST_F(Rft3dMeshIo, AnOpenMeshIsRefusedUnlessAllowed) {
  Mesh m = MakeBox(0.05, 0.03, 0.01, 0.006).mesh;
  m.triangles.pop_back();
  const fs::path p = Write("open.stl", BinaryStl(m));
  const std::string e = ReadError(p);
  EXPECT_TRUE(Contains(e, p.string()) && Contains(e, "not closed") && Contains(e, "open")) << e;
  MeshReadOptions o;
  o.require_closed = false;
  EXPECT_EQ(ReadMeshBody(p, o).mesh.triangles.size(), m.triangles.size());
}

TEST_F(Rft3dMeshIo, ANonManifoldMeshIsRefused) {
  // Two tetrahedra sharing one edge (4 triangles on it), as OBJ.
  const fs::path p = Write("two.obj",
                           "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 0.5 1\nv 0.5 -1 0\nv 0.5 -0.5 -1\n"
                           "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n"
                           "f 1 5 2\nf 1 2 6\nf 2 5 6\nf 5 1 6\n");
  const std::string e = ReadError(p);
  EXPECT_TRUE(Contains(e, p.string()) && Contains(e, "non-manifold")) << e;
}

TEST_F(Rft3dMeshIo, InwardNormalsAreRefused) {
  Mesh m = MakeSphere(0.03, 0.01).mesh;
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  for (const std::string name : {"inward.stl", "inward.obj"}) {
    const fs::path p = Write(name, name.ends_with(".stl") ? ToStlAscii(m, "in") : Obj(m));
    const std::string e = ReadError(p);
    EXPECT_TRUE(Contains(e, p.string()) && Contains(e, "inward")) << e;
  }
}

TEST_F(Rft3dMeshIo, AZeroAreaTriangleIsRefusedNamingIt) {
  // An extra facet on an edge of a 4 x 2 x 1 box, its third vertex the
  // edge's midpoint: exactly collinear in float too (all coordinates are
  // multiples of 1/2).
  Mesh m = MakeBox(4, 2, 1, 1).mesh;
  const auto t = m.triangles[4];
  m.vertices.push_back(0.5 * (m.vertices[t[1]] + m.vertices[t[2]]));
  m.triangles.push_back({t[1], t[2], static_cast<int>(m.vertices.size()) - 1});
  const fs::path p = Write("flat.stl", BinaryStl(m));
  std::string e = ReadError(p);
  EXPECT_TRUE(Contains(e, p.string()) &&
              Contains(e, "triangle " + std::to_string(m.triangles.size()) + " has zero area"))
      << e;
  // A facet that repeats a vertex (CAD exports have them), in an OBJ sphere.
  Mesh s = MakeSphere(0.03, 0.01).mesh;
  s.triangles.insert(s.triangles.begin() + 7,
                     {s.triangles[3][0], s.triangles[3][1], s.triangles[3][0]});
  const fs::path q = Write("repeat.obj", Obj(s));
  e = ReadError(q);
  EXPECT_TRUE(Contains(e, q.string()) && Contains(e, "triangle 8 has zero area")) << e;
}

TEST_F(Rft3dMeshIo, MissingUnknownAndGarbageFilesAreRefusedNamingThem) {
  const fs::path missing = dir_ / "nothing.stl";
  std::string e = ReadError(missing);
  EXPECT_TRUE(Contains(e, missing.string()) && Contains(e, "no such")) << e;

  const fs::path ply = Write("body.ply", "ply\nformat ascii 1.0\nend_header\n");
  e = ReadError(ply);
  EXPECT_TRUE(Contains(e, ply.string()) && Contains(e, "\".ply\"") && Contains(e, ".stl or .obj"))
      << e;

  const fs::path garbage = Write("garbage.stl", "this is not\na mesh at all\n\x01\x02\x03");
  e = ReadError(garbage);
  EXPECT_TRUE(Contains(e, garbage.string()) && Contains(e, "cannot read")) << e;
  EXPECT_FALSE(Contains(e, "\n")) << e;  // one line

  const fs::path empty_obj = Write("empty.obj", "# nothing here\n");
  e = ReadError(empty_obj);
  EXPECT_TRUE(Contains(e, empty_obj.string())) << e;

  const fs::path lines = Write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n");
  e = ReadError(lines);
  EXPECT_TRUE(Contains(e, lines.string()) && Contains(e, "no triangles")) << e;
}

}  // namespace
}  // namespace grft::rft3d
