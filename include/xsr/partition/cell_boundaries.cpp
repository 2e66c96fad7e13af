#include "xsr/partition/cell_boundaries.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "xsr/core/error.h"
#include "xsr/core/planar.h"
#include "xsr/partition/face_mesh_builder.h"

namespace xsr {
namespace {

struct VertexInfo { int id = -1; };
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag>;

using Vec2 = Vec<2>;
using detail::Builder;
using detail::contour_normals;
using detail::contour_frame_boxes;
using detail::cross2;
using detail::PlaneFrame;

template <int D>
double median_segment(const Sections<D>& s) {
  std::vector<double> L;
  if constexpr (D == 3)
    for (const auto& sec : s.sections)
      for (const auto& c : sec.contours)
        for (int j = 0; j < c.rows(); ++j) L.push_back((c.row((j + 1) % c.rows()) - c.row(j)).norm());
  if (L.empty()) return 0.0;
  std::nth_element(L.begin(), L.begin() + L.size() / 2, L.end());
  return L[L.size() / 2];
}

struct UniqueFace {
  int plane = -1;
  std::vector<int> cycle;   // as in the owner cell
  int owner = -1;
  std::vector<std::pair<int, int>> constraints;   // contour pieces on this face
  std::vector<std::array<int, 3>> triangles;      // outward for the owner
  std::vector<ContourCorner<3>> corners;          // simplex: index in triangles
};

// The corners of a face's triangles at the vertices of its contour pieces (ContourCorner).
// boundary: the face's side vertices in order around it; F: the face's frame.
std::vector<ContourCorner<3>> face_contour_corners(const UniqueFace& f, const std::vector<int>& boundary,
                                                    const std::vector<Vec<3>>& X, const PlaneFrame& F) {
  std::unordered_map<int, std::vector<int>> contour_ends, side_ends;
  auto add = [](std::vector<int>& list, int b) {
    if (std::find(list.begin(), list.end(), b) == list.end()) list.push_back(b);
  };
  for (const auto& [a, b] : f.constraints) { add(contour_ends[a], b); add(contour_ends[b], a); }
  if (contour_ends.empty()) return {};
  for (std::size_t q = 0; q < boundary.size(); ++q) {
    const int a = boundary[q], b = boundary[(q + 1) % boundary.size()];
    if (contour_ends.count(a)) add(side_ends[a], b);
    if (contour_ends.count(b)) add(side_ends[b], a);
  }
  constexpr double pi = 3.14159265358979323846, two_pi = 2.0 * pi;
  auto angle = [&](int a, int b) {
    const Vec2 d = F(X[std::size_t(b)]) - F(X[std::size_t(a)]);
    return std::atan2(d.y(), d.x());
  };
  auto ccw = [&](double from, double to) {   // the counter-clockwise turn from one angle to another
    const double t = std::fmod(to - from, two_pi);
    return t < 0.0 ? t + two_pi : t;
  };
  struct Bound { int id; double theta; bool contour; };
  std::unordered_map<int, std::vector<Bound>> bounds_of;
  std::vector<ContourCorner<3>> out;
  for (std::size_t i = 0; i < f.triangles.size(); ++i)
    for (int j = 0; j < 3; ++j) {
      const int a = f.triangles[i][std::size_t(j)];
      const auto ce = contour_ends.find(a);
      if (ce == contour_ends.end()) continue;
      std::vector<Bound>& bounds = bounds_of[a];
      if (bounds.empty()) {
        for (int b : ce->second) bounds.push_back({b, angle(a, b), true});
        for (int b : side_ends[a])
          if (std::find(ce->second.begin(), ce->second.end(), b) == ce->second.end()) bounds.push_back({b, angle(a, b), false});
      }
      // The corner spans the counter-clockwise arc from lo to hi (less than a half turn).
      int lo = f.triangles[i][std::size_t((j + 1) % 3)], hi = f.triangles[i][std::size_t((j + 2) % 3)];
      double tlo = angle(a, lo), thi = angle(a, hi);
      if (ccw(tlo, thi) > pi) { std::swap(lo, hi); std::swap(tlo, thi); }
      // Its sector: from the last bound at or before lo to the first at or after hi.
      const Bound *A = nullptr, *B = nullptr;
      double best_a = two_pi, best_b = two_pi;
      for (const Bound& b : bounds) {
        const double back = b.id == lo ? 0.0 : ccw(b.theta, tlo), ahead = b.id == hi ? 0.0 : ccw(thi, b.theta);
        if (back < best_a) { best_a = back; A = &b; }
        if (ahead < best_b) { best_b = ahead; B = &b; }
      }
      if (!A || !B || !(A->contour || B->contour)) continue;
      const double span = A == B ? two_pi : ccw(A->theta, B->theta);
      if (!(span > 0.0)) continue;   // two bounds in one direction: rounding; leave the corner
      const double u_lo = lo == A->id ? 0.0 : ccw(A->theta, tlo) / span;
      const double u_hi = hi == B->id ? 1.0 : ccw(A->theta, thi) / span;
      // The dual basis of the two edge directions: r_lo . d_lo = 1, r_lo . d_hi = 0, and so on.
      const Vec2 d_lo = (F(X[std::size_t(lo)]) - F(X[std::size_t(a)])).normalized();
      const Vec2 d_hi = (F(X[std::size_t(hi)]) - F(X[std::size_t(a)])).normalized();
      const double det = cross2(d_lo, d_hi);
      if (!(std::abs(det) > 1e-12)) continue;
      const Vec2 r_lo = Vec2(d_hi.y(), -d_hi.x()) / det, r_hi = Vec2(-d_lo.y(), d_lo.x()) / det;
      auto in_space = [&](const Vec2& p) { return Vec<3>(p.x() * F.u + p.y() * F.v); };
      ContourCorner<3> c;
      c.simplex = int(i);
      c.corner = j;
      // The correction along d is delta(u) . d, delta running from (e_A . g) e_A at A to
      // (e_B . g) e_B at B (0 at a face side) linearly in the angle u: a vector that turns
      // slowly, so a wide triangle's gradient stays near g - delta.
      const Bound* ends[2] = {A, B};
      const double w_lo[2] = {1.0 - u_lo, u_lo}, w_hi[2] = {1.0 - u_hi, u_hi};
      Vec2 shifts[2];
      for (int k = 0; k < 2; ++k) {
        const Vec2 e = (F(X[std::size_t(ends[k]->id)]) - F(X[std::size_t(a)])).normalized();
        shifts[k] = w_lo[k] * e.dot(d_lo) * r_lo + w_hi[k] * e.dot(d_hi) * r_hi;
      }
      for (int k = 0; k < 2; ++k) {
        if (!ends[k]->contour) continue;
        c.ends[std::size_t(k)] = ends[k]->id;
        c.edge[std::size_t(k)] = (X[std::size_t(ends[k]->id)] - X[std::size_t(a)]).normalized();
        c.shift[std::size_t(k)] = in_space(shifts[k]);
      }
      out.push_back(c);
    }
  return out;
}

void mesh_faces_3(Builder<3>& bld) {
  const auto& P = bld.P;
  auto& B = bld.B;
  // unique faces
  std::map<std::vector<int>, int> face_index;
  std::vector<UniqueFace> faces;
  std::vector<std::vector<std::pair<int, bool>>> cell_faces(P.cells.size());
  for (int c = 0; c < int(P.cells.size()); ++c)
    for (const auto& f : P.cells[c].faces) {
      std::vector<int> key = f.vertices;
      std::sort(key.begin(), key.end());
      auto it = face_index.find(key);
      if (it == face_index.end()) {
        it = face_index.emplace(key, int(faces.size())).first;
        UniqueFace u;
        u.plane = f.plane;
        u.cycle = f.vertices;
        u.owner = c;
        faces.push_back(u);
      }
      cell_faces[c].push_back({it->second, faces[it->second].owner != c});
    }
  for (const auto& f : faces)
    for (std::size_t i = 0; i < f.cycle.size(); ++i) bld.build_chain(f.cycle[i], f.cycle[(i + 1) % f.cycle.size()]);

  // faces of each cutting plane, in that plane's frame
  std::vector<std::vector<int>> faces_of_plane(P.hyperplanes.size());
  for (int i = 0; i < int(faces.size()); ++i) faces_of_plane[faces[i].plane].push_back(i);

  // contour pieces between consecutive crossings, each assigned to the face holding its midpoint
  for (int s = 0; s < int(bld.S.sections.size()); ++s) {
    const int plane = P.first_cut + s;
    const PlaneFrame F = bld.frame_of(plane);
    const auto& sec = bld.S.sections[s];
    // The plane's faces in its frame. A cycle is counter-clockwise around the outward normal;
    // in this plane's frame it runs either way: the signed area orients the inside test.
    const std::vector<int>& plane_faces = faces_of_plane[plane];
    std::vector<Points<2>> face_ring(plane_faces.size());
    std::vector<double> orient(plane_faces.size());
    std::vector<Eigen::AlignedBox<double, 2>> face_box(plane_faces.size());
    for (std::size_t i = 0; i < plane_faces.size(); ++i) {
      const auto& cyc = faces[plane_faces[i]].cycle;
      face_ring[i].resize(Eigen::Index(cyc.size()), 2);
      for (std::size_t q = 0; q < cyc.size(); ++q) {
        face_ring[i].row(Eigen::Index(q)) = F(P.vertices[cyc[q]]).transpose();
        face_box[i].extend(face_ring[i].row(Eigen::Index(q)).transpose());
      }
      orient[i] = signed_area(face_ring[i]) > 0 ? 1.0 : -1.0;
    }
    // The face that holds a point is the one it lies deepest in (depth >= 0, every other < 0),
    // and that face's box holds it; only where rounding put it outside every face are all read.
    const double margin = 1e-9 * P.domain.diagonal().norm() + bld.snap;
    auto depth_in = [&](std::size_t f, const Vec2& m) {
      const Points<2>& ring = face_ring[f];
      const Eigen::Index r = ring.rows();
      double depth = std::numeric_limits<double>::infinity();
      for (Eigen::Index q = 0; q < r; ++q) {
        const Vec2 p0 = ring.row(q).transpose(), p1 = ring.row((q + 1) % r).transpose();
        depth = std::min(depth, orient[f] * cross2(p1 - p0, m - p0) / (p1 - p0).norm());
      }
      return depth;
    };
    for (int c = 0; c < int(sec.contours.size()); ++c) {
      const int n = int(sec.contours[c].rows());
      for (int k = 0; k < n; ++k) {
        std::vector<std::pair<double, int>> pts = {{0.0, bld.contour_vertex(s, c, k)}, {1.0, bld.contour_vertex(s, c, k + 1)}};
        auto it = bld.crossings.find({s, c, k});
        if (it != bld.crossings.end()) pts.insert(pts.end(), it->second.begin(), it->second.end());
        std::sort(pts.begin(), pts.end());
        for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
          const int a = pts[i].second, b = pts[i + 1].second;
          if (a == b) continue;
          const Vec2 m = F(0.5 * (B.vertices[a] + B.vertices[b]));
          int best = -1;
          double best_depth = -std::numeric_limits<double>::infinity();
          for (int pass = 0; pass < 2 && best_depth < 0; ++pass)
            for (std::size_t f = 0; f < plane_faces.size(); ++f) {
              if (pass == 0 && face_box[f].exteriorDistance(m) > margin) continue;
              const double depth = depth_in(f, m);
              if (depth > best_depth) { best_depth = depth; best = plane_faces[f]; }
            }
          if (best >= 0) faces[best].constraints.push_back({a, b});
        }
      }
    }
  }

  // one constrained Delaunay triangulation per face
  for (auto& f : faces) {
    PlaneFrame F;
    F.n = Vec<3>::Zero();   // outward normal from the owner's cycle (Newell)
    for (std::size_t q = 0; q < f.cycle.size(); ++q)
      F.n += P.vertices[f.cycle[q]].cross(P.vertices[f.cycle[(q + 1) % f.cycle.size()]]);
    F.n.normalize();
    F.o = P.vertices[f.cycle[0]];
    plane_frame(F.n, F.u, F.v);

    CDT cdt;
    std::unordered_map<int, CDT::Vertex_handle> handle;
    auto insert = [&](int id) {
      auto it = handle.find(id);
      if (it != handle.end()) return it->second;
      const Vec2 p = F(B.vertices[id]);
      CDT::Vertex_handle vh = cdt.insert(K::Point_2(p.x(), p.y()));
      if (vh->info().id != -1 && vh->info().id != id)
        throw std::runtime_error("face mesh: vertices " + std::to_string(id) + " and " +
                                 std::to_string(vh->info().id) + " coincide");
      vh->info().id = id;
      handle[id] = vh;
      return vh;
    };
    std::vector<int> boundary;
    for (std::size_t q = 0; q < f.cycle.size(); ++q) {
      std::vector<int> c = bld.chain(f.cycle[q], f.cycle[(q + 1) % f.cycle.size()]);
      boundary.insert(boundary.end(), c.begin(), c.end() - 1);
    }
    try {
      for (std::size_t q = 0; q < boundary.size(); ++q)
        cdt.insert_constraint(insert(boundary[q]), insert(boundary[(q + 1) % boundary.size()]));
      for (auto& e : f.constraints) cdt.insert_constraint(insert(e.first), insert(e.second));
    } catch (const CDT::Intersection_of_constraints_exception&) {
      // Two constraint edges cross between their vertices: the contours, split where other
      // sections cross them, do not fit on this face as disjoint segments.
      const int s = f.plane - P.first_cut;
      throw InputError("", s >= 0 ? "section " + std::to_string(s) : "sections",
                       "on this plane the contours and the points where other sections cross them make edges "
                       "that cross each other, which no face mesh can hold (a section touching another one's "
                       "contour at a vertex, or contours that touch?); move the sections or repair the contours");
    }

    // interior lattice points, kept clear of every constraint
    std::vector<std::pair<Vec2, Vec2>> segs;
    for (std::size_t q = 0; q < f.cycle.size(); ++q)
      segs.push_back({F(P.vertices[f.cycle[q]]), F(P.vertices[f.cycle[(q + 1) % f.cycle.size()]])});
    const std::size_t boundary_segs = segs.size();
    for (auto& e : f.constraints) segs.push_back({F(B.vertices[e.first]), F(B.vertices[e.second])});
    Eigen::AlignedBox<double, 2> box;
    for (int v : f.cycle) box.extend(F(P.vertices[v]));
    const double h = bld.h, clear = 0.5 * h;
    // A triangular lattice (equilateral triangles) whose first row and columns lie 0.43 h, 0.25 h
    // and 0.75 h from the box's sides, never at the clearance: a face side along the box would
    // otherwise keep or drop a whole column by the rounding of its distance, which follows the
    // order in which the cuts made the face.
    const double row = h * std::sqrt(0.75);
    int r = 0;
    for (double y = box.min().y() + 0.5 * row; y < box.max().y(); y += row, ++r)
      for (double x = box.min().x() + (r % 2 ? 0.75 : 0.25) * h; x < box.max().x(); x += h) {
        const Vec2 p(x, y);
        bool ok = true;
        for (std::size_t q = 0; q < segs.size() && ok; ++q) {
          const Vec2 a = segs[q].first, d = segs[q].second - a;
          if (q < boundary_segs && cross2(d, p - a) / d.norm() < clear) ok = false;   // inside, with margin
          const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
          if ((a + t * d - p).norm() < clear) ok = false;
        }
        if (!ok) continue;
        const int id = bld.add_vertex(F.o + p.x() * F.u + p.y() * F.v, {f.plane});
        insert(id);
      }
    // Rounding can leave split points a hair inside the face's straight sides; the slivers the
    // triangulation then adds outside the boundary constraints are found by a flood fill from
    // the infinite face that stops at constrained edges.
    std::set<CDT::Face_handle> outside = {cdt.infinite_face()};
    std::vector<CDT::Face_handle> stack = {cdt.infinite_face()};
    while (!stack.empty()) {
      CDT::Face_handle fh = stack.back();
      stack.pop_back();
      for (int i = 0; i < 3; ++i) {
        CDT::Face_handle nb = fh->neighbor(i);
        if (!cdt.is_constrained(CDT::Edge(fh, i)) && outside.insert(nb).second) stack.push_back(nb);
      }
    }
    for (auto fh : cdt.finite_face_handles()) {
      if (outside.count(fh)) continue;
      std::array<int, 3> t;
      for (int j = 0; j < 3; ++j) {
        t[j] = fh->vertex(j)->info().id;
        if (t[j] < 0) throw std::runtime_error("face mesh: contours cross on a face (a vertex was invented)");
      }
      f.triangles.push_back(t);
    }
    f.corners = face_contour_corners(f, boundary, B.vertices, F);
  }

  B.cells.assign(P.cells.size(), {});
  B.contour_corners.assign(P.cells.size(), {});
  for (int c = 0; c < int(P.cells.size()); ++c)
    for (auto [fi, flip] : cell_faces[c]) {
      const int first = int(B.cells[c].size());
      for (auto t : faces[fi].triangles) {
        if (flip) std::swap(t[1], t[2]);
        B.cells[c].push_back(t);
      }
      for (ContourCorner<3> k : faces[fi].corners) {
        k.simplex += first;
        if (flip && k.corner > 0) k.corner = 3 - k.corner;
        B.contour_corners[c].push_back(k);
      }
    }
}

void mesh_faces_2(Builder<2>& bld) {
  const auto& P = bld.P;
  bld.B.cells.assign(P.cells.size(), {});
  for (int c = 0; c < int(P.cells.size()); ++c)
    for (const auto& f : P.cells[c].faces) {
      bld.build_chain(f.vertices[0], f.vertices[1]);
      const std::vector<int> ch = bld.chain(f.vertices[0], f.vertices[1]);
      for (std::size_t i = 0; i + 1 < ch.size(); ++i) bld.B.cells[c].push_back({ch[i], ch[i + 1]});
    }
}

}  // namespace

template <int D>
double default_face_spacing(const Sections<D>& sections, const Box<D>& domain) {
  const double diag = domain.diagonal().norm();
  if constexpr (D == 2) return diag / 200.0;
  const double m = median_segment(sections);
  if (m <= 0.0) return diag / 30.0;
  return std::clamp(4.0 * m, diag / 60.0, diag / 15.0);
}

template <int D>
CellBoundaries<D> mesh_cell_boundaries(const Partition<D>& P, const Sections<D>& S, const Options& options,
                                       const WarningCallback& warn) {
  CellBoundaries<D> B;
  B.vertices = P.vertices;
  B.planes = P.vertex_planes;
  B.on_contour.assign(P.vertices.size(), 0);
  B.contour_normal.assign(P.vertices.size(), Vec<D>::Zero());
  Builder<D> bld{P, S, B};
  bld.h = options.spacing > 0 ? options.spacing : default_face_spacing(S, P.domain);
  bld.snap = options.snap * P.domain.diagonal().norm();
  B.spacing = bld.h;
  int offset = 0;
  for (const auto& sec : S.sections) { bld.section_offset.push_back(offset); offset += int(sec.contours.size()); }
  if constexpr (D == 3) {
    contour_normals(bld);
    contour_frame_boxes(bld);
    bld.max_gap = 0.1 * P.domain.diagonal().norm();
    mesh_faces_3(bld);
    if (bld.disagree_places) {
      std::ostringstream m;
      m << "contours of two sections cross their common line at different points in " << bld.disagree_places
        << " places, largest gap " << bld.disagree_gap << " (sections " << bld.disagree_sections.first << " and "
        << bld.disagree_sections.second << "): the sections disagree there, each keeps its own crossing";
      warn(m.str());
    }
  } else {
    mesh_faces_2(bld);
  }
  return B;
}

template CellBoundaries<2> mesh_cell_boundaries<2>(const Partition<2>&, const Sections<2>&, const Options&, const WarningCallback&);
template CellBoundaries<3> mesh_cell_boundaries<3>(const Partition<3>&, const Sections<3>&, const Options&, const WarningCallback&);
template double default_face_spacing<2>(const Sections<2>&, const Box<2>&);
template double default_face_spacing<3>(const Sections<3>&, const Box<3>&);

}  // namespace xsr
