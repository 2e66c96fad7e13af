#include "xsr/io/mesh_io.h"

#include <doctest/doctest.h>

#include "scratch_dir.h"
#include "test_meshes.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include "xsr/core/error.h"

namespace {
using xsr::test::icosphere;

std::string temp_path(const std::string& name) {
  static const xsr::test::ScratchDir dir("xsr_test_mesh_io");
  return (dir.path() / name).string();
}

std::string write_text(const std::string& name, const std::string& text) {
  const std::string p = temp_path(name);
  std::ofstream(p) << text;
  return p;
}

// Faces as sets of rotations-normalised triples, so a reader may start a face at any corner.
std::multiset<std::array<int, 3>> face_set(const xsr::TriangleMesh& m) {
  std::multiset<std::array<int, 3>> s;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    std::array<int, 3> t{m.F(f, 0), m.F(f, 1), m.F(f, 2)};
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    s.insert(t);
  }
  return s;
}

double total_area(const xsr::TriangleMesh& m) {
  double a = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d p = m.V.row(m.F(f, 0)), q = m.V.row(m.F(f, 1)), r = m.V.row(m.F(f, 2));
    a += 0.5 * (q - p).cross(r - p).norm();
  }
  return a;
}

}  // namespace

TEST_CASE("mesh_io: write then read gives the same mesh in every format") {
  xsr::TriangleMesh m = icosphere(2, 1.7);
  m.V.col(0).array() += 0.123456789012345;  // digits that a short float format would lose
  m.N = (m.V.rowwise() - Eigen::RowVector3d(0.123456789012345, 0, 0)).rowwise().normalized();
  for (const std::string ext : {"off", "obj", "ply", "stl"}) {
    CAPTURE(ext);
    const std::string p = temp_path("round." + ext);
    xsr::write_mesh(p, m);
    const xsr::TriangleMesh r = xsr::read_mesh(p);
    REQUIRE(r.V.rows() == m.V.rows());
    REQUIRE(r.F.rows() == m.F.rows());
    if (ext == "stl") {
      // STL stores corners, not shared vertices: compare the triangles' geometry instead.
      std::multiset<std::array<double, 3>> a, b;
      for (Eigen::Index i = 0; i < m.V.rows(); ++i) a.insert({m.V(i, 0), m.V(i, 1), m.V(i, 2)});
      for (Eigen::Index i = 0; i < r.V.rows(); ++i) b.insert({r.V(i, 0), r.V(i, 1), r.V(i, 2)});
      auto ia = a.begin();
      for (auto ib = b.begin(); ib != b.end(); ++ia, ++ib)
        for (int k = 0; k < 3; ++k) CHECK(std::abs((*ia)[std::size_t(k)] - (*ib)[std::size_t(k)]) < 1e-6);
      CHECK(total_area(r) == doctest::Approx(total_area(m)).epsilon(1e-6));
    } else {
      CHECK((r.V - m.V).cwiseAbs().maxCoeff() < 1e-12);
      CHECK(face_set(r) == face_set(m));
    }
    if (ext == "off" || ext == "ply") {  // the formats whose CGAL reader gives the normals back
      REQUIRE(r.N.rows() == m.N.rows());
      CHECK((r.N - m.N).cwiseAbs().maxCoeff() < 1e-12);
    }
  }
}

// CGAL's writers only print "Could not create file." on stderr: write_mesh says which file and why.
TEST_CASE("mesh_io: a mesh that cannot be written names the file and the reason") {
  const std::string path = temp_path("missing_folder") + "/m.off";
  try {
    xsr::write_mesh(path, icosphere(1, 1.0));
    FAIL("expected an error");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()) == path + ": cannot write the mesh (No such file or directory)");
  }
}

TEST_CASE("mesh_io: .obj carries the normals as vn lines") {
  xsr::TriangleMesh m = icosphere(0);
  m.N = m.V.rowwise().normalized();
  const std::string p = temp_path("normals.obj");
  xsr::write_mesh(p, m);
  std::ifstream in(p);
  int vn = 0;
  for (std::string line; std::getline(in, line);) vn += line.rfind("vn ", 0) == 0;
  CHECK(vn == m.V.rows());
}

TEST_CASE("mesh_io: the V, F, N overload writes what the TriangleMesh one writes") {
  const xsr::TriangleMesh m = icosphere(1, 0.5);
  const Eigen::MatrixXd V = m.V, N = m.V.rowwise().normalized();
  const Eigen::MatrixXi F = m.F;
  const std::string p = temp_path("matrices.off");
  xsr::write_mesh(p, V, F, N);
  const xsr::TriangleMesh r = xsr::read_mesh(p);
  REQUIRE(r.V.rows() == V.rows());
  CHECK((r.V - m.V).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(face_set(r) == face_set(m));
  REQUIRE(r.N.rows() == N.rows());
  CHECK((Eigen::MatrixXd(r.N) - N).cwiseAbs().maxCoeff() < 1e-12);
  // without normals: none come back
  xsr::write_mesh(p, V, F);
  CHECK(xsr::read_mesh(p).N.rows() == 0);
}

TEST_CASE("mesh_io: polygons are triangulated, area kept") {
  // A unit cube of six quads: twelve triangles, same area.
  const std::string cube = write_text("cube.off",
                                      "OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
                                      "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n");
  const xsr::TriangleMesh c = xsr::read_mesh(cube);
  CHECK(c.F.rows() == 12);
  CHECK(total_area(c) == doctest::Approx(6.0));
  // An L-shaped (non-convex) hexagon: a fan from a bad corner would cover area outside it.
  const std::string ell = write_text("ell.off", "OFF\n6 1 0\n0 0 0\n2 0 0\n2 1 0\n1 1 0\n1 2 0\n0 2 0\n6 3 4 5 0 1 2\n");
  const xsr::TriangleMesh l = xsr::read_mesh(ell);
  CHECK(l.F.rows() == 4);
  CHECK(total_area(l) == doctest::Approx(3.0));
}

TEST_CASE("mesh_io: bad files are InputError naming the file") {
  auto throws_naming = [](const std::string& p) {
    try {
      xsr::read_mesh(p);
    } catch (const xsr::InputError& e) {
      return std::string(e.what()).find(p) != std::string::npos;
    }
    return false;
  };
  CHECK(throws_naming(temp_path("does_not_exist.off")));
  CHECK(throws_naming(write_text("mesh.xyz", "1 2 3\n")));
  CHECK(throws_naming(write_text("empty.off", "OFF\n0 0 0\n")));
  CHECK(throws_naming(write_text("garbage.off", "this is not a mesh\n")));
  CHECK(throws_naming(write_text("nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n")));
  CHECK(throws_naming(write_text("index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")));
  // a huge coordinate (eval crashed on 1e300 before it was refused): named with its vertex
  const std::string huge = write_text("huge.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1e300 0\n3 0 1 2\n");
  CHECK(throws_naming(huge));
  CHECK_THROWS_WITH_AS(xsr::read_mesh(huge), doctest::Contains("vertex 2: a coordinate exceeds the supported magnitude"),
                       xsr::InputError);
  xsr::TriangleMesh m = icosphere(0);
  CHECK_THROWS_AS(xsr::write_mesh(temp_path("out.xyz"), m), xsr::InputError);
  m.F(0, 0) = 99;
  CHECK_THROWS_AS(xsr::write_mesh(temp_path("bad.off"), m), xsr::InputError);
}

// Files the fuzzer (tests/fuzz/fuzz_mesh.cpp) or a hand found: counts beyond what the file holds
// made CGAL's readers reserve gigabytes (std::bad_alloc, exit status 1) or loop for minutes, and
// short lines, unexpected types and bad indices made them read out of bounds. OFF and PLY are
// read by xsr itself now; each case is an InputError naming the file and the place.
namespace {
void refused(const std::string& p, const std::string& what) {
  CAPTURE(p);
  const std::string expected = p + ": " + what;
  CHECK_THROWS_WITH_AS(xsr::read_mesh(p), doctest::Contains(expected.c_str()), xsr::InputError);
}
void refused(const std::string& name, const std::string& text, const std::string& what) {
  refused(write_text(name, text), what);
}

const std::string tri = "0 0 0\n1 0 0\n0 1 0\n";   // three vertex lines
}  // namespace

TEST_CASE("mesh_io: hostile OFF files are InputError naming the place") {
  refused("many_vertices.off", "OFF\n1000000000 1 0\n" + tri,
          "the header announces 1000000000 vertices, the file ends after 3");
  refused("many_faces.off", "OFF\n3 4000000000 0\n" + tri + "3 0 1 2\n",
          "the header announces 4000000000 faces, the file ends after 1");
  refused("negative.off", "OFF\n-3 1 0\n" + tri + "3 0 1 2\n", "header: a negative vertex or face count");
  refused("long_face.off", "OFF\n3 1 0\n" + tri + "4000000000 0 1 2\n",
          "face 0: announces 4000000000 vertices, its line holds 3 indices");
  refused("short_face.off", "OFF\n3 1 0\n" + tri + "4 0 1 2\n", "face 0: announces 4 vertices, its line holds 3 indices");
  refused("negative_index.off", "OFF\n3 1 0\n" + tri + "3 0 1 -3\n", "face 0: vertex index -3 out of range");
  refused("edge.off", "OFF\n3 2 0\n" + tri + "3 0 1 2\n2 0 1\n", "face 1: fewer than three vertices");
  refused("binary.off", "OFF BINARY\n", "binary OFF is not supported");
  refused("homogeneous.off", "4OFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n", "header: '4OFF' is not supported");
  refused("short_vertex.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0\n0 1 0 0 0 1\n3 0 1 2\n",
          "vertex 1: 3 numbers, expected at least 6");
  refused("word.off", "OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", "vertex 1: 'zero' is not a finite number");
  // What is well formed is read: comments, counts on the header's line, colours read past.
  CHECK(xsr::read_mesh(write_text("one_face.off", "OFF\n3 1 0\n# a comment\n" + tri + "3 0 1 2\n")).F.rows() == 1);
  const xsr::TriangleMesh coloured = xsr::read_mesh(write_text(
      "coloured.off", "CNOFF 3 1 0\n0 0 0 0 0 1 255 0 0\n1 0 0 0 0 1 0 255 0 # red\n0 1 0 0 0 1 0 0 255\n3 0 1 2 7 7 7\n"));
  CHECK(coloured.F.rows() == 1);
  CHECK(coloured.N.rows() == 3);
  CHECK(coloured.N.row(1) == Eigen::RowVector3d(0, 0, 1));
}

namespace {
// A binary PLY of a tetrahedron's four vertices and one face whose list length is `count`.
std::string binary_ply(const std::string& name, std::uint32_t count) {
  const std::string p = temp_path(name);
  std::ofstream out(p, std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
         "property float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n";
  const float v[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  out.write(reinterpret_cast<const char*>(v), sizeof v);   // little endian, as on the machines we build for
  out.write(reinterpret_cast<const char*>(&count), sizeof count);
  const std::int32_t f[3] = {0, 1, 2};
  out.write(reinterpret_cast<const char*>(f), sizeof f);
  return p;
}
}  // namespace

TEST_CASE("mesh_io: hostile PLY files are InputError naming the place") {
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  const std::string vertices = "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz;
  const std::string faces = "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string ply = vertices + faces + "end_header\n" + tri;   // a face line follows
  refused("many_items.ply", "ply\nformat ascii 1.0\nelement vertex 4000000000\n" + xyz + faces + "end_header\n0 0\n",
          "element vertex: the header announces 4000000000 items, more than the 4 bytes after it can hold");
  refused("no_properties.ply", vertices + faces + "element junk 1000000000000\nend_header\n" + tri + "3 0 1 2\n",
          "element junk: the header announces 1000000000000 items");
  refused("negative.ply", vertices + "element face -1\nproperty list uchar int vertex_indices\nend_header\n" + tri,
          "header line 7: element face: '-1' is not a count");
  refused("long_list.ply", vertices + "element face 1\nproperty list uint int vertex_indices\nend_header\n" + tri +
                               "4000000000 0 1 2\n",
          "face 0: a list of 4000000000 values, more than the rest of the file holds");
  refused(binary_ply("long_list_binary.ply", 4000000000u),
          "face 0: a list of 4000000000 values, more than the rest of the file holds");
  refused("not_a_number.ply", vertices + faces + "end_header\n0 0 x\n1 0 0\n0 1 0\n3 0 1 2\n",
          "vertex 0: 'x' is not a value of its property's type");
  refused("truncated.ply", ply + "3 0 1\n", "face 0: the file ends before this item");
  refused("past_end.ply", ply + "3 0 1 3\n", "face 0: vertex index 3 out of range");
  refused("type.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty quad x\nend_header\n0\n0\n0\n",
          "header line 4: property 'quad' is not of a PLY type");
  // A face element without its corners made CGAL's reader test a flag it never set; coordinates
  // of an integer type tripped its assertion (a null pointer without assertions). xsr's reader
  // needs the corners and takes coordinates of any numeric type.
  refused("no_corners.ply", vertices + "element face 1\nproperty uchar junk\nend_header\n" + tri + "3\n",
          "element face: no list of integers named vertex_indices");
  const std::string ints = "property int x\nproperty short y\nproperty uchar z\n";
  const std::string int_ply = "ply\nformat ascii 1.0\nelement vertex 3\n" + ints + faces + "end_header\n" + tri + "3 0 1 2\n";
  CHECK(xsr::read_mesh(write_text("int_coordinates.ply", int_ply)).V.row(2) == Eigen::RowVector3d(0, 1, 0));
  // The same files with lengths that fit are read.
  CHECK(xsr::read_mesh(binary_ply("one_face.ply", 3)).F.rows() == 1);
  CHECK(xsr::read_mesh(write_text("one_face.ply", ply + "3 0 1 2\n")).F.rows() == 1);
}

TEST_CASE("mesh_io: polygons and indices CGAL cannot take are InputError naming the face") {
  // Corners that coincide: CGAL cannot split the polygon, and its corners overflowed a triangle;
  // in a Surface_mesh they broke a precondition of the triangulation that splits polygons.
  refused("point_quad.off", "OFF\n7 2 0\n" + tri + "2 2 2\n2 2 2\n2 2 2\n2 2 2\n3 0 1 2\n4 3 4 5 6\n",
          "face 1: a polygon with two corners at the same point");
  refused("repeated_quad.off", "OFF\n4 2 0\n" + tri + "0 0 1\n3 0 1 2\n4 3 3 3 3\n",
          "face 1: a polygon with two corners at the same point");
  refused("pinched_quad.obj", "v 0 0 1\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4 3\n",
          "face 1: a polygon with two corners at the same point");
  // A pentagon far from planar: CGAL reported success and left two triangles with broken links,
  // which the reader then walked for ever.
  refused("twisted.obj", "v 0 0 0\nv 1 0 0\nv 0 0 1\nv 0 1 0\nv 20 1 1\nf 1 2 3\nf 1 2 3 4 5\n",
          "face 1: a polygon that cannot be triangulated");
  // The fuzzer's input on which CGAL's triangulation looped for ever (its first byte picks the
  // format): polygons are split by xsr's own ear clipping now, and this one has no ear.
  std::ifstream seed(std::string(XSR_SOURCE_DIR) + "/tests/fuzz/corpus/mesh/regression_hang_polygon.obj", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(seed)), {});
  REQUIRE(bytes.size() > 1);
  refused("hang.obj", bytes.substr(1), "face 3: a polygon that cannot be triangulated");
  // Non-convex polygons are split into triangles that cover them (the L-shape above), convex ones
  // of any size into a fan.
  std::string circle = "OFF\n2000 1 0\n";
  for (int i = 0; i < 2000; ++i)
    circle += std::to_string(std::cos(i * 3.14159265358979 / 1000)) + " " + std::to_string(std::sin(i * 3.14159265358979 / 1000)) + " 0\n";
  circle += "2000";
  for (int i = 0; i < 2000; ++i) circle += " " + std::to_string(i);
  const xsr::TriangleMesh disc = xsr::read_mesh(write_text("disc.off", circle + "\n"));
  CHECK(disc.F.rows() == 1998);
  CHECK(total_area(disc) == doctest::Approx(3.14159265358979).epsilon(1e-5));
  // A pentagram turns left at every corner, like a convex polygon, but twice around: a fan would
  // cover its middle twice.
  std::string star = "OFF\n5 1 0\n";
  for (int k = 0; k < 5; ++k)
    star += std::to_string(std::cos(1.5707963 + 1.2566371 * k)) + " " + std::to_string(std::sin(1.5707963 + 1.2566371 * k)) + " 0\n";
  refused("star.off", star + "5 0 2 4 1 3\n", "face 0: a polygon that cannot be triangulated");
  refused("flat_quad.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 0\n4 0 1 2 3\n", "face 0: a polygon that cannot be triangulated");
  // A huge coordinate reached the exact predicates that split polygons, which trapped (SIGFPE):
  // coordinates are checked before any polygon is split.
  refused("huge_quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1e200 0\nv 0 1 0\nf 1 2 3 4\n",
          "vertex 2: a coordinate exceeds the supported magnitude");
  // An index one past the last vertex: CGAL's OBJ check lets it through, and its readers into a
  // Surface_mesh index the points with it unchecked.
  refused("past_end.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "face 0: vertex index 3 out of range");
}

TEST_CASE("mesh_io: non-manifold meshes are read and written as they are") {
  // Three triangles sharing one edge: no Surface_mesh holds that, the soup path must.
  const std::string p = write_text("fin.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n");
  const xsr::TriangleMesh m = xsr::read_mesh(p);
  CHECK(m.V.rows() == 5);
  CHECK(m.F.rows() == 3);
  const std::string q = temp_path("fin_out.off");
  xsr::write_mesh(q, m);
  const xsr::TriangleMesh r = xsr::read_mesh(q);
  CHECK(face_set(r) == face_set(m));
}
