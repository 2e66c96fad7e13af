#include "xsr/eval/slice.h"

#include <doctest/doctest.h>

#include "mesh_checks.h"
#include "scratch_dir.h"
#include "test_meshes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "xsr/core/error.h"
#include "xsr/eval/shapes_2.h"
#include "xsr/sections/validate_sections.h"

namespace {
using xsr::test::icosphere;
using xsr::test::max_edge;


// Signed area of a contour seen from the normal's side (positive: counter-clockwise).
double signed_area(const xsr::Points<3>& c, const Eigen::Vector3d& n) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (Eigen::Index i = 0; i < c.rows(); ++i) s += c.row(i).transpose().cross(c.row((i + 1) % c.rows()).transpose());
  return 0.5 * s.dot(n);
}

xsr::Section<3> plane(Eigen::Vector3d o, Eigen::Vector3d n) {
  xsr::Section<3> s;
  s.origin = o;
  s.normal = n.normalized();
  return s;
}

xsr::Section<2> line(Eigen::Vector2d o, Eigen::Vector2d n) {
  xsr::Section<2> s;
  s.origin = o;
  s.normal = n.normalized();
  return s;
}

xsr::MultiPolygon2 square_with_hole() {
  xsr::MultiPolygon2 mp;
  xsr::bg::read_wkt("MULTIPOLYGON(((0 0,4 0,4 4,0 4,0 0),(1 1,1 3,3 3,3 1,1 1)))", mp);
  xsr::bg::correct(mp);
  return mp;
}

std::string temp_file(const std::string& name, const std::string& text) {
  static const xsr::test::ScratchDir dir("xsr_test_slice");
  const auto p = dir.path() / name;
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

TEST_CASE("slice_mesh: a sphere's cut is one circle of radius sqrt(R^2 - d^2) on the plane") {
  const double R = 1.0, d = 0.3;
  const xsr::TriangleMesh m = icosphere(4, R);
  // A vertex of the cut lies on a mesh edge: between R and R minus the edge's sag from the sphere.
  const double L = max_edge(m), sag = R - std::sqrt(R * R - L * L / 4);
  const Eigen::Vector3d n = Eigen::Vector3d(1, 2, 3).normalized();
  const auto s = xsr::slice_mesh(m, {plane(d * n, n)});
  REQUIRE(s.sections.size() == 1);
  REQUIRE(s.sections[0].contours.size() == 1);
  const auto& c = s.sections[0].contours[0];
  CHECK(c.rows() > 20);
  const double rmax = std::sqrt(R * R - d * d), rmin = std::sqrt((R - sag) * (R - sag) - d * d);
  for (Eigen::Index i = 0; i < c.rows(); ++i) {
    const Eigen::Vector3d p = c.row(i).transpose();
    CHECK(std::abs(n.dot(p) - d) < 1e-9);
    const double r = (p - d * n).norm();
    CHECK(r <= rmax + 1e-9);
    CHECK(r >= rmin - 1e-9);
    // No repeated last point, no consecutive duplicates.
    CHECK((c.row(i) - c.row((i + 1) % c.rows())).norm() > 1e-12);
  }
  CHECK(signed_area(c, n) > 0);  // an outer ring runs counter-clockwise seen from the normal
}

// A plane a hair (1e-9) beside a mesh vertex crosses the vertex's edges at points closer than
// reconstruct's tolerance (1e-6 of the domain's diagonal): they count once already in the
// section, so that reconstruct, given the slicer's own sections, has no repeats to warn of.
TEST_CASE("slice_mesh: a plane a hair beside a vertex gives no points within the tolerance") {
  const xsr::TriangleMesh m = icosphere(3);
  const Eigen::Vector3d v = m.V.row(0).transpose(), n = Eigen::Vector3d(0.3, -0.2, 1).normalized();
  const auto s = xsr::slice_mesh(m, {plane(v - 1e-9 * n, n), plane(v + 1e-9 * n, n)});
  const double diag = (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm();
  for (const auto& sec : s.sections) {
    REQUIRE(sec.contours.size() == 1);
    const auto& c = sec.contours[0];
    double closest = INFINITY;
    for (Eigen::Index i = 0; i < c.rows(); ++i) closest = std::min(closest, (c.row(i) - c.row((i + 1) % c.rows())).norm());
    CHECK(closest > 1.1e-6 * diag);
  }
  std::vector<std::string> warnings;
  for (const auto& sec : s.sections) {   // one at a time: 2e-9 apart, the two are one plane to it
    xsr::Sections<3> one;
    one.sections = {sec};
    xsr::validate_sections<3>(one, "", {}, [&](const std::string& w) { warnings.push_back(w); });
  }
  CHECK(xsr::test::count_containing(warnings, "repeat") == 0);
}

// with_normals: the mesh's interpolated vertex normals at the contour points. On an icosphere
// they are the sphere's normals within the facets' angle, and a mesh whose triangles face
// inwards gives the same (outward) normals.
TEST_CASE("slice_mesh: with normals, a sphere's contour points carry its outward normals") {
  const xsr::TriangleMesh m = icosphere(4, 1.0);
  xsr::TriangleMesh flipped = m;
  flipped.F.col(1).swap(flipped.F.col(2));
  const Eigen::Vector3d n = Eigen::Vector3d(1, 2, 3).normalized();
  const double facet = 2 * std::asin(max_edge(m) / 2);   // the angle between neighbouring vertices
  for (const xsr::TriangleMesh* mesh : std::array<const xsr::TriangleMesh*, 2>{&m, &flipped}) {
    const auto s = xsr::slice_mesh(*mesh, {plane(0.3 * n, n), plane({0, 0, 1.5}, {0, 0, 1})}, true);
    REQUIRE(s.sections.size() == 2);
    CHECK(s.sections[1].surface_normals.empty());   // no contours, no normals
    REQUIRE(s.sections[0].surface_normals.size() == 1);
    const auto& c = s.sections[0].contours[0];
    const auto& g = s.sections[0].surface_normals[0];
    REQUIRE(g.rows() == c.rows());
    double worst = 0;
    for (Eigen::Index i = 0; i < c.rows(); ++i) {
      CHECK(g.row(i).norm() == doctest::Approx(1.0));
      worst = std::max(worst, std::acos(std::clamp(g.row(i).dot(c.row(i).normalized()), -1.0, 1.0)));
    }
    MESSAGE("normals at most ", worst * 180 / M_PI, " degrees from the sphere's (facets ", facet * 180 / M_PI, ")");
    CHECK(worst <= facet);
  }
  // Without: none.
  CHECK(xsr::slice_mesh(m, {plane(0.3 * n, n)}).sections[0].surface_normals.empty());
}

TEST_CASE("slice_mesh: a plane missing the mesh gives an empty section") {
  const auto s = xsr::slice_mesh(icosphere(2), {plane({0, 0, 1.5}, {0, 0, 1}), plane({0, 0, 0}, {0, 0, 1})});
  REQUIRE(s.sections.size() == 2);
  CHECK(s.sections[0].contours.empty());
  CHECK(s.sections[1].contours.size() == 1);
  CHECK(s.sections[0].normal.isApprox(Eigen::Vector3d(0, 0, 1)));
}

TEST_CASE("slice_mesh: a torus gives nested rings across its hole and two separate rings through its tube") {
  const double R = 2, r = 0.5;
  const xsr::TriangleMesh m = xsr::test::torus_mesh(R, r, 64, 32);
  const Eigen::Vector3d z(0, 0, 1), y(0, 1, 0);
  const auto s = xsr::slice_mesh(m, {plane({0, 0, 0.1}, z), plane({0, 0.2, 0}, y)});
  REQUIRE(s.sections.size() == 2);

  // z = 0.1: two concentric circles, the outer one counter-clockwise, the hole clockwise.
  const auto& across = s.sections[0].contours;
  REQUIRE(across.size() == 2);
  const double ro = R + std::sqrt(r * r - 0.01), ri = R - std::sqrt(r * r - 0.01);
  int outer = 0, inner = 0;
  for (const auto& c : across) {
    const double mean_r = c.leftCols(2).rowwise().norm().mean();
    if (std::abs(mean_r - ro) < 0.02) {
      ++outer;
      CHECK(signed_area(c, z) > 0);
    } else if (std::abs(mean_r - ri) < 0.02) {
      ++inner;
      CHECK(signed_area(c, z) < 0);
    }
  }
  CHECK(outer == 1);
  CHECK(inner == 1);

  // y = 0.2: the tube is cut twice, near x = ±2; neither ring holds the other.
  const auto& through = s.sections[1].contours;
  REQUIRE(through.size() == 2);
  double xs[2];
  for (int k = 0; k < 2; ++k) {
    xs[k] = through[std::size_t(k)].col(0).mean();
    CHECK(signed_area(through[std::size_t(k)], y) > 0);
    CHECK((through[std::size_t(k)].col(1).array() - 0.2).abs().maxCoeff() < 1e-9);
  }
  CHECK(std::abs(std::abs(xs[0]) - R) < 0.05);
  CHECK(xs[0] * xs[1] < 0);
}

TEST_CASE("slice_mesh: a mesh with a hole is refused") {
  xsr::TriangleMesh m = icosphere(2);
  m.F.conservativeResize(m.F.rows() - 1, 3);  // drop one face: the cut through it is open
  // Aim the plane through the removed face's centroid.
  const xsr::TriangleMesh full = icosphere(2);
  const Eigen::Index last = full.F.rows() - 1;
  const Eigen::Vector3d g = ((full.V.row(full.F(last, 0)) + full.V.row(full.F(last, 1)) + full.V.row(full.F(last, 2))) / 3).transpose();
  CHECK_THROWS_AS(xsr::slice_mesh(m, {plane(g, Eigen::Vector3d(0.3, 1, 0.2))}), xsr::InputError);
}

TEST_CASE("slice_polygon: a square with a hole gives the expected intervals") {
  const auto shape = square_with_hole();
  const auto s = xsr::slice_polygon(shape, {line({0, 2}, {0, -1}),        // through the hole, t = +x
                                            line({0, 0.5}, {0, 1}),       // below the hole, t = -x
                                            line({0, 0}, {1, -1}),        // the diagonal, through 4 corners
                                            line({0, 5}, {0, 1})});       // misses
  REQUIRE(s.sections.size() == 4);
  const auto& a = s.sections[0].contours;
  REQUIRE(a.size() == 2);
  CHECK(a[0].row(0).isApprox(Eigen::RowVector2d(0, 2)));
  CHECK(a[0].row(1).isApprox(Eigen::RowVector2d(1, 2)));
  CHECK(a[1].row(0).isApprox(Eigen::RowVector2d(3, 2)));
  CHECK(a[1].row(1).isApprox(Eigen::RowVector2d(4, 2)));

  const auto& b = s.sections[1].contours;  // sorted along t = (-1, 0): from x = 4 down to x = 0
  REQUIRE(b.size() == 1);
  CHECK(b[0].row(0).isApprox(Eigen::RowVector2d(4, 0.5)));
  CHECK(b[0].row(1).isApprox(Eigen::RowVector2d(0, 0.5)));

  const auto& c = s.sections[2].contours;  // t = (1, 1)/√2
  REQUIRE(c.size() == 2);
  CHECK((c[0].row(0) - Eigen::RowVector2d(0, 0)).norm() < 1e-12);
  CHECK((c[0].row(1) - Eigen::RowVector2d(1, 1)).norm() < 1e-12);
  CHECK((c[1].row(0) - Eigen::RowVector2d(3, 3)).norm() < 1e-12);
  CHECK((c[1].row(1) - Eigen::RowVector2d(4, 4)).norm() < 1e-12);

  CHECK(s.sections[3].contours.empty());
}

TEST_CASE("slice_polygon: touching polygons give one merged interval") {
  xsr::MultiPolygon2 mp;
  xsr::bg::read_wkt("MULTIPOLYGON(((0 0,1 0,1 1,0 1,0 0)),((1 0,2 0,2 1,1 1,1 0)))", mp);
  xsr::bg::correct(mp);
  const auto s = xsr::slice_polygon(mp, {line({0, 0.5}, {0, -1})});
  REQUIRE(s.sections[0].contours.size() == 1);
  CHECK(s.sections[0].contours[0].row(0).isApprox(Eigen::RowVector2d(0, 0.5)));
  CHECK(s.sections[0].contours[0].row(1).isApprox(Eigen::RowVector2d(2, 0.5)));
}

// with_normals: each interval end takes the crossed edge's normal, turned out of the interval:
// the square with a hole cut along y = 2 has vertical edges there: -x at x = 0 and 3, +x at
// x = 1 and 4, out of each interval (the hole's edges face into the hole). On touching squares the merged interval keeps its outer
// ends' normals.
TEST_CASE("slice_polygon: with normals, interval ends carry the outward normals of the edges crossed") {
  const auto s = xsr::slice_polygon(square_with_hole(), {line({0, 2}, {0, -1})}, true);   // along +x
  const auto& c = s.sections[0].contours;
  const auto& g = s.sections[0].surface_normals;
  REQUIRE(c.size() == 2);
  REQUIRE(g.size() == 2);
  CHECK(g[0].row(0).isApprox(Eigen::RowVector2d(-1, 0)));
  CHECK(g[0].row(1).isApprox(Eigen::RowVector2d(1, 0)));
  CHECK(g[1].row(0).isApprox(Eigen::RowVector2d(-1, 0)));
  CHECK(g[1].row(1).isApprox(Eigen::RowVector2d(1, 0)));
  // A circle's polygon: within the edges' turn of the radial direction.
  const int n = 64;
  xsr::MultiPolygon2 disc;
  disc.resize(1);
  for (int i = n; i >= 0; --i)
    disc[0].outer().push_back({std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n)});
  xsr::bg::correct(disc);
  const auto d = xsr::slice_polygon(disc, {line({0, 0.3}, {0.2, 1}), line({0.1, -0.5}, {1, 1})}, true);
  for (const auto& sec : d.sections) {
    REQUIRE(sec.surface_normals.size() == 1);
    for (int e = 0; e < 2; ++e)
      CHECK(std::acos(std::clamp(sec.surface_normals[0].row(e).dot(sec.contours[0].row(e).normalized()), -1.0, 1.0)) <=
            2 * M_PI / n);
  }
  xsr::MultiPolygon2 mp;
  xsr::bg::read_wkt("MULTIPOLYGON(((0 0,1 0,1 1,0 1,0 0)),((1 0,2 0,2 1,1 1,1 0)))", mp);
  xsr::bg::correct(mp);
  const auto m = xsr::slice_polygon(mp, {line({0, 0.5}, {0, -1})}, true);
  REQUIRE(m.sections[0].surface_normals.size() == 1);
  CHECK(m.sections[0].surface_normals[0].row(0).isApprox(Eigen::RowVector2d(-1, 0)));
  CHECK(m.sections[0].surface_normals[0].row(1).isApprox(Eigen::RowVector2d(1, 0)));
  CHECK(xsr::slice_polygon(disc, {line({0, 0}, {0, 1})}).sections[0].surface_normals.empty());
}

TEST_CASE("slice_polygon: interval lengths match Boost.Geometry's line-polygon intersection") {
  const auto shape = xsr::flower_shape(5, 500);
  const auto lines = xsr::random_planes<2>(xsr::Box<2>(Eigen::Vector2d(-1.4, -1.4), Eigen::Vector2d(1.4, 1.4)), 20, 7);
  const auto s = xsr::slice_polygon(shape, lines);
  REQUIRE(s.sections.size() == lines.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const Eigen::Vector2d t(-lines[i].normal.y(), lines[i].normal.x());
    const Eigen::Vector2d a = lines[i].origin - 10 * t, b = lines[i].origin + 10 * t;
    xsr::bg::model::linestring<xsr::Point2> ls{{a.x(), a.y()}, {b.x(), b.y()}};
    xsr::bg::model::multi_linestring<xsr::bg::model::linestring<xsr::Point2>> cut;
    xsr::bg::intersection(ls, shape, cut);
    double len = 0, prev = -1e300;
    for (const auto& c : s.sections[i].contours) {
      const double u = t.dot(c.row(0).transpose() - lines[i].origin), v = t.dot(c.row(1).transpose() - lines[i].origin);
      CHECK(u < v);      // each interval runs along t
      CHECK(prev < u);   // and they are sorted along t, disjoint
      prev = v;
      len += v - u;
      CHECK(std::abs(lines[i].normal.dot(c.row(0).transpose() - lines[i].origin)) < 1e-12);
    }
    CHECK(len == doctest::Approx(xsr::bg::length(cut)).epsilon(1e-9));
  }
}

TEST_CASE("random_planes: deterministic, inside the middle 60 %, unit and uniform directions") {
  const xsr::Box<3> box(Eigen::Vector3d(-1, 0, 2), Eigen::Vector3d(3, 1, 4));
  const auto a = xsr::random_planes<3>(box, 4000, 42), b = xsr::random_planes<3>(box, 4000, 42);
  const auto c = xsr::random_planes<3>(box, 4000, 43);
  REQUIRE(a.size() == 4000);
  int same = 0, flat = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].origin == b[i].origin);
    CHECK(a[i].normal == b[i].normal);
    same += a[i].origin == c[i].origin;
    CHECK(a[i].normal.norm() == doctest::Approx(1.0));
    for (int k = 0; k < 3; ++k) {
      CHECK(a[i].origin[k] >= box.min()[k] + 0.2 * box.sizes()[k]);
      CHECK(a[i].origin[k] <= box.min()[k] + 0.8 * box.sizes()[k]);
    }
    flat += std::abs(a[i].normal.z()) < 0.5;
  }
  CHECK(same == 0);
  // Uniform on the sphere: |n_z| is uniform on [0, 1] (Archimedes), so about half lie below 0.5.
  CHECK(std::abs(flat / 4000.0 - 0.5) < 0.05);
  const auto l = xsr::random_planes<2>(xsr::Box<2>(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)), 3, 1);
  CHECK(l.size() == 3);
  CHECK(l[0].normal.norm() == doctest::Approx(1.0));
}

TEST_CASE("read_planes: reads planes and lines, names the bad entry") {
  const auto p3 = temp_file("p3.json", R"({"planes":[{"origin":[0,0,1],"normal":[0,0,2]},{"origin":[1,2,3],"normal":[1,1,0]}]})");
  const auto planes = xsr::read_planes<3>(p3);
  REQUIRE(planes.size() == 2);
  CHECK(planes[0].origin == Eigen::Vector3d(0, 0, 1));
  CHECK(planes[0].normal == Eigen::Vector3d(0, 0, 1));
  CHECK(planes[1].normal.isApprox(Eigen::Vector3d(1, 1, 0).normalized()));
  CHECK(planes[1].contours.empty());

  const auto p2 = temp_file("p2.json", R"({"planes":[{"origin":[0,1],"normal":[0,-3]}]})");
  const auto lines = xsr::read_planes<2>(p2);
  REQUIRE(lines.size() == 1);
  CHECK(lines[0].normal == Eigen::Vector2d(0, -1));
  CHECK_THROWS_AS(xsr::read_planes<3>(p2), xsr::InputError);  // 2-vectors where 3 are needed

  const auto bad = temp_file("bad.json", R"({"planes":[{"origin":[0,0,1],"normal":[0,0,1]},{"origin":[0,0,1]}]})");
  try {
    xsr::read_planes<3>(bad);
    FAIL("no error");
  } catch (const xsr::InputError& e) {
    CHECK(std::string(e.what()).find("plane 1") != std::string::npos);
    CHECK(std::string(e.what()).find("normal") != std::string::npos);
  }
  const auto zero = temp_file("zero.json", R"({"planes":[{"origin":[0,0,1],"normal":[0,0,0]}]})");
  CHECK_THROWS_AS(xsr::read_planes<3>(zero), xsr::InputError);
  CHECK_THROWS_AS(xsr::read_planes<3>(temp_file("junk.json", "{not json")), xsr::InputError);
  CHECK_THROWS_AS(xsr::read_planes<3>("/nonexistent/planes.json"), xsr::InputError);
  const auto far = temp_file("far.json", R"({"planes":[{"origin":[0,0,1e300],"normal":[0,0,1]}]})");
  CHECK_THROWS_WITH_AS(xsr::read_planes<3>(far), doctest::Contains("plane 0: the origin exceeds the supported magnitude"),
                       xsr::InputError);
  // huge normal components are fine: only the direction counts
  const auto big = temp_file("big.json", R"({"planes":[{"origin":[0,0,1],"normal":[0,1e300,1e300]}]})");
  CHECK((xsr::read_planes<3>(big)[0].normal - xsr::Vec<3>(0, 1, 1).normalized()).norm() < 1e-15);
}

TEST_CASE("parallel_planes: k planes across the longest axis, at the middles of k equal slabs") {
  const xsr::Box<3> box(Eigen::Vector3d(0, -1, 2), Eigen::Vector3d(1, 3, 2.5));   // longest along y
  const auto p = xsr::parallel_planes<3>(box, 4);
  REQUIRE(p.size() == 4);
  for (int i = 0; i < 4; ++i) {
    CHECK(p[std::size_t(i)].normal == Eigen::Vector3d::UnitY());
    CHECK(p[std::size_t(i)].origin.y() == doctest::Approx(-1 + (i + 0.5)));
    CHECK(box.contains(p[std::size_t(i)].origin));
  }
  const auto l = xsr::parallel_planes<2>(xsr::Box<2>(Eigen::Vector2d(0, 0), Eigen::Vector2d(4, 1)), 2);
  REQUIRE(l.size() == 2);
  CHECK(l[1].normal == Eigen::Vector2d::UnitX());
  CHECK(l[1].origin.x() == doctest::Approx(3.0));
  CHECK_THROWS_AS(xsr::parallel_planes<3>(box, 0), xsr::InputError);
}

TEST_CASE("spread_planes: k planes, most across the longest axis within 25 degrees, the rest along it") {
  const xsr::Box<3> box(xsr::Vec<3>(0, 0, 0), xsr::Vec<3>(1, 4, 2));   // longest axis: y
  const auto P = xsr::spread_planes<3>(box, 7, 3);
  REQUIRE(P.size() == 7);
  int across = 0, along = 0;
  for (const auto& s : P) {
    CHECK(s.normal.norm() == doctest::Approx(1.0));
    CHECK(box.contains(s.origin));
    if (std::abs(s.normal.y()) >= std::cos(25.0 * M_PI / 180.0) - 1e-12) ++across;
    if (std::abs(s.normal.y()) < 1e-12) ++along;
  }
  CHECK(across == 5);
  CHECK(along == 2);
  const auto Q = xsr::spread_planes<3>(box, 7, 3);
  for (std::size_t i = 0; i < P.size(); ++i) CHECK(P[i].normal == Q[i].normal);
  const auto L = xsr::spread_planes<2>(xsr::Box<2>(xsr::Vec<2>(0, 0), xsr::Vec<2>(3, 1)), 5, 1);
  CHECK(L.size() == 5);
}
