// marching_tetrahedra / marching_triangles on label grids with random fields: every label's
// shape closed, oriented and manifold, touching labels sharing their interface, nothing
// overlapping -- also where three and four labels meet in one cube.
#include <doctest/doctest.h>

#include <map>
#include <random>
#include <set>

#include "mesh_checks.h"
#include "xsr/extract/marching_simplices.h"

using namespace xsr;
using namespace xsr::test;

namespace {

// L labels (0 included) with random fields on an n^D grid; a sample's label is the largest
// field's.
template <int D>
LabelGrid<D> random_labels(int n, int L, unsigned seed, double smooth) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  LabelGrid<D> lg;
  Box<D> box(Vec<D>::Zero(), Vec<D>::Ones());
  Grid<D> g = make_grid<D>(box, n);
  g.store_all(0.0);
  // Each field: a random affine function plus noise, so that regions are blobs, not salt.
  for (int l = 0; l < L; ++l) {
    lg.labels.push_back(l);
    Grid<D> f = g;
    Vec<D> a;
    for (int k = 0; k < D; ++k) a[k] = u(rng);
    const double b = u(rng);
    for (std::int64_t i = 0; i < g.count(); ++i) f.set(i, smooth * (a.dot(g.point(i)) + b) + u(rng));
    lg.fields.push_back(f);
  }
  lg.label.resize(std::size_t(g.count()));
  for (std::int64_t i = 0; i < g.count(); ++i) {
    int best = 0;
    for (int l = 1; l < L; ++l)
      if (lg.fields[std::size_t(l)].value(i) > lg.fields[std::size_t(best)].value(i)) best = l;
    lg.label[std::size_t(i)] = std::uint8_t(best);
  }
  return lg;
}

using Tri = std::array<int, 3>;
// Triangles by vertex position (shared positions are the same vertex across the meshes).
std::map<std::array<double, 9>, int> by_position(const TriangleMesh& m, bool reversed) {
  std::map<std::array<double, 9>, int> out;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    std::array<std::array<double, 3>, 3> t;
    for (int k = 0; k < 3; ++k) {
      const int v = m.F(f, reversed ? 2 - k : k);
      t[std::size_t(k)] = {m.V(v, 0), m.V(v, 1), m.V(v, 2)};
    }
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    std::array<double, 9> key;
    for (int k = 0; k < 9; ++k) key[std::size_t(k)] = t[std::size_t(k / 3)][std::size_t(k % 3)];
    ++out[key];
  }
  return out;
}

}  // namespace

TEST_CASE("marching_tetrahedra: random labels give closed meshes that share their interfaces") {
  int empty = 0;
  for (unsigned seed = 1; seed <= 6; ++seed)
    for (int L : {2, 3, 5}) {
      CAPTURE(seed);
      CAPTURE(L);
      const LabelGrid<3> lg = random_labels<3>(9, L, seed, seed % 2 ? 3.0 : 0.5);
      TriangleMesh all;
      const std::vector<TriangleMesh> meshes = marching_tetrahedra(lg, &all);
      REQUIRE(meshes.size() == std::size_t(L - 1));
      double sum = 0;
      std::size_t triangles = 0;
      for (const TriangleMesh& m : meshes) {
        if (m.F.rows() == 0) continue;   // a label that wins nowhere
        CHECK(closed_oriented_manifold(m));
        sum += mesh_volume(m);
        triangles += std::size_t(m.F.rows());
      }
      if (triangles == 0) {   // label 0 (the outside) wins everywhere: nothing to check
        ++empty;
        continue;
      }
      CHECK(closed_oriented_manifold(all));
      // The labels fill their union exactly: no overlap, no gap.
      CHECK(sum == doctest::Approx(mesh_volume(all)).epsilon(1e-9));
      // Every triangle of a label's mesh lies either on the union's boundary or, reversed, in
      // exactly one other label's mesh.
      const auto outer = by_position(all, false);
      std::vector<std::map<std::array<double, 9>, int>> rev;
      for (const TriangleMesh& m : meshes) rev.push_back(by_position(m, true));
      std::size_t unmatched = 0;
      for (std::size_t a = 0; a < meshes.size(); ++a)
        for (const auto& [t, count] : by_position(meshes[a], false)) {
          int found = outer.count(t) ? 1 : 0;
          for (std::size_t b = 0; b < meshes.size(); ++b)
            if (b != a && rev[b].count(t)) ++found;
          unmatched += found == 1 ? 0 : 1;
        }
      CHECK(unmatched == 0);
    }
  MESSAGE(empty << " of 18 random grids are all outside");
  CHECK(empty <= 3);   // the checks above ran on most of them
}

TEST_CASE("marching_tetrahedra: four labels at the corners of one cube") {
  LabelGrid<3> lg = random_labels<3>(2, 5, 7, 0.0);
  const int corner_labels[8] = {1, 2, 3, 4, 4, 3, 2, 1};
  for (int c = 0; c < 8; ++c) lg.label[std::size_t(c)] = std::uint8_t(corner_labels[c]);
  for (int l = 0; l < 5; ++l)
    for (int c = 0; c < 8; ++c) lg.fields[std::size_t(l)].set(c, l == corner_labels[c] ? 1.0 : -1.0);
  TriangleMesh all;
  const std::vector<TriangleMesh> meshes = marching_tetrahedra(lg, &all);
  double sum = 0;
  for (std::size_t l = 1; l < meshes.size(); ++l) {   // labels 1..4 (meshes[0] is label 1)
    CHECK(closed_oriented_manifold(meshes[l]));
    sum += mesh_volume(meshes[l]);
  }
  CHECK(closed_oriented_manifold(meshes[0]));
  sum += mesh_volume(meshes[0]);
  CHECK(sum == doctest::Approx(mesh_volume(all)).epsilon(1e-9));
}

TEST_CASE("marching_triangles: random labels give valid regions that tile their union") {
  for (unsigned seed = 1; seed <= 8; ++seed)
    for (int L : {2, 3, 4}) {
      CAPTURE(seed);
      CAPTURE(L);
      const LabelGrid<2> lg = random_labels<2>(14, L, seed, seed % 2 ? 3.0 : 0.5);
      MultiPolygon2 all;
      const std::vector<MultiPolygon2> regions = marching_triangles(lg, &all);
      REQUIRE(regions.size() == std::size_t(L - 1));
      double sum = 0;
      for (const MultiPolygon2& r : regions) {
        CHECK(bg::is_valid(r));
        sum += bg::area(r);
      }
      CHECK(bg::is_valid(all));
      CHECK(sum == doctest::Approx(bg::area(all)).epsilon(1e-9));
      for (std::size_t a = 0; a < regions.size(); ++a)
        for (std::size_t b = a + 1; b < regions.size(); ++b) {
          MultiPolygon2 common;
          bg::intersection(regions[a], regions[b], common);
          CHECK(bg::area(common) <= 1e-12);
        }
    }
}

