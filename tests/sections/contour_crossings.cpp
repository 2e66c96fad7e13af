// contour_crossings: every place where the rings of one plane meet, themselves or each other,
// found exactly; nested or apart rings and consecutive edges at their shared point are not.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>
#include "xsr/sections/contour_crossings.h"

using namespace xsr;

namespace {

Points<2> ring(const std::vector<Vec<2>>& p) {
  Points<2> P(Eigen::Index(p.size()), 2);
  for (std::size_t i = 0; i < p.size(); ++i) P.row(Eigen::Index(i)) = p[i].transpose();
  return P;
}

Points<2> square(double x0, double y0, double side) {
  return ring({{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}});
}

}  // namespace

TEST_CASE("contour_crossings: nested and separate rings do not meet") {
  CHECK(contour_crossings({square(0, 0, 4), square(1, 1, 2), square(1.5, 1.5, 0.5), square(10, 0, 1)}).empty());
  CHECK(contour_crossings({}).empty());
  // a ring that comes back within 1e-12 of itself without touching
  CHECK(contour_crossings({ring({{0, 0}, {2, 0}, {2, 1}, {1, 1e-12}, {0, 1}})}).empty());
}

TEST_CASE("contour_crossings: a ring crossing itself, folding back, and two rings crossing or touching") {
  // a bow tie: edges 0 and 2 cross
  auto m = contour_crossings({ring({{0, 0}, {1, 1}, {1, 0}, {0, 1}})});
  REQUIRE(m.size() == 1);
  CHECK(m[0].ring_a == 0);
  CHECK(m[0].ring_b == 0);
  CHECK(m[0].edge_a == 0);
  CHECK(m[0].edge_b == 2);
  // consecutive edges folding back along a line (edges 1 and 2 share point 2 and overlap)
  m = contour_crossings({ring({{0, 0}, {2, 0}, {1, 0}, {1, 1}})});
  REQUIRE(!m.empty());
  CHECK(m[0].ring_a == 0);
  CHECK(m[0].ring_b == 0);
  // a vertex exactly on another ring's edge: touching is meeting
  m = contour_crossings({square(0, 0, 2), ring({{2, 1}, {3, 0}, {3, 2}})});
  REQUIRE(m.size() == 2);   // both edges of ring 1 at its vertex (2, 1) meet edge 1 of ring 0
  for (const auto& c : m) {
    CHECK(c.ring_a == 0);
    CHECK(c.ring_b == 1);
    CHECK(c.edge_a == 1);
  }
  // first_per_pair: one per pair of rings, and a limit
  CHECK(contour_crossings({square(0, 0, 2), ring({{2, 1}, {3, 0}, {3, 2}})}, true).size() == 1);
  CHECK(contour_crossings({square(0, 0, 2), square(1, 1, 2), square(1.5, -1, 2)}, true).size() == 3);
  CHECK(contour_crossings({square(0, 0, 2), square(1, 1, 2), square(1.5, -1, 2)}, true, 2).size() == 2);
}

TEST_CASE("contour_crossings: a long ring crossing itself once, far from its start, is found") {
  std::vector<Vec<2>> p;
  const int n = 4000;
  for (int i = 0; i < n; ++i) p.emplace_back(std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n));
  CHECK(contour_crossings({ring(p)}).empty());
  std::swap(p[2500], p[2501]);
  const auto m = contour_crossings({ring(p)});
  REQUIRE(m.size() == 1);
  CHECK(m[0].edge_a == 2499);
  CHECK(m[0].edge_b == 2501);
}
