#include <doctest/doctest.h>

#include <algorithm>
#include <map>
#include <random>
#include "analytic_sections.h"
#include "xsr/partition/partition_domain.h"

using namespace xsr;

namespace {

// x is in the cell when it lies on the inner side of every face's hyperplane.
template <int D>
bool inside(const Partition<D>& P, int c, const Vec<D>& x, double tol) {
  for (const auto& f : P.cells[c].faces) {
    const int s = f.plane < P.first_cut ? 1 : -P.cells[c].sign(f.plane - P.first_cut);
    if (s * P.hyperplanes[f.plane].signedDistance(x) > tol) return false;
  }
  return true;
}

template <int D>
void check_partition(int planes, unsigned seed) {
  const Box<D> box(Vec<D>::Constant(-1.0), Vec<D>::Constant(1.0));
  const Partition<D> P = partition_domain<D>(box, test::random_hyperplanes<D>(planes, seed));
  REQUIRE(P.cells.size() >= std::size_t(planes + 1));

  // convex: every vertex of a cell lies on the inner side of each of its faces' hyperplanes
  for (int c = 0; c < int(P.cells.size()); ++c)
    for (int v : P.cell_vertices(c)) CHECK(inside(P, c, P.vertices[v], 1e-9));

  // closed: in 3D every directed face edge is matched by its reverse in the same cell
  if constexpr (D == 3)
    for (const auto& cell : P.cells) {
      std::map<std::pair<int, int>, int> e;
      for (const auto& f : cell.faces)
        for (std::size_t i = 0; i < f.vertices.size(); ++i)
          e[{f.vertices[i], f.vertices[(i + 1) % f.vertices.size()]}]++;
      for (auto& [k, n] : e) {
        CHECK(n == 1);
        CHECK(e.count({k.second, k.first}) == 1);
      }
    }

  // tile the domain: measures are positive and sum to the domain's
  double sum = 0.0;
  for (int c = 0; c < int(P.cells.size()); ++c) {
    CHECK(P.cell_measure(c) > 0.0);
    sum += P.cell_measure(c);
  }
  CHECK(sum == doctest::Approx(box.volume()).epsilon(1e-9));

  // of the two cells beside a face on a cut, the one on its positive side comes first: the face
  // meshes take a face's frame from the first cell holding it, so it does not depend on the
  // order of the sections
  std::map<std::vector<int>, int> first_holder;
  int shared = 0;
  for (int c = 0; c < int(P.cells.size()); ++c)
    for (const auto& f : P.cells[c].faces) {
      if (!P.is_cut(f.plane)) continue;
      std::vector<int> key = f.vertices;
      std::sort(key.begin(), key.end());
      const auto [it, first] = first_holder.emplace(key, c);
      if (first) continue;
      ++shared;
      CHECK(P.cells[std::size_t(it->second)].sign(f.plane - P.first_cut) == 1);
      CHECK(P.cells[std::size_t(c)].sign(f.plane - P.first_cut) == -1);
    }
  CHECK(shared >= planes);

  // every point's sign vector finds the cell that contains it
  std::mt19937 rng(seed + 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    Vec<D> x;
    for (int a = 0; a < D; ++a) x[a] = u(rng);
    const int c = P.locate(x);
    REQUIRE(c >= 0);
    CHECK(inside(P, c, x, 1e-12));
  }
}

}  // namespace

TEST_CASE("partition of a square by lines: convex cells that tile it and are found by sign") {
  check_partition<2>(1, 1);
  check_partition<2>(6, 2);
  check_partition<2>(15, 3);
}

TEST_CASE("partition of a cube by planes: closed convex cells that tile it and are found by sign") {
  check_partition<3>(1, 4);
  check_partition<3>(5, 5);
  check_partition<3>(12, 6);
}

TEST_CASE("vertices are shared by identity: four planes through one point make one vertex") {
  const Box<3> box(Vec<3>::Constant(-1.0), Vec<3>::Constant(1.0));
  std::vector<Hyperplane<3>> H = {
      Hyperplane<3>(Vec<3>(1, 0, 0), Vec<3>::Zero()), Hyperplane<3>(Vec<3>(0, 1, 0), Vec<3>::Zero()),
      Hyperplane<3>(Vec<3>(0, 0, 1), Vec<3>::Zero()), Hyperplane<3>(Vec<3>(1, 1, 1).normalized(), Vec<3>::Zero())};
  const Partition<3> P = partition_domain<3>(box, H);
  int at_origin = 0;
  for (std::size_t v = 0; v < P.vertices.size(); ++v)
    if (P.vertices[v].norm() < 1e-9) {
      ++at_origin;
      CHECK(P.vertex_planes[v].size() >= 4);
    }
  CHECK(at_origin == 1);
  CHECK(P.cells.size() == 14);   // 8 octants, 6 of them cut in two by the fourth plane
}
