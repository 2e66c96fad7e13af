#include "xsr/partition/cell_boundaries.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "xsr/core/error.h"
#include "xsr/core/planar.h"

namespace xsr {
namespace {

struct VertexInfo { int id = -1; };
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag>;

using Vec2 = Vec<2>;
double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | std::uint64_t(b);
}

// 2D coordinates of a point in the frame of a plane (D = 3) or its parameter on a line (D = 2).
struct PlaneFrame {
  Vec<3> o, u, v, n;
  Vec2 operator()(const Vec<3>& x) const { return Vec2((x - o).dot(u), (x - o).dot(v)); }
};

template <int D>
struct Builder {
  const Partition<D>& P;
  const Sections<D>& S;
  CellBoundaries<D>& B;
  double h = 0.0, snap = 0.0;
  std::map<std::array<int, 3>, int> contour_vertex_id;     // (section, contour, vertex) -> id
  // (section, contour, segment) -> crossings (parameter along the segment, vertex id)
  std::map<std::array<int, 3>, std::vector<std::pair<double, int>>> crossings;
  std::unordered_map<std::uint64_t, std::vector<int>> chains;  // edge (a < b) -> ids from a to b
  std::vector<std::vector<Vec<3>>> contour_edge_normals;        // 3D: per section*contour, per edge

  int add_vertex(const Vec<D>& x, std::vector<int> planes) {
    B.vertices.push_back(x);
    B.planes.push_back(std::move(planes));
    B.on_contour.push_back(0);
    B.contour_normal.push_back(Vec<D>::Zero());
    return int(B.vertices.size()) - 1;
  }
  void mark_contour(int id, const Vec<D>& normal) {
    if (B.on_contour[id] && B.contour_normal[id].squaredNorm() > 0) {
      const Vec<D> m = B.contour_normal[id] + normal;   // several contours through one point
      B.contour_normal[id] = m.norm() > 1e-12 ? Vec<D>(m.normalized()) : Vec<D>::Zero();
    } else {
      B.contour_normal[id] = normal;
    }
    B.on_contour[id] = 1;
  }

  Vec<D> contour_point(int s, int c, int j) const {
    const auto& C = S.sections[s].contours[c];
    const int n = int(C.rows());
    return C.row(((j % n) + n) % n).transpose();
  }

  // Inward in-plane normal at a contour vertex.
  Vec<D> vertex_normal(int s, int c, int j) const {
    if constexpr (D == 2) {
      const Vec<2> d = contour_point(s, c, 1 - j) - contour_point(s, c, j);
      return d.normalized();
    } else {
      const auto& N = contour_edge_normals[flat(s, c)];
      const int n = int(N.size());
      const Vec<3> m = N[(j - 1 + n) % n] + N[j % n];
      return m.norm() > 1e-12 ? Vec<3>(m.normalized()) : N[j % n];
    }
  }
  std::vector<int> section_offset;
  int flat(int s, int c) const { return section_offset[s] + c; }

  int contour_vertex(int s, int c, int j) {
    if constexpr (D == 3) j %= int(S.sections[s].contours[c].rows());
    auto it = contour_vertex_id.find({s, c, j});
    if (it != contour_vertex_id.end()) return it->second;
    const int id = add_vertex(contour_point(s, c, j), {P.first_cut + s});
    mark_contour(id, vertex_normal(s, c, j));
    contour_vertex_id[{s, c, j}] = id;
    return id;
  }
  // The contour vertex coincides with an existing vertex (snapped).
  void alias_contour_vertex(int s, int c, int j, int id) {
    if constexpr (D == 3) j %= int(S.sections[s].contours[c].rows());
    if (contour_vertex_id.count({s, c, j})) return;
    contour_vertex_id[{s, c, j}] = id;
    mark_contour(id, vertex_normal(s, c, j));
  }

  PlaneFrame frame_of(int plane) const {
    PlaneFrame f;
    if constexpr (D == 3) {
      f.n = P.hyperplanes[plane].normal();
      f.o = -P.hyperplanes[plane].offset() * f.n;
      plane_frame(f.n, f.u, f.v);
    }
    return f;
  }

  // Where the contours of two planes through an arrangement edge cross it at points farther
  // apart than `snap` and than polygons of one smooth shape would (scanned or traced data rarely
  // agree exactly), each plane keeps its own
  // crossing; the places and the largest gap are counted here and reported once. Each crossing
  // is paired with every other section's nearest crossing on the same edge; gaps beyond
  // `max_gap` are not one place seen twice but different parts of the shape.
  int disagree_places = 0;
  double disagree_gap = 0.0, max_gap = 0.0;
  std::pair<int, int> disagree_sections{-1, -1};
  template <class Hit>
  double segment_length(const Hit& h) const {
    return (contour_point(h.s, h.c, h.k + 1) - contour_point(h.s, h.c, h.k)).norm();
  }
  template <class Hit>
  void report_disagreements(const std::vector<Hit>& hits, double len) {
    std::set<std::pair<std::size_t, std::size_t>> pairs;
    for (std::size_t i = 0; i < hits.size(); ++i) {
      std::map<int, std::size_t> nearest;   // other section -> its nearest crossing
      for (std::size_t j = 0; j < hits.size(); ++j) {
        if (hits[j].s == hits[i].s) continue;
        auto it = nearest.find(hits[j].s);
        if (it == nearest.end() || std::abs(hits[j].se - hits[i].se) < std::abs(hits[it->second].se - hits[i].se))
          nearest[hits[j].s] = j;
      }
      for (auto [sec, j] : nearest) pairs.insert({std::min(i, j), std::max(i, j)});
    }
    for (auto [i, j] : pairs) {
      const double gap = std::abs(hits[i].se - hits[j].se) * len;
      // Two polygons approximating one smooth shape cross a line at chord points up to a
      // sagitta (about segment² / 8R) apart: only gaps beyond a tenth of the longer segment count.
      const double chord = std::max(segment_length(hits[i]), segment_length(hits[j]));
      if (gap <= std::max(snap, 0.1 * chord) || gap > max_gap) continue;
      ++disagree_places;
      if (gap > disagree_gap) {
        disagree_gap = gap;
        disagree_sections = {std::min(hits[i].s, hits[j].s), std::max(hits[i].s, hits[j].s)};
      }
    }
  }

  // Splits arrangement edge a-b into its chain.
  void build_chain(int a, int b) {
    const std::uint64_t key = edge_key(a, b);
    if (chains.count(key)) return;
    if (a > b) std::swap(a, b);
    const Vec<D> xa = P.vertices[a], xb = P.vertices[b];
    const double len = (xb - xa).norm();
    const std::vector<int> L = common_planes(P.vertex_planes[a], P.vertex_planes[b]);
    std::vector<std::pair<double, int>> split = {{0.0, a}, {1.0, b}};
    struct Hit { double se, tk; int s, c, k; bool at_vertex; };   // a contour segment crossing the edge
    std::vector<Hit> hits;
    for (int p : L) {
      if (!P.is_cut(p)) continue;
      const int s = p - P.first_cut;
      const auto& sec = S.sections[s];
      for (int c = 0; c < int(sec.contours.size()); ++c) {
        if constexpr (D == 2) {
          for (int j = 0; j < 2; ++j) {
            const Vec2 q = contour_point(s, c, j);
            const double t = (q - xa).dot(xb - xa) / (len * len);
            if (t * len < -snap || (1 - t) * len < -snap) continue;
            if (std::abs(t) * len <= snap) alias_contour_vertex(s, c, j, a);
            else if (std::abs(1 - t) * len <= snap) alias_contour_vertex(s, c, j, b);
            else split.push_back({t, contour_vertex(s, c, j)});
          }
        } else {
          const PlaneFrame F = frame_of(p);
          const Vec2 a2 = F(xa), b2 = F(xb), e = b2 - a2;
          const int n = int(sec.contours[c].rows());
          for (int k = 0; k < n; ++k) {
            const Vec2 p0 = F(contour_point(s, c, k)), p1 = F(contour_point(s, c, k + 1)), g = p1 - p0;
            const double lk = g.norm();
            const double denom = cross2(e, g);
            if (std::abs(denom) <= 1e-14 * len * lk) {   // parallel: a contour vertex may lie on the edge
              const double se = (p0 - a2).dot(e) / (len * len);
              const bool on_line = std::abs(cross2(e, p0 - a2)) / len <= snap;
              if (on_line && se * len >= -snap && (1 - se) * len >= -snap) hits.push_back({se, 0.0, s, c, k, true});
              continue;
            }
            const double se = cross2(p0 - a2, g) / denom;       // along the edge
            const double tk = cross2(p0 - a2, e) / denom;       // along the contour segment
            if (se * len < -snap || (1 - se) * len < -snap) continue;
            if (tk * lk < -snap || (1 - tk) * lk <= snap) continue;   // the next segment's start
            hits.push_back({se, tk, s, c, k, std::abs(tk) * lk <= snap});
          }
        }
      }
    }
    if constexpr (D == 3) {
      report_disagreements(hits, len);
      // Hits closer than `snap` along the edge are one point: where the contours of the two
      // planes through the edge meet their common line (consistent sections always do), or a
      // contour vertex lying on the edge.
      std::sort(hits.begin(), hits.end(), [](const Hit& x, const Hit& y) { return x.se < y.se; });
      for (std::size_t i = 0; i < hits.size();) {
        std::size_t j = i;
        while (j + 1 < hits.size() && (hits[j + 1].se - hits[j].se) * len <= snap) ++j;
        const double se = hits[i].se;
        const bool at_a = std::abs(se) * len <= snap, at_b = std::abs(1 - se) * len <= snap;
        int id = at_a ? a : (at_b ? b : -1);
        for (std::size_t m = i; m <= j && id < 0; ++m)
          if (hits[m].at_vertex) id = contour_vertex(hits[m].s, hits[m].c, hits[m].k);
        if (id < 0) id = add_vertex(xa + se * (xb - xa), L);
        for (int q : L) add_plane(B.planes[id], q);
        for (std::size_t m = i; m <= j; ++m) {
          const Hit& h = hits[m];
          if (h.at_vertex) {
            alias_contour_vertex(h.s, h.c, h.k, id);
          } else {
            mark_contour(id, contour_edge_normals[flat(h.s, h.c)][h.k]);
            crossings[{h.s, h.c, h.k}].push_back({h.tk, id});
          }
        }
        if (!at_a && !at_b) split.push_back({se, id});
        i = j + 1;
      }
    }
    std::sort(split.begin(), split.end());
    std::vector<int> chain;
    for (std::size_t i = 0; i < split.size(); ++i) {
      if (!chain.empty() && chain.back() == split[i].second) continue;
      if (!chain.empty()) {
        const double t0 = split[i - 1].first, t1 = split[i].first;
        const int pieces = std::max(1, int(std::ceil((t1 - t0) * len / h - 1e-9)));
        for (int q = 1; q < pieces; ++q)
          chain.push_back(add_vertex(xa + (t0 + (t1 - t0) * q / pieces) * (xb - xa), L));
      }
      chain.push_back(split[i].second);
    }
    chains[key] = chain;
  }

  std::vector<int> chain(int a, int b) const {
    std::vector<int> c = chains.at(edge_key(a, b));
    if (a > b) std::reverse(c.begin(), c.end());
    return c;
  }
};

// 3D only: in-plane inward normals of every contour edge (even-odd fill of the section).
void contour_normals(Builder<3>& bld) {
  const auto& S = bld.S;
  for (int s = 0; s < int(S.sections.size()); ++s) {
    const auto& sec = S.sections[s];
    Vec<3> u, v;
    const Vec<3> n = sec.normal.normalized();
    plane_frame(n, u, v);
    auto proj = [&](const Vec<3>& x) { return Vec2(x.dot(u), x.dot(v)); };
    for (int c = 0; c < int(sec.contours.size()); ++c) {
      const auto& C = sec.contours[c];
      const int m = int(C.rows());
      double area = 0.0;
      for (int j = 0; j < m; ++j) area += cross2(proj(C.row(j)), proj(C.row((j + 1) % m)));
      // nesting depth: how many other contours contain this one's first vertex
      int depth = 0;
      const Vec2 q = proj(C.row(0));
      for (int o = 0; o < int(sec.contours.size()); ++o) {
        if (o == c) continue;
        const auto& O = sec.contours[o];
        bool in = false;
        for (int j = 0, i = int(O.rows()) - 1; j < int(O.rows()); i = j++) {
          const Vec2 pi = proj(O.row(i)), pj = proj(O.row(j));
          if ((pj.y() > q.y()) != (pi.y() > q.y()) &&
              q.x() < (pi.x() - pj.x()) * (q.y() - pj.y()) / (pi.y() - pj.y()) + pj.x())
            in = !in;
        }
        depth += in;
      }
      const double side = (area > 0 ? 1.0 : -1.0) * (depth % 2 == 0 ? 1.0 : -1.0);
      std::vector<Vec<3>> N;
      for (int j = 0; j < m; ++j) {
        const Vec<3> t = (C.row((j + 1) % m) - C.row(j)).transpose();
        N.push_back(side * n.cross(t).normalized());   // n x t: left of t in the plane
      }
      bld.contour_edge_normals.push_back(N);
    }
  }
}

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
};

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
          for (int fi : faces_of_plane[plane]) {
            const auto& cyc = faces[fi].cycle;
            // the cycle is counter-clockwise around the outward normal; in this plane's frame it
            // runs either way: use the signed area to orient the inside test
            double area = 0.0;
            for (std::size_t q = 0; q < cyc.size(); ++q)
              area += cross2(F(P.vertices[cyc[q]]), F(P.vertices[cyc[(q + 1) % cyc.size()]]));
            const double orient = area > 0 ? 1.0 : -1.0;
            double depth = std::numeric_limits<double>::infinity();
            for (std::size_t q = 0; q < cyc.size(); ++q) {
              const Vec2 p0 = F(P.vertices[cyc[q]]), p1 = F(P.vertices[cyc[(q + 1) % cyc.size()]]);
              depth = std::min(depth, orient * cross2(p1 - p0, m - p0) / (p1 - p0).norm());
            }
            if (depth > best_depth) { best_depth = depth; best = fi; }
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
    for (std::size_t q = 0; q < boundary.size(); ++q)
      cdt.insert_constraint(insert(boundary[q]), insert(boundary[(q + 1) % boundary.size()]));
    for (auto& e : f.constraints) cdt.insert_constraint(insert(e.first), insert(e.second));

    // interior lattice points, kept clear of every constraint
    std::vector<std::pair<Vec2, Vec2>> segs;
    for (std::size_t q = 0; q < f.cycle.size(); ++q)
      segs.push_back({F(P.vertices[f.cycle[q]]), F(P.vertices[f.cycle[(q + 1) % f.cycle.size()]])});
    const std::size_t boundary_segs = segs.size();
    for (auto& e : f.constraints) segs.push_back({F(B.vertices[e.first]), F(B.vertices[e.second])});
    Eigen::AlignedBox<double, 2> box;
    for (int v : f.cycle) box.extend(F(P.vertices[v]));
    const double h = bld.h, clear = 0.5 * h;
    const double row = h * std::sqrt(0.75);   // a triangular lattice: equilateral triangles
    int r = 0;
    for (double y = box.min().y() + 0.5 * row; y < box.max().y(); y += row, ++r)
      for (double x = box.min().x() + (r % 2 ? 0.5 : 0.25) * h; x < box.max().x(); x += h) {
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
  }

  B.cells.assign(P.cells.size(), {});
  for (int c = 0; c < int(P.cells.size()); ++c)
    for (auto [fi, flip] : cell_faces[c])
      for (auto t : faces[fi].triangles) {
        if (flip) std::swap(t[1], t[2]);
        B.cells[c].push_back(t);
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
