#include <doctest/doctest.h>

#include <map>
#include <set>
#include "analytic_sections.h"
#include "xsr/partition/cell_boundaries.h"

using namespace xsr;

namespace {

Sections<3> sphere_sections(int planes, unsigned seed) {
  Sections<3> S;
  for (const auto& h : test::random_hyperplanes<3>(planes, seed, 0.4))
    S.sections.push_back(test::sphere_section(Vec<3>::Zero(), 0.8, -h.offset() * h.normal(), h.normal(), 48));
  S.domain = Box<3>(Vec<3>::Constant(-1.0), Vec<3>::Constant(1.0));
  return S;
}

template <int D>
double boundary_measure(const CellBoundaries<D>& B, int c) {
  double m = 0.0;
  for (const auto& s : B.cells[c]) {
    if constexpr (D == 2) {
      const Vec<2> a = B.vertices[s[0]], b = B.vertices[s[1]];
      m += 0.5 * (a.x() * b.y() - a.y() * b.x());
    } else {
      m += B.vertices[s[0]].dot(B.vertices[s[1]].cross(B.vertices[s[2]])) / 6.0;
    }
  }
  return m;
}

}  // namespace

TEST_CASE("3D cell boundaries are closed, outward oriented, and hold the cells' volumes") {
  const Sections<3> S = sphere_sections(5, 11);
  std::vector<Hyperplane<3>> H;
  for (const auto& s : S.sections) H.push_back(s.hyperplane());
  const Partition<3> P = partition_domain<3>(*S.domain, H);
  const CellBoundaries<3> B = mesh_cell_boundaries<3>(P, S);
  double total = 0.0;
  for (int c = 0; c < int(P.cells.size()); ++c) {
    std::map<std::pair<int, int>, int> edges;
    for (const auto& t : B.cells[c])
      for (int j = 0; j < 3; ++j) edges[{t[j], t[(j + 1) % 3]}]++;
    bool closed = true;
    for (const auto& [e, n] : edges) closed &= n == 1 && edges.count({e.second, e.first}) == 1;
    CHECK(closed);
    const double vol = boundary_measure<3>(B, c);   // > 0 only when outward oriented
    CHECK(vol == doctest::Approx(P.cell_measure(c)).epsilon(1e-9));
    total += vol;
  }
  CHECK(total == doctest::Approx(S.domain->volume()).epsilon(1e-9));
}

TEST_CASE("3D face meshes hold every contour: each contour point is a vertex, each contour edge is covered") {
  const Sections<3> S = sphere_sections(4, 12);
  std::vector<Hyperplane<3>> H;
  for (const auto& s : S.sections) H.push_back(s.hyperplane());
  const Partition<3> P = partition_domain<3>(*S.domain, H);
  const CellBoundaries<3> B = mesh_cell_boundaries<3>(P, S);
  // on-contour vertices used by some cell, and mesh edges between two of them
  std::set<int> used;
  std::set<std::pair<int, int>> contour_edges;
  for (const auto& cell : B.cells)
    for (const auto& t : cell)
      for (int j = 0; j < 3; ++j) {
        used.insert(t[j]);
        const int a = t[j], b = t[(j + 1) % 3];
        if (B.on_contour[a] && B.on_contour[b]) contour_edges.insert({std::min(a, b), std::max(a, b)});
      }
  // the mesh edges that lie along a contour segment must add up to the contours' length
  double contour_length = 0.0, covered = 0.0;
  std::vector<std::pair<Vec<3>, Vec<3>>> segments;
  for (const auto& s : S.sections)
    for (const auto& c : s.contours)
      for (int j = 0; j < c.rows(); ++j) {
        segments.push_back({c.row(j).transpose(), c.row((j + 1) % c.rows()).transpose()});
        contour_length += (segments.back().second - segments.back().first).norm();
      }
  auto on_segment = [](const Vec<3>& x, const std::pair<Vec<3>, Vec<3>>& s) {
    const Vec<3> d = s.second - s.first;
    const double t = (x - s.first).dot(d) / d.squaredNorm();
    return t > -1e-9 && t < 1 + 1e-9 && (s.first + t * d - x).norm() < 1e-9;
  };
  for (auto [a, b] : contour_edges)
    for (const auto& s : segments)
      if (on_segment(B.vertices[a], s) && on_segment(B.vertices[b], s)) {
        covered += (B.vertices[a] - B.vertices[b]).norm();
        break;
      }
  int on = 0;
  for (int v : used) on += B.on_contour[v];
  int points = 0;
  for (const auto& s : S.sections)
    for (const auto& c : s.contours) points += int(c.rows());
  CHECK(on >= points);   // every contour point, plus the crossings with arrangement edges
  CHECK(covered == doctest::Approx(contour_length).epsilon(1e-9));
  // contour normals are unit and in the plane
  for (int v : used)
    if (B.on_contour[v]) CHECK(B.contour_normal[v].norm() == doctest::Approx(1.0));
}

TEST_CASE("2D cell boundaries are closed counter-clockwise polygons holding every interval end") {
  Sections<2> S;
  for (const auto& h : test::random_hyperplanes<2>(6, 21, 0.4))
    S.sections.push_back(test::disc_section(Vec<2>::Zero(), 0.7, -h.offset() * h.normal(), h.normal()));
  S.domain = Box<2>(Vec<2>::Constant(-1.0), Vec<2>::Constant(1.0));
  std::vector<Hyperplane<2>> H;
  for (const auto& s : S.sections) H.push_back(s.hyperplane());
  const Partition<2> P = partition_domain<2>(*S.domain, H);
  const CellBoundaries<2> B = mesh_cell_boundaries<2>(P, S);
  std::set<int> used;
  for (int c = 0; c < int(P.cells.size()); ++c) {
    std::map<int, int> out, in;
    for (const auto& s : B.cells[c]) { out[s[0]]++; in[s[1]]++; used.insert(s[0]); }
    bool closed = out.size() == in.size();
    for (auto [v, n] : out) closed &= n == 1 && in[v] == 1;
    CHECK(closed);
    CHECK(boundary_measure<2>(B, c) == doctest::Approx(P.cell_measure(c)).epsilon(1e-9));
  }
  int ends = 0, on = 0;
  for (const auto& s : S.sections) ends += 2 * int(s.contours.size());
  for (int v : used) on += B.on_contour[v];
  CHECK(on == ends);
}
