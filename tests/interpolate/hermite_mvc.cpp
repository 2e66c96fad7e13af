#include <doctest/doctest.h>

#include <random>
#include "test_meshes.h"
#include "xsr/interpolate/hermite_mvc.h"

using namespace xsr;

namespace {
template <int D>
CellBoundary<D> with_data(const BoundaryVertices<D>& V, const BoundarySimplices<D>& F, unsigned seed, bool affine) {
  CellBoundary<D> c;
  c.V = V;
  c.F = F;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec<D> a;
  for (int k = 0; k < D; ++k) a[k] = u(rng);
  const double b = u(rng);
  c.f.resize(V.rows());
  c.G.resize(V.rows(), D);
  for (int i = 0; i < V.rows(); ++i) {
    if (affine) {
      c.f[i] = a.dot(V.row(i).transpose()) + b;
      c.G.row(i) = a.transpose();
    } else {
      c.f[i] = u(rng);
      for (int k = 0; k < D; ++k) c.G(i, k) = u(rng);
    }
  }
  return c;
}

template <int D>
void check_affine(const CellBoundary<D>& c, const std::vector<Vec<D>>& xs) {
  const Vec<D> a = c.G.row(0).transpose();
  const double b = c.f[0] - a.dot(c.V.row(0).transpose());
  Eigen::VectorXd s;
  for (const auto& x : xs) CHECK(hermite_mvc<D>(c, x, Interpolation::hermite, 1e-14, s) == doctest::Approx(a.dot(x) + b).epsilon(1e-10));
}

// Value at a vertex is f_i; the one-sided difference quotient from inside tends to g_i.
template <int D>
void check_vertex(const CellBoundary<D>& c, int i, const Vec<D>& inward) {
  Eigen::VectorXd s;
  const Vec<D> v = c.V.row(i).transpose();
  CHECK(hermite_mvc<D>(c, v, Interpolation::hermite, 1e-14, s) == doctest::Approx(c.f[i]));
  const Vec<D> g = c.G.row(i).transpose();
  double previous = 1e9;
  for (double delta : {1e-2, 1e-3, 1e-4}) {
    const double f1 = hermite_mvc<D>(c, v + delta * inward, Interpolation::hermite, 1e-14, s);
    const double err = std::abs((f1 - c.f[i]) / delta - g.dot(inward));
    CHECK(err < previous);   // converges
    previous = err;
  }
  CHECK(previous < 2e-2);
}
}  // namespace

TEST_CASE("Hermite MVC reproduces affine functions exactly (2D and 3D)") {
  BoundaryVertices<2> V2;
  BoundarySimplices<2> F2;
  test::convex_polygon(8, V2, F2);
  check_affine<2>(with_data<2>(V2, F2, 1, true), {Vec<2>(0, 0), Vec<2>(0.5, 0.2), Vec<2>(-0.9, -0.1)});
  BoundaryVertices<3> V3;
  BoundarySimplices<3> F3;
  test::cube(V3, F3);
  check_affine<3>(with_data<3>(V3, F3, 2, true), {Vec<3>(0.5, 0.5, 0.5), Vec<3>(0.1, 0.8, 0.3), Vec<3>(0.9, 0.05, 0.6)});
}

TEST_CASE("Hermite MVC: value and gradient at a vertex are f_i and g_i") {
  BoundaryVertices<2> V2;
  BoundarySimplices<2> F2;
  test::convex_polygon(6, V2, F2);
  const auto c2 = with_data<2>(V2, F2, 3, false);
  for (int i = 0; i < V2.rows(); ++i) {
    const Vec<2> inward = (Vec<2>(0, 0) - Vec<2>(V2.row(i))).normalized();
    check_vertex<2>(c2, i, inward);
  }
  BoundaryVertices<3> V3;
  BoundarySimplices<3> F3;
  test::cube(V3, F3);
  const auto c3 = with_data<3>(V3, F3, 4, false);
  for (int i = 0; i < 8; ++i) check_vertex<3>(c3, i, (Vec<3>::Constant(0.5) - Vec<3>(V3.row(i))).normalized());
}

TEST_CASE("linear interpolation is plain MVC: sum of lambda_i f_i") {
  BoundaryVertices<2> V2;
  BoundarySimplices<2> F2;
  test::convex_polygon(8, V2, F2);
  const auto c = with_data<2>(V2, F2, 5, false);
  Eigen::VectorXd l, s;
  const Vec<2> x(0.2, -0.1);
  REQUIRE(mean_value_coordinates<2>(c.V, c.F, x, l, 1e-14));
  CHECK(hermite_mvc<2>(c, x, Interpolation::linear, 1e-14, s) == doctest::Approx(l.dot(c.f)));
}
