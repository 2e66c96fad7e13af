// hermite_across: the cubic Hermite interpolant along a cell's direction between the faces below
// and above a point, and the direction each cell of a partition takes.
#include <doctest/doctest.h>

#include <map>
#include <random>
#include <tuple>

#include "xsr/interpolate/hermite_across.h"
#include "xsr/interpolate/hermite_mvc.h"
#include "xsr/partition/partition_domain.h"

using namespace xsr;

namespace {

// The boundary of the box [lo, hi], each side split into n x n squares of two triangles,
// outward oriented, vertices shared between sides.
CellBoundary<3> box_boundary(const Vec<3>& lo, const Vec<3>& hi, int n) {
  std::map<std::tuple<int, int, int>, int> id;
  std::vector<Vec<3>> V;
  std::vector<std::array<int, 3>> F;
  auto vertex = [&](std::array<int, 3> k) {
    auto [it, fresh] = id.emplace(std::make_tuple(k[0], k[1], k[2]), int(V.size()));
    if (fresh) {
      Vec<3> p;
      for (int a = 0; a < 3; ++a) p[a] = lo[a] + (hi[a] - lo[a]) * k[a] / n;
      V.push_back(p);
    }
    return it->second;
  };
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      const int u = (a + 1) % 3, v = (a + 2) % 3;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          int q[4];
          for (int c = 0; c < 4; ++c) {
            std::array<int, 3> k;
            k[a] = side * n;
            k[u] = i + (c == 1 || c == 2);
            k[v] = j + (c >= 2);
            q[c] = vertex(k);
          }
          // e_u x e_v = e_a: counter-clockwise in (u, v) faces +a
          if (side == 1) { F.push_back({q[0], q[1], q[2]}); F.push_back({q[0], q[2], q[3]}); }
          else { F.push_back({q[0], q[2], q[1]}); F.push_back({q[0], q[3], q[2]}); }
        }
    }
  CellBoundary<3> c;
  c.V.resize(int(V.size()), 3);
  for (std::size_t i = 0; i < V.size(); ++i) c.V.row(int(i)) = V[i].transpose();
  c.F.resize(int(F.size()), 3);
  for (std::size_t f = 0; f < F.size(); ++f)
    for (int j = 0; j < 3; ++j) c.F(int(f), j) = F[f][std::size_t(j)];
  c.f.resize(c.V.rows());
  c.G.resize(c.V.rows(), 3);
  return c;
}

}  // namespace

// With a function's exact values and gradients at the vertices: affine functions come back
// exactly for any direction (through the box's sides too, where an oblique stack's rays leave
// the cell), and so does a cubic along the direction plus an affine part, where the sheets are
// normal to it.
TEST_CASE("hermite_across: reproduces affine functions, and cubics along the stack") {
  CellBoundary<3> c = box_boundary(Vec<3>(-1, -0.5, -0.8), Vec<3>(1, 0.7, 0.6), 5);
  const Vec<3> slope(0.4, -1.1, 0.7);
  auto phi = [](double z) { return 0.1 + 0.5 * z - 0.2 * z * z + 0.3 * z * z * z; };
  auto dphi = [](double z) { return 0.5 - 0.4 * z + 0.9 * z * z; };
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto inside = [&] {
    Vec<3> x;
    for (int a = 0; a < 3; ++a) x[a] = c.V.col(a).minCoeff() + u(rng) * (c.V.col(a).maxCoeff() - c.V.col(a).minCoeff());
    return x;
  };
  for (const Vec<3>& d : {Vec<3>(0, 0, 1), Vec<3>(0.3, 0.2, 1).normalized(), Vec<3>(1, 1, 1).normalized()}) {
    c.across = d;
    for (int i = 0; i < c.V.rows(); ++i) {
      c.f[i] = 0.25 + slope.dot(c.V.row(i).transpose());
      c.G.row(i) = slope.transpose();
    }
    const AcrossTables<3> t = across_tables<3>(c);
    double worst = 0.0;
    for (int k = 0; k < 500; ++k) {
      const Vec<3> x = inside();
      worst = std::max(worst, std::abs(hermite_across<3>(c, t, x) - (0.25 + slope.dot(x))));
    }
    CHECK(worst < 1e-12);
  }
  c.across = Vec<3>(0, 0, -1);   // either orientation of the stack's normal
  for (int i = 0; i < c.V.rows(); ++i) {
    const Vec<3> v = c.V.row(i).transpose();
    c.f[i] = phi(v.z()) + slope.x() * v.x() + slope.y() * v.y();
    c.G.row(i) = Vec<3>(slope.x(), slope.y(), dphi(v.z())).transpose();
  }
  const AcrossTables<3> t = across_tables<3>(c);
  double worst = 0.0;
  for (int k = 0; k < 500; ++k) {
    const Vec<3> x = inside();
    worst = std::max(worst, std::abs(hermite_across<3>(c, t, x) - (phi(x.z()) + slope.x() * x.x() + slope.y() * x.y())));
  }
  CHECK(worst < 1e-12);
}

// On the faces that the stack crosses both interpolants are the face's data, so a cell that
// goes across meets a mean-value neighbour without a step.
TEST_CASE("hermite_across: equals the Hermite mean-value interpolant on the faces it crosses") {
  CellBoundary<3> c = box_boundary(Vec<3>(-1, -1, -0.3), Vec<3>(1, 1, 0.3), 4);
  c.across = Vec<3>(0, 0, 1);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < c.V.rows(); ++i) {
    c.f[i] = u(rng);
    c.G.row(i) = Vec<3>(u(rng), u(rng), u(rng)).transpose();
  }
  const AcrossTables<3> t = across_tables<3>(c);
  Eigen::VectorXd scratch;
  double worst = 0.0;
  for (int k = 0; k < 400; ++k) {
    const Vec<3> x(0.999 * u(rng), 0.999 * u(rng), k % 2 ? 0.3 : -0.3);
    worst = std::max(worst, std::abs(hermite_across<3>(c, t, x) - hermite_mvc<3>(c, x, Interpolation::hermite, 1e-12, scratch)));
  }
  CHECK(worst < 1e-12);
}

TEST_CASE("hermite_across: a polygon between two parallel lines (2D)") {
  // The rectangle [-1, 1] x [-0.5, 0.5], its long sides split in 4, counter-clockwise.
  std::vector<Vec<2>> P;
  for (int i = 0; i <= 4; ++i) P.push_back(Vec<2>(-1 + 0.5 * i, -0.5));
  for (int i = 4; i >= 0; --i) P.push_back(Vec<2>(-1 + 0.5 * i, 0.5));
  CellBoundary<2> c;
  c.V.resize(int(P.size()), 2);
  c.F.resize(int(P.size()), 2);
  c.f.resize(int(P.size()));
  c.G.resize(int(P.size()), 2);
  const Vec<2> slope(0.8, -0.3);
  for (std::size_t i = 0; i < P.size(); ++i) {
    c.V.row(int(i)) = P[i].transpose();
    c.F(int(i), 0) = int(i);
    c.F(int(i), 1) = int((i + 1) % P.size());
    c.f[int(i)] = 1.0 + slope.dot(P[i]);
    c.G.row(int(i)) = slope.transpose();
  }
  c.across = Vec<2>(0, 1);
  const AcrossTables<2> t = across_tables<2>(c);
  double worst = 0.0;
  for (double x = -0.95; x < 1.0; x += 0.1)
    for (double y = -0.45; y < 0.5; y += 0.1) worst = std::max(worst, std::abs(hermite_across<2>(c, t, Vec<2>(x, y)) - (1.0 + slope.dot(Vec<2>(x, y)))));
  CHECK(worst < 1e-12);
}

// A stack's cells take the planes' normal exactly; a cell that an oblique plane and the stack
// both bound takes the principal direction of the two normals, weighted by the faces' areas: in
// their span, nearer the larger face's normal.
TEST_CASE("across_directions: the stack's normal, else the cutting faces' principal direction") {
  const Box<3> box(Vec<3>::Constant(-1), Vec<3>::Constant(1));
  std::vector<Hyperplane<3>> cuts;
  for (double z : {-0.5, 0.0, 0.5}) cuts.push_back(Hyperplane<3>(Vec<3>(0, 0, 1), Vec<3>(0, 0, z)));
  const Partition<3> stack = partition_domain<3>(box, cuts, Options{});
  for (const Vec<3>& d : across_directions<3>(stack)) CHECK(std::abs(std::abs(d.z()) - 1.0) < 1e-15);

  const Vec<3> n = Vec<3>(1, 0, 1).normalized();
  cuts.push_back(Hyperplane<3>(n, Vec<3>(0.8, 0, 0.8)));   // x + z = 1.6: cuts the top slab's corner off
  const Partition<3> mixed = partition_domain<3>(box, cuts, Options{});
  const std::vector<Vec<3>> d = across_directions<3>(mixed);
  int both = 0, corner = 0, slabs = 0;
  for (std::size_t c = 0; c < mixed.cells.size(); ++c) {
    CHECK(d[c].norm() == doctest::Approx(1.0));
    bool oblique = false, level = false;
    for (const auto& f : mixed.cells[c].faces) {
      oblique = oblique || f.plane == mixed.first_cut + 3;
      level = level || (mixed.is_cut(f.plane) && f.plane != mixed.first_cut + 3);
    }
    if (oblique && level) {   // the face z = 0.5 (area 4) and the oblique one (0.4 sqrt 2 by 2)
      CHECK(std::abs(d[c].y()) < 1e-12);                        // in the span of the two normals
      CHECK(std::abs(d[c].z()) > std::abs(d[c].dot(n)));          // nearer the larger face's normal
      CHECK(std::abs(d[c].z()) < 1.0 - 1e-3);                     // but not that normal alone
      ++both;
    } else if (oblique) {
      CHECK(std::abs(std::abs(d[c].dot(n)) - 1.0) < 1e-15);
      ++corner;
    } else {
      CHECK(std::abs(std::abs(d[c].z()) - 1.0) < 1e-15);
      ++slabs;
    }
  }
  CHECK(both == 1);
  CHECK(corner == 1);
  CHECK(slabs == 3);
}
