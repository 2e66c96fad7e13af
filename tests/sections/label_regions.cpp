// label_regions: each label's region on each plane from labelled contours (nesting, holes,
// touching and overlapping contours), and the occupied region.
#include <doctest/doctest.h>

#include "xsr/core/geometry_2.h"
#include "xsr/core/planar.h"
#include "xsr/sections/label_regions.h"

using namespace xsr;

namespace {

// A square [x0, x0 + a] x [y0, y0 + a] on the plane z = 0, counter-clockwise seen from +z.
Points<3> square(double x0, double y0, double a) {
  Points<3> P(4, 3);
  P << x0, y0, 0, x0 + a, y0, 0, x0 + a, y0 + a, 0, x0, y0 + a, 0;
  return P;
}

Sections<3> plane(const std::vector<std::pair<Points<3>, int>>& contours) {
  Sections<3> S;
  Section<3> s;
  s.origin = Vec<3>::Zero();
  s.normal = Vec<3>::UnitZ();
  for (const auto& [P, label] : contours) {
    s.contours.push_back(P);
    s.labels.push_back(label);
  }
  S.sections.push_back(s);
  return S;
}

// The even-odd area of a region's contours (each ring's signed area, holes clockwise).
double area(const Sections<3>& region) {
  double a = 0;
  Vec<3> u, v;
  plane_frame(Vec<3>::UnitZ(), u, v);
  for (const auto& c : region.sections[0].contours) a += signed_area(to_frame(c, u, v));
  return a;
}

}  // namespace

TEST_CASE("label_regions: nesting, holes and the outside") {
  // A square of label 1 with a square of label 2 inside, and in that a square of label 2
  // (the label around it: a hole, back to 1) and a square of label 0 (the outside again).
  const Sections<3> S = plane({{square(0, 0, 10), 1}, {square(1, 1, 6), 2}, {square(2, 2, 1), 2}, {square(4, 4, 2), 0}});
  const LabelRegions<3> R = label_regions<3>(S, "", 1e-9);
  REQUIRE(R.labels == std::vector<int>{1, 2});
  CHECK(area(R.regions[0]) == doctest::Approx(100 - 36 + 1));
  CHECK(area(R.regions[1]) == doctest::Approx(36 - 1 - 4));
  CHECK(area(R.occupied) == doctest::Approx(100 - 4));
  CHECK(has_labels(S));
  CHECK_FALSE(has_labels(plane({{square(0, 0, 10), 1}, {square(1, 1, 2), 1}})));
  CHECK(has_labels(plane({{square(0, 0, 10), 2}})));   // one label, but not the default
}

TEST_CASE("label_regions: touching squares keep their labels and make one occupied region") {
  const Sections<3> S = plane({{square(0, 0, 1), 1}, {square(1, 0, 1), 2}, {square(2, 0, 1), 3}});
  const LabelRegions<3> R = label_regions<3>(S, "", 1e-9);
  REQUIRE(R.labels == std::vector<int>{1, 2, 3});
  for (int l = 0; l < 3; ++l) CHECK(area(R.regions[std::size_t(l)]) == doctest::Approx(1.0));
  REQUIRE(R.occupied.sections[0].contours.size() == 1);   // the union is one rectangle, no seams
  CHECK(area(R.occupied) == doctest::Approx(3.0));
}

TEST_CASE("label_regions: an overlap goes to the smaller contour, with a warning") {
  const Sections<3> S = plane({{square(0, 0, 4), 1}, {square(3, 0, 2), 2}});
  std::vector<std::string> warnings;
  const LabelRegions<3> R = label_regions<3>(S, "f.json", 1e-9, [&](const std::string& m) { warnings.push_back(m); });
  CHECK(area(R.regions[0]) == doctest::Approx(16 - 2));
  CHECK(area(R.regions[1]) == doctest::Approx(4));
  CHECK(area(R.occupied) == doctest::Approx(18));
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("f.json: section 0, contours 0 (label 1) and 1 (label 2) overlap") != std::string::npos);
}

TEST_CASE("label_regions: 2D intervals by label, touching ones join in the occupied region") {
  Sections<2> S;
  Section<2> s;
  s.origin = Vec<2>::Zero();
  s.normal = Vec<2>::UnitY();   // the x axis
  auto interval = [&](double a, double b, int label) {
    Points<2> P(2, 2);
    P << a, 0, b, 0;
    s.contours.push_back(P);
    s.labels.push_back(label);
  };
  interval(0, 1, 1);
  interval(1, 3, 2);
  interval(5, 6, 1);
  S.sections.push_back(s);
  const LabelRegions<2> R = label_regions<2>(S, "", 1e-9);
  REQUIRE(R.labels == std::vector<int>{1, 2});
  CHECK(R.regions[0].sections[0].contours.size() == 2);
  CHECK(R.regions[1].sections[0].contours.size() == 1);
  REQUIRE(R.occupied.sections[0].contours.size() == 2);   // [0, 3] and [5, 6]
  double longest = 0;
  for (const auto& c : R.occupied.sections[0].contours) longest = std::max(longest, std::abs(c(1, 0) - c(0, 0)));
  CHECK(longest == doctest::Approx(3.0));
  s.labels[0] = 0;
  S.sections[0] = s;
  CHECK_THROWS_AS(label_regions<2>(S, "", 1e-9), InputError);
}
