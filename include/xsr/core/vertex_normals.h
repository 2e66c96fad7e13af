// Vertex normals of a triangle mesh from its triangles, for the extractions whose vertices have
// no field gradient (marching simplices, the conforming extraction's own vertices, remeshing).
#pragma once
#include "xsr/core/types.h"

namespace xsr {

// Sets the rows first .. #V - 1 of m.N (resized to #V by 3 if needed) to the unit mean of the
// normals of the triangles around each vertex, weighted by their areas (0 for a vertex that no
// triangle uses). Rows before `first` are left as they are.
inline void area_weighted_normals(TriangleMesh& m, Eigen::Index first = 0) {
  if (m.N.rows() != m.V.rows()) m.N.conservativeResize(m.V.rows(), 3);
  m.N.bottomRows(m.V.rows() - first).setZero();
  for (Eigen::Index t = 0; t < m.F.rows(); ++t) {
    const Vec<3> a = m.V.row(m.F(t, 0)).transpose(), b = m.V.row(m.F(t, 1)).transpose(), c = m.V.row(m.F(t, 2)).transpose();
    const Vec<3> n = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k)
      if (m.F(t, k) >= first) m.N.row(m.F(t, k)) += n.transpose();
  }
  for (Eigen::Index i = first; i < m.N.rows(); ++i)
    if (m.N.row(i).norm() > 0) m.N.row(i).normalize();
}

}  // namespace xsr
