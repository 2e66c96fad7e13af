#include <doctest/doctest.h>

#include <random>
#include "test_meshes.h"
#include "xsr/interpolate/mean_value_coordinates.h"

using namespace xsr;

TEST_CASE("2D mean value coordinates: positive, sum to one, reproduce linear functions") {
  BoundaryVertices<2> V;
  BoundarySimplices<2> F;
  test::convex_polygon(9, V, F);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd l;
  int tested = 0;
  for (int i = 0; i < 500; ++i) {
    const Vec<2> x(1.2 * u(rng), 0.7 * u(rng));
    // inside test: left of every edge
    bool in = true;
    for (int e = 0; e < F.rows(); ++e) {
      const Vec<2> a = V.row(F(e, 0)), b = V.row(F(e, 1));
      in &= (b - a).x() * (x - a).y() - (b - a).y() * (x - a).x() > 1e-9;
    }
    if (!in) continue;
    ++tested;
    REQUIRE(mean_value_coordinates<2>(V, F, x, l, 1e-14));
    CHECK(l.minCoeff() > 0.0);
    CHECK(l.sum() == doctest::Approx(1.0).epsilon(1e-12));
    const Vec<2> r = V.transpose() * l;
    CHECK((r - x).norm() < 1e-12);
  }
  CHECK(tested > 100);
}

TEST_CASE("2D mean value coordinates: boundary values on edges and at vertices") {
  BoundaryVertices<2> V;
  BoundarySimplices<2> F;
  test::convex_polygon(7, V, F);
  Eigen::VectorXd l;
  for (int e = 0; e < F.rows(); ++e) {
    const Vec<2> a = V.row(F(e, 0)), b = V.row(F(e, 1));
    const Vec<2> x = 0.3 * a + 0.7 * b;
    REQUIRE(mean_value_coordinates<2>(V, F, x, l, 1e-14));
    CHECK(l[F(e, 0)] == doctest::Approx(0.3).epsilon(1e-9));
    CHECK(l[F(e, 1)] == doctest::Approx(0.7).epsilon(1e-9));
    REQUIRE(mean_value_coordinates<2>(V, F, a + Vec<2>(1e-16, 0), l, 1e-14));   // at a vertex
    CHECK(l[F(e, 0)] == doctest::Approx(1.0));
  }
}

TEST_CASE("3D mean value coordinates: positive, sum to one, reproduce linear functions") {
  BoundaryVertices<3> V;
  BoundarySimplices<3> F;
  test::cube(V, F);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.02, 0.98);
  Eigen::VectorXd l;
  for (int i = 0; i < 300; ++i) {
    const Vec<3> x(u(rng), u(rng), u(rng));
    REQUIRE(mean_value_coordinates<3>(V, F, x, l, 1e-14));
    CHECK(l.minCoeff() > 0.0);
    CHECK(l.sum() == doctest::Approx(1.0).epsilon(1e-12));
    CHECK((Vec<3>(V.transpose() * l) - x).norm() < 1e-10);
  }
}

TEST_CASE("3D mean value coordinates: boundary values on faces and at vertices") {
  BoundaryVertices<3> V;
  BoundarySimplices<3> F;
  test::cube(V, F);
  Eigen::VectorXd l;
  for (int t = 0; t < F.rows(); ++t) {
    const Vec<3> a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
    const Vec<3> x = 0.2 * a + 0.3 * b + 0.5 * c;
    REQUIRE(mean_value_coordinates<3>(V, F, x, l, 1e-14));
    CHECK(l[F(t, 0)] == doctest::Approx(0.2).epsilon(1e-7));
    CHECK(l[F(t, 1)] == doctest::Approx(0.3).epsilon(1e-7));
    CHECK(l[F(t, 2)] == doctest::Approx(0.5).epsilon(1e-7));
    CHECK(l.sum() == doctest::Approx(1.0));
    // very near a vertex: that vertex's coordinate tends to one
    REQUIRE(mean_value_coordinates<3>(V, F, a + Vec<3>::Constant(1e-15), l, 1e-13));
    CHECK(l[F(t, 0)] == doctest::Approx(1.0));
  }
}

TEST_CASE("xsr_atan2_nonneg agrees with std::atan2 to the last bits on the closed quadrant") {
  // Dense in the ratio, including the reduction's switch points (k/8 +- 1/16, ratio 1) and both
  // axes, then random pairs at all scales.
  double worst = 0.0;
  auto check = [&](double y, double x) {
    const double ours = element::xsr_atan2_nonneg(y, x), ref = std::atan2(y, x);
    worst = std::max(worst, std::abs(ours - ref));
    CHECK(std::abs(ours - ref) <= 4e-16 * ref);
    CHECK(ours >= 0.0);
    CHECK(ours <= 0.5 * XSR_PI);
  };
  for (int i = 0; i <= 20000; ++i) {
    const double t = i / 20000.0;
    check(t, 1.0);
    check(1.0, t);
  }
  for (int k = 0; k <= 16; ++k)
    for (double d : {-1e-15, 0.0, 1e-15}) check(std::max(0.0, k / 16.0 + d), 1.0);
  check(0.0, 2.0);
  check(2.0, 0.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> e(-300.0, 300.0), u(0.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const double s = std::pow(10.0, e(rng) / 10.0);
    check(s * u(rng), s * u(rng));
  }
  CHECK(std::isnan(element::xsr_atan2_nonneg(std::nan(""), 1.0)));
  MESSAGE("largest |xsr_atan2_nonneg - std::atan2| = " << worst);
}

// The far-field rules against the exact weights of random triangles seen from random directions,
// at the distances where each rule takes over (mvc_element.h states these bounds).
TEST_CASE("far-field triangle weights: within the stated error of the exact formula") {
  std::mt19937 rng(1);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0, 1);
  const double theta = 1.0;
  // At d = r / 2 (just inside the 3-point rule's range) and d = r (the 7-point rule's).
  for (double ratio : {0.499, 0.999}) {
    double worst = 0.0, mean = 0.0;
    int n = 0;
    for (int t = 0; t < 5000; ++t) {
      const Vec<3> a(0, 0, 0), b(1, 0, 0), c(u(rng), 0.3 + u(rng), 0);
      const double d = std::max({(a - b).norm(), (b - c).norm(), (c - a).norm()});
      const Vec<3> dir = Vec<3>(g(rng), g(rng), std::abs(g(rng)) + 0.05).normalized();
      const Vec<3> x = (a + b + c) / 3 + dir * (d / (ratio * theta));
      double s[9], w[3], f[3], r[XSR_FAR_RECORD];
      const Vec<3> v[3] = {a, b, c};
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) s[3 * j + k] = v[j][k] - x[k];
      if (mvc_element<3>(s, w, 1e-12) != XSR_ACCUMULATE) continue;
      far_record(a, b, c, r);
      const int tier = element::xsr_far_tier(r[0] - x[0], r[1] - x[1], r[2] - x[2], r[3], theta);
      REQUIRE(tier == (ratio < 0.5 ? 1 : 2));
      if (tier == 1) element::xsr_far_midpoint(r, x[0], x[1], x[2], f);
      else element::xsr_far_rule7(s, f);
      for (int j = 0; j < 3; ++j) {
        const double e = std::abs(f[j] - w[j]) / std::abs(w[j]);
        worst = std::max(worst, e);
        mean += e;
        ++n;
      }
    }
    CAPTURE(ratio);
    MESSAGE("d/r = " << ratio << ": worst " << worst << ", mean " << mean / n);
    CHECK(n > 10000);
    CHECK(worst < (ratio < 0.5 ? 0.14 : 0.07));
    CHECK(mean / n < (ratio < 0.5 ? 0.035 : 0.002));
  }
  // Near triangles, and theta = 0, are left to the exact formula: d = sqrt(2), r = 1 / sqrt(3).
  double r[XSR_FAR_RECORD];
  far_record(Vec<3>(1, 0, 0), Vec<3>(0, 1, 0), Vec<3>(0, 0, 1), r);
  CHECK(element::xsr_far_tier(r[0], r[1], r[2], r[3], 1.0) == 0);
  CHECK(element::xsr_far_tier(10 * r[0], 10 * r[1], 10 * r[2], r[3], 1.0) == 1);
  CHECK(element::xsr_far_tier(10 * r[0], 10 * r[1], 10 * r[2], r[3], 0.0) == 0);
}
