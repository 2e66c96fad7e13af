// Topology checks on triangle meshes shared by the end-to-end tests.
#pragma once
#include <map>
#include <set>
#include <string>
#include <vector>
#include "xsr/core/types.h"

namespace xsr::test {

// The mesh of a reconstruction (xsr::Result<3>, or anything with V, F and N) as a TriangleMesh.
template <class R>
TriangleMesh mesh_of(const R& r) {
  TriangleMesh m;
  m.V = r.V;
  m.F = r.F;
  m.N = r.N;
  return m;
}

// How many of the messages contain `word`.
inline int count_containing(const std::vector<std::string>& messages, const std::string& word) {
  int n = 0;
  for (const auto& m : messages) n += m.find(word) != std::string::npos;
  return n;
}

// Closed and consistently oriented: every directed edge appears once and its reverse once.
inline bool closed_oriented_manifold(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> e;
  for (int f = 0; f < m.F.rows(); ++f)
    for (int j = 0; j < 3; ++j) e[{m.F(f, j), m.F(f, (j + 1) % 3)}]++;
  for (const auto& [k, n] : e)
    if (n != 1 || !e.count({k.second, k.first})) return false;
  return m.F.rows() > 0;
}

inline int euler_characteristic(const TriangleMesh& m) {
  std::set<std::pair<int, int>> edges;
  std::set<int> used;
  for (int f = 0; f < m.F.rows(); ++f)
    for (int j = 0; j < 3; ++j) {
      const int a = m.F(f, j), b = m.F(f, (j + 1) % 3);
      edges.insert({std::min(a, b), std::max(a, b)});
      used.insert(a);
    }
  return int(used.size()) - int(edges.size()) + int(m.F.rows());
}

// Volume by the divergence theorem (positive for outward orientation).
inline double mesh_volume(const TriangleMesh& m) {
  double v = 0.0;
  for (int f = 0; f < m.F.rows(); ++f)
    v += Vec<3>(m.V.row(m.F(f, 0))).dot(Vec<3>(m.V.row(m.F(f, 1))).cross(Vec<3>(m.V.row(m.F(f, 2))))) / 6.0;
  return v;
}

// A torus with radii R > r about the z axis, n by m quads split into triangles, outward.
inline TriangleMesh torus_mesh(double R, double r, int n, int m) {
  TriangleMesh t;
  t.V.resize(n * m, 3);
  t.F.resize(2 * n * m, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      t.V.row(i * m + j) << (R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v);
      const int a = i * m + j, b = ((i + 1) % n) * m + j, c = ((i + 1) % n) * m + (j + 1) % m, d = i * m + (j + 1) % m;
      t.F.row(2 * (i * m + j)) << a, b, c;
      t.F.row(2 * (i * m + j) + 1) << a, c, d;
    }
  return t;
}

}  // namespace xsr::test
