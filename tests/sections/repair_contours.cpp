// repair_contours: contours that cross themselves or each other become simple contours that do
// not meet, bounding the same even-odd region; validate_sections calls it and warns; the whole
// reconstruction then runs on the result. What cannot be repaired stays an input error.
#include <doctest/doctest.h>

#include <xsr/xsr.h>

#include <cmath>
#include <regex>
#include <string>
#include <vector>
#include "analytic_sections.h"
#include "mesh_checks.h"
#include "xsr/core/planar.h"
#include "xsr/sections/contour_crossings.h"
#include "xsr/sections/repair_contours.h"
#include "xsr/sections/validate_sections.h"

using namespace xsr;

namespace {

const double pi = std::acos(-1.0);

// A tilted plane and its frame, so that the repair's frame and its way back are exercised.
struct Plane {
  Vec<3> origin = Vec<3>(0.3, -0.2, 0.5), normal = Vec<3>(1, 2, 3).normalized(), u, v;
  Plane() { plane_frame(normal, u, v); }
  Points<3> lift(const std::vector<Vec<2>>& pts) const {
    Points<3> P(Eigen::Index(pts.size()), 3);
    for (std::size_t i = 0; i < pts.size(); ++i)
      P.row(Eigen::Index(i)) = (origin + pts[i][0] * u + pts[i][1] * v).transpose();
    return P;
  }
  Section<3> section(std::vector<Points<3>> contours) const {
    Section<3> s;
    s.origin = origin;
    s.normal = normal;
    s.contours = std::move(contours);
    return s;
  }
  Points<2> frame(const Points<3>& P) const {
    Points<2> r(P.rows(), 2);
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      const Vec<3> p = P.row(i).transpose() - origin;
      r.row(i) << p.dot(u), p.dot(v);
    }
    return r;
  }
};

// A figure eight (the lemniscate of Gerono, x = cos t, y = sin t cos t) of n points, n a multiple
// of 4, sampled half a step off t = ±pi/2 so that it crosses itself at the origin between points.
std::vector<Vec<2>> figure_eight(int n) {
  std::vector<Vec<2>> p;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * pi * (i + 0.5) / n;
    p.emplace_back(std::cos(t), std::sin(t) * std::cos(t));
  }
  return p;
}

// The area of its right loop: the origin and the points with x > 0, in order.
double figure_eight_loop_area(int n) {
  const std::vector<Vec<2>> p = figure_eight(n);
  Points<2> loop(n / 2 + 1, 2);
  loop.row(0) << 0, 0;
  for (int k = 0; k < n / 2; ++k) loop.row(k + 1) = p[std::size_t((3 * n / 4 + k) % n)].transpose();
  return std::abs(signed_area(loop));
}

// The rings of a section in its frame: simple, not meeting, and how deep each is nested.
struct Shape {
  std::vector<Points<2>> rings;
  double area = 0.0;   // even-odd: outer rings add, holes subtract
};
Shape shape_of(const Section<3>& s, const Plane& P) {
  Shape out;
  for (const auto& c : s.contours) out.rings.push_back(P.frame(c));
  const std::vector<int> depth = nesting_depths(out.rings);
  for (std::size_t i = 0; i < out.rings.size(); ++i)
    out.area += (depth[i] % 2 ? -1.0 : 1.0) * std::abs(signed_area(out.rings[i]));
  return out;
}

// The message of the InputError validate_sections throws on a copy of s, "" if none.
std::string problem(Sections<3> s) {
  try {
    validate_sections(s, "cut.json", {}, [](const std::string&) {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("repair_contours: a figure eight becomes its two loops, with the area of both") {
  const Plane P;
  const int n = 200;
  const std::vector<Vec<2>> eight = figure_eight(n);
  Section<3> s = P.section({P.lift(eight)});
  const Section<3> input = s;
  const double tol = 1e-6 * 3.0;   // plane_tolerance × a diagonal of about 3
  const std::vector<ContourRepair> rep = repair_contours(s, {{0}}, tol, "eight.json", 4);
  REQUIRE(rep.size() == 1);
  CHECK(rep[0].contours == std::vector<std::size_t>{0});
  CHECK(rep[0].first == 0);
  CHECK(rep[0].count == 2);
  REQUIRE(s.contours.size() == 2);

  const Shape sh = shape_of(s, P);
  // two loops side by side: neither contains the other, they do not meet, each its own area
  CHECK(nesting_depths(sh.rings) == std::vector<int>{0, 0});
  CHECK(contour_crossings(sh.rings).empty());
  const double loop = figure_eight_loop_area(n);
  for (const auto& r : sh.rings) CHECK(std::abs(signed_area(r)) == doctest::Approx(loop).epsilon(1e-5));
  CHECK(sh.area == doctest::Approx(2 * loop).epsilon(1e-5));
  CHECK(rep[0].area == doctest::Approx(2 * loop).epsilon(1e-5));
  // what the cut at the crossing took off (and the rounding of the crossing to the grid): little
  CHECK(rep[0].changed > 0.0);
  CHECK(rep[0].changed < 1e-6 * rep[0].area);
  // the loops are counter-clockwise seen from the normal (outer rings), on the plane, and keep
  // the input's points bit for bit away from the crossing
  int kept = 0;
  for (const auto& c : s.contours) {
    CHECK(signed_area(P.frame(c)) > 0);
    for (Eigen::Index i = 0; i < c.rows(); ++i) {
      CHECK(std::abs(P.normal.dot(c.row(i).transpose() - P.origin)) < 1e-12);
      for (Eigen::Index j = 0; j < input.contours[0].rows(); ++j) kept += c.row(i) == input.contours[0].row(j);
    }
  }
  CHECK(kept == n);   // the crossing lies between points: every point is kept
}

TEST_CASE("repair_contours: a bow tie becomes two triangles, each of area 1") {
  const Plane P;
  Section<3> s = P.section({P.lift({{0, 0}, {2, 2}, {2, 0}, {0, 2}})});
  const double tol = 3e-6;
  const std::vector<ContourRepair> rep = repair_contours(s, {{0}}, tol);
  REQUIRE(s.contours.size() == 2);
  const Shape sh = shape_of(s, P);
  CHECK(contour_crossings(sh.rings).empty());
  for (const auto& r : sh.rings) CHECK(std::abs(signed_area(r)) == doctest::Approx(1.0).epsilon(1e-6));
  CHECK(rep[0].area == doctest::Approx(2.0).epsilon(1e-6));   // the points rounded to the grid of tol / 16
  // the cut at the crossing (1, 1) (two right-angled corners in a square of half side 4 tol) and
  // the crossing's rounding to the grid
  CHECK(rep[0].changed > 0.0);
  CHECK(rep[0].changed < 1e-6 * rep[0].area);

  // Through validate_sections: a warning naming the file, the section, the contour and the area.
  Sections<3> S;
  S.sections = {P.section({P.lift({{0, 0}, {2, 2}, {2, 0}, {0, 2}})})};
  std::vector<std::string> w;
  validate_sections(S, "bowtie.json", {}, [&](const std::string& m) { w.push_back(m); });
  REQUIRE(w.size() == 2);   // and that one section alone has contours
  CHECK(has(w[1], "one section alone"));
  CHECK(has(w[0], "bowtie.json: section 0, contour 0 crosses or touches itself (edges from points 0 and 2)"));
  CHECK(has(w[0], "2 simple contour(s) (now contours 0 to 1); area 2, the area changed by "));
  const std::regex frac("a fraction ([0-9.eE+-]+)\\)");
  std::smatch m;
  REQUIRE(std::regex_search(w[0], m, frac));
  CHECK(std::stod(m[1]) > 0.0);
  CHECK(std::stod(m[1]) < 1e-6);
  CHECK(S.sections[0].contours.size() == 2);
}

TEST_CASE("repair_contours: two contours that cross become their even-odd region; the others stay") {
  const Plane P;
  const Points<3> a = P.lift({{0, 0}, {2, 0}, {2, 2}, {0, 2}}), b = P.lift({{1, 1}, {3, 1}, {3, 3}, {1, 3}});
  const Points<3> island = P.lift({{5, 5}, {6, 5}, {6, 6}});
  Section<3> s = P.section({island, a, b});
  const std::vector<ContourRepair> rep = repair_contours(s, {{1, 2}}, 3e-6);
  REQUIRE(rep.size() == 1);
  CHECK(rep[0].first == 1);
  CHECK(rep[0].count == 2);   // the two L-shaped pieces, cut apart where they touched
  REQUIRE(s.contours.size() == 3);
  CHECK(s.contours[0] == island);   // bit for bit, in its place
  const Shape sh = shape_of(s, P);
  CHECK(contour_crossings(sh.rings).empty());
  CHECK(rep[0].area == doctest::Approx(6.0).epsilon(1e-6));   // 4 + 4 - 2 × the overlap of 1
  CHECK(sh.area == doctest::Approx(6.0 + 0.5).epsilon(1e-6));   // and the island
}

// A star polygon {n/k}: n points on the unit circle, each joined to the k-th next.
std::vector<Vec<2>> star(int n, int k) {
  std::vector<Vec<2>> p;
  for (int i = 0; i < n; ++i) p.emplace_back(std::cos(2 * pi * i * k / n), std::sin(2 * pi * i * k / n));
  return p;
}

TEST_CASE("repair_contours: the even-odd rule: a pentagram is its five points, its centre outside") {
  const Plane P;
  Section<3> s = P.section({P.lift(star(5, 2))});
  const std::vector<ContourRepair> rep = repair_contours(s, {{0}}, 3e-6);
  CHECK(rep[0].count == 5);   // the centre (covered twice) is not inside, so the points come apart
  const Shape sh = shape_of(s, P);
  CHECK(nesting_depths(sh.rings) == std::vector<int>(5, 0));
  // the star's area (a decagon: inner radius r = cos 72° / cos 36°) less its inner pentagon
  const double r = std::cos(0.4 * pi) / std::cos(0.2 * pi);
  const double points = 5 * r * std::sin(0.2 * pi) - 2.5 * r * r * std::sin(0.4 * pi);
  CHECK(rep[0].area == doctest::Approx(points).epsilon(1e-6));
  CHECK(sh.area == doctest::Approx(points).epsilon(1e-6));
}

TEST_CASE("repair_contours: a contour crossing itself between two nearby points is repaired and reconstructs") {
  // A sphere cut by six planes, as scanned data: one contour has two neighbouring points swapped,
  // a small twist where it crosses itself (as in a public benchmark's .csl input).
  Sections<3> S;
  const std::vector<std::pair<Vec<3>, double>> planes = {{{0, 0, 1}, 0.2}, {{1, 0, 0}, -0.1}, {{0, 1, 0}, 0.3},
                                                          {{1, 1, 0}, 0.0}, {{0, 1, 1}, 0.1}, {{1, 0, 1}, -0.25}};
  for (const auto& [n, d] : planes)
    S.sections.push_back(test::sphere_section(Vec<3>::Zero(), 1.0, d * n.normalized(), n, 64));
  S.source = "twist.csl";
  Points<3>& twisted = S.sections[2].contours[0];
  twisted.row(20).swap(twisted.row(21));

  Sections<3> checked = S;
  std::vector<std::string> w;
  validate_sections(checked, S.source, {}, [&](const std::string& m) { w.push_back(m); });
  REQUIRE(w.size() == 1);
  CHECK(has(w[0], "twist.csl: section 2, contour 0 crosses or touches itself (edges from points 19 and 21)"));
  CHECK(has(w[0], "the area changed by"));
  // the big loop and the small twist, apart
  REQUIRE(checked.sections[2].contours.size() == 2);

  Options o;
  o.resolution = 32;
  const Result<3> r = reconstruct<3>(S, o);
  CHECK(test::count_containing(r.warnings, "section 2, contour 0 crosses or touches itself") == 1);
  const TriangleMesh mesh = test::mesh_of(r);
  REQUIRE(mesh.F.rows() > 0);
  CHECK(test::closed_oriented_manifold(mesh));
  CHECK(test::mesh_volume(mesh) > 0.5 * 4.0 / 3.0 * pi);   // about the unit ball, not a fragment
  CHECK(test::mesh_volume(mesh) < 1.2 * 4.0 / 3.0 * pi);
}

TEST_CASE("repair_contours: a crossing contour with no area left is still an input error naming it") {
  const Plane P;
  Sections<3> S;
  S.sections = {P.section({P.lift({{0, 0}, {1, 0}, {0, 1}}), P.lift({{3, 0}, {4, 0}, {5, 0}, {4, 0}})})};
  // contour 1 runs along a line and back: it meets itself everywhere and encloses nothing
  const std::string m = problem(S);
  CHECK(has(m, "cut.json: section 0, contour 1: crosses itself"));
  CHECK(has(m, "empty (no area)"));
  CHECK(has(m, "cannot be repaired"));
  // a scribble: the star {41/20} crosses itself at 41 × 19 places
  std::vector<Vec<2>> scribble = star(41, 20);
  for (auto& q : scribble) q += Vec<2>(5, 0);   // apart from contour 0
  S.sections[0].contours[1] = P.lift(scribble);
  const std::string t = problem(S);
  CHECK(has(t, "cut.json: section 0, contour 1: crosses itself at more than 256 places: too tangled to repair"));
  // the same directly, and for two contours whose even-odd region is empty (one traced twice)
  Section<3> s = P.section({P.lift({{0, 0}, {1, 0}, {0, 1}}), P.lift({{0, 0}, {1, 0}, {0, 1}})});
  try {
    repair_contours(s, {{0, 1}}, 3e-6, "twice.json", 7);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.file == "twice.json");
    CHECK(e.where == "section 7, contours 0 and 1");
    CHECK(has(e.problem, "cross each other"));
  }
}
