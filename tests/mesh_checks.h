// Topology checks on triangle meshes shared by the end-to-end tests.
#pragma once
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>
#include "xsr/core/types.h"
#include "xsr/sections/sections.h"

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

// How the mesh meets the planes of S, within eps: edges from one side of a plane to the other,
// vertices on a plane but off its contours, triangles lying in a plane, contour points that are
// no vertex, and contour segments that no chain of output edges covers.
struct PlaneContact {
  int crossing_edges = 0, off_contour = 0, flat_triangles = 0, missing_points = 0, uncovered_segments = 0;
};

inline PlaneContact plane_contact(const TriangleMesh& m, const Sections<3>& S, double eps) {
  PlaneContact c;
  std::set<std::pair<int, int>> edges;
  for (int f = 0; f < m.F.rows(); ++f)
    for (int j = 0; j < 3; ++j) edges.insert(std::minmax(m.F(f, j), m.F(f, (j + 1) % 3)));
  std::map<int, std::vector<int>> neighbours;
  for (const auto& [a, b] : edges) {
    neighbours[a].push_back(b);
    neighbours[b].push_back(a);
  }
  for (const auto& sec : S.sections) {
    const Hyperplane<3> H = sec.hyperplane();
    std::vector<double> s(std::size_t(m.V.rows()));
    for (int v = 0; v < m.V.rows(); ++v) s[std::size_t(v)] = H.signedDistance(m.V.row(v).transpose());
    for (const auto& [a, b] : edges)
      c.crossing_edges += (s[std::size_t(a)] > eps && s[std::size_t(b)] < -eps) || (s[std::size_t(a)] < -eps && s[std::size_t(b)] > eps);
    for (int f = 0; f < m.F.rows(); ++f) {
      bool flat = true;
      for (int j = 0; j < 3; ++j) flat = flat && std::abs(s[std::size_t(m.F(f, j))]) <= eps;
      c.flat_triangles += flat;
    }
    auto to_segment = [](const Vec<3>& x, const Vec<3>& a, const Vec<3>& b, double* t = nullptr) {
      const Vec<3> e = b - a;
      const double u = std::clamp((x - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
      if (t) *t = u;
      return (a + u * e - x).norm();
    };
    std::vector<int> on;
    for (int v = 0; v < m.V.rows(); ++v)
      if (std::abs(s[std::size_t(v)]) <= eps) on.push_back(v);
    for (int v : on) {
      double best = 1e300;
      for (const auto& C : sec.contours)
        for (int i = 0; i < C.rows(); ++i)
          best = std::min(best, to_segment(m.V.row(v).transpose(), C.row(i).transpose(), C.row((i + 1) % C.rows()).transpose()));
      c.off_contour += best > eps;
    }
    for (const auto& C : sec.contours)
      for (int i = 0; i < C.rows(); ++i) {
        const Vec<3> a = C.row(i).transpose(), b = C.row((i + 1) % C.rows()).transpose();
        std::vector<std::pair<double, int>> along;
        bool found_a = false;
        for (int v : on) {
          double t;
          if (to_segment(m.V.row(v).transpose(), a, b, &t) <= eps) along.push_back({t, v});
          found_a = found_a || (m.V.row(v).transpose() - a).norm() <= eps;
        }
        c.missing_points += !found_a;
        // Covered: the vertices at a and at b are joined by output edges between vertices on the
        // segment (nearly coincident vertices may come in any order along it).
        std::sort(along.begin(), along.end());
        bool covered = along.size() >= 2;
        if (covered) {
          std::set<int> on_segment, reached{along.front().second};
          for (const auto& [t, v] : along) on_segment.insert(v);
          std::vector<int> todo{along.front().second};
          while (!todo.empty()) {
            const int v = todo.back();
            todo.pop_back();
            for (int w : neighbours[v])
              if (on_segment.count(w) && reached.insert(w).second) todo.push_back(w);
          }
          covered = false;
          for (const auto& [t, v] : along) covered = covered || (t >= along.back().first - 1e-6 && reached.count(v));
        }
        c.uncovered_segments += !covered;

      }
  }
  return c;
}

}  // namespace xsr::test
