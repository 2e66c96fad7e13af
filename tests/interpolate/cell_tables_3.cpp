#include <doctest/doctest.h>

#include <random>
#include "analytic_sections.h"
#include "face_data.h"
#include "test_meshes.h"
#include "xsr/interpolate/cell_tables_3.h"
#include "xsr/interpolate/evaluate_grid.h"

using namespace xsr;

namespace {

// The pipeline's cells for sphere sections on k random planes.
std::vector<CellBoundary<3>> sphere_cells(int k, unsigned seed, Box<3>& domain) {
  Sections<3> S;
  for (const auto& h : test::random_hyperplanes<3>(k, seed, 0.5))
    S.sections.push_back(test::sphere_section(Vec<3>(0.05, -0.1, 0.02), 1.0, Vec<3>(-h.offset() * h.normal()), h.normal(), 48));
  const test::FaceData d = test::face_data(S);
  domain = d.P.domain;
  return cell_boundaries_with_field<3>(d.B, d.F);
}

// hermite_mvc_3x4 against hermite_mvc, relative to the cell's largest |f|. Points are queued and
// evaluated four at a time, so a group mixes points on faces, edges, vertices and inside.
struct Agreement {
  double worst = 0.0;
  int points = 0, nan_mismatch = 0;
  std::vector<Vec<3>> queue;
  void add(const CellBoundary<3>& c, const CellTables3& t, const Vec<3>& x, Interpolation how, double far,
           Scratch3& s) {
    queue.push_back(x);
    if (queue.size() == 4) flush(c, t, how, far, s);
  }
  void flush(const CellBoundary<3>& c, const CellTables3& t, Interpolation how, double far, Scratch3& s) {
    if (queue.empty()) return;
    while (queue.size() < 4) queue.push_back(queue.back());
    double fast[4];
    hermite_mvc_3x4(c, t, queue.data(), how, 1e-12, far, s, fast);
    for (int l = 0; l < 4; ++l) {
      Eigen::VectorXd lambda;
      const double ref = hermite_mvc<3>(c, queue[std::size_t(l)], how, 1e-12, lambda, far);
      ++points;
      if (std::isnan(ref) || std::isnan(fast[l])) {
        nan_mismatch += std::isnan(ref) != std::isnan(fast[l]);
        continue;
      }
      worst = std::max(worst, std::abs(ref - fast[l]) / (1.0 + c.f.cwiseAbs().maxCoeff()));
    }
    queue.clear();
  }
};

}  // namespace

TEST_CASE("cell_tables_3: the CPU passes give hermite_mvc's field at four points at once, exact and with the far field") {
  Box<3> domain;
  const std::vector<CellBoundary<3>> cells = sphere_cells(5, 11, domain);
  std::vector<CellBoundary<3>> with_far = cells;
  for (auto& c : with_far) c.far = far_records(c.V, c.F);
  std::vector<CellTables3> tables;
  for (const auto& c : with_far) tables.push_back(cell_tables_3(c));
  std::mt19937 rng(5);
  for (Interpolation how : {Interpolation::hermite, Interpolation::linear})
    for (double far : {0.0, 0.7, 1.0}) {
      CAPTURE(int(how));
      CAPTURE(far);
      Agreement a;
      Scratch3 s;
      for (std::size_t ci = 0; ci < with_far.size(); ++ci) {
        const CellBoundary<3>& c = with_far[ci];
        // Points on the boundary (vertices, edge points, face points) and inside (convex
        // combinations of boundary points: the cells are convex).
        std::uniform_int_distribution<int> vertex(0, int(c.V.rows()) - 1), face(0, int(c.F.rows()) - 1);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        for (int k = 0; k < 40; ++k) {
          const int f = face(rng);
          const Vec<3> p0 = c.V.row(c.F(f, 0)), p1 = c.V.row(c.F(f, 1)), p2 = c.V.row(c.F(f, 2));
          const double b1 = u(rng), b2 = u(rng) * (1.0 - b1);
          a.add(c, tables[ci], p0 + b1 * (p1 - p0) + b2 * (p2 - p0), how, far, s);           // on a face
          a.add(c, tables[ci], p0 + b1 * (p1 - p0), how, far, s);                            // on an edge
          a.add(c, tables[ci], c.V.row(vertex(rng)).transpose(), how, far, s);               // on a vertex
          const Vec<3> q = c.V.row(vertex(rng)).transpose();
          for (double t : {1e-9, 1e-4, 0.1, 0.5, 0.9})
            a.add(c, tables[ci], (1.0 - t) * q + t * Vec<3>(p0 + b1 * (p1 - p0) + b2 * (p2 - p0)), how, far, s);
        }
        a.flush(c, tables[ci], how, far, s);
      }
      MESSAGE(a.points << " points, max |fast - reference| / (1 + max |f|) = " << a.worst);
      CHECK(a.points > 1000);
      CHECK(a.nan_mismatch == 0);
      CHECK(a.worst <= 1e-12);
    }
}

TEST_CASE("cell_tables_3: a cube's corners, edges and faces give their boundary values") {
  CellBoundary<3> c;
  test::cube(c.V, c.F);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  c.f.resize(8);
  c.G.resize(8, 3);
  for (int i = 0; i < 8; ++i) {
    c.f[i] = u(rng);
    c.G.row(i) << u(rng), u(rng), u(rng);
  }
  c.far = far_records(c.V, c.F);
  const CellTables3 t = cell_tables_3(c);
  CHECK(t.ne == 18);   // 12 cube edges and 6 face diagonals
  Scratch3 s;
  Eigen::VectorXd lambda;
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j)
      for (int k = 0; k <= 4; ++k) {
        const Vec<3> x(i / 4.0, j / 4.0, k / 4.0);
        const double ref = hermite_mvc<3>(c, x, Interpolation::hermite, 1e-12, lambda, 0.7);
        CHECK(hermite_mvc_3(c, t, x, Interpolation::hermite, 1e-12, 0.7, s) == doctest::Approx(ref).epsilon(1e-12));
      }
  for (int m = 0; m < 8; ++m)
    CHECK(hermite_mvc_3(c, t, c.V.row(m).transpose(), Interpolation::hermite, 1e-12, 0.7, s) ==
          doctest::Approx(c.f[m]).epsilon(1e-12));
  // Affine data (f = a·v + b, g = a), which the boundary's own interpolant holds exactly: on
  // every edge and face point the value is the affine function's.
  const Vec<3> a(0.3, -0.7, 0.45);
  const double b = 0.2;
  for (int i = 0; i < 8; ++i) {
    c.f[i] = a.dot(c.V.row(i).transpose()) + b;
    c.G.row(i) = a.transpose();
  }
  const CellTables3 affine = cell_tables_3(c);
  int on_boundary = 0;
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j)
      for (int k = 0; k <= 4; ++k) {
        if (i % 4 && j % 4 && k % 4) continue;   // inside the cube
        ++on_boundary;
        const Vec<3> x(i / 4.0, j / 4.0, k / 4.0);
        CAPTURE(x.transpose());
        CHECK(hermite_mvc_3(c, affine, x, Interpolation::hermite, 1e-12, 0.7, s) == doctest::Approx(a.dot(x) + b).epsilon(1e-12));
      }
  CHECK(on_boundary == 125 - 27);
}
