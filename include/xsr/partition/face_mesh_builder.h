// Internal to mesh_cell_boundaries (not part of the API): the state shared by its two halves.
// edge_chains.cpp splits each arrangement edge into its chain of vertex ids (at the contours'
// crossings and at the spacing) and gives the contour vertices and crossings their ids;
// cell_boundaries.cpp meshes the faces from those chains and contour pieces.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <unordered_map>
#include <utility>
#include <vector>

#include "xsr/partition/cell_boundaries.h"

namespace xsr::detail {

inline double cross2(const Vec<2>& a, const Vec<2>& b) { return a.x() * b.y() - a.y() * b.x(); }

inline std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | std::uint64_t(b);
}

// 2D coordinates of a point in the frame of a plane, relative to the point o of the plane.
struct PlaneFrame {
  Vec<3> o, u, v, n;
  Vec<2> operator()(const Vec<3>& x) const { return Vec<2>((x - o).dot(u), (x - o).dot(v)); }
};

template <int D>
struct Builder {
  const Partition<D>& P;
  const Sections<D>& S;
  CellBoundaries<D>& B;
  double h = 0.0, snap = 0.0;
  std::map<std::array<int, 3>, int> contour_vertex_id;     // (section, contour, vertex) -> id
  // (section, position rounded to `snap`) -> ids: points of contours that touch (contours of
  // different labels) closer than `snap` are one vertex
  std::map<std::pair<int, std::array<std::int64_t, D>>, std::vector<int>> contour_point_ids;
  // (section, contour, segment) -> crossings (parameter along the segment, vertex id)
  std::map<std::array<int, 3>, std::vector<std::pair<double, int>>> crossings;
  std::unordered_map<std::uint64_t, std::vector<int>> chains;  // edge (a < b) -> ids from a to b
  std::vector<std::vector<Vec<3>>> contour_edge_normals;        // 3D: per section*contour, per edge
  std::vector<int> section_offset;                              // first flat contour index per section
  // 3D: per flat contour, the box of its points in its plane's frame (contour_frame_boxes), so
  // that an edge skips the contours it cannot meet without reading them
  std::vector<Eigen::AlignedBox<double, 2>> contour_frame_box;

  // Where the contours of two planes through an arrangement edge cross it at points farther
  // apart than `snap` and than polygons of one smooth shape would (scanned or traced data rarely
  // agree exactly), each plane keeps its own crossing; the places and the largest gap are
  // counted here and reported once. Each crossing is paired with every other section's nearest
  // crossing on the same edge; gaps beyond `max_gap` are not one place seen twice but different
  // parts of the shape.
  int disagree_places = 0;
  double disagree_gap = 0.0, max_gap = 0.0;
  std::pair<int, int> disagree_sections{-1, -1};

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
  int flat(int s, int c) const { return section_offset[s] + c; }

  // Inward in-plane normal at a contour vertex.
  Vec<D> vertex_normal(int s, int c, int j) const;
  // The id of a contour vertex, created on first use.
  int contour_vertex(int s, int c, int j);
  // The contour vertex coincides with an existing vertex (snapped).
  void alias_contour_vertex(int s, int c, int j, int id);
  // The frame of a hyperplane (D = 3; D = 2: unused).
  PlaneFrame frame_of(int plane) const;

  // A contour segment crossing an arrangement edge.
  struct Hit { double se, tk; int s, c, k; bool at_vertex; };
  double segment_length(const Hit& h) const;
  void report_disagreements(const std::vector<Hit>& hits, double len);

  // Splits arrangement edge a-b into its chain (once; later calls return at once).
  void build_chain(int a, int b);
  // The chain of a built edge, from a to b.
  std::vector<int> chain(int a, int b) const {
    std::vector<int> c = chains.at(edge_key(a, b));
    if (a > b) std::reverse(c.begin(), c.end());
    return c;
  }
};

extern template struct Builder<2>;
extern template struct Builder<3>;

// 3D only: in-plane inward normals of every contour edge (even-odd fill of the section), into
// bld.contour_edge_normals.
void contour_normals(Builder<3>& bld);
// 3D only: each contour's box in its plane's frame, into bld.contour_frame_box.
void contour_frame_boxes(Builder<3>& bld);

}  // namespace xsr::detail
