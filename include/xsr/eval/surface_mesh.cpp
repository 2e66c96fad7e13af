#include "xsr/eval/surface_mesh.h"

#include "xsr/core/error.h"

namespace xsr {

SurfaceMesh to_surface_mesh(const TriangleMesh& m, const std::string& what) {
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> vs;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    vs.push_back(sm.add_vertex(SurfaceKernel::Point_3(m.V(i, 0), m.V(i, 1), m.V(i, 2))));
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k)
      if (m.F(f, k) < 0 || m.F(f, k) >= m.V.rows())
        throw InputError("", what + " face " + std::to_string(f), "vertex index out of range");
    if (sm.add_face(vs[std::size_t(m.F(f, 0))], vs[std::size_t(m.F(f, 1))], vs[std::size_t(m.F(f, 2))]) ==
        SurfaceMesh::null_face())
      throw InputError("", what + " face " + std::to_string(f), "non-manifold or inconsistently oriented face");
  }
  return sm;
}

}  // namespace xsr
