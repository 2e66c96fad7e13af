#include "xsr/extract/marching_squares.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include "xsr/core/error.h"

using namespace xsr;

namespace {

Grid<2> square_grid(double lo, double hi, int n, const std::function<double(double, double)>& f) {
  Grid<2> g;
  g.origin = Vec<2>(lo, lo);
  g.spacing = (hi - lo) / (n - 1);
  g.size = Eigen::Vector2i(n, n);
  g.store_all();
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec<2> p = g.point(Eigen::Vector2i(i, j));
      g.set(std::int64_t(j) * n + i, f(p[0], p[1]));
    }
  return g;
}

std::size_t holes(const MultiPolygon2& mp) {
  std::size_t n = 0;
  for (const auto& p : mp) n += p.inners().size();
  return n;
}

// The contract that makes the output usable: valid, and it separates the samples exactly
// (crossings are kept off the samples, so no sample is on the boundary).
void check_valid_and_separating(const Grid<2>& g, const MultiPolygon2& mp, double iso = 0.0) {
  std::string why;
  CHECK_MESSAGE(bg::is_valid(mp, why), why);
  int wrong = 0;
  for (std::int64_t s = 0; s < g.count(); ++s) {
    const Vec<2> p = g.point(s);
    const bool in = g.value(std::int64_t(s)) >= iso;
    if (bg::within(Point2(p[0], p[1]), mp) != in) ++wrong;
  }
  CHECK(wrong == 0);
}

// Radius bounds of the boundary of a disc of radius R sampled with the signed distance
// f = R - |x - c| on a grid of spacing h:
//  - f is concave, so the linear root on an edge has f >= 0: vertices lie in the disc, and so
//    do the segments (chords). Upper bound R (+ the crossing margin).
//  - on an edge (length h, within h of the circle) |f''| <= 1/(R - h), so a vertex is at most
//    delta = h^2 / (8 (R - h)) inside; a segment point is a convex combination of two vertices
//    at most sqrt(2) h apart, |l a + (1-l) b|^2 >= (R - delta)^2 - h^2 / 2.
struct DiscBounds {
  double inner, outer;
};
DiscBounds disc_bounds(double R, double h) {
  const double delta = h * h / (8 * (R - h));
  return {std::sqrt((R - delta) * (R - delta) - 0.5 * h * h), R + 2 * crossing_margin * h};
}

}  // namespace

TEST_CASE("marching_squares: a disc is one valid ring, area within the chord and interpolation bound") {
  const double R = 0.7;
  const Grid<2> g = square_grid(-1, 1, 41, [&](double x, double y) { return R - std::hypot(x, y); });
  const MultiPolygon2 mp = marching_squares(g);
  check_valid_and_separating(g, mp);
  REQUIRE(mp.size() == 1);
  CHECK(holes(mp) == 0);
  const DiscBounds b = disc_bounds(R, g.spacing);
  double rmin = 1e9, rmax = 0;
  for (const Point2& p : mp[0].outer()) {
    rmin = std::min(rmin, std::hypot(p.x(), p.y()));
    rmax = std::max(rmax, std::hypot(p.x(), p.y()));
  }
  CHECK(rmax <= b.outer);
  CHECK(rmin >= R - g.spacing * g.spacing / (8 * (R - g.spacing)));  // vertices: interpolation error only
  const double area = bg::area(mp);
  CHECK(area <= M_PI * b.outer * b.outer);
  CHECK(area >= M_PI * b.inner * b.inner);
  // The bound is tight: about 0.4 % of the area here, far below 1 %.
  CHECK((M_PI * b.outer * b.outer - M_PI * b.inner * b.inner) < 0.005 * M_PI * R * R);
}

TEST_CASE("marching_squares: the level is a parameter, f == iso counts as inside") {
  const double R = 0.55;
  const Grid<2> g = square_grid(-1, 1, 33, [&](double x, double y) { return -std::hypot(x, y); });
  const MultiPolygon2 mp = marching_squares(g, -R);
  check_valid_and_separating(g, mp, -R);
  REQUIRE(mp.size() == 1);
  const DiscBounds b = disc_bounds(R, g.spacing);
  CHECK(bg::area(mp) <= M_PI * b.outer * b.outer);
  CHECK(bg::area(mp) >= M_PI * b.inner * b.inner);

  // A single sample exactly at the level is inside: a tiny valid diamond around it.
  Grid<2> one = square_grid(0, 4, 5, [](double, double) { return -1.0; });
  one.set(2 * 5 + 2, 0.0);
  const MultiPolygon2 dot = marching_squares(one);
  check_valid_and_separating(one, dot);
  CHECK(dot.size() == 1);
  CHECK(bg::area(dot) > 0);
}

TEST_CASE("marching_squares: an annulus is one polygon with one hole") {
  const double r1 = 0.3, r2 = 0.8;
  // Near each circle the field is that circle's signed distance (they switch at 0.55, more
  // than a spacing away from both).
  const Grid<2> g = square_grid(-1, 1, 61, [&](double x, double y) {
    const double r = std::hypot(x, y);
    return std::min(r2 - r, r - r1);
  });
  const MultiPolygon2 mp = marching_squares(g);
  check_valid_and_separating(g, mp);
  REQUIRE(mp.size() == 1);
  REQUIRE(mp[0].inners().size() == 1);
  // Outer ring as for a disc; the hole ring: f = |x| - r1 is convex there, so its vertices
  // and chords lie inside the hole's disc, at most the same delta + chord sag away.
  const DiscBounds bo = disc_bounds(r2, g.spacing), bi = disc_bounds(r1, g.spacing);
  const double outer = std::abs(bg::area(mp[0].outer())), hole = std::abs(bg::area(mp[0].inners()[0]));
  CHECK(outer <= M_PI * bo.outer * bo.outer);
  CHECK(outer >= M_PI * bo.inner * bo.inner);
  CHECK(hole <= M_PI * bi.outer * bi.outer);
  CHECK(hole >= M_PI * bi.inner * bi.inner);
  CHECK(bg::area(mp[0].inners()[0]) < 0);  // clockwise hole
  CHECK(bg::area(mp) == doctest::Approx(outer - hole));
}

TEST_CASE("marching_squares: two discs, and an island inside a hole goes to the inner outer ring") {
  const double R = 0.35;
  const Grid<2> g = square_grid(-1, 1, 61, [&](double x, double y) {
    return std::max(R - std::hypot(x - 0.45, y), R - std::hypot(x + 0.45, y + 0.1));
  });
  const MultiPolygon2 mp = marching_squares(g);
  check_valid_and_separating(g, mp);
  REQUIRE(mp.size() == 2);
  CHECK(holes(mp) == 0);
  const DiscBounds b = disc_bounds(R, g.spacing);
  for (const auto& p : mp) {
    CHECK(bg::area(p) <= M_PI * b.outer * b.outer);
    CHECK(bg::area(p) >= M_PI * b.inner * b.inner);
  }

  // Nested: disc r < 0.12 inside ring 0.3 < r < 0.5 inside ring 0.7 < r < 0.9. The hole at 0.3
  // lies inside both outer rings (0.5 and 0.9): it belongs to the smaller one.
  const Grid<2> n = square_grid(-1, 1, 61, [](double x, double y) {
    const double r = std::hypot(x, y);
    return std::max({0.12 - r, std::min(r - 0.3, 0.5 - r), std::min(r - 0.7, 0.9 - r)});
  });
  const MultiPolygon2 nested = marching_squares(n);
  check_valid_and_separating(n, nested);
  REQUIRE(nested.size() == 3);
  CHECK(holes(nested) == 2);
  for (const auto& p : nested) {
    const double outer = bg::area(p.outer());
    CHECK(p.inners().size() == (outer > M_PI * 0.12 * 0.12 * 1.1 ? 1u : 0u));
    for (const auto& h : p.inners()) CHECK(std::abs(bg::area(h)) > 0.25 * outer);  // its own hole, not a far inner one
  }
}

TEST_CASE("marching_squares: saddle xy = c, border-touching regions, area within the sag bound") {
  // f = xy - c is linear along every grid edge, so vertices lie on the hyperbola (up to the
  // margin); the only error is the chords' sag, <= kappa l^2 / 8 per chord of length
  // l <= sqrt(2) h, i.e. an area <= perimeter * kappa_max * h^2 / 4 with kappa_max = 1/sqrt(2|c|)
  // at the hyperbola's vertex. The regions {xy >= c} for c > 0 are convex (chords inside: the
  // area can only be short); for c < 0 the outside pieces are convex (it can only be long).
  const double L = 1;
  for (double c : {0.1, -0.1}) {
    CAPTURE(c);
    const Grid<2> g = square_grid(-L, L, 81, [&](double x, double y) { return x * y - c; });
    const MultiPolygon2 mp = marching_squares(g);
    check_valid_and_separating(g, mp);
    CHECK(mp.size() == (c > 0 ? 2u : 1u));
    CHECK(holes(mp) == 0);
    const double a = std::abs(c);
    const double convex_pieces = 2 * (L * L - a - a * std::log(L * L / a));
    const double exact = c > 0 ? convex_pieces : 4 * L * L - convex_pieces;
    const double h = g.spacing;
    const double sag = bg::perimeter(mp) * h * h / (4 * std::sqrt(2 * a));
    const double margin = 8 * L * 2 * crossing_margin * h;  // the border is pushed out by the margin
    const double area = bg::area(mp);
    if (c > 0) {
      CHECK(area <= exact + margin);
      CHECK(area >= exact - sag);
    } else {
      CHECK(area >= exact - 1e-12);
      CHECK(area <= exact + sag + margin);
    }
    CHECK(sag < 0.005 * exact);
  }
}

TEST_CASE("marching_squares: an ambiguous cell is decided by the mean of its corners") {
  // Samples at +-h/2 around the saddle point: the centre cell has corners +-a^2 - c, mean -c.
  for (double c : {1e-3, -1e-3, 0.0}) {
    CAPTURE(c);
    Grid<2> g;
    g.spacing = 0.25;  // binary fractions: exact products, an exactly zero mean for c = 0
    g.size = Eigen::Vector2i(10, 10);
    g.origin = Vec<2>(-1.125, -1.125);
    g.store_all();
    for (std::int64_t s = 0; s < g.count(); ++s) {
      const Vec<2> p = g.point(s);
      g.set(s, p[0] * p[1] - c);
    }
    const MultiPolygon2 mp = marching_squares(g);
    check_valid_and_separating(g, mp);
    CHECK(mp.size() == (-c >= 0 ? 1u : 2u));  // mean >= 0: the inside corners are joined
  }
}

TEST_CASE("marching_squares: all 16 sign patterns of one cell, unit and random magnitudes") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> mag(0.05, 1.0);
  for (int variant = 0; variant < 3; ++variant)
    for (int mask = 0; mask < 16; ++mask) {
      CAPTURE(variant);
      CAPTURE(mask);
      Grid<2> g;
      g.size = Eigen::Vector2i(2, 2);
      g.store_all();
      // Sample order x fastest: (0,0), (1,0), (0,1), (1,1).
      for (int s = 0; s < 4; ++s) {
        const bool in = (mask >> s) & 1;
        const double m = variant == 0 ? 1.0 : mag(rng);
        g.set(s, variant == 2 ? (in ? 0.0 : -m) : (in ? m : -m));  // variant 2: inside exactly at iso
      }
      const MultiPolygon2 mp = marching_squares(g);
      check_valid_and_separating(g, mp);
      CHECK(holes(mp) == 0);  // every outside sample touches the padding
      std::size_t expect = mask == 0 ? 0 : 1;
      if (mask == 0b1001 || mask == 0b0110) {  // diagonal pair: joined iff the mean is >= 0
        const double mean = (g.value(std::int64_t(0)) + g.value(std::int64_t(1)) + g.value(std::int64_t(2)) + g.value(std::int64_t(3))) / 4;
        expect = mean >= 0 ? 1 : 2;
      }
      CHECK(mp.size() == expect);
    }
}

TEST_CASE("marching_squares: random fields stay valid and separate the samples") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    Grid<2> g;
    g.size = Eigen::Vector2i(3 + trial % 7, 2 + trial % 5);
    g.spacing = 0.1;
    g.store_all();
    for (std::int64_t s = 0; s < g.count(); ++s) g.set(s, trial % 3 == 0 ? std::round(u(rng)) : u(rng));  // with exact zeros
    CAPTURE(trial);
    check_valid_and_separating(g, marching_squares(g));
  }
}

TEST_CASE("marching_squares: a full grid is closed along its border; bad grids are input errors") {
  const Grid<2> g = square_grid(0, 1, 5, [](double, double) { return 1.0; });
  const MultiPolygon2 mp = marching_squares(g);
  check_valid_and_separating(g, mp);
  REQUIRE(mp.size() == 1);
  const double side = 1 + 2 * crossing_margin * g.spacing;
  CHECK(bg::area(mp) == doctest::Approx(side * side).epsilon(1e-12));

  Grid<2> bad = g;
  bad.slot.pop_back();
  CHECK_THROWS_AS(marching_squares(bad), InputError);
}
