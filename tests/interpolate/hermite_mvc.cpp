#include <doctest/doctest.h>

#include <map>
#include <random>
#include "analytic_sections.h"
#include "face_data.h"
#include "test_meshes.h"
#include "xsr/interpolate/cell_tables_3.h"
#include "xsr/interpolate/evaluate_grid.h"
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

namespace {

// The pipeline's cells for a sphere of radius 1 cut by three parallel planes and one oblique
// one, with coarse contours (16 points: each turns by 22.5 degrees at a vertex).
std::vector<CellBoundary<3>> coarse_sphere_cells(Gradient gradient, CellBoundaries<3>& B) {
  Sections<3> S;
  for (double z : {-0.5, 0.0, 0.5})
    S.sections.push_back(test::sphere_section(Vec<3>::Zero(), 1.0, Vec<3>(0.0, 0.0, z), Vec<3>::UnitZ(), 16));
  S.sections.push_back(test::sphere_section(Vec<3>::Zero(), 1.0, Vec<3>(0.1, 0.0, 0.0), Vec<3>(1.0, 0.2, 0.3), 16));
  Options o;
  o.gradient = gradient;
  const test::FaceData d = test::face_data(S, o);
  B = d.B;
  return cell_boundaries_with_field<3>(d.B, d.F);
}

// The same cell with every corner's gradient its vertex's own (the copies folded back).
CellBoundary<3> without_copies(const CellBoundary<3>& c) {
  CellBoundary<3> out = c;
  const int n0 = primary_rows<3>(c);
  for (int p = 0; p < n0 && !c.copy_start.empty(); ++p)
    for (int k = c.copy_start[std::size_t(p)]; k < c.copy_start[std::size_t(p) + 1]; ++k)
      for (int t = 0; t < c.F.rows(); ++t)
        for (int j = 0; j < 3; ++j)
          if (out.F(t, j) == k) out.F(t, j) = p;
  out.V.conservativeResize(n0, 3);
  out.G.conservativeResize(n0, 3);
  out.f.conservativeResize(n0);
  out.copy_start.clear();
  out.far = far_records(out.V, out.F);
  return out;
}

}  // namespace

TEST_CASE("Hermite MVC: the field vanishes along every contour edge, and the face data stay continuous") {
  for (Gradient gradient : {Gradient::distance, Gradient::surface}) {
    CAPTURE(int(gradient));
    CellBoundaries<3> B;
    const std::vector<CellBoundary<3>> cells = coarse_sphere_cells(gradient, B);
    Eigen::VectorXd s;
    double worst_edge = 0.0, worst_jump = 0.0, worst_without = 0.0;
    int edges = 0, sides = 0, copies = 0;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const CellBoundary<3>& cell = cells[c];
      const CellBoundary<3> plain = without_copies(cell);
      copies += int(cell.V.rows()) - primary_rows<3>(cell);
      const CellTables3 tables = cell_tables_3(cell);
      Scratch3 scratch;
      // Each triangle side: its triangles in this cell (two, the boundary is closed).
      std::map<std::pair<int, int>, std::vector<int>> side_triangles;
      for (int t = 0; t < int(B.cells[c].size()); ++t)
        for (int j = 0; j < 3; ++j) {
          const int a = B.cells[c][std::size_t(t)][std::size_t(j)], b = B.cells[c][std::size_t(t)][std::size_t((j + 1) % 3)];
          side_triangles[{std::min(a, b), std::max(a, b)}].push_back(t);
        }
      for (const ContourCorner<3>& k : B.contour_corners[c]) {
        const auto& tri = B.cells[c][std::size_t(k.simplex)];
        const int a = tri[std::size_t(k.corner)];
        const Vec<3> va = B.vertices[std::size_t(a)];
        // Along the contour edges bounding the corner's sector: zero, on the scalar and the
        // vectorised evaluator alike.
        for (int e : k.ends) {
          if (e < 0) continue;
          for (double t : {0.25, 0.5, 0.75}) {
            const Vec<3> x = va + t * (B.vertices[std::size_t(e)] - va);
            worst_edge = std::max(worst_edge, std::abs(hermite_mvc<3>(cell, x, Interpolation::hermite, 1e-12, s)));
            worst_edge = std::max(worst_edge, std::abs(hermite_mvc_3(cell, tables, x, Interpolation::hermite, 1e-12, 0.0, scratch)));
            worst_without = std::max(worst_without, std::abs(hermite_mvc<3>(plain, x, Interpolation::hermite, 1e-12, s)));
            ++edges;
          }
        }
        // Across the corner's two sides from a: points just inside the two triangles on each
        // side, on the face, agree.
        for (int j : {1, 2}) {
          const int b = tri[std::size_t((k.corner + j) % 3)];
          const auto& ts = side_triangles[{std::min(a, b), std::max(a, b)}];
          if (ts.size() != 2) continue;
          const Vec<3> m = 0.5 * (va + B.vertices[std::size_t(b)]);
          double F[2];
          for (int q = 0; q < 2; ++q) {
            const auto& u = B.cells[c][std::size_t(ts[std::size_t(q)])];
            const Vec<3> centroid = (B.vertices[std::size_t(u[0])] + B.vertices[std::size_t(u[1])] + B.vertices[std::size_t(u[2])]) / 3.0;
            F[q] = hermite_mvc<3>(cell, m + 1e-7 * (centroid - m).normalized(), Interpolation::hermite, 1e-12, s);
          }
          worst_jump = std::max(worst_jump, std::abs(F[0] - F[1]));
          ++sides;
        }
      }
    }
    CHECK(copies > 0);
    CHECK(edges > 100);
    CHECK(sides > 100);
    MESSAGE("contour edges: |F| <= ", worst_edge, " (with the vertices' own gradients ", worst_without,
            "); largest jump across a side ", worst_jump);
    CHECK(worst_without > 1e-3);   // what the corner gradients remove: the zero set beside the contour
    CHECK(worst_edge < 1e-12);
    CHECK(worst_jump < 1e-5);
  }
}
