#include "xsr/core/planar.h"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using namespace xsr;

namespace {

Points<2> square(double x0, double y0, double side, bool ccw = true) {
  Points<2> P(4, 2);
  if (ccw)
    P << x0, y0, x0 + side, y0, x0 + side, y0 + side, x0, y0 + side;
  else
    P << x0, y0, x0, y0 + side, x0 + side, y0 + side, x0 + side, y0;
  return P;
}

}  // namespace

TEST_CASE("plane_frame is orthonormal and right-handed for many normals") {
  std::vector<Vec<3>> normals = {Vec<3>::UnitX(), Vec<3>::UnitY(), Vec<3>::UnitZ(), -Vec<3>::UnitX(),
                                 -Vec<3>::UnitY(), -Vec<3>::UnitZ(), Vec<3>(1, 1, 0), Vec<3>(0, 1, 1),
                                 Vec<3>(1, 0, 1), Vec<3>(1, 1, 1), Vec<3>(-1, 2, -3), Vec<3>(0.6, 0.8, 0),
                                 Vec<3>(0.6, 0, 0.8), Vec<3>(1e-9, 1, 1e-9)};
  for (int i = 0; i < 200; ++i)   // a deterministic spread over the sphere
    normals.emplace_back(std::sin(0.37 * i) * std::cos(1.3 * i), std::sin(0.37 * i) * std::sin(1.3 * i),
                         std::cos(0.37 * i));
  for (Vec<3> n : normals) {
    n.normalize();
    CAPTURE(n.transpose());
    Vec<3> u, v;
    plane_frame(n, u, v);
    CHECK(u.norm() == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(v.norm() == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(std::abs(u.dot(v)) < 1e-12);
    CHECK(std::abs(u.dot(n)) < 1e-12);
    CHECK(std::abs(v.dot(n)) < 1e-12);
    CHECK((u.cross(v) - n).norm() < 1e-12);   // right-handed: u x v = n
  }
}

TEST_CASE("to_frame gives the coordinates along u and v") {
  const Vec<3> n = Vec<3>(1, 2, 2).normalized();
  Vec<3> u, v;
  plane_frame(n, u, v);
  Points<3> C(3, 3);
  C.row(0) = (2.0 * u + 3.0 * v + 5.0 * n).transpose();
  C.row(1) = (-1.0 * u).transpose();
  C.row(2) = (0.5 * v - n).transpose();
  const Points<2> F = to_frame(C, u, v);
  REQUIRE(F.rows() == 3);
  CHECK((F.row(0) - Eigen::RowVector2d(2, 3)).norm() < 1e-12);
  CHECK((F.row(1) - Eigen::RowVector2d(-1, 0)).norm() < 1e-12);
  CHECK((F.row(2) - Eigen::RowVector2d(0, 0.5)).norm() < 1e-12);
}

TEST_CASE("a ring counter-clockwise from the normal's side has a positive area in the frame") {
  const Vec<3> n = Vec<3>(-0.3, 0.4, 0.5).normalized();
  Vec<3> u, v;
  plane_frame(n, u, v);
  // A triangle counter-clockwise seen from +n: (a x b) . n > 0.
  const Vec<3> a = n.unitOrthogonal(), b = n.cross(a);
  Points<3> T(3, 3);
  T.row(0) = Vec<3>::Zero().transpose();
  T.row(1) = a.transpose();
  T.row(2) = b.transpose();
  CHECK(signed_area(to_frame(T, u, v)) == doctest::Approx(0.5));
}

TEST_CASE("signed_area is positive counter-clockwise, negative clockwise") {
  CHECK(signed_area(square(0, 0, 2)) == doctest::Approx(4.0));
  CHECK(signed_area(square(0, 0, 2, false)) == doctest::Approx(-4.0));
  // Far from the origin (2^30): a tiny ring (side 2^-10) keeps its sign and size.
  const double far = std::ldexp(1.0, 30), tiny = std::ldexp(1.0, -10);
  CHECK(signed_area(square(far, -far, tiny)) == doctest::Approx(tiny * tiny));
  CHECK(signed_area(square(far, -far, tiny, false)) == doctest::Approx(-tiny * tiny));
  Points<2> T(3, 2);   // a right triangle, clockwise
  T << 0, 0, 0, 3, 4, 0;
  CHECK(signed_area(T) == doctest::Approx(-6.0));
  CHECK(signed_area(Points<2>(0, 2)) == 0.0);
}

TEST_CASE("contains_point: inside, outside, and a hole through nesting_depths") {
  const Points<2> outer = square(0, 0, 10), hole = square(3, 3, 4, false);
  CHECK(contains_point(outer, Vec<2>(5, 5)));
  CHECK(contains_point(outer, Vec<2>(0.1, 9.9)));
  CHECK_FALSE(contains_point(outer, Vec<2>(-1, 5)));
  CHECK_FALSE(contains_point(outer, Vec<2>(5, 11)));
  CHECK_FALSE(contains_point(outer, Vec<2>(11, 11)));
  // The orientation does not matter.
  CHECK(contains_point(square(0, 0, 10, false), Vec<2>(5, 5)));
  // A non-convex ring: a U shape, the notch is outside.
  Points<2> U(8, 2);
  U << 0, 0, 3, 0, 3, 3, 2, 3, 2, 1, 1, 1, 1, 3, 0, 3;
  CHECK(contains_point(U, Vec<2>(0.5, 2)));
  CHECK(contains_point(U, Vec<2>(2.5, 2)));
  CHECK_FALSE(contains_point(U, Vec<2>(1.5, 2)));
  CHECK(contains_point(U, Vec<2>(1.5, 0.5)));
  // A degenerate ring holds nothing.
  CHECK_FALSE(contains_point(Points<2>(0, 2), Vec<2>(0, 0)));

  // Even-odd: inside the section means inside an odd number of rings.
  const std::vector<Points<2>> rings = {outer, hole, square(20, 0, 1), square(4, 4, 1)};
  const std::vector<int> depth = nesting_depths(rings);
  CHECK(depth == std::vector<int>{0, 1, 0, 2});
  const auto containers = containing_rings(rings);
  REQUIRE(containers.size() == 4);
  CHECK(containers[0].empty());
  CHECK(containers[1] == std::vector<std::size_t>{0});
  CHECK(containers[2].empty());
  CHECK(containers[3] == std::vector<std::size_t>{0, 1});
  auto inside = [&](const Vec<2>& q) {
    bool in = false;
    for (const auto& r : rings) in ^= contains_point(r, q);
    return in;
  };
  CHECK(inside(Vec<2>(1, 1)));          // in the outer ring
  CHECK_FALSE(inside(Vec<2>(3.5, 3.5)));  // in the hole
  CHECK(inside(Vec<2>(4.5, 4.5)));      // in the island in the hole
  CHECK(inside(Vec<2>(20.5, 0.5)));     // in the separate ring
  CHECK_FALSE(inside(Vec<2>(15, 5)));   // between them
  // Rings with fewer than 3 points contain nothing; an empty ring is in nothing.
  Points<2> segment(2, 2);
  segment << 0.5, 0.5, 0.6, 0.6;
  const std::vector<Points<2>> odd = {Points<2>(0, 2), square(0, 0, 1), segment};
  CHECK(nesting_depths(odd) == std::vector<int>{0, 0, 1});
}

TEST_CASE("without_repeated_points drops consecutive repeats, the wrap-around pair included") {
  Points<3> C(7, 3);
  C << 0, 0, 0,
       1, 0, 0,
       1, 0, 1e-9,   // a repeat of the previous point
       1, 1, 0,
       0, 1, 0,
       0, 1, 0,      // an exact repeat
       1e-9, 0, 0;   // the same as the first point: the closing pair
  const Points<3> P = without_repeated_points(C, 1e-6);
  REQUIRE(P.rows() == 4);
  CHECK(P.row(0) == C.row(0));   // the first point kept
  CHECK(P.row(1) == C.row(1));
  CHECK(P.row(2) == C.row(3));
  CHECK(P.row(3) == C.row(4));
  CHECK(distinct_point_rows(C, 1e-6) == std::vector<Eigen::Index>{0, 1, 3, 4});
  // tol 0: only exact repeats go.
  CHECK(without_repeated_points(C, 0.0).rows() == 6);

  // 2D, and a contour that is one point repeated: one point is left.
  Points<2> Q(3, 2);
  Q << 2, 2, 2, 2, 2, 2;
  const Points<2> R = without_repeated_points(Q, 0.5);
  REQUIRE(R.rows() == 1);
  CHECK(R.row(0) == Q.row(0));
  CHECK(without_repeated_points(Points<2>(0, 2), 0.5).rows() == 0);
  // Nothing to drop: unchanged.
  const Points<2> S = square(0, 0, 1);
  CHECK(without_repeated_points(S, 1e-3) == S);
}

// EvenOddRegion answers as contains_point XOR-ed over the rings, point for point: random points,
// the rings' own vertices and edge midpoints, points on a vertex's height (where the half-open
// crossing rule decides), a ring of 20 000 points (many bands), a comb of long edges (few
// bands), and no rings or a flat ring.
TEST_CASE("EvenOddRegion: the same answer as contains_point over the rings") {
  std::vector<Points<2>> rings;
  const int n = 20000;
  Points<2> flower(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n, r = 1 + 0.3 * std::cos(7 * t);
    flower.row(i) << r * std::cos(t), r * std::sin(t);
  }
  rings.push_back(flower);
  rings.push_back(square(-0.2, -0.2, 0.4, false));   // a hole
  rings.push_back(square(0.9, -0.1, 0.6));          // crossing the flower's edge
  Points<2> comb(40, 2);                             // 20 teeth, each two edges 4 high
  for (int k = 0; k < 20; ++k) {
    comb.row(2 * k) << -2 + 0.2 * k, -2;
    comb.row(2 * k + 1) << -1.9 + 0.2 * k, 2;
  }
  rings.push_back(comb);
  const EvenOddRegion region(rings);
  auto reference = [&](const Vec<2>& q) {
    bool in = false;
    for (const auto& r : rings) in ^= contains_point(r, q);
    return in;
  };
  std::vector<Vec<2>> queries;
  std::srand(7);
  for (int i = 0; i < 20000; ++i) queries.push_back(Vec<2>(3.0 * std::rand() / RAND_MAX - 1.5, 5.0 * std::rand() / RAND_MAX - 2.5));
  for (const auto& r : rings)
    for (Eigen::Index i = 0; i < r.rows(); i += 7) {
      const Vec<2> a = r.row(i).transpose(), b = r.row((i + 1) % r.rows()).transpose();
      queries.push_back(a);
      queries.push_back(0.5 * (a + b));
      queries.push_back(Vec<2>(a[0] - 0.01, a[1]));
    }
  int differ = 0, inside = 0;
  for (const auto& q : queries) {
    differ += region.contains(q) != reference(q);
    inside += reference(q);
  }
  CHECK(differ == 0);
  CHECK(inside > 1000);   // the test reads both answers
  CHECK_FALSE(EvenOddRegion(std::vector<Points<2>>{}).contains(Vec<2>(0, 0)));
  Points<2> flat(3, 2);
  flat << 0, 1, 1, 1, 2, 1;
  CHECK_FALSE(EvenOddRegion(std::vector<Points<2>>{flat}).contains(Vec<2>(0.5, 1)));
}
