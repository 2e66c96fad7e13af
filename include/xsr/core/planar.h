// Planar helpers shared by every stage that works in a hyperplane: the plane's frame, signed
// area, even-odd point in contour (one, or many at once: EvenOddRegion), nesting, and repeated
// points. One copy of each.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>
#include "xsr/core/types.h"

namespace xsr {

// A right-handed orthonormal frame (u, v) of a plane with unit normal n (u × v = n), so that
// counter-clockwise seen from the normal's side is a positive signed area in (u, v).
void plane_frame(const Vec<3>& n, Vec<3>& u, Vec<3>& v);

// A contour (#P by 3) in the frame (u, v): #P by 2 coordinates.
Points<2> to_frame(const Points<3>& contour, const Vec<3>& u, const Vec<3>& v);
// Each contour in the frame (u, v).
std::vector<Points<2>> to_frame(const std::vector<Points<3>>& contours, const Vec<3>& u, const Vec<3>& v);

// Signed area of a closed polygon (#P by 2, first point not repeated): > 0 if counter-clockwise.
// Summed relative to the first point, so that small rings far from the origin keep their sign.
double signed_area(const Points<2>& ring);

// Even-odd (crossing number) test: is q inside the closed polygon (#P by 2)? Points on the
// boundary may fall either way.
bool contains_point(const Points<2>& ring, const Vec<2>& q);

// The even-odd region of several closed polygons (each #P by 2) for many point queries: the
// same crossing rule as contains_point, hence the same answer as XOR-ing it over the rings, but
// the edges sorted into horizontal bands so that a query reads only the edges of its band (a
// section's contours of 1e5 points: the test per face-mesh vertex grew with the points).
class EvenOddRegion {
 public:
  EvenOddRegion() = default;
  explicit EvenOddRegion(const std::vector<Points<2>>& rings);
  bool contains(const Vec<2>& q) const;

 private:
  struct Edge {
    double xi, yi, xj, yj;   // from end j to end i, as contains_point reads it
  };
  int band(double y) const;
  std::vector<Edge> edges;
  std::vector<std::size_t> first;       // band b holds in_band[first[b] .. first[b + 1])
  std::vector<std::uint32_t> in_band;   // edge indices
  double y_min = 0, y_max = 0, per_unit = 0;
  int bands = 0;
};

// For each ring, the other rings (of at least 3 points) that contain its first point, in
// increasing order; an empty ring is in none.
std::vector<std::vector<std::size_t>> containing_rings(const std::vector<Points<2>>& rings);

// For each ring, how many of the other rings contain its first point (even-odd nesting: even
// depth is an outer ring, odd a hole); the sizes of containing_rings.
std::vector<int> nesting_depths(const std::vector<Points<2>>& rings);

// In-plane inward unit normals of the edges of contours (#P by 3 each) lying in the plane with
// unit normal n: per contour, edge j from point j to point j + 1 (cyclic), inward by the
// even-odd fill of all the contours together; a zero-length edge gets 0.
std::vector<std::vector<Vec<3>>> inward_edge_normals(const std::vector<Points<3>>& contours, const Vec<3>& n);

// The rows of the contour (#P by D) kept when consecutive points closer than tol count once, the
// closing pair included (the first point kept), in increasing order.
template <int D>
std::vector<Eigen::Index> distinct_point_rows(const Points<D>& contour, double tol);

// The contour (#P by D) without consecutive points closer than tol, the closing pair included
// (the first point kept): the rows of distinct_point_rows.
template <int D>
Points<D> without_repeated_points(const Points<D>& contour, double tol);

}  // namespace xsr
