// Connected components of a triangle mesh, for the stages that keep or count them (the
// conforming extraction drops components through no contour; eval counts the ones no plane cuts).
#pragma once
#include <numeric>
#include <vector>
#include "xsr/core/types.h"

namespace xsr {

// Per vertex of m a representative vertex of its component (vertices joined by m's triangles);
// a vertex that no triangle uses is its own. m.F's indices must lie in [0, #V).
inline std::vector<int> vertex_components(const TriangleMesh& m) {
  std::vector<int> parent(static_cast<std::size_t>(m.V.rows()));
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int v) {
    while (parent[std::size_t(v)] != v) v = parent[std::size_t(v)] = parent[std::size_t(parent[std::size_t(v)])];
    return v;
  };
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int c = 1; c < 3; ++c) parent[std::size_t(root(m.F(f, 0)))] = root(m.F(f, c));
  for (std::size_t v = 0; v < parent.size(); ++v) parent[v] = root(int(v));
  return parent;
}

}  // namespace xsr
