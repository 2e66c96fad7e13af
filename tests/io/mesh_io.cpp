#include "xsr/io/mesh_io.h"

#include <doctest/doctest.h>

#include "test_meshes.h"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "xsr/core/error.h"

namespace {
using xsr::test::icosphere;

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "xsr_test_mesh_io";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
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
