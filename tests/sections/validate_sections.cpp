#include <doctest/doctest.h>

#include <xsr/xsr.h>

#include <cmath>
#include <functional>
#include <limits>
#include <regex>
#include <string>
#include <vector>
#include "analytic_sections.h"
#include "mesh_checks.h"
#include "xsr/core/error.h"
#include "xsr/sections/validate_sections.h"

using namespace xsr;

namespace {

// The message of the InputError validate_sections throws on (a copy of) s, "" if none.
template <int D>
std::string problem(Sections<D> s, const Options& o = {}, const WarningCallback& warn = print_warning) {
  try {
    validate_sections(s, "input.json", o, warn);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

Points<3> ring(const std::vector<Vec<3>>& pts) {
  Points<3> P(Eigen::Index(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) P.row(Eigen::Index(i)) = pts[i].transpose();
  return P;
}

Points<3> square(double cx, double cy, double r, double z) {
  return ring({{cx - r, cy - r, z}, {cx + r, cy - r, z}, {cx + r, cy + r, z}, {cx - r, cy + r, z}});
}

Section<3> plane_z(double z, std::vector<Points<3>> contours = {}) {
  Section<3> s;
  s.origin = Vec<3>(0, 0, z);
  s.normal = Vec<3>(0, 0, 1);
  s.contours = std::move(contours);
  return s;
}

// A valid 3D input: a square with a hole and an island, an empty plane, a tilted plane.
Sections<3> good_3d() {
  Sections<3> s;
  s.sections.push_back(plane_z(0, {square(0, 0, 1, 0), square(0, 0, 0.6, 0), square(0.1, 0, 0.2, 0)}));
  s.sections.push_back(plane_z(5));
  Section<3> t;
  t.normal = Vec<3>(1, 1, 1).normalized();
  t.origin = Vec<3>(0.1, 0.1, 0.1);
  const Vec<3> u = Vec<3>(1, -1, 0).normalized(), v = t.normal.cross(u);
  t.contours.push_back(ring({t.origin, t.origin + 0.5 * u, t.origin + 0.5 * v}));
  s.sections.push_back(t);
  return s;
}

Points<2> interval(const Vec<2>& a, const Vec<2>& b) {
  Points<2> P(2, 2);
  P.row(0) = a.transpose();
  P.row(1) = b.transpose();
  return P;
}

// Lines y = c with intervals [x0, x1] on them.
Section<2> line_y(double c, std::vector<std::pair<double, double>> iv = {}) {
  Section<2> s;
  s.origin = Vec<2>(0, c);
  s.normal = Vec<2>(0, 1);
  for (auto [a, b] : iv) s.contours.push_back(interval(Vec<2>(a, c), Vec<2>(b, c)));
  return s;
}

Sections<2> good_2d() {
  Sections<2> s;
  s.sections.push_back(line_y(0, {{-1, -0.5}, {0.5, 1}}));
  s.sections.push_back(line_y(0.5, {{-0.5, 0.5}}));
  Section<2> d;   // a diagonal through the origin, interval from (-0.3,-0.3) to (0.3,0.3)
  d.normal = Vec<2>(1, -1).normalized();
  d.contours.push_back(interval(Vec<2>(-0.3, -0.3), Vec<2>(0.3, 0.3)));
  s.sections.push_back(d);
  s.sections.push_back(line_y(3));   // misses the shape
  return s;
}

}  // namespace

TEST_CASE("validate_sections: valid inputs pass, including sections with no contours") {
  std::vector<std::string> warnings;
  const auto keep = [&](const std::string& w) { warnings.push_back(w); };
  CHECK(problem(good_3d(), {}, keep) == "");
  CHECK(problem(good_2d(), {}, keep) == "");
  CHECK(warnings.empty());   // an empty section beside others is ordinary input
  // Every hyperplane missing the shape is valid too, but the result can only be empty: warned.
  Sections<3> only_empty;
  only_empty.sections.push_back(plane_z(1));
  only_empty.sections.push_back(plane_z(2));
  CHECK(problem(only_empty, {}, keep) == "");
  Sections<2> only_empty_2;
  only_empty_2.sections.push_back(line_y(3));
  CHECK(problem(only_empty_2, {}, keep) == "");
  REQUIRE(warnings.size() == 2);
  CHECK(has(warnings[0], "input.json: no section has a contour: the shape misses every plane"));
  CHECK(has(warnings[1], "misses every line, so the reconstruction is empty"));
  // One section alone with contours: how thick the shape is comes from the domain (warned),
  // unless the sections give one.
  warnings.clear();
  Sections<3> lone;
  lone.sections.push_back(plane_z(0, {square(0, 0, 1, 0)}));
  lone.sections.push_back(plane_z(5));
  CHECK(problem(lone, {}, keep) == "");
  REQUIRE(warnings.size() == 1);
  CHECK(has(warnings[0], "input.json: one section alone has contours: nothing says how far the shape reaches across its plane"));
  lone.domain = Box<3>(Vec<3>(-2, -2, -1), Vec<3>(2, 2, 6));
  CHECK(problem(lone, {}, keep) == "");
  CHECK(warnings.size() == 1);
  // Every contour of label 0 (the outside): nothing is inside, also warned.
  warnings.clear();
  Sections<3> holes = good_3d();
  holes.sections[0].labels = {0, 0, 0};
  holes.sections[2].labels = {0};
  CHECK(problem(holes, {}, keep) == "");
  REQUIRE(warnings.size() == 1);
  CHECK(has(warnings[0], "input.json: every contour has label 0"));
  holes.sections[2].labels = {3};
  warnings.clear();
  CHECK(problem(holes, {}, keep) == "");
  CHECK(warnings.empty());
  // Near-parallel distinct planes and a point off its plane well inside the tolerance.
  Sections<3> s = good_3d();
  s.sections.push_back(plane_z(0.01));
  s.sections[0].contours[0](2, 2) = 1e-9;
  CHECK(problem(s) == "");
}

TEST_CASE("validate_sections: no sections") {
  const std::string m = problem(Sections<3>());
  CHECK(has(m, "input.json"));
  CHECK(has(m, "no sections"));
  CHECK(has(problem(Sections<2>()), "no sections"));
}

TEST_CASE("validate_sections: zero or non-finite normal, origin or coordinates") {
  Sections<3> s = good_3d();
  s.sections[1].normal = Vec<3>::Zero();
  std::string m = problem(s);
  CHECK(has(m, "input.json: section 1"));
  CHECK(has(m, "normal is zero"));

  s = good_3d();
  s.sections[2].normal[1] = std::numeric_limits<double>::quiet_NaN();
  m = problem(s);
  CHECK(has(m, "section 2"));
  CHECK(has(m, "normal is not finite"));

  Sections<2> t = good_2d();
  t.sections[1].origin[0] = std::numeric_limits<double>::infinity();
  m = problem(t);
  CHECK(has(m, "section 1"));
  CHECK(has(m, "origin is not finite"));

  s = good_3d();
  s.sections[0].contours[1](2, 0) = std::numeric_limits<double>::quiet_NaN();
  m = problem(s);
  CHECK(has(m, "section 0, contour 1"));
  CHECK(has(m, "point 2 is not finite"));
}

// A normal's length does not matter, however far from 1: 1e300 overflowed when squared (the
// planes' frames came out NaN and the contour "crossed itself at more than 256 places"), 1e-300
// underflowed ("the normal is zero"). The checks scale every normal to unit length.
TEST_CASE("validate_sections: normals of any length pass and come out of unit length") {
  for (double length : {1e300, 1e-300}) {
    CAPTURE(length);
    Sections<3> s = good_3d();
    for (auto& sec : s.sections) sec.normal *= length;
    s.sections[0].surface_normals.clear();
    for (const auto& P : s.sections[0].contours) {
      Points<3> G = Points<3>::Zero(P.rows(), 3);
      G.col(0).setConstant(length);
      G.col(2).setConstant(-length);   // leaning out of the plane: a plain outward-down normal
      s.sections[0].surface_normals.push_back(G);
    }
    CHECK(problem(s, {}, [](const std::string&) {}) == "");
    validate_sections(s, "input.json", {}, [](const std::string&) {});
    for (const auto& sec : s.sections) CHECK(sec.normal.norm() == doctest::Approx(1.0));
    CHECK(s.sections[2].normal.isApprox(Vec<3>(1, 1, 1).normalized()));
    for (const auto& G : s.sections[0].surface_normals)
      for (Eigen::Index i = 0; i < G.rows(); ++i) CHECK(G.row(i).norm() == doctest::Approx(1.0));
  }
  Sections<3> s = good_3d();
  s.sections[1].normal = Vec<3>(0, 0, 1e-320);   // subnormal, but not zero
  CHECK(problem(s) == "");
}

TEST_CASE("validate_sections: coordinates beyond 1e15 and contours too small for their position") {
  Sections<3> s = good_3d();
  s.sections[2].origin[0] = 2e15;
  std::string m = problem(s);
  CHECK(has(m, "section 2"));
  CHECK(has(m, "origin exceeds the supported magnitude of 1e15"));

  s = good_3d();
  s.sections[0].contours[2](1, 1) = -1e300;
  m = problem(s);
  CHECK(has(m, "section 0, contour 2"));
  CHECK(has(m, "point 1 exceeds the supported magnitude"));

  Sections<2> t = good_2d();
  t.domain = Box<2>(Vec<2>(-1e16, -5), Vec<2>(5, 5));
  CHECK(has(problem(t), "domain: a corner exceeds the supported magnitude"));

  // 1e-3 wide at 1e12 from the origin: below the coordinates' rounding (1e-12 relative).
  Sections<2> far;
  far.sections.push_back(line_y(1e12, {{1e12, 1e12 + 1e-3}}));
  m = problem(far);
  CHECK(has(m, "the contours span only"));
  CHECK(has(m, "rescale or recentre"));
  // The same interval near the origin, and a shape 1e-50 wide, are fine: tolerances are
  // relative to the contours' size.
  Sections<2> near;
  near.sections.push_back(line_y(0.0, {{0.0, 1e-3}}));
  CHECK(problem(near) == "");
  Sections<3> tiny;
  tiny.sections.push_back(plane_z(0.0, {square(0, 0, 1e-50, 0)}));
  CHECK(problem(tiny) == "");
  // Squared lengths would underflow below 1e-100.
  Sections<3> minute;
  minute.sections.push_back(plane_z(0.0, {square(0, 0, 1e-200, 0)}));
  CHECK(has(problem(minute), "the contours span only"));
  // 2D: Boost.Geometry compares coordinates below 1 absolutely, so a span under 1e-12 is refused
  // even near the origin (fuzz_reconstruct crash-6d93ae9d: an interval 2e-30 long gave a polygon
  // that Boost found invalid, though scaled by 1e30 it is valid).
  Sections<2> small;
  small.sections.push_back(line_y(0.0, {{1e-300, 2e-30}}));
  m = problem(small);
  CHECK(has(m, "the contours span only"));
  CHECK(has(m, "at least 1e-12"));
  Sections<2> enough;
  enough.sections.push_back(line_y(0.0, {{0.0, 1e-11}}));
  CHECK(problem(enough) == "");
}

TEST_CASE("validate_sections: 2D interval end off its line") {
  Sections<2> s = good_2d();
  s.sections[1].contours[0](1, 1) = 0.51;
  const std::string m = problem(s);
  CHECK(has(m, "input.json: section 1, contour 0"));
  CHECK(has(m, "end 1 is off the line"));
}

TEST_CASE("validate_sections: 2D interval of zero length") {
  Sections<2> s = good_2d();
  s.sections[0].contours[1] = interval(Vec<2>(0.7, 0), Vec<2>(0.7, 0));
  const std::string m = problem(s);
  CHECK(has(m, "section 0, contour 1"));
  CHECK(has(m, "zero length"));
}

TEST_CASE("validate_sections: 2D contour that is not one interval") {
  Sections<2> s = good_2d();
  Points<2> three(3, 2);
  three << 0, 0.5, 0.1, 0.5, 0.2, 0.5;
  s.sections[1].contours.push_back(three);
  const std::string m = problem(s);
  CHECK(has(m, "section 1, contour 1"));
  CHECK(has(m, "exactly 2 points"));
}

TEST_CASE("validate_sections: overlapping intervals on one line") {
  Sections<2> s = good_2d();
  s.sections[0].contours.push_back(interval(Vec<2>(-0.2, 0), Vec<2>(-0.8, 0)));   // overlaps contour 0
  std::string m = problem(s);
  CHECK(has(m, "input.json: section 0"));
  CHECK(has(m, "contours 0 and 2 overlap"));
  // One interval containing another (sorted by start, the overlap is with an earlier one).
  s = good_2d();
  s.sections[1].contours = {interval(Vec<2>(-2, 0.5), Vec<2>(2, 0.5)), interval(Vec<2>(3, 0.5), Vec<2>(4, 0.5)),
                            interval(Vec<2>(-1, 0.5), Vec<2>(1, 0.5))};
  m = problem(s);
  CHECK(has(m, "section 1"));
  CHECK(has(m, "contours 0 and 2 overlap"));
}

TEST_CASE("validate_sections: 3D contour point off its plane") {
  Sections<3> s = good_3d();
  s.sections[2].contours[0](1, 0) += 0.01;
  const std::string m = problem(s);
  CHECK(has(m, "input.json: section 2, contour 0"));
  CHECK(has(m, "point 1 is off the plane"));
}

TEST_CASE("validate_sections: 3D contour with fewer than 3 distinct points") {
  Sections<3> s = good_3d();
  s.sections[0].contours.push_back(ring({{0.5, 0.8, 0}, {0.7, 0.8, 0}, {0.5, 0.8, 0}}));
  const std::string m = problem(s);
  CHECK(has(m, "section 0, contour 3"));
  CHECK(has(m, "fewer than 3 distinct points"));
}

// Crossing contours are resolved to their even-odd region by repair_contours
// (tests/sections/repair_contours.cpp); here: validate_sections finds every kind of meeting, warns
// with the place, and leaves contours that pass every check.
TEST_CASE("validate_sections: self-intersecting 3D contours are repaired with a warning naming them") {
  const auto repaired = [](Sections<3> s, std::vector<std::string>& warnings) {
    warnings.clear();
    validate_sections(s, "input.json", {}, [&](const std::string& w) { warnings.push_back(w); });
    return s;
  };
  std::vector<std::string> w;
  Sections<3> s = good_3d();
  s.sections[1].contours.push_back(ring({{0, 0, 5}, {1, 1, 5}, {1, 0, 5}, {0, 1, 5}}));   // a bow tie
  Sections<3> r = repaired(s, w);
  REQUIRE(w.size() == 1);
  CHECK(has(w[0], "input.json: section 1, contour 0 crosses or touches itself (edges from points 0 and 2)"));
  CHECK(r.sections[1].contours.size() == 2);   // its two triangles
  CHECK(problem(r, {}, [](const std::string& m) { FAIL(m); }) == "");   // the repair passes again, silently
  // Folding back along a line: adjacent edges that overlap; what is left is a triangle.
  s = good_3d();
  s.sections[1].contours.push_back(ring({{0, 0, 5}, {2, 0, 5}, {1, 0, 5}, {1, 1, 5}}));
  r = repaired(s, w);
  REQUIRE(w.size() == 1);
  CHECK(has(w[0], "section 1, contour 0 crosses or touches itself"));
  REQUIRE(r.sections[1].contours.size() == 1);
  CHECK(r.sections[1].contours[0].rows() == 3);
  // A long contour crossing itself once, far from the start (the candidate grid must find it).
  s = good_3d();
  std::vector<Vec<3>> pts;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    pts.push_back(Vec<3>(std::cos(a), std::sin(a), 5));
  }
  s.sections[1].contours.push_back(ring(pts));
  CHECK(problem(s) == "");
  std::swap(pts[700], pts[1300]);
  s.sections[1].contours[0] = ring(pts);
  r = repaired(s, w);
  REQUIRE(w.size() == 1);
  CHECK(has(w[0], "section 1, contour 0 crosses or touches itself (edges from points "));
  CHECK(problem(r, {}, [](const std::string& m) { FAIL(m); }) == "");
}

TEST_CASE("validate_sections: two contours of one section that cross or touch are repaired with a warning") {
  std::vector<std::string> w;
  const auto warn = [&](const std::string& m) { w.push_back(m); };
  Sections<3> s = good_3d();
  s.sections[0].contours.push_back(square(1, 1, 0.3, 0));   // crosses the outer square's corner
  validate_sections(s, "input.json", {}, warn);
  REQUIRE(w.size() == 1);
  CHECK(has(w[0], "input.json: section 0, contours 0 and 3 cross or touch: resolved to the even-odd region"));
  CHECK(has(w[0], "2 simple contour(s) (now contours 0 to 1)"));   // the two pieces, cut apart where they touched
  // the other contours (the hole and the island) stay as they were, after them
  REQUIRE(s.sections[0].contours.size() == 4);
  CHECK(s.sections[0].contours[2] == good_3d().sections[0].contours[1]);
  CHECK(s.sections[0].contours[3] == good_3d().sections[0].contours[2]);
  w.clear();
  s = good_3d();
  s.sections[0].contours.push_back(ring({{1, 0, 0}, {1.5, -0.5, 0}, {1.5, 0.5, 0}}));   // touches at a point
  validate_sections(s, "input.json", {}, warn);
  REQUIRE(w.size() == 1);
  CHECK(has(w[0], "section 0, contours 0 and 3 cross or touch"));
  CHECK(s.sections[0].contours.size() == 4);   // the square and the triangle, now apart
}

// A contour given twice would bound no region with its copy (even-odd); the copy is dropped
// with one warning, whatever its start and direction, in 3D and in 2D; with another label it is
// refused. Before, the 3D pair was refused as crossing contours with no area left, and the 2D
// pair as overlapping intervals.
TEST_CASE("validate_sections: a contour given twice is dropped with a warning") {
  std::vector<std::string> w;
  const auto warn = [&](const std::string& m) { w.push_back(m); };
  Sections<3> s = good_3d();
  const Points<3> outer = s.sections[0].contours[0];
  Points<3> copy = outer.colwise().reverse();                               // the other direction,
  copy = (Points<3>(copy.rows(), 3) << copy.bottomRows(1), copy.topRows(copy.rows() - 1)).finished();   // another start
  copy(1, 0) += 1e-9;                                                       // and a hair off
  s.sections[0].contours.push_back(copy);
  s.sections[0].contours.push_back(s.sections[0].contours[2]);            // the island again
  s.sections[0].surface_normals.clear();
  validate_sections(s, "input.json", {}, warn);
  REQUIRE(w.size() == 1);
  CHECK(has(w[0], "input.json: section 0: contour 3 repeats contour 0 (and 1 more contours repeat earlier ones)"));
  REQUIRE(s.sections[0].contours.size() == 3);
  for (int c = 0; c < 3; ++c) CHECK(s.sections[0].contours[std::size_t(c)] == good_3d().sections[0].contours[std::size_t(c)]);
  // labels and surface normals go with their contours
  s = good_3d();
  s.sections[0].contours.push_back(outer);
  s.sections[0].labels = {2, 1, 1, 2};
  s.sections[0].surface_normals.assign(4, Points<3>());
  for (std::size_t c = 0; c < 4; ++c) {   // contour c's normals all (1, c, 0), in the plane
    s.sections[0].surface_normals[c] = Points<3>::Zero(s.sections[0].contours[c].rows(), 3);
    s.sections[0].surface_normals[c].col(0).setOnes();
    s.sections[0].surface_normals[c].col(1).setConstant(double(c));
  }
  w.clear();
  validate_sections(s, "input.json", {}, warn);
  CHECK(s.sections[0].labels == std::vector<int>{2, 1, 1});
  REQUIRE(s.sections[0].surface_normals.size() == 3);
  CHECK(s.sections[0].surface_normals[2](0, 1) == doctest::Approx(2.0 * s.sections[0].surface_normals[2](0, 0)));
  s.sections[0].contours.push_back(outer);
  s.sections[0].labels = {2, 1, 1, 3};
  s.sections[0].surface_normals.clear();
  CHECK(has(problem(s), "section 0: contours 0 and 3 are the same polygon with different labels (2 and 3)"));
  // 2D: the same interval twice, its ends swapped
  Sections<2> l = good_2d();
  l.sections[1].contours.push_back(interval(Vec<2>(0.5, 0.5), Vec<2>(-0.5, 0.5)));
  w.clear();
  validate_sections(l, "input.json", {}, warn);
  REQUIRE(w.size() == 1);
  CHECK(has(w[0], "section 1: contour 1 repeats contour 0"));
  CHECK(l.sections[1].contours.size() == 1);
  // a contour that differs (a point moved beyond the tolerance) is no copy
  s = good_3d();
  copy = outer;
  copy(1, 0) += 0.05;
  s.sections[0].contours.push_back(copy);
  w.clear();
  validate_sections(s, "input.json", {}, warn);
  CHECK(test::count_containing(w, "repeats") == 0);
}

TEST_CASE("validate_sections: duplicate hyperplanes") {
  Sections<3> s = good_3d();
  Section<3> again = plane_z(5);
  again.normal = -again.normal;              // the same plane with the other normal sign
  again.origin = Vec<3>(0.3, -0.2, 5);
  s.sections.push_back(again);
  std::string m = problem(s);
  CHECK(has(m, "input.json: sections 1 and 3"));
  CHECK(has(m, "same plane"));

  Sections<2> t = good_2d();
  t.sections.push_back(line_y(0.5 + 1e-9));
  m = problem(t);
  CHECK(has(m, "sections 1 and 4"));
  CHECK(has(m, "same line"));
}

TEST_CASE("validate_sections: repeated consecutive points pass with a warning") {
  std::vector<std::string> warnings;
  Sections<3> s = good_3d();
  Points<3> closed = ring({{-1, -1, 0}, {1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {-1, -1, 0}});
  s.sections[0].contours[0] = closed;   // a repeat and the first point repeated at the end
  const std::string m = problem(s, {}, [&](const std::string& w) { warnings.push_back(w); });
  CHECK(m == "");
  REQUIRE(warnings.size() == 1);
  CHECK(has(warnings[0], "section 0, contour 0"));
  CHECK(has(warnings[0], "repeat consecutive points"));
  // Only the first point again at the end (a common way to close a polygon): said as such.
  warnings.clear();
  s = good_3d();
  for (int c : {0, 2}) {
    Points<3>& P = s.sections[0].contours[std::size_t(c)];
    P.conservativeResize(P.rows() + 1, 3);
    P.row(P.rows() - 1) = P.row(0);
  }
  CHECK(problem(s, {}, [&](const std::string& w) { warnings.push_back(w); }) == "");
  REQUIRE(warnings.size() == 1);
  CHECK(has(warnings[0], "section 0, contour 0 and 1 more contours end with their first point again"));
}

TEST_CASE("validate_sections: the tolerance scales with the domain") {
  Sections<2> s = good_2d();
  s.sections[1].contours[0](1, 1) = 0.5 + 1e-4;   // 1e-4 off a line, in a domain of diagonal ~3
  CHECK(has(problem(s), "off the line"));
  Options loose;
  loose.plane_tolerance = 1e-3;
  CHECK(problem(s, loose) == "");
  s.domain = Box<2>(Vec<2>(-1000, -1000), Vec<2>(1000, 1000));   // a huge user domain
  CHECK(problem(s) == "");
}

TEST_CASE("merge_duplicate_sections: planes 1e-9 rad apart with equal contours merge, different contours fail") {
  using namespace xsr;
  auto square = [](double z) {
    Points<3> P(4, 3);
    P << -1, -1, z, 1, -1, z, 1, 1, z, -1, 1, z;
    return P;
  };
  Sections<3> S;
  Section<3> a;
  a.origin = Vec<3>::Zero();
  a.normal = Vec<3>::UnitZ();
  a.contours = {square(0)};
  Section<3> b = a;
  b.normal = Vec<3>(1e-9, 0, 1).normalized();       // 1e-9 rad from a
  b.contours[0] = b.contours[0].colwise().reverse().eval();   // other direction and start
  Section<3> c;
  c.origin = Vec<3>(0, 0, 0.5);
  c.normal = Vec<3>::UnitX();
  S.sections = {a, c, b};
  std::vector<std::string> warnings;
  CHECK(merge_duplicate_sections<3>(S, "f.json", {}, [&](const std::string& m) { warnings.push_back(m); }) == 1);
  CHECK(S.sections.size() == 2);
  CHECK(warnings.size() == 1);   // the dropped section is reported
  CHECK_NOTHROW(validate_sections<3>(S, "f.json"));

  Sections<3> T;
  Section<3> d = b;
  d.contours[0] *= 0.5;
  T.sections = {a, d};
  try {
    merge_duplicate_sections<3>(T, "g.json");
    FAIL("no error");
  } catch (const InputError& e) {
    const std::string m = e.what();
    CHECK(m.find("g.json") != std::string::npos);
    CHECK(m.find("sections 0 and 1") != std::string::npos);
    CHECK(m.find("contours differ") != std::string::npos);
  }
}

// The same circle of the unit sphere on the plane z = 0.1, sampled at other points, on a plane
// 1e-9 rad from it: the same curves, not the same points. Merged with a warning, then
// reconstructed. The sections of the unit sphere otherwise: the plane z = 0.1 and two more.
namespace {
Sections<3> sphere_with_tilted_copy(int copy_points, double copy_radius) {
  Sections<3> S;
  S.sections = {test::sphere_section(Vec<3>::Zero(), 1, Vec<3>(0, 0, 0.1), Vec<3>::UnitZ(), 64),
                test::sphere_section(Vec<3>::Zero(), 1, Vec<3>(0.05, 0, 0), Vec<3>::UnitX(), 48),
                test::sphere_section(Vec<3>::Zero(), 1, Vec<3>(0, -0.1, 0), Vec<3>::UnitY(), 48)};
  const Vec<3> tilted = Eigen::AngleAxisd(1e-9, Vec<3>::UnitX()) * Vec<3>::UnitZ();
  S.sections.push_back(test::sphere_section(Vec<3>::Zero(), copy_radius, Vec<3>(0, 0, 0.1), tilted, copy_points));
  S.source = "copies.json";
  return S;
}
}  // namespace

TEST_CASE("merge_duplicate_sections: planes 1e-9 rad apart, the same circle sampled at other points, merge") {
  Sections<3> S = sphere_with_tilted_copy(40, 1.0);   // 40 points against 64: few in common
  std::vector<std::string> warnings;
  CHECK(merge_duplicate_sections<3>(S, S.source, {}, [&](const std::string& m) { warnings.push_back(m); }) == 1);
  REQUIRE(S.sections.size() == 3);
  CHECK(S.sections[0].contours[0].rows() == 64);   // the first one is kept
  REQUIRE(warnings.size() == 1);
  const std::string& w = warnings[0];
  CHECK(w.find("copies.json: sections 0 and 3 lie on the same plane and their contours describe the same curves") !=
        std::string::npos);
  CHECK(w.find("section 0 kept") != std::string::npos);
  // the largest gap: the sagitta of the 40-gon's chords, r (1 - cos(pi / 40)), r = sqrt(0.99)
  std::smatch m;
  REQUIRE(std::regex_search(w, m, std::regex("the largest gap between them is ([0-9.eE+-]+)")));
  CHECK(std::stod(m[1]) == doctest::Approx(std::sqrt(0.99) * (1 - std::cos(M_PI / 40))).epsilon(0.01));
  const std::string gap = m[1].str();   // m points into warnings[0], which is cleared below
  CHECK_NOTHROW(validate_sections<3>(S, S.source));
  // the copy in the other direction and from another start: the same curves, the same gap
  Sections<3> T = sphere_with_tilted_copy(40, 1.0);
  const Points<3> c = T.sections[3].contours[0];
  for (Eigen::Index i = 0; i < c.rows(); ++i) T.sections[3].contours[0].row(i) = c.row((c.rows() + 7 - i) % c.rows());
  warnings.clear();
  CHECK(merge_duplicate_sections<3>(T, T.source, {}, [&](const std::string& m) { warnings.push_back(m); }) == 1);
  REQUIRE(warnings.size() == 1);
  std::smatch m2;
  REQUIRE(std::regex_search(warnings[0], m2, std::regex("the largest gap between them is ([0-9.eE+-]+)")));
  CHECK(m2[1].str() == gap);

  Options o;
  o.resolution = 32;
  const Result<3> r = reconstruct<3>(sphere_with_tilted_copy(40, 1.0), o);
  CHECK(test::count_containing(r.warnings, "describe the same curves") == 1);
  CHECK(test::closed_oriented_manifold(test::mesh_of(r)));
  CHECK(test::mesh_volume(test::mesh_of(r)) > 0);
}

TEST_CASE("merge_duplicate_sections: nearly coincident planes whose contours truly differ are an error with the gap") {
  // the copy's circle is 0.8 of the other: 0.2 × 0.995 apart everywhere
  Sections<3> S = sphere_with_tilted_copy(40, std::sqrt(0.8 * 0.8 * 0.99 + 0.01));
  try {
    merge_duplicate_sections<3>(S, S.source);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.file == "copies.json");
    CHECK(e.where == "sections 0 and 3");
    const std::string m = e.what();
    CHECK(m.find("lie on the same plane but their contours differ") != std::string::npos);
    std::smatch g;
    REQUIRE(std::regex_search(m, g, std::regex("the largest gap between them is ([0-9.eE+-]+)")));
    CHECK(std::stod(g[1]) == doctest::Approx(0.2 * std::sqrt(0.99)).epsilon(0.03));
    CHECK(m.find("a quarter of the face-mesh spacing") != std::string::npos);
  }
  // as many contours matter: the same circle plus a small island on the copy
  S = sphere_with_tilted_copy(40, 1.0);
  S.sections[3].contours.push_back(S.sections[3].contours[0] * 0.01);
  S.sections[3].contours.back().col(2).setConstant(0.1);
  try {
    merge_duplicate_sections<3>(S, S.source);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.where == "sections 0 and 3");
    CHECK(std::string(e.what()).find("1 against 2 contours") != std::string::npos);
  }
}
