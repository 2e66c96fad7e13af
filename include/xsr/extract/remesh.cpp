#include "xsr/extract/remesh.h"

#include <CGAL/Polygon_mesh_processing/remesh.h>

#include <cmath>
#include <vector>
#include "xsr/eval/surface_mesh.h"

namespace xsr {

namespace PMP = CGAL::Polygon_mesh_processing;

TriangleMesh remesh_holding_contours(const TriangleMesh& m, const Sections<3>& S, double edge_length, double on) {
  SurfaceMesh sm = to_surface_mesh(m, "reconstruction");
  std::vector<Hyperplane<3>> planes;
  for (const auto& s : S.sections) planes.push_back(s.hyperplane());
  // Per vertex the planes it lies on.
  auto vertex_planes = [&](SurfaceMesh::Vertex_index v) {
    const auto& p = sm.point(v);
    const Vec<3> x(p.x(), p.y(), p.z());
    std::vector<int> out;
    for (int k = 0; k < int(planes.size()); ++k)
      if (std::abs(planes[std::size_t(k)].signedDistance(x)) <= on) out.push_back(k);
    return out;
  };
  auto vcm = sm.add_property_map<SurfaceMesh::Vertex_index, bool>("v:on_plane", false).first;
  auto ecm = sm.add_property_map<SurfaceMesh::Edge_index, bool>("e:on_plane", false).first;
  std::vector<std::vector<int>> on_planes(sm.number_of_vertices());
  for (auto v : sm.vertices()) on_planes[std::size_t(v)] = vertex_planes(v);
  // The input's contour points stay; the other vertices on a contour (its crossings with the
  // grid) may slide along it or go.
  std::vector<SurfaceMesh::Vertex_index> on_a_plane;
  for (auto v : sm.vertices())
    if (!on_planes[std::size_t(v)].empty()) on_a_plane.push_back(v);
  for (const auto& sec : S.sections)
    for (const auto& C : sec.contours)
      for (Eigen::Index i = 0; i < C.rows(); ++i) {
        double best = on;
        SurfaceMesh::Vertex_index pick;
        for (auto v : on_a_plane) {
          const auto& p = sm.point(v);
          const double d = (Vec<3>(p.x(), p.y(), p.z()) - C.row(i).transpose()).norm();
          if (d <= best) {
            best = d;
            pick = v;
          }
        }
        if (pick != SurfaceMesh::Vertex_index()) vcm[pick] = true;
      }
  for (auto e : sm.edges()) {
    const auto a = sm.vertex(e, 0), b = sm.vertex(e, 1);
    for (int k : on_planes[std::size_t(a)])
      for (int l : on_planes[std::size_t(b)]) ecm[e] = ecm[e] || k == l;
  }
  PMP::isotropic_remeshing(faces(sm), edge_length, sm,
                           PMP::parameters::number_of_iterations(3).edge_is_constrained_map(ecm).vertex_is_constrained_map(vcm));
  // A collapse onto a contour can leave an edge between two of its points that is no contour
  // edge: it lies in the plane, and so does a triangle beside it. Each such edge is flipped to
  // the edge between the two opposite vertices (off the plane).
  auto planes_of = [&](SurfaceMesh::Vertex_index v) { return vertex_planes(v); };
  auto share_plane = [&](SurfaceMesh::Vertex_index a, SurfaceMesh::Vertex_index b) {
    const std::vector<int> pa = planes_of(a), pb = planes_of(b);
    for (int k : pa)
      for (int l : pb)
        if (k == l) return true;
    return false;
  };
  for (int round = 0; round < 4; ++round) {
    int flipped = 0;
    for (auto e : sm.edges()) {
      if (ecm[e]) continue;
      const auto h = sm.halfedge(e);
      const auto a = sm.source(h), b = sm.target(h);
      if (!share_plane(a, b)) continue;
      const auto c = sm.target(sm.next(h)), d = sm.target(sm.next(sm.opposite(h)));
      if (c == d || share_plane(c, d) || CGAL::halfedge(c, d, sm).second) continue;
      CGAL::Euler::flip_edge(h, sm);
      ++flipped;
    }
    if (!flipped) break;
  }
  sm.collect_garbage();
  TriangleMesh r;
  r.V.resize(Eigen::Index(sm.number_of_vertices()), 3);
  r.N = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>::Zero(r.V.rows(), 3);
  r.F.resize(Eigen::Index(sm.number_of_faces()), 3);
  for (auto v : sm.vertices()) {
    const auto& p = sm.point(v);
    r.V.row(Eigen::Index(v)) << p.x(), p.y(), p.z();
  }
  Eigen::Index f = 0;
  for (auto face : sm.faces()) {
    int c = 0;
    for (auto v : vertices_around_face(sm.halfedge(face), sm)) r.F(f, c++) = int(v);
    const Vec<3> a = r.V.row(r.F(f, 0)), b = r.V.row(r.F(f, 1)), d = r.V.row(r.F(f, 2));
    const Vec<3> area = (b - a).cross(d - a);
    for (int k = 0; k < 3; ++k) r.N.row(r.F(f, k)) += area.transpose();
    ++f;
  }
  for (Eigen::Index v = 0; v < r.N.rows(); ++v)
    if (r.N.row(v).norm() > 0) r.N.row(v).normalize();
  return r;
}

}  // namespace xsr
