#include "xsr/extract/remesh.h"

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <functional>
#include <limits>
#include <numeric>
#include <vector>
#include "xsr/core/vertex_normals.h"
#include "xsr/eval/surface_mesh.h"

namespace xsr {

namespace PMP = CGAL::Polygon_mesh_processing;

namespace {

// Triangles of sm that lie in a plane (their three vertices on one plane), by patch.
template <class PlanesOf, class PatchMap>
std::vector<std::size_t> flat_patches(const SurfaceMesh& sm, const PlanesOf& planes_of, const PatchMap& patch) {
  std::vector<std::size_t> out;
  for (auto f : sm.faces()) {
    std::vector<int> common;
    bool first = true;
    for (auto v : vertices_around_face(sm.halfedge(f), sm)) {
      const std::vector<int>& pv = planes_of(v);
      if (first) common = pv;
      else common.erase(std::remove_if(common.begin(), common.end(), [&](int k) { return std::find(pv.begin(), pv.end(), k) == pv.end(); }),
                        common.end());
      first = false;
    }
    if (!common.empty()) out.push_back(patch[f]);
  }
  return out;
}

}  // namespace

TriangleMesh remesh_holding_contours(const TriangleMesh& m, const Sections<3>& S, double edge_length, double on, RemeshStats* stats) {
  RemeshStats local;
  RemeshStats& st = stats ? *stats : local;
  std::vector<Hyperplane<3>> planes;
  for (const auto& s : S.sections) planes.push_back(s.hyperplane());
  // Patches (the surface between contours) kept as they are: those too low to remesh, and those
  // an earlier round left lying in a plane.
  std::vector<std::size_t> keep;
  SurfaceMesh sm;
  for (int round = 0;; ++round) {
    sm = to_surface_mesh(m, "reconstruction");
    auto vertex_planes = [&](SurfaceMesh::Vertex_index v) {
      const auto& p = sm.point(v);
      const Vec<3> x(p.x(), p.y(), p.z());
      std::vector<int> out;
      for (int k = 0; k < int(planes.size()); ++k)
        if (std::abs(planes[std::size_t(k)].signedDistance(x)) <= on) out.push_back(k);
      return out;
    };
    auto vcm = sm.add_property_map<SurfaceMesh::Vertex_index, bool>("v:fixed", false).first;
    auto ecm = sm.add_property_map<SurfaceMesh::Edge_index, bool>("e:contour", false).first;
    auto patch = sm.add_property_map<SurfaceMesh::Face_index, std::size_t>("f:patch", 0).first;
    std::vector<std::vector<int>> on_planes(sm.number_of_vertices());
    for (auto v : sm.vertices()) on_planes[std::size_t(v)] = vertex_planes(v);
    // The input's contour points and the points on two planes stay; the other vertices on a
    // contour (its crossings with the grid) may slide along it or go.
    std::vector<SurfaceMesh::Vertex_index> on_a_plane;
    for (auto v : sm.vertices()) {
      if (!on_planes[std::size_t(v)].empty()) on_a_plane.push_back(v);
      if (on_planes[std::size_t(v)].size() >= 2) vcm[v] = true;   // where two sections meet
    }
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
    // Patches: faces joined across edges that are no contour edge.
    std::vector<std::size_t> parent(sm.number_of_faces());
    std::iota(parent.begin(), parent.end(), std::size_t(0));
    std::function<std::size_t(std::size_t)> root = [&](std::size_t f) {
      while (parent[f] != f) f = parent[f] = parent[parent[f]];
      return f;
    };
    for (auto e : sm.edges()) {
      if (ecm[e] || sm.is_border(e)) continue;
      const std::size_t a = root(std::size_t(sm.face(sm.halfedge(e)))), b = root(std::size_t(sm.face(sm.opposite(sm.halfedge(e)))));
      parent[std::max(a, b)] = std::min(a, b);
    }
    for (auto f : sm.faces()) patch[f] = root(std::size_t(f));
    if (round == 0) {
      // A patch that rises less than the target length from the planes would collapse into them
      // (its inner vertices merged into its border).
      std::vector<double> rise(sm.number_of_faces(), 0.0), area(sm.number_of_faces(), 0.0);
      double total = 0.0;
      for (auto f : sm.faces()) {
        for (auto v : vertices_around_face(sm.halfedge(f), sm)) {
          const auto& p = sm.point(v);
          double nearest = std::numeric_limits<double>::infinity();
          for (const auto& H : planes) nearest = std::min(nearest, std::abs(H.signedDistance(Vec<3>(p.x(), p.y(), p.z()))));
          rise[patch[f]] = std::max(rise[patch[f]], nearest);
        }
        const double a = PMP::face_area(f, sm);
        area[patch[f]] += a;
        total += a;
      }
      for (std::size_t f = 0; f < rise.size(); ++f) {
        if (root(f) != f) continue;
        ++st.patches;
        if (!planes.empty() && rise[f] < edge_length) {
          keep.push_back(f);
          ++st.low_patches;
          st.low_area += total > 0.0 ? area[f] / total : 0.0;
        }
      }
    }
    std::sort(keep.begin(), keep.end());
    std::vector<SurfaceMesh::Face_index> remeshed;
    for (auto f : sm.faces())
      if (!std::binary_search(keep.begin(), keep.end(), patch[f])) remeshed.push_back(f);
    PMP::isotropic_remeshing(remeshed, edge_length, sm,
                             PMP::parameters::number_of_iterations(3).edge_is_constrained_map(ecm).vertex_is_constrained_map(vcm).face_patch_map(patch));
    // The planes each vertex now lies on (flips move no vertex).
    auto planes_now = sm.add_property_map<SurfaceMesh::Vertex_index, std::vector<int>>("v:planes").first;
    for (auto v : sm.vertices()) planes_now[v] = vertex_planes(v);
    auto planes_of = [&](SurfaceMesh::Vertex_index v) -> const std::vector<int>& { return planes_now[v]; };
    // A collapse onto a contour can leave an edge between two of its points that is no contour
    // edge: it lies in the plane, and so does a triangle beside it. Each such edge is flipped to
    // the edge between the two opposite vertices (off the plane).
    auto share_plane = [&](SurfaceMesh::Vertex_index a, SurfaceMesh::Vertex_index b) {
      for (int k : planes_of(a))
        for (int l : planes_of(b))
          if (k == l) return true;
      return false;
    };
    for (int pass = 0; pass < 4; ++pass) {
      int flipped = 0;
      for (auto e : sm.edges()) {
        if (ecm[e]) continue;
        const auto h = sm.halfedge(e);
        if (!share_plane(sm.source(h), sm.target(h))) continue;
        const auto c = sm.target(sm.next(h)), d = sm.target(sm.next(sm.opposite(h)));
        if (c == d || share_plane(c, d) || CGAL::halfedge(c, d, sm).second) continue;
        CGAL::Euler::flip_edge(h, sm);
        ++flipped;
      }
      if (!flipped) break;
    }
    const std::vector<std::size_t> flat = flat_patches(sm, planes_of, patch);
    st.flat_triangles = int(flat.size());
    if (flat.empty() || round == 3) break;
    keep.insert(keep.end(), flat.begin(), flat.end());   // again, with those patches as they are
  }
  sm.collect_garbage();
  std::vector<Vec<3>> V;
  for (auto v : sm.vertices()) {
    const auto& p = sm.point(v);
    V.push_back(Vec<3>(p.x(), p.y(), p.z()));
  }
  std::vector<std::array<int, 3>> F;
  for (auto face : sm.faces()) {
    std::array<int, 3> t{};
    int c = 0;
    for (auto v : vertices_around_face(sm.halfedge(face), sm)) t[std::size_t(c++)] = int(v);
    F.push_back(t);
  }
  // An edge left between two points of one plane whose two triangles lie on one side of it (no
  // flip could take it away: the other diagonal exists) touches the plane along a chord: it is
  // split, its middle raised off the plane towards those triangles.
  const auto ecm = sm.property_map<SurfaceMesh::Edge_index, bool>("e:contour").first;
  std::map<std::pair<int, int>, std::size_t> face_of;   // directed edge -> its face
  for (std::size_t t = 0; t < F.size(); ++t)
    for (int c = 0; c < 3; ++c) face_of[{F[t][std::size_t(c)], F[t][std::size_t((c + 1) % 3)]}] = t;
  auto third = [&](std::size_t t, int a, int b) {
    for (int v : F[t])
      if (v != a && v != b) return v;
    return a;
  };
  for (auto e : sm.edges()) {
    if (ecm[e]) continue;
    const int a = int(sm.vertex(e, 0)), b = int(sm.vertex(e, 1));
    for (int k = 0; k < int(planes.size()); ++k) {
      const Hyperplane<3>& H = planes[std::size_t(k)];
      if (std::abs(H.signedDistance(V[std::size_t(a)])) > on || std::abs(H.signedDistance(V[std::size_t(b)])) > on) continue;
      const auto fa = face_of.find({a, b}), fb = face_of.find({b, a});
      if (fa == face_of.end() || fb == face_of.end()) continue;
      const int c = third(fa->second, a, b), d = third(fb->second, b, a);
      const double sc = H.signedDistance(V[std::size_t(c)]), sd = H.signedDistance(V[std::size_t(d)]);
      if (!((sc > on && sd > on) || (sc < -on && sd < -on))) {
        ++st.flat_triangles;   // crosses the plane there: not mended
        break;
      }
      const double lift = std::min(0.25 * (V[std::size_t(a)] - V[std::size_t(b)]).norm(), 0.5 * std::min(std::abs(sc), std::abs(sd)));
      const int w = int(V.size());
      V.push_back(0.5 * (V[std::size_t(a)] + V[std::size_t(b)]) + (sc > 0 ? lift : -lift) * H.normal());
      const std::size_t t1 = fa->second, t2 = fb->second;
      F[t1] = {a, w, c};
      F.push_back({w, b, c});
      F[t2] = {b, w, d};
      F.push_back({w, a, d});
      for (std::size_t t : {t1, t2, F.size() - 2, F.size() - 1})
        for (int q = 0; q < 3; ++q) face_of[{F[t][std::size_t(q)], F[t][std::size_t((q + 1) % 3)]}] = t;
      break;
    }
  }
  TriangleMesh r;
  r.V.resize(Eigen::Index(V.size()), 3);
  r.F.resize(Eigen::Index(F.size()), 3);
  for (std::size_t v = 0; v < V.size(); ++v) r.V.row(Eigen::Index(v)) = V[v].transpose();
  for (std::size_t t = 0; t < F.size(); ++t)
    for (int c = 0; c < 3; ++c) r.F(Eigen::Index(t), c) = F[t][std::size_t(c)];
  area_weighted_normals(r);
  return r;
}

}  // namespace xsr
