// Degenerate arrangements: sections as scanners and hand tracing give them — nearly
// parallel or repeated planes, many planes through one line, contours touching each other or the
// domain, sliver cells, many planes, data that disagree. Every case runs the whole pipeline
// (xsr::reconstruct: merge_duplicate_sections, validate_sections, field, extraction) and checks
// the result: 3D closed, oriented and edge-manifold; 2D valid polygons; and in both R meets every
// input contour within one grid spacing (section_error_3 / section_error_2).
#include <doctest/doctest.h>

#include <chrono>
#include <regex>
#include <string>
#include <vector>

#include "analytic_sections.h"
#include "mesh_checks.h"
#include "xsr/core/error.h"
#include "xsr/eval/metrics.h"
#include "xsr/reconstruct.h"
#include "xsr/eval/slice.h"
#include "xsr/sections/validate_sections.h"

using namespace xsr;

namespace {

// cos and sin with the values that are exactly 0, ±1 in exact arithmetic made exact, so that
// contour vertices can lie exactly on axis planes.
double exact(double x) {
  if (std::abs(x) < 1e-15) return 0.0;
  if (std::abs(std::abs(x) - 1.0) < 1e-15) return x > 0 ? 1.0 : -1.0;
  return x;
}

// A circle of m points about c in the plane spanned by the unit vectors u, v (vertex 0 at
// c + rho·u): counter-clockwise seen from u × v.
Points<3> circle(const Vec<3>& c, const Vec<3>& u, const Vec<3>& v, double rho, int m, double phase = 0.0) {
  Points<3> P(m, 3);
  for (int i = 0; i < m; ++i) {
    const double t = 2 * M_PI * i / m + phase;
    P.row(i) = (c + rho * (exact(std::cos(t)) * u + exact(std::sin(t)) * v)).transpose();
  }
  return P;
}

// The section of the unit sphere on the plane through o with normal u × v (u, v orthonormal),
// its contour starting at the point in direction u from the circle's centre.
Section<3> sphere_cut(const Vec<3>& o, const Vec<3>& u, const Vec<3>& v, int m, double phase = 0.0, double r = 1.0) {
  Section<3> s;
  s.normal = u.cross(v).normalized();
  s.origin = o;
  const double d = s.normal.dot(o);
  const Vec<3> centre = d * s.normal;
  s.contours.push_back(circle(centre, u, v, std::sqrt(r * r - d * d), m, phase));
  return s;
}

// One reconstruction (xsr::reconstruct runs merge_duplicate_sections, validate_sections, the
// field and the extraction) with the mesh, its section error and the warnings of the run.
// `merged` is what merge_duplicate_sections alone says of the same input.
struct Result3 {
  TriangleMesh mesh;
  double section_error = 0, spacing = 0;
  int merged = 0;
  Timings timings;
  std::vector<std::string> warnings;
  int count(const std::string& word) const { return test::count_containing(warnings, word); }
};
Result3 run_3d(const Sections<3>& input, int resolution) {
  Result3 r;
  Sections<3> S = input;
  r.merged = merge_duplicate_sections<3>(S, "test", {}, [](const std::string&) {});
  Options o;
  o.resolution = resolution;
  const Result<3> R = reconstruct<3>(input, o);
  r.mesh = test::mesh_of(R);
  r.section_error = section_error_3(r.mesh, S);
  r.spacing = R.grid.spacing;
  r.timings = R.timings;
  r.warnings = R.warnings;
  return r;
}
void check_3d(const Result3& r) {
  CHECK(r.mesh.F.rows() > 0);
  CHECK(test::closed_oriented_manifold(r.mesh));
  CHECK(r.section_error <= r.spacing);
}

struct Result2 {
  MultiPolygon2 shape;
  double section_error = 0, spacing = 0;
  int merged = 0;
  std::vector<std::string> warnings;
  int count(const std::string& word) const { return test::count_containing(warnings, word); }
};
Result2 run_2d(const Sections<2>& input, int resolution) {
  Result2 r;
  Sections<2> S = input;
  r.merged = merge_duplicate_sections<2>(S, "test", {}, [](const std::string&) {});
  Options o;
  o.resolution = resolution;
  const Result<2> R = reconstruct<2>(input, o);
  r.shape = R.polygons;
  r.section_error = section_error_2(r.shape, S);
  r.spacing = R.grid.spacing;
  r.warnings = R.warnings;
  return r;
}
void check_2d(const Result2& r) {
  CHECK(!r.shape.empty());
  CHECK(bg::is_valid(r.shape));
  CHECK(r.section_error <= r.spacing);
}

// The line through o at angle a (direction (cos a, sin a)), cutting the unit disc.
Section<2> disc_line(const Vec<2>& o, double a, double r = 1.0) {
  return test::disc_section(Vec<2>::Zero(), r, o, Vec<2>(-std::sin(a), std::cos(a)));
}

const Vec<3> X = Vec<3>::UnitX(), Y = Vec<3>::UnitY(), Z = Vec<3>::UnitZ(), O = Vec<3>::Zero();

// Rotates v about the unit axis by angle a.
Vec<3> rotate(const Vec<3>& v, const Vec<3>& axis, double a) { return Eigen::AngleAxisd(a, axis) * v; }

// The "disagree" warning of mesh_cell_boundaries: (places, largest gap), (0, 0) when absent.
std::pair<int, double> disagreement_report(const std::vector<std::string>& warnings) {
  const std::regex re("([0-9]+) places?[^0-9]*largest gap ([0-9.eE+-]+)");
  for (const auto& w : warnings) {
    std::smatch m;
    if (std::regex_search(w, m, re)) return {std::stoi(m[1]), std::stod(m[2])};
  }
  return {0, 0.0};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
TEST_CASE("degenerate 3D: planes 1e-9 rad apart and a plane given twice are merged, then reconstructed") {
  Sections<3> S;
  S.sections = {sphere_cut(0.1 * Z, X, Y, 32), sphere_cut(0.05 * X, Y, Z, 32), sphere_cut(-0.1 * Y, Z, X, 32)};
  // the first plane again, its normal tilted by 1e-9 rad about the contour's centre (same contour)
  Section<3> tilted = S.sections[0];
  tilted.normal = rotate(tilted.normal, X, 1e-9);
  S.sections.push_back(tilted);
  // the second plane again, normal reversed and contour reversed: the same section
  Section<3> twice = S.sections[1];
  twice.normal = -twice.normal;
  twice.contours[0] = twice.contours[0].colwise().reverse().eval();
  S.sections.push_back(twice);
  const Result3 r = run_3d(S, 32);
  CHECK(r.merged == 2);
  CHECK(r.count("the same") == 2);   // reconstruct merged them too: one warning per merged section
  check_3d(r);
}

TEST_CASE("degenerate 2D: lines 1e-9 rad apart and a line given twice are merged, then reconstructed") {
  Sections<2> S;
  S.sections = {disc_line({0, 0.1}, 0.0), disc_line({0.05, 0}, M_PI / 2), disc_line({0.2, 0.2}, M_PI / 4)};
  Section<2> tilted = S.sections[0];
  tilted.normal = Eigen::Rotation2Dd(1e-9) * tilted.normal;
  S.sections.push_back(tilted);
  S.sections.push_back(S.sections[1]);
  const Result2 r = run_2d(S, 40);
  CHECK(r.merged == 2);
  CHECK(r.count("the same") == 2);
  check_2d(r);
}

// ---------------------------------------------------------------------------------------------
// Three (and four) planes through the z axis and the equator plane, all through the origin;
// contours share their crossings as vertices, so they cross exactly on the common lines.
TEST_CASE("degenerate 3D: three and four planes through one line, contours crossing exactly on it") {
  for (int k : {3, 4}) {
    CAPTURE(k);
    Sections<3> S;
    for (int i = 0; i < k; ++i) {
      const Vec<3> d = rotate(X, Z, M_PI * i / k);
      S.sections.push_back(sphere_cut(O, Z, d, 48));   // vertices at the poles and at ±d
    }
    // the equator, with vertices at every ±d (angles multiple of 2 pi / 48), so that it meets
    // each meridian's contour at a shared point as well; all planes pass through the origin
    S.sections.push_back(sphere_cut(O, X, Y, 48));
    const Result3 r = run_3d(S, 32);
    check_3d(r);
    CHECK(disagreement_report(r.warnings).first == 0);   // consistent contours: nothing to report
  }
}

// Oblique planes through a sphere, each contour a polygon of its own vertex count and phase:
// where two planes' polygons cross their common line their chords pass a sagitta apart, so a
// contour vertex of one lies just outside the other's polygon. That is no disagreement: a
// contour vertex is 0 whatever the votes, and the data agree everywhere else.
TEST_CASE("degenerate 3D: consistent oblique sections report no disagreement") {
  const Vec<3> a = Vec<3>(1, 0.3, 0.2).normalized(), b = Vec<3>(-0.2, 1, 0.4).normalized(),
               c = Vec<3>(0.3, -0.25, 1).normalized();
  Sections<3> S;
  S.sections = {sphere_cut(0.1 * a, b.cross(a).normalized(), a.cross(b.cross(a)).normalized(), 37, 0.3),
                sphere_cut(-0.2 * b, c.cross(b).normalized(), b.cross(c.cross(b)).normalized(), 45, 1.1),
                sphere_cut(0.15 * c, a.cross(c).normalized(), c.cross(a.cross(c)).normalized(), 52, 2.0)};
  const Result3 r = run_3d(S, 40);
  check_3d(r);
  CHECK(r.count("disagree") == 0);
}

TEST_CASE("degenerate 2D: three and four lines through one point") {
  for (int k : {3, 4}) {
    CAPTURE(k);
    Sections<2> S;
    for (int i = 0; i < k; ++i) S.sections.push_back(disc_line({0, 0}, M_PI * i / k + 0.1));
    S.sections.push_back(disc_line({0, 0.4}, 0.3));
    const Result2 r = run_2d(S, 40);
    check_2d(r);
  }
}

// ---------------------------------------------------------------------------------------------
namespace {
// The unit sphere as a subdivided octahedron: vertices exactly at (±1, 0, 0), (0, ±1, 0),
// (0, 0, ±1), and the equator z = 0 runs along mesh edges.
TriangleMesh octahedron_sphere(int levels) {
  std::vector<Vec<3>> V = {X, -X, Y, -Y, Z, -Z};
  std::vector<std::array<int, 3>> F = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                       {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto m = [&](int a, int b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      V.push_back((V[a] + V[b]).normalized());
      return mid[key] = int(V.size()) - 1;
    };
    std::vector<std::array<int, 3>> G;
    for (auto [a, b, c] : F) {
      const int ab = m(a, b), bc = m(b, c), ca = m(c, a);
      G.push_back({a, ab, ca});
      G.push_back({ab, b, bc});
      G.push_back({ca, bc, c});
      G.push_back({ab, bc, ca});
    }
    F = G;
  }
  TriangleMesh t;
  t.V.resize(V.size(), 3);
  for (std::size_t i = 0; i < V.size(); ++i) t.V.row(i) = V[i].transpose();
  t.F.resize(F.size(), 3);
  for (std::size_t f = 0; f < F.size(); ++f) t.F.row(f) << F[f][0], F[f][1], F[f][2];
  return t;
}
}  // namespace

// Cuts of a mesh: the plane z = 0 runs through mesh vertices and along mesh edges, x = 0
// through vertices, an oblique plane through the vertex (1, 0, 0), and z = 1 only touches the
// north pole (a touching point is no contour: the section is empty).
TEST_CASE("degenerate 3D: planes through mesh vertices and a plane tangent to the shape") {
  const TriangleMesh sphere = octahedron_sphere(3);
  REQUIRE(test::mesh_volume(sphere) > 0);
  Sections<3> S = slice_mesh(sphere, {test::plane_through(O, Z), test::plane_through(O, X), test::plane_through(X, Vec<3>(1, 1, 1)),
                                      test::plane_through(0.3 * Y, Vec<3>(0.1, 1, 0.2)), test::plane_through(Z, Z)});
  REQUIRE(S.sections.size() == 5);
  CHECK(S.sections.back().contours.empty());   // touching the pole only: an empty section
  const Result3 r = run_3d(S, 32);
  CHECK(test::closed_oriented_manifold(r.mesh));
  // The tangent plane cannot be met "within a spacing" by section_error_3: marching cubes puts
  // the crossing between the positive sample below the pole and the barely negative one above
  // it, so R pokes through z = 1 by a fraction of a spacing, and a non-empty R ∩ Π against an
  // empty section costs the distance to Ω's boundary. Check what holds instead: R stays within a
  // spacing of the tangent plane, and meets the other contours within a spacing.
  CHECK(r.mesh.V.col(2).maxCoeff() <= 1.0 + r.spacing);
  Sections<3> cut = S;
  cut.domain = default_domain(S);
  cut.sections.pop_back();
  CHECK(section_error_3(r.mesh, cut) <= r.spacing);
}

TEST_CASE("degenerate 2D: lines through polygon vertices and a line touching a corner") {
  // a regular 12-gon of radius 1 with exact vertices at (±1, 0), (0, ±1)
  Polygon2 p;
  for (int i = 0; i <= 12; ++i) {
    const double t = 2 * M_PI * (i % 12) / 12;
    p.outer().push_back(Point2(exact(std::cos(t)), exact(std::sin(t))));
  }
  MultiPolygon2 shape = {p};
  REQUIRE(bg::is_valid(shape));
  auto line = [](const Vec<2>& o, const Vec<2>& n) {
    Section<2> s;
    s.origin = o;
    s.normal = n.normalized();
    return s;
  };
  // y = 0 through two vertices, x = 0 through two, x = 1 touching only the vertex (1, 0), and
  // the line through (0, 1) and (1, 0) (along no edge: it cuts the 12-gon's interior)
  const Sections<2> S = slice_polygon(shape, {line({0, 0}, {0, 1}), line({0, 0}, {1, 0}), line({1, 0}, {1, 0}),
                                              line({1, 0}, {1, 1}), line({0, 0.3}, {0.2, 1})});
  const Result2 r = run_2d(S, 40);
  check_2d(r);
}

// ---------------------------------------------------------------------------------------------
// Contour vertices exactly on another plane, away from that plane's own contour vertices: the
// circle on z = 0 has vertices at x = 0.5 exactly, on the plane x = 0.5, whose own contour
// has no vertex on z = 0 (its polygon chord crosses z = 0 a hair inside the circle).
TEST_CASE("degenerate 3D: a contour vertex lying exactly on another plane") {
  Sections<3> S;
  Section<3> equator = sphere_cut(O, X, Y, 24);
  for (int i = 0; i < 24; ++i)   // vertices 4 and 20 at 60 and 300 degrees: x = cos 60 = 0.5
    if (i == 4 || i == 20) equator.contours[0](i, 0) = 0.5;
  S.sections.push_back(equator);
  S.sections.push_back(sphere_cut(0.5 * X, Y, Z, 24, M_PI / 24));
  S.sections.push_back(sphere_cut(-0.2 * Y, Z, X, 24));
  const Result3 r = run_3d(S, 32);
  check_3d(r);
}

TEST_CASE("degenerate 2D: an interval end lying exactly on another line") {
  // the end (0.6, 0.8) of y = 0.8 is on x = 0.6, and is that line's end too
  Sections<2> S;
  auto interval = [](const Vec<2>& a, const Vec<2>& b) {
    Section<2> s;
    s.origin = a;
    const Vec<2> d = (b - a).normalized();
    s.normal = Vec<2>(-d.y(), d.x());
    Points<2> P(2, 2);
    P.row(0) = a.transpose();
    P.row(1) = b.transpose();
    s.contours.push_back(P);
    return s;
  };
  S.sections = {interval({-0.6, 0.8}, {0.6, 0.8}), interval({0.6, -0.8}, {0.6, 0.8}), interval({-1, 0}, {1, 0})};
  const Result2 r = run_2d(S, 40);
  check_2d(r);
}

// ---------------------------------------------------------------------------------------------
// Exact crossings on the common line with only two planes (a third plane would meet their
// polygons' chords a hair apart, which is itself a disagreement), and the same data with one
// contour scaled by 1e-7, 1e-3 and 5 %: each reconstructs, and says what it did to the crossings
// and, at 5 %, at how many places and by how much the contours disagree.
TEST_CASE("degenerate 3D: contours of two planes that disagree along their common line") {
  for (double scale : {1.0, 1.0 + 1e-7, 1.0 + 1e-3, 1.05}) {
    CAPTURE(scale);
    Sections<3> S;
    S.sections.push_back(sphere_cut(O, Y, X, 32));          // z = 0, vertices at (0, ±1, 0)
    Section<3> meridian = sphere_cut(O, Y, Z, 32);           // x = 0, vertices at (0, ±1, 0)
    meridian.contours[0] *= scale;
    S.sections.push_back(meridian);
    const Result3 r = run_3d(S, 32);
    check_3d(r);
    const auto [places, gap] = disagreement_report(r.warnings);
    // Gaps far below a contour segment (0.2 here) are no disagreement: two polygons of one
    // shape cross a line a sagitta apart. The conforming extraction moves both sections'
    // crossings to their midpoint and says so, unless they are within the data's rounding (1e-5
    // of the diagonal: 1 + 1e-7 puts them 1e-7 apart, silently). At 5 % it holds the contours
    // too (when the later section's crossings moved the whole gap onto the earlier one's, it
    // could not, and marching cubes took over).
    CHECK(places == (scale > 1.01 ? 2 : 0));                  // at y = +1 and y = -1
    if (scale > 1.01) CHECK(gap == doctest::Approx(0.05).epsilon(1e-6));   // 1.05 - 1
    CHECK(r.count("cross their common lines at points up to") == (scale > 1.0 + 1e-6 ? 1 : 0));
    CHECK(r.count("cannot hold the contours exactly") == 0);
  }
}

// In 2D two lines meet in a point: data disagree there when one line's interval holds the point
// and the other's does not; boundary_field reports such vertices.
TEST_CASE("degenerate 2D: two lines that disagree at their crossing") {
  Sections<2> S;
  S.sections.push_back(disc_line({0, 0}, 0.0));             // y = 0: [-1, 1] holds (0.9, 0)
  Section<2> v = disc_line({0.9, 0}, M_PI / 2);             // x = 0.9: its lower end moved just above (0.9, 0)
  for (int e = 0; e < 2; ++e) v.contours[0](e, 1) = std::max(v.contours[0](e, 1), 0.01);
  S.sections.push_back(v);
  S.sections.push_back(disc_line({0, 0.5}, 0.1));
  S.sections.push_back(disc_line({0, -0.5}, -0.1));
  const Result2 r = run_2d(S, 40);
  CHECK(r.count("disagree") >= 1);
  check_2d(r);
}

// ---------------------------------------------------------------------------------------------
// A user domain that is exactly the contours' box: contour vertices lie on the domain's sides.
TEST_CASE("degenerate 3D: contours touching a tight user domain") {
  Sections<3> S;
  S.sections = {sphere_cut(O, X, Y, 32), sphere_cut(O, Y, Z, 32), sphere_cut(O, Z, X, 32)};
  S.domain = Box<3>(-Vec<3>::Ones(), Vec<3>::Ones());
  const Result3 r = run_3d(S, 32);
  check_3d(r);
}

TEST_CASE("degenerate 2D: intervals touching a tight user domain") {
  Sections<2> S;
  S.sections = {disc_line({0, 0}, 0.0), disc_line({0, 0}, M_PI / 2), disc_line({0, 0.3}, 0.7)};
  S.domain = Box<2>(-Vec<2>::Ones(), Vec<2>::Ones());
  const Result2 r = run_2d(S, 40);
  check_2d(r);
}

// ---------------------------------------------------------------------------------------------
// Sliver cells: two parallel planes 1e-4 apart and a plane 1e-3 rad off another that it crosses
// inside the shape; a grid spacing here is about 0.07.
TEST_CASE("degenerate 3D: sliver cells far thinner than a grid spacing") {
  Sections<3> S;
  S.sections = {sphere_cut(0.1 * Z, X, Y, 32), sphere_cut((0.1 + 1e-4) * Z, X, Y, 32), sphere_cut(O, Y, Z, 32),
                sphere_cut(0.02 * Y, rotate(Y, Z, 1e-3), Z, 32), sphere_cut(-0.3 * Y, Z, X, 32)};
  const Result3 r = run_3d(S, 32);
  CHECK(r.spacing > 100 * 1e-4);
  check_3d(r);
}

TEST_CASE("degenerate 2D: sliver cells far thinner than a grid spacing") {
  Sections<2> S;
  S.sections = {disc_line({0, 0.1}, 0.0), disc_line({0, 0.1 + 1e-5}, 0.0), disc_line({0, 0}, M_PI / 2),
                disc_line({0.01, 0}, M_PI / 2 + 1e-4), disc_line({0, -0.4}, 0.8)};
  const Result2 r = run_2d(S, 40);
  check_2d(r);
}

// ---------------------------------------------------------------------------------------------
// 100 random planes: it must finish; the time is reported.
TEST_CASE("degenerate 3D: 100 random planes") {
  Sections<3> S;
  for (const auto& h : test::random_hyperplanes<3>(100, 7, 0.6))
    S.sections.push_back(test::sphere_section(O, 1.0, -h.offset() * h.normal(), h.normal(), 16));
  const auto t0 = std::chrono::steady_clock::now();
  // polygon chords of one circle cross another plane's chords apart: reported in r.warnings
  const Result3 r = run_3d(S, 24);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  MESSAGE("100 random planes, resolution 24, 16-point contours: " << seconds << " s; stages " << r.timings.to_json());
  check_3d(r);
}

TEST_CASE("degenerate 2D: 100 random lines") {
  Sections<2> S;
  for (const auto& h : test::random_hyperplanes<2>(100, 7, 0.6))
    S.sections.push_back(test::disc_section(Vec<2>::Zero(), 1.0, -h.offset() * h.normal(), h.normal()));
  const auto t0 = std::chrono::steady_clock::now();
  const Result2 r = run_2d(S, 40);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  MESSAGE("100 random lines, resolution 40: " << seconds << " s");
  check_2d(r);
}
