// Small closed boundaries for the interpolation tests.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>
#include "xsr/interpolate/mean_value_coordinates.h"

namespace xsr::test {

// A convex polygon: n points on an ellipse, counter-clockwise.
inline void convex_polygon(int n, BoundaryVertices<2>& V, BoundarySimplices<2>& F) {
  V.resize(n, 2);
  F.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n + 0.1 * std::sin(3.0 * i);
    V.row(i) << 1.3 * std::cos(t), 0.8 * std::sin(t);
    F.row(i) << i, (i + 1) % n;
  }
}

// The unit cube [0,1]^3 with each side split into two triangles, outward oriented.
inline void cube(BoundaryVertices<3>& V, BoundarySimplices<3>& F) {
  V.resize(8, 3);
  for (int m = 0; m < 8; ++m) V.row(m) << (m & 1), (m >> 1) & 1, (m >> 2) & 1;
  F.resize(12, 3);
  F << 0, 2, 1, 1, 2, 3,   // z = 0
      4, 5, 6, 5, 7, 6,    // z = 1
      0, 1, 4, 1, 5, 4,    // y = 0
      2, 6, 3, 3, 6, 7,    // y = 1
      0, 4, 2, 2, 4, 6,    // x = 0
      1, 3, 5, 3, 7, 5;    // x = 1
}

// A unit icosphere scaled by r: `levels` midpoint subdivisions of an icosahedron, outward CCW.
inline TriangleMesh icosphere(int levels, double r = 1.0) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                       {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                       {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (auto& p : v) p.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto m = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = int(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (auto& q : f) {
      const int a = m(q[0], q[1]), b = m(q[1], q[2]), c = m(q[2], q[0]);
      g.push_back({q[0], a, c});
      g.push_back({q[1], b, a});
      g.push_back({q[2], c, b});
      g.push_back({a, b, c});
    }
    f.swap(g);
  }
  TriangleMesh mesh;
  mesh.V.resize(Eigen::Index(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) mesh.V.row(Eigen::Index(i)) = r * v[i].transpose();
  mesh.F.resize(Eigen::Index(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i) mesh.F.row(Eigen::Index(i)) << f[i][0], f[i][1], f[i][2];
  return mesh;
}

// Largest distance between the ends of an edge of m: bounds how far a mesh inscribed in a
// sphere strays from it.
inline double max_edge(const TriangleMesh& m) {
  double e = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) e = std::max(e, (m.V.row(m.F(f, k)) - m.V.row(m.F(f, (k + 1) % 3))).norm());
  return e;
}

}  // namespace xsr::test
